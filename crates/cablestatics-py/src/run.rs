//! Long native runs watched from Python: progress callbacks, Ctrl-C and exceptions.

use std::sync::atomic::Ordering;
use std::sync::{Condvar, Mutex};
use std::time::Duration;

use cablestatics_core::dgp::Progress;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the calling thread checks signals and reports progress.
const INTERVAL: Duration = Duration::from_millis(100);

/// Run `work` on a worker thread while the calling thread, about ten times a second, checks
/// Python's signals and calls `progress(done, total)` with `counter`'s counts (and once more at
/// the end). An exception from either (`KeyboardInterrupt` from Ctrl-C, or one the callback
/// raises) raises `counter`'s cancel flag, so that the work stops starting paths, and is raised
/// as soon as the work has returned. A panic of the work is a `RuntimeError`.
pub(crate) fn watched<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    counter: &Progress,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    // The worker says when it is done, so that the wait ends at once rather than at the next
    // tick.
    let done = (Mutex::new(false), Condvar::new());
    std::thread::scope(|scope| -> PyResult<T> {
        let worker = scope.spawn(|| {
            let result = work();
            *done.0.lock().unwrap_or_else(|e| e.into_inner()) = true;
            done.1.notify_all();
            result
        });
        let mut raised = None;
        loop {
            let signalled = py.detach(|| {
                let flag = done.0.lock().unwrap_or_else(|e| e.into_inner());
                match done
                    .1
                    .wait_timeout_while(flag, INTERVAL, |finished| !*finished)
                {
                    Ok((flag, _)) => *flag,
                    Err(e) => *e.into_inner().0,
                }
            });
            // A worker that panicked never sets the flag.
            if signalled || worker.is_finished() {
                break;
            }
            if raised.is_none() {
                if let Err(e) = py.check_signals() {
                    raised = Some(e);
                } else if let Some(cb) = progress {
                    let d = counter.done.load(Ordering::Relaxed);
                    let t = counter.total.load(Ordering::Relaxed);
                    if let Err(e) = cb.call1((d, t)) {
                        raised = Some(e);
                    }
                }
                if raised.is_some() {
                    // No new path starts; the wait ends when the paths in flight have.
                    counter.cancel.store(true, Ordering::Relaxed);
                }
            }
        }
        let result = py.detach(|| worker.join());
        if let Some(e) = raised {
            return Err(e);
        }
        if let Some(cb) = progress {
            let total = counter.total.load(Ordering::Relaxed);
            cb.call1((total, total))?;
        }
        result.map_err(|_| PyRuntimeError::new_err("the solver panicked"))
    })
}

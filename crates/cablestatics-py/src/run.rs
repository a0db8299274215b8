//! Long native runs watched from Python: progress callbacks, Ctrl-C and exceptions.
//!
//! Every long run takes a [`RunContext`]. [`Watch::poll`] is the one place that checks Python's
//! signals and calls the `progress(done, total)` callback: [`watched`] polls from the calling
//! thread while the work runs on a worker thread (the direct problem, the preparation of a start
//! system), and [`Watch::listen`] polls at each step of a run made on the calling thread itself
//! (tracking, one sample at a time).
//!
//! A watched run returns its value with the exception that stopped it ([`Watched`]): a caller
//! raises it ([`Watched::value`]), or, for Ctrl-C, returns what the run had done
//! ([`Watched::value_unless_failed`]), as the direct problem does.

use std::sync::{Condvar, Mutex};
use std::time::Duration;

use cablestatics_core::RunContext;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;

/// How often the calling thread checks signals and reports progress.
const INTERVAL: Duration = Duration::from_millis(100);

/// Python's side of a run: the progress callback, if any, and the first exception raised (by
/// Ctrl-C or by the callback), which stops the run.
pub(crate) struct Watch {
    progress: Option<Py<PyAny>>,
    raised: Mutex<Option<PyErr>>,
}

impl Watch {
    /// Watching with the callback `progress`, if given.
    pub(crate) fn new(progress: Option<&Bound<'_, PyAny>>) -> Watch {
        Watch {
            progress: progress.map(|cb| cb.clone().unbind()),
            raised: Mutex::new(None),
        }
    }

    /// Check Python's signals, then call `progress(done, total)`; `false` (and the exception
    /// kept) if either raised. Once an exception is kept, does nothing and returns `false`.
    pub(crate) fn poll(&self, py: Python<'_>, done: usize, total: usize) -> bool {
        let mut raised = self.raised.lock().unwrap_or_else(|e| e.into_inner());
        if raised.is_some() {
            return false;
        }
        let result = py.check_signals().and_then(|()| match &self.progress {
            Some(cb) => cb.call1(py, (done, total)).map(|_| ()),
            None => Ok(()),
        });
        match result {
            Ok(()) => true,
            Err(e) => {
                *raised = Some(e);
                false
            }
        }
    }

    /// A listener for [`RunContext::with_listener`], for a run made on the calling thread:
    /// [`Watch::poll`] at each step; an exception cancels the run.
    pub(crate) fn listen(&self, done: usize, total: usize) -> bool {
        Python::attach(|py| self.poll(py, done, total))
    }

    /// The exception kept, if any.
    pub(crate) fn take_raised(&self) -> Option<PyErr> {
        self.raised.lock().unwrap_or_else(|e| e.into_inner()).take()
    }

    /// Call `progress(total, total)`, if there is a callback: the report of a finished run.
    fn finish(&self, py: Python<'_>, total: usize) -> PyResult<()> {
        if let Some(cb) = &self.progress {
            cb.call1(py, (total, total))?;
        }
        Ok(())
    }
}

/// What a watched run returned, and the exception that stopped it, if one did.
pub(crate) struct Watched<T> {
    value: T,
    raised: Option<PyErr>,
}

impl<T> Watched<T> {
    /// The value, or the exception that stopped the run.
    pub(crate) fn value(self) -> PyResult<T> {
        match self.raised {
            Some(e) => Err(e),
            None => Ok(self.value),
        }
    }

    /// The value, also when Ctrl-C (`KeyboardInterrupt`) stopped the run: the run was then
    /// cancelled (it stopped as interrupted) and the value holds what it had done. Any other
    /// exception (one the progress callback raised) is raised.
    pub(crate) fn value_unless_failed(self, py: Python<'_>) -> PyResult<T> {
        match self.raised {
            Some(e) if !e.is_instance_of::<PyKeyboardInterrupt>(py) => Err(e),
            _ => Ok(self.value),
        }
    }
}

/// Run `work` on a worker thread while the calling thread, about ten times a second, checks
/// Python's signals and calls `progress(done, total)` with `run`'s counts (and once more at the
/// end of a run that nothing stopped). An exception from either (`KeyboardInterrupt` from
/// Ctrl-C, or one the callback raises) cancels `run`, so that the work stops starting paths,
/// and is returned with the work's value as soon as the work has returned (so is one the
/// final `progress` call raises). A panic of the work is a `RuntimeError`.
pub(crate) fn watched<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    run: &RunContext,
    work: impl FnOnce() -> T + Send,
) -> PyResult<Watched<T>> {
    let watch = Watch::new(progress);
    // The worker says when it is done, so that the wait ends at once rather than at the next
    // tick.
    let done = (Mutex::new(false), Condvar::new());
    std::thread::scope(|scope| -> PyResult<Watched<T>> {
        let worker = scope.spawn(|| {
            let result = work();
            *done.0.lock().unwrap_or_else(|e| e.into_inner()) = true;
            done.1.notify_all();
            result
        });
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
            let (d, t) = run.progress();
            if !watch.poll(py, d, t) {
                // No new path starts; the wait ends when the paths in flight have.
                run.cancel();
            }
        }
        let value = py
            .detach(|| worker.join())
            .map_err(|_| PyRuntimeError::new_err("the solver panicked"))?;
        // The report of a finished run may raise too (Ctrl-C in the callback): the run is done.
        let raised = match watch.take_raised() {
            Some(e) => Some(e),
            None => watch.finish(py, run.progress().1).err(),
        };
        Ok(Watched { value, raised })
    })
}

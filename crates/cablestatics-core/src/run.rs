//! The context of a long run: when to stop, and how far it has got ([`RunContext`]).
//!
//! Every long operation (tracking paths, solving a system, the direct problem, preparing a start
//! system, following an equilibrium along a trajectory) takes one `&RunContext`. The run checks
//! [`RunContext::is_stopped`] before it starts each unit of work (a path, a sample): once the
//! deadline has passed or the context was cancelled, no new unit starts; units already running
//! end, so a run stops within the time of one unit. The first cause seen is remembered
//! ([`Stopped`]).
//!
//! The run counts its progress in the context (`done` of `total`, in the operation's own unit:
//! paths, subsets, samples), readable from any thread ([`RunContext::progress`]), and tells an
//! optional listener ([`RunContext::with_listener`]) of each step on the thread that made it.
//! [`RunContext::unbounded`] never stops and reports to no one: the simple case.

use std::fmt;
use std::sync::atomic::{AtomicBool, AtomicU8, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Why a run stopped before it had done all its work.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stopped {
    /// The wall-clock deadline passed.
    Timeout,
    /// The context was cancelled (Ctrl-C, or a listener that asked to stop).
    Interrupted,
}

impl Stopped {
    /// Short lowercase name: `timeout` or `interrupted`.
    pub fn name(&self) -> &'static str {
        match self {
            Stopped::Timeout => "timeout",
            Stopped::Interrupted => "interrupted",
        }
    }
}

const RUNNING: u8 = 0;
const TIMEOUT: u8 = 1;
const INTERRUPTED: u8 = 2;

/// Told of each step of a run, with `(done, total)`, on the thread that made it; returns `false`
/// to cancel the run.
pub type Listener<'a> = &'a (dyn Fn(usize, usize) -> bool + Sync);

/// A deadline and a cancel flag, checked before each unit of work starts, and the progress of
/// the run; shared by every thread of the run.
pub struct RunContext<'a> {
    deadline: Option<Instant>,
    cancel: AtomicBool,
    state: AtomicU8,
    done: AtomicUsize,
    total: AtomicUsize,
    listener: Option<Listener<'a>>,
    parent: Option<&'a RunContext<'a>>,
}

impl fmt::Debug for RunContext<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (done, total) = self.progress();
        f.debug_struct("RunContext")
            .field("deadline", &self.deadline)
            .field("stopped", &self.stopped())
            .field("done", &done)
            .field("total", &total)
            .field("listener", &self.listener.is_some())
            .field("child", &self.parent.is_some())
            .finish()
    }
}

impl Default for RunContext<'_> {
    /// [`RunContext::unbounded`].
    fn default() -> Self {
        RunContext::unbounded()
    }
}

impl<'a> RunContext<'a> {
    /// Never stops unless cancelled; reports to no listener.
    pub fn unbounded() -> RunContext<'a> {
        RunContext {
            deadline: None,
            cancel: AtomicBool::new(false),
            state: AtomicU8::new(RUNNING),
            done: AtomicUsize::new(0),
            total: AtomicUsize::new(0),
            listener: None,
            parent: None,
        }
    }

    /// Stops `timeout` after now (no deadline if `None`, or if too far to represent).
    pub fn with_timeout(timeout: Option<Duration>) -> RunContext<'a> {
        RunContext {
            deadline: timeout.and_then(|t| Instant::now().checked_add(t)),
            ..RunContext::unbounded()
        }
    }

    /// The same context, telling `listener` of each step ([`RunContext::advance`],
    /// [`RunContext::set_progress`]) on the thread that made it. A listener that returns `false`
    /// cancels the run.
    pub fn with_listener(self, listener: Listener<'a>) -> RunContext<'a> {
        RunContext {
            listener: Some(listener),
            ..self
        }
    }

    /// A context for a part of this run that must not count in its progress (retries, inner
    /// loops): it stops when this one does, and counts in its own counters, which nobody reads.
    pub fn child(&self) -> RunContext<'_> {
        RunContext {
            parent: Some(self),
            ..RunContext::unbounded()
        }
    }

    /// Cancel the run (from any thread): no new unit of work starts, and the run stops with
    /// [`Stopped::Interrupted`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether no more work may start. Once true, stays true.
    pub fn is_stopped(&self) -> bool {
        if self.state.load(Ordering::Relaxed) != RUNNING {
            return true;
        }
        let cause = if self.cancel.load(Ordering::Relaxed) {
            INTERRUPTED
        } else if self.deadline.is_some_and(|d| Instant::now() >= d) {
            TIMEOUT
        } else if let Some(p) = self.parent.filter(|p| p.is_stopped()) {
            p.state.load(Ordering::Relaxed)
        } else {
            return false;
        };
        // The first cause seen wins.
        let _ = self
            .state
            .compare_exchange(RUNNING, cause, Ordering::Relaxed, Ordering::Relaxed);
        true
    }

    /// Why the run stopped, if it did (as last seen by [`RunContext::is_stopped`]).
    pub fn stopped(&self) -> Option<Stopped> {
        match self.state.load(Ordering::Relaxed) {
            TIMEOUT => Some(Stopped::Timeout),
            INTERRUPTED => Some(Stopped::Interrupted),
            _ => None,
        }
    }

    /// Units of work done so far and in all.
    pub fn progress(&self) -> (usize, usize) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }

    /// Start counting: `total` units to do, none done.
    pub fn set_total(&self, total: usize) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
    }

    /// One more unit of work done; tells the listener.
    pub fn advance(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.tell(done, self.total.load(Ordering::Relaxed));
    }

    /// `done` units of `total` done; tells the listener.
    pub fn set_progress(&self, done: usize, total: usize) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(done, Ordering::Relaxed);
        self.tell(done, total);
    }

    fn tell(&self, done: usize, total: usize) {
        if let Some(listen) = self.listener {
            if !listen(done, total) {
                self.cancel();
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_context_without_deadline_or_cancel_never_stops() {
        let run = RunContext::unbounded();
        assert!(!run.is_stopped());
        assert_eq!(run.stopped(), None);
        let far = RunContext::with_timeout(Some(Duration::from_secs(3600)));
        assert!(!far.is_stopped());
    }

    #[test]
    fn a_past_deadline_stops_with_timeout_and_stays_stopped() {
        let run = RunContext::with_timeout(Some(Duration::ZERO));
        assert!(run.is_stopped());
        assert_eq!(run.stopped(), Some(Stopped::Timeout));
        assert!(run.is_stopped());
    }

    #[test]
    fn cancel_stops_with_interrupted_and_the_first_cause_wins() {
        let run = RunContext::with_timeout(Some(Duration::from_secs(3600)));
        assert!(!run.is_stopped());
        run.cancel();
        assert!(run.is_stopped());
        assert_eq!(run.stopped(), Some(Stopped::Interrupted));
        let both = RunContext::with_timeout(Some(Duration::ZERO));
        both.cancel();
        assert!(both.is_stopped());
        assert_eq!(both.stopped().map(|s| s.name()), Some("interrupted"));
        let huge = RunContext::with_timeout(Some(Duration::MAX));
        assert!(!huge.is_stopped());
    }

    #[test]
    fn a_child_stops_with_its_parent_and_counts_apart() {
        let run = RunContext::unbounded();
        run.set_total(3);
        let child = run.child();
        child.advance();
        assert_eq!(run.progress(), (0, 3));
        assert!(!child.is_stopped());
        run.cancel();
        assert!(child.is_stopped());
        assert_eq!(child.stopped(), Some(Stopped::Interrupted));
        assert_eq!(run.stopped(), Some(Stopped::Interrupted));
    }

    #[test]
    fn a_listener_sees_each_step_and_may_cancel() {
        let seen = std::sync::Mutex::new(Vec::new());
        let listen = |d: usize, t: usize| {
            seen.lock().unwrap().push((d, t));
            d < 2
        };
        let run = RunContext::unbounded().with_listener(&listen);
        run.set_total(3);
        run.advance();
        assert!(!run.is_stopped());
        run.set_progress(2, 3);
        assert!(run.is_stopped());
        assert_eq!(*seen.lock().unwrap(), vec![(1, 3), (2, 3)]);
    }
}

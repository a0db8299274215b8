//! The events of a track, their location in time by bisection, and what follows each.
//!
//! After every accepted substep the new state is compared with the previous one (same taut
//! set). An event has happened when a taut cable's tension has become negative (`slack`), a
//! slack cable's distance has exceeded its length (`taut`), or `H_r` has gained or lost a
//! negative eigenvalue (`stability_lost`, `stability_gained`: its smallest eigenvalue, the
//! stability margin, has crossed zero). Its time is then bracketed
//! by bisection, each midpoint corrected by Newton's method from the interpolated pose, until
//! the bracket is shorter than [`super::TrackOptions::time_tol`]; the event is reported at the
//! bracket's upper end, where it has happened. When several events happen in one substep the
//! earliest is handled first and the others are found again by the next substeps.
//!
//! What follows: `slack` and `taut` change the taut set and tracking goes on;
//! `stability_gained` is only recorded; `stability_lost` and `fold` start a fall
//! ([`super::fall`]). A `slack` or `taut` event whose new taut set holds the platform in an
//! unstable equilibrium is followed at once by `stability_lost` and a fall: this is how a
//! cable that tightens against a free rotation (a 2-cable platform hanging from one cable,
//! turned the wrong way) makes the platform turn over into the other operation mode.

use super::continuation::{motion, TrackState, Tracker};
use super::fall::{self, Fall};
use super::TrackEvent;
use crate::stability::StabilityClass;

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// A taut cable's tension reached zero: it went slack and left the taut set.
    Slack,
    /// A slack cable's distance reached its length: it became taut and joined the taut set.
    Taut,
    /// The smallest eigenvalue of `H_r` crossed zero downwards (became negative): the
    /// equilibrium became unstable.
    StabilityLost,
    /// The smallest eigenvalue of `H_r` crossed zero upwards (no negative eigenvalue left).
    StabilityGained,
    /// Newton's method cannot follow the branch further: it turns back in the lengths.
    Fold,
}

impl EventKind {
    /// `slack`, `taut`, `stability_lost`, `stability_gained` or `fold`.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Slack => "slack",
            EventKind::Taut => "taut",
            EventKind::StabilityLost => "stability_lost",
            EventKind::StabilityGained => "stability_gained",
            EventKind::Fold => "fold",
        }
    }
}

impl std::fmt::Display for EventKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// One candidate event between two states of the same taut set.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Watch {
    Slack(usize),
    Taut(usize),
    Stability(bool),
}

/// A tension below `-ZERO_BAND` times the weight, or a slack cable's distance above `1 +
/// ZERO_BAND` times its length, is a sign change; within the band it is the zero that a cable
/// sits at just after it has changed sets (Newton's method leaves it there to about 1e-12).
/// Without the band, a cable left a hair past zero by its own event would never be seen to
/// cross again: a slack cable could then be stretched, or a taut one push, with no event.
const ZERO_BAND: f64 = 1e-9;

impl Watch {
    /// Whether the event has happened at `s` (it had not at the start of the substep);
    /// `weight`: the platform's.
    fn happened(self, s: &TrackState, weight: f64) -> bool {
        match self {
            Watch::Slack(i) => s.tensions[i] < -ZERO_BAND * weight,
            Watch::Taut(i) => s.distances[i] > s.lengths[i] * (1.0 + ZERO_BAND),
            Watch::Stability(was_unstable) => unstable(s) != was_unstable,
        }
    }
}

/// `H_r` has a negative eigenvalue (beyond the zero threshold): the equilibrium is unstable.
/// A zero eigenvalue alone (class `>=`, e.g. a free rotation, or a cable whose tension is just
/// reaching zero) is not: it is the boundary that the margin crosses.
fn unstable(s: &TrackState) -> bool {
    matches!(
        s.class,
        StabilityClass::Indefinite
            | StabilityClass::NegativeDefinite
            | StabilityClass::NegativeSemidefinite
    )
}

/// The events that happened between `a` and `b`.
fn watches(a: &TrackState, b: &TrackState, weight: f64) -> Vec<Watch> {
    let mut out = Vec::new();
    for i in 0..a.lengths.len() {
        let w = if a.taut.contains(&i) {
            Watch::Slack(i)
        } else {
            Watch::Taut(i)
        };
        if !w.happened(a, weight) && w.happened(b, weight) {
            out.push(w);
        }
    }
    let w = Watch::Stability(unstable(a));
    if w.happened(b, weight) {
        out.push(w);
    }
    out
}

/// Most taut-set changes in a row without the time moving on by `time_tol`: beyond it the
/// cable set chatters, which the model of inextensible cables cannot resolve.
const MAX_CHATTER: usize = 4;

/// A track in progress.
#[derive(Debug)]
pub(crate) struct Run<'a> {
    tracker: Tracker<'a>,
    cur: TrackState,
    prev: Option<TrackState>,
    step: f64,
    states: Vec<TrackState>,
    event_rows: Vec<usize>,
    events: Vec<TrackEvent>,
    steps: usize,
    chatter: (f64, usize),
}

impl<'a> Run<'a> {
    pub(crate) fn new(tracker: Tracker<'a>, first: TrackState) -> Self {
        let step = tracker.options.max_step / 4.0;
        Run {
            tracker,
            states: vec![first.clone()],
            cur: first,
            prev: None,
            step,
            event_rows: Vec::new(),
            events: Vec::new(),
            steps: 0,
            chatter: (f64::NEG_INFINITY, 0),
        }
    }

    pub(crate) fn finish(self) -> (Vec<TrackState>, Vec<usize>, Vec<TrackEvent>, usize) {
        (self.states, self.event_rows, self.events, self.steps)
    }

    /// Track up to the sample time `t_end` and record the state there; `Err(why)` if tracking
    /// cannot go on.
    pub(crate) fn advance_to(&mut self, t_end: f64) -> Result<(), String> {
        let o = self.tracker.options;
        let size = self.tracker.robot.size();
        while self.cur.time < t_end {
            let h = self.step.min(t_end - self.cur.time);
            let t = if h >= t_end - self.cur.time {
                t_end
            } else {
                self.cur.time + h
            };
            let guess = self.tracker.predict(self.prev.as_ref(), &self.cur, t);
            let next = self
                .tracker
                .correct(t, &guess, &self.cur.taut)
                .filter(|s| {
                    motion(self.tracker.robot, &self.cur.pose, &s.pose) <= o.max_motion * size
                })
                .filter(|s| {
                    motion(self.tracker.robot, &guess, &s.pose) <= 0.25 * o.max_motion * size
                });
            let Some(next) = next else {
                if h <= o.time_tol {
                    let state = self.cur.clone();
                    self.leave(EventKind::Fold, Vec::new(), state)?;
                    continue;
                }
                self.step = h / 2.0;
                continue;
            };
            let found = watches(&self.cur, &next, self.tracker.robot.weight());
            if found.is_empty() {
                self.steps += 1;
                if o.record_substeps && next.time < t_end {
                    self.states.push(next.clone());
                }
                self.prev = Some(std::mem::replace(&mut self.cur, next));
                self.step = (h * 1.5).min(o.max_step);
                continue;
            }
            let (watch, at) = found
                .into_iter()
                .map(|w| (w, self.locate(w, next.clone())))
                .min_by(|a, b| a.1.time.total_cmp(&b.1.time))
                .expect("at least one event");
            self.handle(watch, at)?;
        }
        // A fall that lands after `t_end` skips that sample: the platform was moving.
        if self.cur.time == t_end {
            self.states.push(self.cur.clone());
        }
        Ok(())
    }

    /// Bisect between the current state and `b`, where `w` has happened, to the time tolerance;
    /// returns the first bracketing state where it has happened.
    fn locate(&self, w: Watch, mut b: TrackState) -> TrackState {
        let mut a = self.cur.clone();
        let tol = self.tracker.options.time_tol;
        while b.time - a.time > tol {
            let t = 0.5 * (a.time + b.time);
            let guess = super::continuation::interpolate(&a.pose, &b.pose, 0.5);
            let Some(m) = self.tracker.correct(t, &guess, &a.taut) else {
                break;
            };
            if w.happened(&m, self.tracker.robot.weight()) {
                b = m;
            } else {
                a = m;
            }
        }
        b
    }

    fn record(
        &mut self,
        kind: EventKind,
        cables: Vec<usize>,
        state: TrackState,
        fall: Option<Fall>,
    ) {
        self.event_rows.push(self.states.len());
        self.states.push(state.clone());
        self.events.push(TrackEvent {
            kind,
            time: state.time,
            cables,
            state,
            fall,
        });
    }

    fn handle(&mut self, w: Watch, at: TrackState) -> Result<(), String> {
        match w {
            Watch::Stability(false) => self.leave(EventKind::StabilityLost, Vec::new(), at),
            Watch::Stability(true) => {
                self.record(EventKind::StabilityGained, Vec::new(), at.clone(), None);
                self.prev = None;
                self.cur = at;
                Ok(())
            }
            Watch::Slack(i) | Watch::Taut(i) => {
                let tol = self.tracker.options.time_tol;
                if at.time - self.chatter.0 <= tol {
                    self.chatter.1 += 1;
                } else {
                    self.chatter = (at.time, 0);
                }
                let mut taut = at.taut.clone();
                let kind = if let Watch::Slack(_) = w {
                    taut.retain(|&j| j != i);
                    EventKind::Slack
                } else {
                    taut.push(i);
                    taut.sort_unstable();
                    EventKind::Taut
                };
                if self.chatter.1 >= MAX_CHATTER {
                    return self.leave(EventKind::Fold, vec![i], at);
                }
                if taut.is_empty() {
                    self.record(kind, vec![i], at.clone(), None);
                    return Err(format!(
                        "at t = {}, the last taut cable went slack: the platform falls freely",
                        at.time
                    ));
                }
                let Some(next) = self.tracker.correct(at.time, &at.pose, &taut) else {
                    return self.leave(kind, vec![i], at);
                };
                self.record(kind, vec![i], next.clone(), None);
                // The new taut set may hold the platform only in an unstable equilibrium (a
                // cable that tightens on the far side of a free rotation): it cannot stay.
                // The margin did not cross zero along a branch, so no other watch sees this.
                if unstable(&next) && !unstable(&at) {
                    return self.leave(EventKind::StabilityLost, Vec::new(), next);
                }
                self.prev = None;
                self.cur = next;
                self.step = self.step.max(10.0 * tol);
                Ok(())
            }
        }
    }

    /// The platform leaves the tracked equilibrium at `at`: simulate the fall, record the event,
    /// and resume from where it lands.
    fn leave(&mut self, kind: EventKind, cables: Vec<usize>, at: TrackState) -> Result<(), String> {
        let f = fall::fall(&self.tracker, &at, kind == EventKind::StabilityLost);
        let landed = f.landed_state.clone();
        let decided = f.landed.is_some();
        let why = f.note.clone();
        self.record(kind, cables, at, Some(f));
        match landed {
            Some(s) if decided => {
                self.states.push(s.clone());
                self.prev = None;
                self.cur = s;
                self.step = self.tracker.options.max_step / 4.0;
                Ok(())
            }
            _ => Err(why),
        }
    }
}

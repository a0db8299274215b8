//! Tracking one equilibrium while the winches change the cable lengths.
//!
//! The lengths are given at sample times `t_k` and vary linearly in between
//! ([`Trajectory`]). From a start equilibrium (pose and taut set, e.g. one found by
//! [`crate::dgp`]), [`track`] follows the equilibrium of the current taut set with small adaptive
//! substeps ([`continuation`]): a secant predictor, then Newton's method on the real equilibrium
//! equations of the taut set ([`crate::polish()`]: cable lengths, force and moment, with the
//! quaternion kept unit), whose least-squares (SVD) steps keep free rotations from breaking it.
//!
//! Along the way it watches for [`events`], each located in time by bisection:
//!
//! - [`EventKind::Slack`]: a taut cable's tension reaches zero: the cable leaves the taut set;
//! - [`EventKind::Taut`]: a slack cable's distance `|B_i - A_i|` reaches its length: it joins;
//! - [`EventKind::StabilityLost`] / [`EventKind::StabilityGained`]: the smallest eigenvalue of
//!   the reduced Hessian `H_r`, the stability margin, becomes negative (stops being negative);
//! - [`EventKind::Fold`]: Newton's method cannot follow the branch any further (it turns back in
//!   the lengths).
//!
//! After a stability loss or a fold the platform leaves the equilibrium. The fall is assumed
//! fast compared with the winches: the lengths are frozen at their value a short delay
//! ([`TrackOptions::fall_delay`]) after the event, every stable equilibrium at those lengths is
//! computed by [`crate::dgp`], the fall itself is simulated ([`crate::dynamics::settle`]) from the
//! pose at the event, and the settled pose is matched to the nearest stable equilibrium
//! ([`Fall`]). Tracking resumes there. When the simulation does not come to rest, or comes to
//! rest away from every stable equilibrium, the event says so and tracking stops.

pub mod continuation;
pub mod events;
pub mod fall;

use std::time::Instant;

use crate::error::{model_err, pose_err, Error};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::run::RunContext;
use crate::tolerance::Tolerances;

pub use continuation::TrackState;
pub use events::EventKind;
pub use fall::Fall;

/// Cable lengths as a function of time: samples `(t_k, rho(t_k))`, linear in between.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    times: Vec<f64>,
    lengths: Vec<Vec<f64>>,
}

impl Trajectory {
    /// A trajectory of `n` cables from sample times (strictly increasing, finite, at least two)
    /// and one row of `n` positive finite lengths per sample.
    ///
    /// # Errors
    /// [`Error::Model`] naming the first bad sample.
    ///
    /// ```
    /// use cablestatics_core::track::Trajectory;
    /// let traj = Trajectory::new(2, vec![0.0, 1.0], vec![vec![6.0, 6.0], vec![7.0, 5.0]]).unwrap();
    /// assert_eq!(traj.at(0.25), vec![6.25, 5.75]);
    /// assert!(Trajectory::new(2, vec![0.0, 0.0], vec![vec![6.0, 6.0]; 2]).is_err());
    /// ```
    pub fn new(n: usize, times: Vec<f64>, lengths: Vec<Vec<f64>>) -> Result<Trajectory, Error> {
        if times.len() < 2 {
            return Err(model_err(format!(
                "a trajectory needs at least two samples (got {})",
                times.len()
            ))
            .into());
        }
        if lengths.len() != times.len() {
            return Err(model_err(format!(
                "{} times but {} rows of lengths",
                times.len(),
                lengths.len()
            ))
            .into());
        }
        for (k, (t, row)) in times.iter().zip(&lengths).enumerate() {
            if !t.is_finite() {
                return Err(model_err(format!("sample {k}: time must be finite (got {t})")).into());
            }
            if k > 0 && *t <= times[k - 1] {
                return Err(model_err(format!(
                    "sample {k}: times must increase strictly (t = {t} after {})",
                    times[k - 1]
                ))
                .into());
            }
            if row.len() != n {
                return Err(model_err(format!(
                    "sample {k}: expected {n} lengths, one per cable (got {})",
                    row.len()
                ))
                .into());
            }
            if let Some((i, l)) = row
                .iter()
                .enumerate()
                .find(|(_, l)| !(l.is_finite() && **l > 0.0))
            {
                return Err(model_err(format!(
                    "sample {k}: length of cable {i} must be finite and > 0 (got {l})"
                ))
                .into());
            }
        }
        Ok(Trajectory { times, lengths })
    }

    /// Sample times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// First sample time.
    pub fn start(&self) -> f64 {
        self.times[0]
    }

    /// Last sample time.
    pub fn end(&self) -> f64 {
        self.times[self.times.len() - 1]
    }

    /// Lengths at time `t`, linear between samples, held constant outside them.
    pub fn at(&self, t: f64) -> Vec<f64> {
        let k = self.times.partition_point(|&s| s <= t);
        if k == 0 {
            return self.lengths[0].clone();
        }
        if k == self.times.len() {
            return self.lengths[k - 1].clone();
        }
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let w = (t - t0) / (t1 - t0);
        self.lengths[k - 1]
            .iter()
            .zip(&self.lengths[k])
            .map(|(a, b)| a + w * (b - a))
            .collect()
    }
}

/// Options of [`track`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackOptions {
    /// Events are located to this time (absolute, in the trajectory's time unit); `<= 0`: a
    /// millionth of the duration.
    pub time_tol: f64,
    /// Largest substep; `<= 0`: a fiftieth of the duration.
    pub max_step: f64,
    /// Largest motion of `G` or of an attach point in one substep, relative to the robot's size.
    pub max_motion: f64,
    /// Newton iterations allowed per substep.
    pub newton_iterations: usize,
    /// Target of Newton's method (largest scaled residual, see [`crate::polish()`]).
    pub newton_tol: f64,
    /// Time between an event and the lengths at which the fall is simulated; `<= 0`: a thousandth
    /// of the duration (at least ten times `time_tol`).
    pub fall_delay: f64,
    /// Size of the initial push along the softest mode of `H_r`, relative to the length scale.
    pub push: f64,
    /// A settled pose matches a stable equilibrium closer than this, relative to the size.
    pub match_tol: f64,
    /// Seed of the direct problems solved after a fall.
    pub seed: u64,
    /// Worker threads of those direct problems (0: every core).
    pub threads: usize,
    /// Tolerances of the statics and stability tests.
    pub tolerances: Tolerances,
    /// Record the state after every accepted substep too, not only at the samples and events.
    pub record_substeps: bool,
}

impl Default for TrackOptions {
    fn default() -> Self {
        TrackOptions {
            time_tol: 0.0,
            max_step: 0.0,
            max_motion: 0.02,
            newton_iterations: 8,
            newton_tol: 1e-12,
            fall_delay: 0.0,
            push: 1e-3,
            match_tol: 0.02,
            seed: 0,
            threads: 0,
            tolerances: Tolerances::default(),
            record_substeps: false,
        }
    }
}

impl TrackOptions {
    fn resolved(&self, duration: f64) -> TrackOptions {
        let mut o = *self;
        if o.time_tol.is_nan() || o.time_tol <= 0.0 {
            o.time_tol = 1e-6 * duration;
        }
        if o.max_step.is_nan() || o.max_step <= 0.0 {
            o.max_step = duration / 50.0;
        }
        if o.fall_delay.is_nan() || o.fall_delay <= 0.0 {
            o.fall_delay = (1e-3 * duration).max(10.0 * o.time_tol);
        }
        o
    }
}

/// One event along the trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackEvent {
    /// What happened.
    pub kind: EventKind,
    /// When (to [`TrackOptions::time_tol`]): the first bracketing time at which it has happened.
    pub time: f64,
    /// The cables concerned (the one that went slack or taut), ascending; empty otherwise.
    pub cables: Vec<usize>,
    /// The tracked equilibrium at `time`.
    pub state: TrackState,
    /// After a stability loss or a fold: where the platform went.
    pub fall: Option<Fall>,
}

/// Everything [`track`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOutcome {
    /// The tracked equilibrium at every sample time reached, at every event, where it resumed
    /// after each fall and, with [`TrackOptions::record_substeps`], after every substep, in time
    /// order.
    pub states: Vec<TrackState>,
    /// Index in `states` of each event's state (same order as `events`).
    pub event_rows: Vec<usize>,
    /// The events, in time order.
    pub events: Vec<TrackEvent>,
    /// Whether the end of the trajectory was reached.
    pub completed: bool,
    /// Why tracking stopped early, if it did.
    pub stopped: Option<String>,
    /// Accepted substeps.
    pub steps: usize,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// Follow the equilibrium of `robot` that starts at `start` with the cables `taut` taut, along
/// the lengths of `trajectory`; see the [module documentation](self).
///
/// After every sample, `run` counts it (`(samples done, samples in all)`, telling its listener)
/// and is checked: once it is stopped, tracking ends there (the outcome then says why in
/// `stopped`: `"interrupted"` or `"timeout"`).
///
/// # Errors
/// [`Error::Model`] if the trajectory does not fit the robot; [`Error::Pose`] if the taut set
/// is invalid or `start` is not an equilibrium of it at the first lengths.
pub fn track(
    robot: &Robot,
    trajectory: &Trajectory,
    start: &Pose,
    taut: &[usize],
    options: &TrackOptions,
    run: &RunContext,
) -> Result<TrackOutcome, Error> {
    let clock = Instant::now();
    let n = robot.n_cables();
    if trajectory.lengths[0].len() != n {
        return Err(model_err(format!(
            "the trajectory has {} cables, the robot {n}",
            trajectory.lengths[0].len()
        ))
        .into());
    }
    let taut = crate::check::validate_taut(robot, taut)?;
    if taut.is_empty() {
        return Err(pose_err("the start needs at least one taut cable").into());
    }
    let opts = options.resolved(trajectory.end() - trajectory.start());
    let tracker = continuation::Tracker::new(robot, trajectory, &opts);
    let t0 = trajectory.start();
    let robot0 = robot.with_lengths(&trajectory.at(t0))?;
    let rep = crate::check::check(&robot0, start, Some(&taut), &opts.tolerances)?;
    if !rep.equilibrium || !rep.short.is_empty() || !rep.stretched.is_empty() {
        return Err(pose_err(format!(
            "the start is not an equilibrium of its taut cables at the first lengths \
             (relative residual {:.3e}, cables off their length: {:?})",
            rep.statics.relative_residual,
            [rep.short.clone(), rep.stretched.clone()].concat()
        ))
        .into());
    }
    let first = tracker.correct(t0, start, &taut).ok_or_else(|| {
        pose_err("the start is not an equilibrium of its taut cables at the first lengths")
    })?;
    if !first.feasible(robot, &opts.tolerances) {
        return Err(pose_err(format!(
            "the start is not feasible at the first lengths (tensions {:?})",
            first.tensions
        ))
        .into());
    }
    let mut following = events::Run::new(tracker, first);
    let samples = trajectory.times().len();
    let mut stopped = None;
    for k in 1..samples {
        if let Err(why) = following.advance_to(trajectory.times()[k]) {
            stopped = Some(why);
            break;
        }
        run.set_progress(k + 1, samples);
        if run.is_stopped() {
            let why = run.stopped().map_or("interrupted", |w| w.name());
            stopped = Some(why.to_string());
            break;
        }
    }
    let (states, event_rows, events, steps) = following.finish();
    Ok(TrackOutcome {
        states,
        event_rows,
        events,
        completed: stopped.is_none(),
        stopped,
        steps,
        seconds: clock.elapsed().as_secs_f64(),
    })
}

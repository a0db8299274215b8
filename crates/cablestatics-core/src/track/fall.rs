//! Where the platform goes after it leaves an equilibrium (a stability loss or a fold).
//!
//! The fall is assumed fast compared with the winches: the lengths are frozen at their value
//! [`super::TrackOptions::fall_delay`] after the event. At those lengths:
//!
//! 1. every equilibrium is computed by the direct problem ([`crate::dgp`]); the feasible stable
//!    ones are the places the platform can come to rest;
//! 2. the fall is simulated from the equilibrium it leaves, pushed by
//!    [`super::TrackOptions::push`] times the length scale along the softest mode of `H_r` (the
//!    eigenvector of the smallest eigenvalue, signed so that `G` moves along the weight). After
//!    a stability loss that equilibrium still exists, unstable, and the platform lingers at it
//!    while the winches move on: it is followed (same taut cables) to the frozen lengths, and
//!    the fall starts there, every cable at its length. After a fold there is nothing to
//!    follow, and the fall starts from the pose at the event;
//! 3. the settled pose is refined as an equilibrium of its taut cables ([`crate::polish()`]) and
//!    matched to the nearest stable equilibrium, comparing `G` and every attach point.
//!
//! If the simulation does not come to rest, or rests away from every stable equilibrium (by
//! more than [`super::TrackOptions::match_tol`] times the robot's size), no equilibrium is
//! chosen: [`Fall::landed`] is `None` and [`Fall::note`] says why.

use nalgebra::{UnitQuaternion, Vector3};

use super::continuation::{continuous_sign, motion, TrackState, Tracker};
use crate::dgp::{self, DgpOptions, DgpSolution};
use crate::dynamics::{self, SettleOptions, Stop};
use crate::polish::polish;
use crate::pose::Pose;
use crate::run::RunContext;
use crate::stability::StabilityClass;

/// Where the simulated fall came to rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Settle {
    /// Final pose of the simulation.
    pub pose: Pose,
    /// Cables stretched at that pose.
    pub taut: Vec<usize>,
    /// Simulated time, seconds.
    pub time: f64,
    /// Whether the platform came to rest before the simulation's time limit.
    pub at_rest: bool,
}

/// The fall after an event.
#[derive(Debug, Clone, PartialEq)]
pub struct Fall {
    /// Time whose lengths the fall is simulated at, and tracking resumes from.
    pub time: f64,
    /// The lengths at `time`.
    pub lengths: Vec<f64>,
    /// The pose the simulation started from (the equilibrium left, pushed along its softest
    /// mode).
    pub start: Pose,
    /// Every place the platform can come to rest at `lengths` (from the direct problem): the
    /// feasible stable equilibria, and the families with a free rotation whose reduced Hessian
    /// is positive semidefinite (one vertical taut cable), with a feasible arc.
    pub candidates: Vec<DgpSolution>,
    /// The end of the simulation, if it ran.
    pub settled: Option<Settle>,
    /// Index in `candidates` of the equilibrium the platform fell into; `None` if undecided.
    pub landed: Option<usize>,
    /// Distance from the settled pose to that equilibrium (largest over `G` and the attach
    /// points); NaN if none.
    pub distance: f64,
    /// Whether the settled pose, refined on its taut cables, is that equilibrium (to 1e-6 of
    /// the robot's size), rather than only near it.
    pub refined_match: bool,
    /// What happened, in one line.
    pub note: String,
    pub(crate) landed_state: Option<TrackState>,
}

/// Simulate the fall from the state `at` and match where it lands; with `linger`, the
/// platform first stays on the (unstable) branch of `at` up to the frozen lengths.
pub(crate) fn fall(tracker: &Tracker, at: &TrackState, linger: bool) -> Fall {
    let robot = tracker.robot;
    let o = &tracker.options;
    let time = (at.time + o.fall_delay)
        .min(tracker.trajectory.end())
        .max(at.time);
    let lengths = tracker.trajectory.at(time);
    let robot_l = robot
        .with_lengths(&lengths)
        .expect("lengths validated by the trajectory");
    let left = if linger {
        follow_branch(tracker, at, time)
    } else {
        at.clone()
    };
    let start = pushed(&left, robot_l.gravity(), o.push * robot.length_scale());
    let mut out = Fall {
        time,
        lengths: lengths.clone(),
        start,
        candidates: Vec::new(),
        settled: None,
        landed: None,
        distance: f64::NAN,
        refined_match: false,
        note: String::new(),
        landed_state: None,
    };
    let options = DgpOptions {
        seed: o.seed,
        threads: o.threads,
        tolerances: o.tolerances,
        ..DgpOptions::default()
    };
    match dgp::solve(&robot_l, &options, &RunContext::unbounded()) {
        Ok(found) => out.candidates = found.solutions.into_iter().filter(resting_place).collect(),
        Err(e) => {
            out.note = format!("the direct problem failed at the lengths after the event: {e}");
            return out;
        }
    }
    if out.candidates.is_empty() {
        out.note =
            "undecided: no feasible stable equilibrium at the lengths after the event".to_string();
        return out;
    }
    let sim = match dynamics::settle(&robot_l, &lengths, &start, &SettleOptions::default()) {
        Ok(sim) => sim,
        Err(e) => {
            out.note = format!("undecided: the fall simulation failed: {e}");
            return out;
        }
    };
    let settled = Settle {
        pose: sim.pose,
        taut: sim.taut,
        time: sim.time,
        at_rest: sim.stop == Stop::AtRest,
    };
    out.settled = Some(settled.clone());
    if !settled.at_rest {
        out.note = format!(
            "undecided: the fall simulation did not come to rest in {:.3e} s",
            settled.time
        );
        return out;
    }
    let refined = if settled.taut.is_empty() {
        None
    } else {
        let p = polish(&robot_l, &settled.pose, &settled.taut, 1e-12, 30);
        p.converged.then_some(p.pose)
    };
    let size = robot.size();
    let (best, dist) = out
        .candidates
        .iter()
        .enumerate()
        .map(|(k, c)| (k, distance(&robot_l, &settled, c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("candidates");
    let cand = &out.candidates[best];
    out.distance = dist;
    // A member of a family is the refined settled pose itself (the fall chose its angle).
    let landing = if cand.family.is_some() {
        let p = polish(&robot_l, &settled.pose, &cand.taut, 1e-12, 30);
        out.refined_match =
            p.converged && (p.pose.position - cand.pose.position).norm() <= 1e-6 * size;
        p.converged.then_some((p.pose, p.residual))
    } else {
        out.refined_match =
            refined.is_some_and(|p| motion(&robot_l, &p, &cand.pose) <= 1e-6 * size);
        Some((cand.pose, cand.residual))
    };
    let Some((pose, residual)) =
        landing.filter(|_| out.refined_match || dist <= o.match_tol * size)
    else {
        out.note = format!(
            "undecided: the fall came to rest {dist:.3e} away from the nearest stable \
             equilibrium (taut {:?})",
            cand.taut
        );
        return out;
    };
    out.landed = Some(best);
    let what = if cand.family.is_some() {
        "a member of the family (free rotation, marginally stable) of"
    } else {
        "the stable equilibrium with"
    };
    out.note = format!(
        "fell into {what} taut cables {:?} ({} candidates)",
        cand.taut,
        out.candidates.len()
    );
    let pose = Pose {
        position: pose.position,
        orientation: continuous_sign(pose.orientation, &at.pose.orientation),
    };
    out.landed_state = Some(tracker.state(time, lengths, pose, &cand.taut, residual));
    out
}

/// Most substeps of [`follow_branch`].
const LINGER_STEPS: usize = 64;

/// The equilibrium of `at`'s taut cables followed by continuation from `at.time` to `time`; it
/// stops at the last state reached if the branch cannot be followed (a fold on the way).
fn follow_branch(tracker: &Tracker, at: &TrackState, time: f64) -> TrackState {
    let limit = tracker.options.max_motion * tracker.robot.size();
    let mut prev: Option<TrackState> = None;
    let mut cur = at.clone();
    let mut h = (time - at.time) / 4.0;
    let mut steps = 0;
    while cur.time < time && steps < LINGER_STEPS && h > 0.0 {
        steps += 1;
        let t = (cur.time + h).min(time);
        let guess = tracker.predict(prev.as_ref(), &cur, t);
        match tracker
            .correct(t, &guess, &cur.taut)
            .filter(|s| motion(tracker.robot, &cur.pose, &s.pose) <= limit)
        {
            Some(next) => prev = Some(std::mem::replace(&mut cur, next)),
            None => h /= 2.0,
        }
    }
    cur
}

/// Where a fall can end: a feasible stable equilibrium, or a family with a free rotation whose
/// reduced Hessian is positive semidefinite (a platform on one vertical cable, or turning about
/// the line of its attach points), which rests at whatever angle the fall leaves it.
fn resting_place(s: &DgpSolution) -> bool {
    let marginal_family = s
        .family
        .as_ref()
        .is_some_and(|f| !f.feasible_arcs.is_empty())
        && s.report.spatial.class == StabilityClass::PositiveSemidefinite;
    (s.feasible() && s.stable()) || marginal_family
}

/// Distance from the settled pose to a candidate: over `G` and every attach point, or over `G`
/// alone for a family (its members differ by the free rotation).
fn distance(robot: &crate::robot::Robot, settled: &Settle, c: &DgpSolution) -> f64 {
    if c.family.is_some() {
        if settled.taut != c.taut {
            return f64::INFINITY;
        }
        (settled.pose.position - c.pose.position).norm()
    } else {
        motion(robot, &settled.pose, &c.pose)
    }
}

/// The pose of `at` displaced by `size` along its softest mode, `G` moving along `gravity`.
fn pushed(at: &TrackState, gravity: Vector3<f64>, size: f64) -> Pose {
    let m = &at.soft_mode;
    if m.len() != 6 {
        return at.pose;
    }
    let dx = Vector3::new(m[0], m[1], m[2]);
    let dth = Vector3::new(m[3], m[4], m[5]);
    let sign = if dx.dot(&gravity) < 0.0 { -1.0 } else { 1.0 };
    Pose {
        position: at.pose.position + sign * size * dx,
        orientation: UnitQuaternion::from_scaled_axis(sign * size * dth) * at.pose.orientation,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dgp::family::member;
    use crate::robot::{Cable, Robot};
    use crate::track::{TrackOptions, Trajectory};

    /// The Fig. 4 robot of the paper with cable 2 let out far: it hangs from cable 1 alone.
    fn fig4() -> Robot {
        Robot::new(
            "fig4",
            vec![
                Cable::new("1", Vector3::zeros(), Vector3::new(-1.0, 0.0, -0.5), None),
                Cable::new("2", Vector3::new(5.0, 0.0, -0.5), Vector3::x(), None),
            ],
            10.0,
            Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap()
    }

    #[test]
    fn a_platform_on_one_cable_rests_at_the_angle_it_has() {
        let robot = fig4();
        let lengths = vec![6.5, 11.5];
        let traj = Trajectory::new(2, vec![0.0, 1.0], vec![lengths.clone(); 2]).unwrap();
        let tracker = Tracker::new(&robot, &traj, &TrackOptions::default().resolved(1.0));
        let sols = dgp::solve(
            &robot.with_lengths(&lengths).unwrap(),
            &DgpOptions::default(),
            &RunContext::unbounded(),
        )
        .unwrap()
        .solutions;
        let fam = sols
            .iter()
            .find(|s| {
                s.taut == vec![0] && s.report.spatial.class == StabilityClass::PositiveSemidefinite
            })
            .unwrap();
        let f = fam.family.as_ref().unwrap();
        let turned = member(&fam.pose, &f.axis.unwrap(), &f.point, 0.3);
        let at = tracker.correct(0.0, &turned, &[0]).unwrap();
        let out = fall(&tracker, &at, false);
        let k = out.landed.expect("decided");
        assert!(out.candidates[k].family.is_some(), "{}", out.note);
        let landed = out.landed_state.unwrap();
        assert_eq!(landed.taut, vec![0]);
        // The member it rests at is the turned one, not the family's representative.
        let (d_turned, d_rep) = (
            motion(&robot, &landed.pose, &turned),
            motion(&robot, &landed.pose, &fam.pose),
        );
        assert!(d_turned < 1e-2, "{d_turned} {d_rep} {}", out.note);
        assert!(motion(&robot, &landed.pose, &fam.pose) > 0.1);
    }
}

//! Predictor-corrector continuation of one equilibrium of a fixed taut set in time.
//!
//! The corrector is Newton's method on the scaled equilibrium equations of the taut set at the
//! lengths of time `t` ([`crate::polish()`]): its steps are least-squares (SVD) solutions, so a
//! free rotation (one taut cable, or attach points collinear with `G`) gives a minimum-norm step
//! instead of a singular system. The predictor is the secant through the last two accepted
//! states, the rotation extrapolated on the rotation group. Quaternion signs are kept
//! continuous: each state's quaternion is the one of the two closest to the previous state's.

use nalgebra::{Quaternion, UnitQuaternion};

use super::{TrackOptions, Trajectory};
use crate::check::check_on_branch;
use crate::polish::polish;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::stability::StabilityClass;
use crate::statics::configuration_points;
use crate::tolerance::Tolerances;

/// The tracked equilibrium at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackState {
    /// Time.
    pub time: f64,
    /// Cable lengths at `time`.
    pub lengths: Vec<f64>,
    /// Pose (quaternion sign continuous along the track).
    pub pose: Pose,
    /// Taut cables, ascending.
    pub taut: Vec<usize>,
    /// Tension of every cable (zero for slack cables), newtons.
    pub tensions: Vec<f64>,
    /// `|B_i - A_i|` of every cable.
    pub distances: Vec<f64>,
    /// Class of the reduced Hessian `H_r`.
    pub class: StabilityClass,
    /// Stability margin: the smallest eigenvalue of `H_r` in the scaled coordinates of
    /// [`crate::stability`] (a stiffness, N/m); NaN when the platform is rigid (no `H_r`).
    pub margin: f64,
    /// Largest scaled residual of the equilibrium equations after Newton's method.
    pub residual: f64,
    /// The reduced Hessian's eigenvector of `margin` as a twist `(dx, dTheta)` of the platform
    /// (paper coordinates), unit in the scaled coordinates; empty when rigid.
    pub(crate) soft_mode: Vec<f64>,
}

impl TrackState {
    /// No taut cable pushes and no slack cable is stretched (to the tolerances).
    pub fn feasible(&self, robot: &Robot, tol: &Tolerances) -> bool {
        let q = robot.weight();
        self.taut
            .iter()
            .all(|&i| self.tensions[i] >= -tol.tension * q)
            && (0..self.lengths.len()).all(|i| {
                self.taut.contains(&i) || self.distances[i] <= self.lengths[i] * (1.0 + tol.length)
            })
    }

    /// Whether the class is stable (positive definite, or rigid).
    pub fn stable(&self) -> bool {
        self.class.is_stable()
    }
}

/// Flip `q` to the sign closest to `reference`.
pub(crate) fn continuous_sign(
    q: UnitQuaternion<f64>,
    reference: &UnitQuaternion<f64>,
) -> UnitQuaternion<f64> {
    if q.coords.dot(&reference.coords) < 0.0 {
        UnitQuaternion::new_unchecked(Quaternion::from(-q.coords))
    } else {
        q
    }
}

/// Largest distance between the configuration points (`G` and every `B_i`) of two poses.
pub(crate) fn motion(robot: &Robot, a: &Pose, b: &Pose) -> f64 {
    configuration_points(robot, a)
        .iter()
        .zip(configuration_points(robot, b))
        .map(|(p, q)| (p - q).norm())
        .fold(0.0, f64::max)
}

/// The pose a fraction `w` of the way from `a` to `b` (linear position, geodesic rotation).
pub(crate) fn interpolate(a: &Pose, b: &Pose, w: f64) -> Pose {
    let b_rot = continuous_sign(b.orientation, &a.orientation);
    let delta = (b_rot * a.orientation.inverse()).scaled_axis();
    Pose {
        position: a.position + w * (b.position - a.position),
        orientation: UnitQuaternion::from_scaled_axis(w * delta) * a.orientation,
    }
}

/// The continuation machinery for one robot and trajectory.
#[derive(Debug)]
pub(crate) struct Tracker<'a> {
    pub(crate) robot: &'a Robot,
    pub(crate) trajectory: &'a Trajectory,
    pub(crate) options: TrackOptions,
}

impl<'a> Tracker<'a> {
    pub(crate) fn new(
        robot: &'a Robot,
        trajectory: &'a Trajectory,
        options: &TrackOptions,
    ) -> Self {
        Tracker {
            robot,
            trajectory,
            options: *options,
        }
    }

    /// Newton's method from `guess` for the taut set `taut` at the lengths of time `t`; the
    /// state there if it converges.
    pub(crate) fn correct(&self, t: f64, guess: &Pose, taut: &[usize]) -> Option<TrackState> {
        let lengths = self.trajectory.at(t);
        self.correct_at(t, &lengths, guess, taut)
    }

    /// [`Tracker::correct`] at given lengths.
    pub(crate) fn correct_at(
        &self,
        t: f64,
        lengths: &[f64],
        guess: &Pose,
        taut: &[usize],
    ) -> Option<TrackState> {
        let robot = self.robot.with_lengths(lengths).ok()?;
        let o = &self.options;
        let p = polish(&robot, guess, taut, o.newton_tol, o.newton_iterations);
        // Newton's method stalls at about the rounding level of the robot's coordinates.
        if !(p.converged || p.residual <= 1e-10) {
            return None;
        }
        let pose = Pose {
            position: p.pose.position,
            orientation: continuous_sign(p.pose.orientation, &guess.orientation),
        };
        Some(self.state(t, lengths.to_vec(), pose, taut, p.residual))
    }

    /// Statics and stability of the equilibrium `pose` of `taut` at `lengths`.
    pub(crate) fn state(
        &self,
        t: f64,
        lengths: Vec<f64>,
        pose: Pose,
        taut: &[usize],
        residual: f64,
    ) -> TrackState {
        let robot = self
            .robot
            .with_lengths(&lengths)
            .expect("lengths validated by the trajectory");
        let rep = check_on_branch(&robot, &pose, taut, &self.options.tolerances)
            .expect("taut set validated");
        let (margin, soft_mode) = softest_mode(&rep);
        TrackState {
            time: t,
            lengths,
            pose,
            taut: taut.to_vec(),
            tensions: rep.statics.tensions.clone(),
            distances: rep.distances.clone(),
            class: rep.spatial.class,
            margin,
            residual,
            soft_mode,
        }
    }

    /// The secant prediction at time `t` from the states `prev` (if any) and `cur`.
    pub(crate) fn predict(&self, prev: Option<&TrackState>, cur: &TrackState, t: f64) -> Pose {
        match prev {
            Some(p) if p.taut == cur.taut && cur.time > p.time => {
                let w = (t - p.time) / (cur.time - p.time);
                interpolate(&p.pose, &cur.pose, w)
            }
            _ => cur.pose,
        }
    }
}

/// The smallest eigenvalue of the reduced Hessian and its eigenvector as a twist.
fn softest_mode(rep: &crate::check::CheckReport) -> (f64, Vec<f64>) {
    let hr = &rep.reduced_hessian;
    let k = hr.nrows();
    if k == 0 {
        return (f64::NAN, Vec::new());
    }
    let Some(eig) = nalgebra::SymmetricEigen::try_new(
        hr.clone(),
        f64::EPSILON,
        crate::linalg::DECOMPOSITION_ITERATIONS,
    ) else {
        return (f64::NAN, Vec::new());
    };
    let (j, _) = eig
        .eigenvalues
        .iter()
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |best, (j, &v)| if v < best.1 { (j, v) } else { best },
        );
    let v = eig.eigenvectors.column(j);
    let twist = &rep.null_space * v;
    let margin = rep.spatial.eigenvalues()[0];
    let mode: Vec<f64> = twist.iter().copied().collect();
    if mode.iter().all(|c| c.is_finite()) {
        (margin, mode)
    } else {
        (margin, Vec::new())
    }
}

//! Statics at a given pose and taut set: cable vectors, least-squares tensions, and the force and
//! moment residual of the equilibrium equations (docs/design.md, "Equations"):
//!
//! ```text
//! r_i = R b_i,   s_i = x + r_i - a_i,   lambda_i = tau_i / rho_i,   g = Q * gravity
//! force:  sum_i lambda_i s_i = g        moment about G:  sum_i lambda_i (r_i x s_i) = 0
//! ```
//!
//! Everything is computed in a reusable [`Workspace`] so that batch evaluation does not allocate.
//! Internally the twist space is scaled by the robot's length scale `L`
//! ([`Robot::length_scale`]): a twist `(dx, dTheta)` is represented as `(dx, L dTheta)`, which
//! makes the constraint rows `[s_i; (r_i x s_i) / L]` commensurate. The same factorisation gives
//! the tensions, the rank of the constraint Jacobian and the null-space basis of the stability test.

use nalgebra::Vector3;

use crate::linalg::{PivotedQr, MAX_ROWS};
use crate::pose::Pose;
use crate::robot::Robot;

/// Pivots below this fraction of the largest one make the taut cables' wrenches dependent.
pub(crate) const RANK_TOL: f64 = 1e-10;

/// Geometry of one cable at a pose.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CableState {
    /// `r_i = R b_i`: from `G` to the attach point, base frame.
    pub r: Vector3<f64>,
    /// `s_i = B_i - A_i`: from the anchor to the attach point.
    pub s: Vector3<f64>,
    /// `|s_i|`.
    pub distance: f64,
}

/// Tensions and residual at a pose for a taut set.
#[derive(Debug, Clone, PartialEq)]
pub struct Statics {
    /// Indices of the taut cables, ascending.
    pub taut: Vec<usize>,
    /// `lambda_i = tau_i / |s_i|` of each taut cable (same order as `taut`).
    pub lambda: Vec<f64>,
    /// Tension of every cable (zero for slack cables), newtons.
    pub tensions: Vec<f64>,
    /// `sum lambda_i s_i - g`.
    pub force_residual: Vector3<f64>,
    /// `sum lambda_i r_i x s_i`.
    pub moment_residual: Vector3<f64>,
    /// `max(|force| / Q, |moment| / (Q L))`.
    pub relative_residual: f64,
    /// Rank of the taut cables' wrench matrix; less than the number of taut cables when the
    /// tensions are not unique (statically indeterminate), in which case `lambda` is the basic
    /// least-squares solution (free tensions set to zero).
    pub rank: usize,
}

/// Scratch space for statics and stability at one pose; reuse it across poses.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    pub(crate) cables: Vec<CableState>,
    pub(crate) taut: Vec<usize>,
    pub(crate) columns: Vec<[f64; MAX_ROWS]>,
    pub(crate) qr: PivotedQr,
    pub(crate) lambda: Vec<f64>,
    pub(crate) force_residual: Vector3<f64>,
    pub(crate) moment_residual: Vector3<f64>,
    pub(crate) relative_residual: f64,
    pub(crate) position: Vector3<f64>,
    pub(crate) length_scale: f64,
    /// The robot is a point mass: stability concerns translations only.
    pub(crate) point_mass: bool,
}

impl Workspace {
    /// An empty workspace.
    pub fn new() -> Self {
        Self::default()
    }

    /// Cable vectors of every cable at `pose`.
    pub fn set_pose(&mut self, robot: &Robot, pose: &Pose) {
        let rot = pose.rotation_matrix();
        let x = pose.position;
        self.position = x;
        self.length_scale = robot.length_scale();
        self.point_mass = robot.is_point_mass();
        self.cables.clear();
        for i in 0..robot.n_cables() {
            let r = rot * robot.attach_from_g(i);
            let s = x + r - robot.anchor(i);
            self.cables.push(CableState {
                r,
                s,
                distance: s.norm(),
            });
        }
    }

    /// Cable states of the last pose.
    pub fn cables(&self) -> &[CableState] {
        &self.cables
    }

    /// Least-squares tensions for the taut set `taut` (indices, ascending, no duplicates) at the
    /// pose of the last [`Workspace::set_pose`].
    pub fn solve_tensions(&mut self, robot: &Robot, taut: &[usize]) {
        let l = self.length_scale;
        self.taut.clear();
        self.taut.extend_from_slice(taut);
        self.columns.clear();
        for &i in taut {
            let c = &self.cables[i];
            let m = c.r.cross(&c.s) / l;
            self.columns
                .push([c.s[0], c.s[1], c.s[2], m[0], m[1], m[2]]);
        }
        self.qr.factor(MAX_ROWS, &self.columns, RANK_TOL);
        let g = robot.load();
        let rhs = [g[0], g[1], g[2], 0.0, 0.0, 0.0];
        self.qr.solve_least_squares(&rhs, &mut self.lambda);
        self.update_residual(robot);
    }

    /// Replace the multipliers of the last [`Workspace::solve_tensions`] by `lambda` (same taut
    /// set and order), keeping its factorisation, and recompute the residual.
    pub fn set_multipliers(&mut self, robot: &Robot, lambda: &[f64]) {
        assert_eq!(
            lambda.len(),
            self.taut.len(),
            "one multiplier per taut cable"
        );
        self.lambda.clear();
        self.lambda.extend_from_slice(lambda);
        self.update_residual(robot);
    }

    fn update_residual(&mut self, robot: &Robot) {
        let l = self.length_scale;
        let g = robot.load();
        let taut = &self.taut;
        let mut f = -g;
        let mut m = Vector3::zeros();
        for (&i, &lam) in taut.iter().zip(&self.lambda) {
            let c = &self.cables[i];
            f += lam * c.s;
            m += lam * c.r.cross(&c.s);
        }
        let q = robot.weight();
        self.force_residual = f;
        self.moment_residual = m;
        self.relative_residual = (f.norm() / q).max(m.norm() / (q * l));
    }

    /// Tension of taut cable number `k` of the taut set (`tau = lambda |s|`).
    pub(crate) fn tension_of(&self, k: usize) -> f64 {
        self.lambda[k] * self.cables[self.taut[k]].distance
    }

    /// The result of the last [`Workspace::solve_tensions`] as an owned value.
    pub fn statics(&self, robot: &Robot) -> Statics {
        let mut tensions = vec![0.0; robot.n_cables()];
        for (k, &i) in self.taut.iter().enumerate() {
            tensions[i] = self.tension_of(k);
        }
        Statics {
            taut: self.taut.clone(),
            lambda: self.lambda.clone(),
            tensions,
            force_residual: self.force_residual,
            moment_residual: self.moment_residual,
            relative_residual: self.relative_residual,
            rank: self.qr.rank(),
        }
    }
}

/// Cable vectors of every cable at a pose.
///
/// ```
/// use cablestatics_core::{cable_states, Cable, Pose, Robot};
/// use nalgebra::Vector3;
/// let robot = Robot::new("one", vec![Cable::new("1", Vector3::zeros(), Vector3::zeros(), None)],
///                        1.0, Vector3::z(), Vector3::zeros()).unwrap();
/// let pose = Pose::new(Vector3::new(0.0, 0.0, 2.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
/// assert_eq!(cable_states(&robot, &pose)[0].distance, 2.0);
/// ```
pub fn cable_states(robot: &Robot, pose: &Pose) -> Vec<CableState> {
    let mut ws = Workspace::new();
    ws.set_pose(robot, pose);
    ws.cables
}

/// `G` followed by every attach point `B_i` at a pose, base frame: the points that tell two
/// configurations apart (two poses with the same points are one configuration, even when their
/// orientations differ by a free rotation).
pub fn configuration_points(robot: &Robot, pose: &Pose) -> Vec<Vector3<f64>> {
    let r = pose.rotation_matrix();
    std::iter::once(pose.position)
        .chain((0..robot.n_cables()).map(|i| pose.position + r * robot.attach_from_g(i)))
        .collect()
}

/// Whether two lists of [`configuration_points`] agree point by point within `tol`.
pub fn same_configuration(a: &[Vector3<f64>], b: &[Vector3<f64>], tol: f64) -> bool {
    a.iter().zip(b).all(|(p, q)| (p - q).norm() <= tol)
}

/// Least-squares tensions and residual at `pose` with the cables `taut` taut.
///
/// `taut` must hold valid, distinct cable indices (see [`crate::check::check`], which validates).
pub fn statics(robot: &Robot, pose: &Pose, taut: &[usize]) -> Statics {
    let mut ws = Workspace::new();
    ws.set_pose(robot, pose);
    let mut sorted = taut.to_vec();
    sorted.sort_unstable();
    ws.solve_tensions(robot, &sorted);
    ws.statics(robot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Cable;

    /// A platform hanging from one vertical cable carries the whole weight.
    #[test]
    fn single_vertical_cable() {
        let robot = Robot::new(
            "one",
            vec![Cable::new(
                "1",
                Vector3::zeros(),
                Vector3::new(0.0, 0.0, -1.0),
                Some(3.0),
            )],
            10.0,
            Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap();
        let pose = Pose::new(Vector3::new(0.0, 0.0, 4.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
        let st = statics(&robot, &pose, &[0]);
        assert!((st.tensions[0] - 10.0).abs() < 1e-12);
        assert!(st.relative_residual < 1e-14);
        assert_eq!(st.rank, 1);
    }
}

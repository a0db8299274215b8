//! Unilateral cable forces: a cable pulls only when the distance `|B_i - A_i|` exceeds its
//! length `rho_i`, never pushes.
//!
//! Each cable is a stiff linear spring of axial stiffness `EA` (newtons), so of stiffness
//! `k_i = EA / rho_i`, that acts only when stretched: the tension is `k_i e_i` with the stretch
//! `e_i = |s_i| - rho_i > 0`, and zero otherwise. [`CableStiffness`] sets `EA` from the weight:
//! with `EA = Q / strain` a cable holding the whole weight stretches by `strain` times its
//! length. A small strain makes the cables practically inextensible; the integrator treats
//! their forces implicitly, so the stiffness does not limit the time step.

use nalgebra::{UnitQuaternion, Vector3, Vector6};

use crate::pose::Pose;
use crate::robot::Robot;

/// How stiff the cables are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CableStiffness {
    /// `EA = weight / strain`: a cable holding the whole weight stretches by `strain` times its
    /// length (dimensionless, > 0).
    Strain(f64),
    /// Axial stiffness `EA` in newtons (> 0), the same for every cable.
    Axial(f64),
}

impl Default for CableStiffness {
    fn default() -> Self {
        CableStiffness::Strain(1e-7)
    }
}

/// Geometry of one cable at a pose, for the dynamics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CableRow {
    /// Stretch `|s_i| - rho_i`: positive when the cable pulls.
    pub stretch: f64,
    /// `J_i = [u_i; r_i x u_i]`, `u_i` the unit vector from the anchor to the attach point:
    /// the rate of stretch is `J_i . (v, omega)` (base frame).
    pub jacobian: Vector6<f64>,
}

/// The robot's cables with their lengths and stiffnesses.
#[derive(Debug, Clone, PartialEq)]
pub struct Cables {
    anchors: Vec<Vector3<f64>>,
    attach: Vec<Vector3<f64>>,
    lengths: Vec<f64>,
    stiffness: Vec<f64>,
}

impl Cables {
    /// The cables of `robot` with the lengths `lengths` (one per cable, already validated) and
    /// the axial stiffness `axial` (newtons).
    pub fn new(robot: &Robot, lengths: &[f64], axial: f64) -> Cables {
        let n = robot.n_cables();
        Cables {
            anchors: (0..n).map(|i| robot.anchor(i)).collect(),
            attach: (0..n).map(|i| robot.attach_from_g(i)).collect(),
            lengths: lengths.to_vec(),
            stiffness: lengths.iter().map(|rho| axial / rho).collect(),
        }
    }

    /// Number of cables.
    pub fn len(&self) -> usize {
        self.lengths.len()
    }

    /// Whether there are no cables (never, for a valid robot).
    pub fn is_empty(&self) -> bool {
        self.lengths.is_empty()
    }

    /// Cable lengths `rho_i`.
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// Spring stiffnesses `k_i = EA / rho_i` (N/m).
    pub fn stiffness(&self) -> &[f64] {
        &self.stiffness
    }

    /// Stretch and Jacobian row of every cable at `pose`, written into `rows`.
    pub fn rows(&self, pose: &Pose, rows: &mut Vec<CableRow>) {
        let rot = pose.rotation_matrix();
        rows.clear();
        for i in 0..self.len() {
            let r = rot * self.attach[i];
            let s = pose.position + r - self.anchors[i];
            let d = s.norm();
            // An attach point on its anchor is slack (d = 0 < rho): no direction is needed.
            let u = if d > 0.0 { s / d } else { Vector3::zeros() };
            let m = r.cross(&u);
            rows.push(CableRow {
                stretch: d - self.lengths[i],
                jacobian: Vector6::new(u[0], u[1], u[2], m[0], m[1], m[2]),
            });
        }
    }

    /// `pose` moved by least-norm Gauss-Newton steps until no cable is longer than its length
    /// (aiming `1e-10` of the length inside it), or `None` if that fails in `max_steps` steps. A start with a
    /// stretched cable would otherwise be thrown back by the stiff spring with a velocity of
    /// about the stretch divided by the time step.
    pub fn unstretch(&self, pose: &Pose, max_steps: usize) -> Option<Pose> {
        let mut pose = *pose;
        let mut rows = Vec::with_capacity(self.len());
        let mut held = vec![false; self.len()];
        for _ in 0..=max_steps {
            self.rows(&pose, &mut rows);
            if rows.iter().all(|row| row.stretch <= 0.0) {
                return Some(pose);
            }
            // Aim a hair inside the lengths, so that round-off leaves no cable stretched.
            let excess: Vec<f64> = rows
                .iter()
                .zip(&self.lengths)
                .map(|(row, rho)| row.stretch + 1e-10 * rho)
                .collect();
            let worst = excess.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            // Cables close to their length join the stretched ones (and stay), so that
            // shortening some cables does not stretch their neighbours in turn.
            for (h, e) in held.iter_mut().zip(&excess) {
                *h |= *e > -2.0 * worst;
            }
            let idx: Vec<usize> = (0..self.len()).filter(|&i| held[i]).collect();
            let jac = nalgebra::DMatrix::from_fn(idx.len(), 6, |r, c| rows[idx[r]].jacobian[c]);
            let rhs = nalgebra::DVector::from_iterator(idx.len(), idx.iter().map(|&i| -excess[i]));
            let step = jac.svd(true, true).solve(&rhs, 1e-12).ok()?;
            pose = Pose {
                position: pose.position + Vector3::new(step[0], step[1], step[2]),
                orientation: UnitQuaternion::from_scaled_axis(Vector3::new(
                    step[3], step[4], step[5],
                )) * pose.orientation,
            };
            if !pose.position.iter().all(|c| c.is_finite()) {
                return None;
            }
        }
        None
    }
}

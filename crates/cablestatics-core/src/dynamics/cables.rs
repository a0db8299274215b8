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

    /// `pose` moved until no cable is longer than its length (aiming `1e-10` of the length
    /// inside it), or `None` if that fails in `max_steps` steps. A start with a stretched cable
    /// would otherwise be thrown back by the stiff spring with a velocity of about the stretch
    /// divided by the time step.
    ///
    /// Each step is the smallest twist `(dx, L dphi)` (`L` the platform radius) that brings
    /// every cable inside its length to first order: a small quadratic program with one
    /// inequality per cable, solved by Hildreth's dual coordinate ascent, its length capped at a
    /// quarter of the longest cable so that a start far outside stays on a sane path.
    pub fn unstretch(&self, pose: &Pose, max_steps: usize) -> Option<Pose> {
        let radius = self.attach.iter().map(|b| b.norm()).fold(0.0, f64::max);
        let longest = self.lengths.iter().cloned().fold(0.0, f64::max);
        let scale = if radius > 1e-12 * longest {
            radius
        } else {
            1.0
        };
        let n = self.len();
        let mut pose = *pose;
        let mut rows = Vec::with_capacity(n);
        let mut a = vec![Vector6::zeros(); n];
        let mut b = vec![0.0; n];
        let mut mu = vec![0.0; n];
        for _ in 0..=max_steps {
            self.rows(&pose, &mut rows);
            if rows.iter().all(|row| row.stretch <= 0.0) {
                return Some(pose);
            }
            // Constraints a_i . t <= b_i on the scaled twist t = (dx, L dphi).
            for i in 0..n {
                let j = rows[i].jacobian;
                a[i] = Vector6::new(j[0], j[1], j[2], j[3] / scale, j[4] / scale, j[5] / scale);
                b[i] = -(rows[i].stretch + 1e-10 * self.lengths[i]);
            }
            mu.iter_mut().for_each(|m| *m = 0.0);
            let mut twist = Vector6::zeros();
            for _ in 0..HILDRETH_SWEEPS {
                let mut worst: f64 = 0.0;
                for i in 0..n {
                    let norm2 = a[i].norm_squared();
                    if norm2 == 0.0 {
                        continue;
                    }
                    let violation = a[i].dot(&twist) - b[i];
                    worst = worst.max(violation);
                    let next = (mu[i] + violation / norm2).max(0.0);
                    twist -= (next - mu[i]) * a[i];
                    mu[i] = next;
                }
                if worst <= 1e-14 * longest {
                    break;
                }
            }
            let size = twist.norm();
            if size > 0.25 * longest {
                twist *= 0.25 * longest / size;
            }
            let phi = Vector3::new(twist[3], twist[4], twist[5]) / scale;
            pose = Pose {
                position: pose.position + Vector3::new(twist[0], twist[1], twist[2]),
                orientation: UnitQuaternion::from_scaled_axis(phi) * pose.orientation,
            };
            if !pose.position.iter().all(|c| c.is_finite()) {
                return None;
            }
        }
        None
    }
}

/// Most sweeps of Hildreth's method per step of [`Cables::unstretch`].
const HILDRETH_SWEEPS: usize = 500;

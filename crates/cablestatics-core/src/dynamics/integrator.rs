//! One time step of the platform's motion: linearly implicit (semi-implicit) Euler with the cable
//! forces implicit and their unilateral switching solved exactly.
//!
//! With the generalized velocity `nu = (v, omega)` (base frame), the mass matrix
//! `M = diag(m I, R I_body R^T)`, the viscous damping `C = diag(c_lin I, c_ang I)`, the weight
//! `f_g = (Q gravity, 0)` and the gyroscopic moment `-omega x (I omega)`, a step of length `h`
//! solves for the velocity at the end of the step
//!
//! ```text
//! (M + h C) nu+ = M nu + h (f_g + gyro) - h sum_i T_i J_i,
//! T_i = k_i max(0, e_i + h J_i . nu+)
//! ```
//!
//! where `e_i` is the stretch at the start of the step and `e_i + h J_i . nu+` its prediction at
//! the end: the cable tension is the spring force at the end of the step (backward Euler in the
//! stiff direction), and it is never negative. This piecewise linear system is solved by active
//! set iterations (semismooth Newton): guess the set of pulling cables, solve the symmetric
//! positive definite 6x6 system, update the set, until it no longer changes. Then
//! `x+ = x + h v+` and `q+ = exp(h omega+) q` (the exponential map keeps the quaternion unit).
//!
//! Why this scheme: the cables are inextensible in the statics, so their springs are very stiff
//! (periods of milliseconds against the seconds of the platform's swing). Treating them
//! implicitly makes the step stable whatever the stiffness, and damps the spurious
//! high-frequency stretching of a taut cable within a few steps (the scheme is L-stable in that
//! direction), which is what an inextensible cable would do: a cable that snaps taut takes the
//! velocity along it away, like an inelastic impact. The slow motion (swing, rotation) is
//! integrated as by symplectic Euler (forces at the start of the step, positions with the new
//! velocity), which keeps the energy of a free swing from drifting. At rest (`nu+ = nu = 0`)
//! the step is an exact fixed point where the weight balances the spring forces, so the rest
//! pose is an equilibrium of the statics up to the cables' small static stretch `T_i / k_i`.

use nalgebra::{Matrix3, Matrix6, UnitQuaternion, Vector3, Vector6};

use super::body::RigidBody;
use super::cables::{CableRow, Cables};
use crate::pose::Pose;

/// Position, orientation and velocities of the platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Pose of the platform (`G` and orientation).
    pub pose: Pose,
    /// Velocity of `G` (base frame).
    pub velocity: Vector3<f64>,
    /// Angular velocity (base frame).
    pub angular_velocity: Vector3<f64>,
}

/// Fixed data of the motion: body, cables, load and damping.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// The platform.
    pub body: RigidBody,
    /// The cables.
    pub cables: Cables,
    /// The weight `Q gravity` (newtons, base frame).
    pub load: Vector3<f64>,
    /// Linear and angular viscous damping.
    pub damping: (f64, f64),
}

/// What one step found, besides the new state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Generalized acceleration `(nu+ - nu) / h`.
    pub acceleration: Vector6<f64>,
    /// Largest stretch `e_i` at the start of the step.
    pub max_stretch: f64,
    /// Largest stretch relative to the cable length at the start of the step.
    pub max_relative_stretch: f64,
}

/// Most active-set iterations in one step; the set settles in one or two in practice.
const MAX_ACTIVE_SET_ITERATIONS: usize = 20;

/// Scratch space of the integrator.
#[derive(Debug, Clone, Default)]
pub struct Stepper {
    rows: Vec<CableRow>,
    active: Vec<bool>,
    /// Spring tensions of the last step (newtons), zero for slack cables.
    pub tensions: Vec<f64>,
}

impl Stepper {
    /// A stepper for `n` cables.
    pub fn new(n: usize) -> Stepper {
        Stepper {
            rows: Vec::with_capacity(n),
            active: vec![false; n],
            tensions: vec![0.0; n],
        }
    }

    /// Advance `state` by `h` seconds.
    pub fn step(&mut self, model: &Model, state: &mut State, h: f64) -> StepInfo {
        let cables = &model.cables;
        cables.rows(&state.pose, &mut self.rows);
        let rot = state.pose.rotation_matrix();
        let inertia = rot * Matrix3::from_diagonal(&model.body.inertia) * rot.transpose();
        let m = model.body.mass;
        let (c_lin, c_ang) = model.damping;
        let w = state.angular_velocity;
        let nu = Vector6::new(
            state.velocity[0],
            state.velocity[1],
            state.velocity[2],
            w[0],
            w[1],
            w[2],
        );
        let mut mass = Matrix6::zeros();
        mass.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * m));
        mass.fixed_view_mut::<3, 3>(3, 3).copy_from(&inertia);
        let gyro = -w.cross(&(inertia * w));
        let force = Vector6::new(
            model.load[0],
            model.load[1],
            model.load[2],
            gyro[0],
            gyro[1],
            gyro[2],
        );
        let mut base = mass;
        for k in 0..3 {
            base[(k, k)] += h * c_lin;
            base[(3 + k, 3 + k)] += h * c_ang;
        }
        let base_rhs = mass * nu + h * force;

        // Initial guess of the pulling cables: those stretched at the end of the step if the
        // velocity did not change.
        for (a, row) in self.active.iter_mut().zip(&self.rows) {
            *a = row.stretch + h * row.jacobian.dot(&nu) > 0.0;
        }
        let mut next = nu;
        for _ in 0..MAX_ACTIVE_SET_ITERATIONS {
            let mut lhs = base;
            let mut rhs = base_rhs;
            for ((row, &k), &a) in self.rows.iter().zip(cables.stiffness()).zip(&self.active) {
                if a {
                    lhs += (h * h * k) * row.jacobian * row.jacobian.transpose();
                    rhs -= (h * k * row.stretch) * row.jacobian;
                }
            }
            next = match lhs.cholesky() {
                Some(ch) => ch.solve(&rhs),
                None => Vector6::repeat(f64::NAN),
            };
            let mut changed = false;
            for (a, row) in self.active.iter_mut().zip(&self.rows) {
                let pulls = row.stretch + h * row.jacobian.dot(&next) > 0.0;
                changed |= pulls != *a;
                *a = pulls;
            }
            if !changed {
                break;
            }
        }
        let mut max_stretch = f64::NEG_INFINITY;
        let mut max_relative = f64::NEG_INFINITY;
        for (i, row) in self.rows.iter().enumerate() {
            let end = row.stretch + h * row.jacobian.dot(&next);
            self.tensions[i] = cables.stiffness()[i] * end.max(0.0);
            max_stretch = max_stretch.max(row.stretch);
            max_relative = max_relative.max(row.stretch / cables.lengths()[i]);
        }
        let v = Vector3::new(next[0], next[1], next[2]);
        let w_next = Vector3::new(next[3], next[4], next[5]);
        state.pose = Pose {
            position: state.pose.position + h * v,
            orientation: UnitQuaternion::from_scaled_axis(h * w_next) * state.pose.orientation,
        };
        state.velocity = v;
        state.angular_velocity = w_next;
        StepInfo {
            acceleration: (next - nu) / h,
            max_stretch,
            max_relative_stretch: max_relative,
        }
    }
}

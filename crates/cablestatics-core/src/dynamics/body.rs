//! The platform as a rigid body: mass, principal moments of inertia and viscous damping.
//!
//! The statics do not depend on the inertia, but the motion does, and so can the equilibrium a
//! falling platform lands in. The choices here are those of the project's MuJoCo export
//! (`python/cablestatics/mujoco.py`, `platform_box` and `default_damping`), so that the two
//! simulations model the same body:
//!
//! - the mass is `weight / g`, with `g` = [`STANDARD_GRAVITY`];
//! - the platform is a uniform solid box centred at `G` and aligned with the platform frame,
//!   whose half extent along each axis is the farthest attach point from `G` along that axis
//!   (at least a tenth of the largest one, so that the box is never flat; `0.05` along every
//!   axis for a point-mass platform);
//! - the linear damping is `2 m sqrt(g / l)`, `l` the mean cable length (critical damping of a
//!   pendulum of that length), and the angular damping gives rotations the same decay time
//!   with the mean principal moment.

use nalgebra::Vector3;

use crate::robot::Robot;

/// Acceleration of gravity of the dynamic model (m/s^2), the same as the MuJoCo export's.
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Mass and principal moments of inertia (platform frame, about `G`) of the platform.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidBody {
    /// Mass (kg).
    pub mass: f64,
    /// Principal moments of inertia about the platform axes through `G` (kg m^2).
    pub inertia: Vector3<f64>,
}

/// Half extents of the platform's box (see the module documentation).
///
/// ```
/// use cablestatics_core::dynamics::platform_box;
/// use cablestatics_core::{Cable, Robot};
/// use nalgebra::Vector3;
/// let cables = vec![
///     Cable::new("1", Vector3::zeros(), Vector3::new(2.0, 0.0, 0.0), Some(5.0)),
///     Cable::new("2", Vector3::new(9.0, 0.0, 0.0), Vector3::new(0.0, -1.0, 0.0), Some(5.0)),
/// ];
/// let robot = Robot::new("flat", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// assert_eq!(platform_box(&robot), Vector3::new(2.0, 1.0, 0.2));
/// ```
pub fn platform_box(robot: &Robot) -> Vector3<f64> {
    let mut reach = Vector3::zeros();
    for i in 0..robot.n_cables() {
        reach = reach.sup(&robot.attach_from_g(i).abs());
    }
    let largest = reach.max();
    if largest > 0.0 {
        reach.map(|h| h.max(0.1 * largest))
    } else {
        Vector3::repeat(0.05)
    }
}

impl RigidBody {
    /// The platform of `robot`: mass `weight / gravity_acceleration`, inertia of
    /// [`platform_box`].
    pub fn of_robot(robot: &Robot, gravity_acceleration: f64) -> RigidBody {
        let mass = robot.weight() / gravity_acceleration;
        let sq = platform_box(robot).map(|h| h * h);
        let inertia = mass / 3.0 * Vector3::new(sq[1] + sq[2], sq[0] + sq[2], sq[0] + sq[1]);
        RigidBody { mass, inertia }
    }
}

/// Linear (N s/m) and angular (N m s/rad) viscous damping that let the platform settle quickly
/// (see the module documentation); `lengths` are the cable lengths.
pub fn default_damping(body: &RigidBody, lengths: &[f64], gravity_acceleration: f64) -> (f64, f64) {
    let mean_length = lengths.iter().sum::<f64>() / lengths.len() as f64;
    let linear = 2.0 * body.mass * (gravity_acceleration / mean_length).sqrt();
    let mean_inertia = body.inertia.sum() / 3.0;
    (linear, linear * mean_inertia / body.mass)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Cable;

    #[test]
    fn table3_platform_is_a_unit_cube_with_pendulum_damping() {
        // Attach points (1,0,0), (0,1,0), (0,0,1): half extents 1, so I = m (1 + 1) / 3.
        let cables = vec![
            Cable::new("1", Vector3::zeros(), Vector3::x(), Some(7.5)),
            Cable::new("2", Vector3::new(10.0, 0.0, 0.0), Vector3::y(), Some(10.0)),
            Cable::new("3", Vector3::new(0.0, 12.0, 0.0), Vector3::z(), Some(9.5)),
        ];
        let robot = Robot::new("t3", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
        let body = RigidBody::of_robot(&robot, STANDARD_GRAVITY);
        let m = 10.0 / 9.81;
        assert!((body.mass - m).abs() < 1e-15);
        assert!((body.inertia - Vector3::repeat(2.0 * m / 3.0)).norm() < 1e-14);
        let (lin, ang) = default_damping(&body, &[7.5, 10.0, 9.5], STANDARD_GRAVITY);
        assert!((lin - 2.0 * m * (9.81f64 / 9.0).sqrt()).abs() < 1e-14);
        assert!((ang - lin * 2.0 / 3.0).abs() < 1e-14);
    }

    #[test]
    fn point_mass_platform_gets_a_small_box() {
        let cables = vec![Cable::new(
            "1",
            Vector3::zeros(),
            Vector3::zeros(),
            Some(1.0),
        )];
        let robot = Robot::new("p", cables, 1.0, Vector3::z(), Vector3::zeros()).unwrap();
        assert_eq!(platform_box(&robot), Vector3::repeat(0.05));
    }
}

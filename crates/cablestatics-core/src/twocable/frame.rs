//! The paper's frames for a robot with two cables (section IV-A) and assumption A.
//!
//! Base frame: origin at `A_1`, `z` along the weight, `x` horizontal towards `A_2`, `y = z x x`;
//! then `a_2 = (a2x, 0, a2z)`. Platform frame: origin `G`, `y'` normal to the plane of `B_1`, `B_2`
//! and `G`, so that `b'_i = (b'_ix, 0, b'_iz)`. At an equilibrium `G`, `A_i` and `B_i` lie in one
//! vertical plane, the `xz`-plane, and the platform frame's `y'` is `+y` (operation mode I) or
//! `-y` (mode II); the orientation is then one angle `theta` (eqs. 21-22).
//!
//! When the robot is given in frames that already have this form (as the paper's examples are),
//! these are the user's frames, so `theta` and `G = (x, 0, z)` read as in the paper's tables.

use nalgebra::{Matrix3, Vector3};

use crate::error::{method_err, pose_err, MethodError, PoseError};
use crate::pose::Pose;
use crate::robot::Robot;

/// Operation mode of the 2-2 robot: `y'` along `+y` (I) or `-y` (II).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mode {
    /// `y'` and `y` point the same way (eq. 21).
    I,
    /// `y'` and `y` point opposite ways (eq. 22).
    II,
}

impl Mode {
    /// Both modes.
    pub const BOTH: [Mode; 2] = [Mode::I, Mode::II];

    /// "I" or "II".
    pub fn name(self) -> &'static str {
        match self {
            Mode::I => "I",
            Mode::II => "II",
        }
    }

    /// Parse "I" or "II".
    pub fn parse(s: &str) -> Option<Mode> {
        match s {
            "I" | "i" | "1" => Some(Mode::I),
            "II" | "ii" | "2" => Some(Mode::II),
            _ => None,
        }
    }

    /// In-plane rotation of a platform vector `(b'_x, b'_z)` by `theta` in this mode: the `x` and
    /// `z` components of `R_I(theta) b'` or `R_II(theta) b'`.
    pub fn rotate(self, theta: f64, b: [f64; 2]) -> [f64; 2] {
        let (s, c) = theta.sin_cos();
        match self {
            Mode::I => [c * b[0] + s * b[1], -s * b[0] + c * b[1]],
            Mode::II => [c * b[0] + s * b[1], s * b[0] - c * b[1]],
        }
    }

    /// The rotation matrix of eq. 21 (mode I) or eq. 22 (mode II).
    pub fn matrix(self, theta: f64) -> Matrix3<f64> {
        let (s, c) = theta.sin_cos();
        match self {
            Mode::I => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            Mode::II => Matrix3::new(c, 0.0, s, 0.0, -1.0, 0.0, s, 0.0, -c),
        }
    }
}

/// The paper's base and platform frames of a 2-cable robot.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarFrame {
    /// `A_1`, the origin of the paper's base frame, in base coordinates.
    pub origin: Vector3<f64>,
    /// Columns: the paper's `x`, `y`, `z` axes in base coordinates (`z` along the weight).
    pub base_rotation: Matrix3<f64>,
    /// Columns: the paper's `x'`, `y'`, `z'` axes in platform coordinates.
    pub platform_rotation: Matrix3<f64>,
    /// `(a2x, a2z)`.
    pub a2: [f64; 2],
    /// `(b'_ix, b'_iz)` of both attach points.
    pub b: [[f64; 2]; 2],
    /// `B_1`, `B_2` and `G` are collinear: the platform turns freely about that line and the two
    /// operation modes give the same configurations.
    pub collinear: bool,
}

impl PlanarFrame {
    /// The frames of a 2-cable robot, checking the paper's assumption A: the segment `B_1 B_2` is
    /// strictly shorter than the horizontal projection of `A_1 A_2`.
    pub fn new(robot: &Robot) -> Result<PlanarFrame, MethodError> {
        if robot.n_cables() != 2 {
            return Err(method_err(format!(
                "the closed-form method is for robots with 2 cables (this one has {})",
                robot.n_cables()
            )));
        }
        let k = robot.gravity();
        let origin = robot.anchor(0);
        let d = robot.anchor(1) - origin;
        let h = d - k * k.dot(&d);
        let b1 = robot.attach_from_g(0);
        let b2 = robot.attach_from_g(1);
        let span = (b2 - b1).norm();
        if span >= h.norm() {
            return Err(method_err(format!(
                "outside assumption A of the closed-form method: |B1B2| = {span:.6} is not \
                 shorter than the horizontal distance between the anchors ({:.6})",
                h.norm()
            )));
        }
        let xc = h.normalize();
        let yc = k.cross(&xc);
        let base_rotation = Matrix3::from_columns(&[xc, yc, k]);

        let size = b1.norm().max(b2.norm()).max(span);
        let normal = b1.cross(&b2);
        let collinear = normal.norm() <= 1e-12 * size * size;
        let ey = Vector3::y();
        let yp = if !collinear {
            let n = normal.normalize();
            // Keep the user's y' when the attach points already lie in its x'z' plane.
            if n.dot(&ey).abs() > 1.0 - 1e-12 {
                ey
            } else {
                n
            }
        } else {
            // Any normal of the line B1B2 (through G); prefer the user's y'.
            let line = if span > 0.0 {
                (b2 - b1) / span
            } else if b1.norm() > 0.0 {
                b1.normalize()
            } else {
                Vector3::x()
            };
            let cand = ey - line * line.dot(&ey);
            if cand.norm() > 1e-6 {
                cand.normalize()
            } else {
                let ez = Vector3::z();
                (ez - line * line.dot(&ez)).normalize()
            }
        };
        // x': the user's x' projected on the plane normal to y' (or z' if x' is along y').
        let ex = Vector3::x();
        let xp = {
            let c = ex - yp * yp.dot(&ex);
            if c.norm() > 1e-6 {
                c.normalize()
            } else {
                let ez = Vector3::z();
                (ez - yp * yp.dot(&ez)).normalize()
            }
        };
        let zp = xp.cross(&yp);
        let platform_rotation = Matrix3::from_columns(&[xp, yp, zp]);
        let bprime = |b: Vector3<f64>| [xp.dot(&b), zp.dot(&b)];
        Ok(PlanarFrame {
            origin,
            base_rotation,
            platform_rotation,
            a2: [xc.dot(&d), k.dot(&d)],
            b: [bprime(b1), bprime(b2)],
            collinear,
        })
    }

    /// The pose, in the user's frames, of the planar configuration `(mode, theta, x, z)`.
    pub fn pose(&self, mode: Mode, theta: f64, x: f64, z: f64) -> Pose {
        let position = self.origin + self.base_rotation * Vector3::new(x, 0.0, z);
        let rot = self.base_rotation * mode.matrix(theta) * self.platform_rotation.transpose();
        Pose::from_matrix(position, &rot).expect("a product of rotations")
    }

    /// `(mode, theta, x, z)` of a pose, if it is planar in the paper's frame within `tol`
    /// (radians and relative lengths); `theta` in `[0, 2 pi)`.
    pub fn planar_coordinates(
        &self,
        pose: &Pose,
        tol: f64,
    ) -> Result<Option<(Mode, f64, f64, f64)>, PoseError> {
        let p = self.base_rotation.transpose() * (pose.position - self.origin);
        let rc = self.base_rotation.transpose() * pose.rotation_matrix() * self.platform_rotation;
        let scale = self.a2[0].abs().max(1.0);
        if p[1].abs() > tol * scale {
            return Ok(None);
        }
        let yy = rc[(1, 1)];
        let mode = if (yy - 1.0).abs() <= tol {
            Mode::I
        } else if (yy + 1.0).abs() <= tol {
            Mode::II
        } else {
            return Ok(None);
        };
        // Both matrices have R[0][0] = cos(theta) and R[0][2] = sin(theta).
        let mut theta = rc[(0, 2)]
            .atan2(rc[(0, 0)])
            .rem_euclid(std::f64::consts::TAU);
        if theta > std::f64::consts::TAU - 1e-12 {
            theta = 0.0; // rounding just below 2 pi
        }
        if !theta.is_finite() {
            return Err(pose_err("non-finite orientation"));
        }
        Ok(Some((mode, theta, p[0], p[2])))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Cable;

    fn fig4(gravity: Vector3<f64>) -> Robot {
        Robot::new(
            "fig4",
            vec![
                Cable::new(
                    "1",
                    Vector3::zeros(),
                    Vector3::new(-1.0, 0.0, -0.5),
                    Some(6.5),
                ),
                Cable::new("2", Vector3::new(5.0, 0.0, -0.5), Vector3::x(), Some(6.5)),
            ],
            10.0,
            gravity,
            Vector3::zeros(),
        )
        .unwrap()
    }

    #[test]
    fn paper_robot_frames_are_the_users() {
        let f = PlanarFrame::new(&fig4(Vector3::z())).unwrap();
        assert!((f.base_rotation - Matrix3::identity()).norm() < 1e-15);
        assert!((f.platform_rotation - Matrix3::identity()).norm() < 1e-15);
        assert_eq!(f.a2, [5.0, -0.5]);
        assert_eq!(f.b, [[-1.0, -0.5], [1.0, 0.0]]);
        assert!(!f.collinear);
        let pose = f.pose(Mode::II, 1.375, 5.7566, 4.9491);
        let (m, t, x, z) = f.planar_coordinates(&pose, 1e-9).unwrap().unwrap();
        assert_eq!(m, Mode::II);
        assert!(
            (t - 1.375).abs() < 1e-12 && (x - 5.7566).abs() < 1e-12 && (z - 4.9491).abs() < 1e-12
        );
    }

    #[test]
    fn assumption_a_is_checked() {
        let r = Robot::new(
            "wide",
            vec![
                Cable::new(
                    "1",
                    Vector3::zeros(),
                    Vector3::new(-3.0, 0.0, 0.0),
                    Some(6.5),
                ),
                Cable::new(
                    "2",
                    Vector3::new(5.0, 0.0, 0.0),
                    Vector3::new(3.0, 0.0, 0.0),
                    Some(6.5),
                ),
            ],
            10.0,
            Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap();
        assert!(PlanarFrame::new(&r).unwrap_err().0.contains("assumption A"));
    }

    #[test]
    fn mode_matrices_match_in_plane_rotation() {
        for mode in Mode::BOTH {
            let m = mode.matrix(0.7);
            let v = mode.rotate(0.7, [0.3, -1.1]);
            let w = m * Vector3::new(0.3, 0.0, -1.1);
            assert!((w[0] - v[0]).abs() < 1e-15 && (w[2] - v[1]).abs() < 1e-15 && w[1] == 0.0);
            assert!((m.determinant() - 1.0).abs() < 1e-14);
        }
    }
}

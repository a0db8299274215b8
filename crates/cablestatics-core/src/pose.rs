//! Platform pose: position of the centre of mass `G` and orientation as a unit quaternion.
//!
//! Quaternions are scalar first, `(w, x, y, z)`, Hamilton convention, with the standard rotation
//! matrix. The paper's Euler parameters `(e0, e1, e2, e3)` are the same quaternion, unnormalised
//! (its tables print `e0 = 1`).

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

use crate::error::{pose_err, PoseError};
use crate::robot::fmt_num;

/// Largest magnitude of a position coordinate that [`Pose::new`] accepts: ten decades beyond the
/// largest robot ([`crate::MAX_MAGNITUDE`]), whose equilibria lie within about `6e20` of the
/// origin, so that any pose a person evaluates is accepted, while squared distances (below
/// `1e61`) and stiffnesses stay far inside double precision.
pub const MAX_POSITION: f64 = 1e30;

/// Position of `G` (base frame) and orientation of the platform frame.
///
/// ```
/// use cablestatics_core::Pose;
/// use nalgebra::Vector3;
/// // Table III row 1 of the paper, Euler parameters with e0 = 1.
/// let p = Pose::new(Vector3::new(2.931333, 4.076890, 6.045191),
///                   [1.0, -3.355398, 0.542536, 1.711023]).unwrap();
/// let e = p.euler_parameters();
/// assert!((e[1] + 3.355398).abs() < 1e-12);
/// let back = Pose::from_matrix(p.position, &p.rotation_matrix()).unwrap();
/// assert!((back.rotation_matrix() - p.rotation_matrix()).norm() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position of the centre of mass `G` in the base frame.
    pub position: Vector3<f64>,
    /// Orientation of the platform frame relative to the base frame.
    pub orientation: UnitQuaternion<f64>,
}

/// Errors unless every coordinate of a position (named `field`) is at most [`MAX_POSITION`] in
/// magnitude; one line, as `Pose::new` reports it. Non-finite values are left to the caller.
pub(crate) fn check_position(field: &str, values: &[f64]) -> Result<(), PoseError> {
    if values.iter().all(|v| v.is_nan() || v.abs() <= MAX_POSITION) {
        return Ok(());
    }
    let shown: Vec<String> = values.iter().map(|&v| fmt_num(v)).collect();
    Err(pose_err(if values.len() == 1 {
        format!(
            "{field} must be at most {} in magnitude (got {})",
            fmt_num(MAX_POSITION),
            shown[0]
        )
    } else {
        format!(
            "{field} coordinates must be at most {} in magnitude (got [{}])",
            fmt_num(MAX_POSITION),
            shown.join(", ")
        )
    }))
}

/// Normalise a quaternion given as `(w, x, y, z)`.
///
/// Any scale is accepted: when the squares of the components overflow or underflow, they are
/// divided by the largest one first. Errors on non-finite components or a zero quaternion.
pub fn normalize_quaternion(q: [f64; 4]) -> Result<[f64; 4], PoseError> {
    if !q.iter().all(|c| c.is_finite()) {
        return Err(pose_err(format!(
            "quaternion must be finite (got [{}, {}, {}, {}])",
            fmt_num(q[0]),
            fmt_num(q[1]),
            fmt_num(q[2]),
            fmt_num(q[3])
        )));
    }
    let norm = |q: &[f64; 4]| q.iter().map(|c| c * c).sum::<f64>().sqrt();
    let mut q = q;
    let mut n = norm(&q);
    if !(n.is_finite() && n >= 1e-150) {
        let m = q.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
        if m == 0.0 {
            return Err(pose_err("quaternion must be non-zero"));
        }
        q = q.map(|c| c / m);
        n = norm(&q);
    }
    Ok([q[0] / n, q[1] / n, q[2] / n, q[3] / n])
}

/// Rotation matrix of a quaternion `(w, x, y, z)` (normalised first).
pub fn quaternion_to_matrix(q: [f64; 4]) -> Result<Matrix3<f64>, PoseError> {
    let u = unit_quaternion(q)?;
    Ok(u.to_rotation_matrix().into_inner())
}

/// Unit quaternion `(w, x, y, z)` with `w >= 0` of a rotation matrix.
///
/// Errors if the matrix is not orthonormal with determinant +1 (tolerance `1e-6`).
pub fn matrix_to_quaternion(m: &Matrix3<f64>) -> Result<[f64; 4], PoseError> {
    if !m.iter().all(|c| c.is_finite()) {
        return Err(pose_err("rotation matrix must be finite"));
    }
    let orth = (m.transpose() * m - Matrix3::identity()).amax();
    let det = m.determinant();
    if orth > 1e-6 || (det - 1.0).abs() > 1e-6 {
        return Err(pose_err(format!(
            "matrix is not a rotation (|R^T R - I| = {orth:.3e}, det = {det:.6})"
        )));
    }
    let u = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*m));
    let q = u.into_inner();
    let s = if q.w < 0.0 { -1.0 } else { 1.0 };
    Ok([s * q.w, s * q.i, s * q.j, s * q.k])
}

fn unit_quaternion(q: [f64; 4]) -> Result<UnitQuaternion<f64>, PoseError> {
    let q = normalize_quaternion(q)?;
    Ok(UnitQuaternion::new_unchecked(Quaternion::new(
        q[0], q[1], q[2], q[3],
    )))
}

impl Pose {
    /// Pose from a position and a quaternion `(w, x, y, z)`, which may be unnormalised (for example
    /// the paper's Euler parameters with `e0 = 1`).
    ///
    /// Errors on a non-finite position, a coordinate above [`MAX_POSITION`] in magnitude, or a
    /// quaternion that is not finite or zero.
    pub fn new(position: Vector3<f64>, quaternion: [f64; 4]) -> Result<Pose, PoseError> {
        if !position.iter().all(|c| c.is_finite()) {
            return Err(pose_err(format!(
                "position must be finite (got [{}, {}, {}])",
                fmt_num(position[0]),
                fmt_num(position[1]),
                fmt_num(position[2])
            )));
        }
        check_position("position", position.as_slice())?;
        Ok(Pose {
            position,
            orientation: unit_quaternion(quaternion)?,
        })
    }

    /// Pose from a position and a rotation matrix.
    pub fn from_matrix(position: Vector3<f64>, m: &Matrix3<f64>) -> Result<Pose, PoseError> {
        Pose::new(position, matrix_to_quaternion(m)?)
    }

    /// The unit quaternion `(w, x, y, z)`.
    pub fn quaternion(&self) -> [f64; 4] {
        let q = self.orientation.quaternion();
        [q.w, q.i, q.j, q.k]
    }

    /// The paper's Euler parameters: the quaternion scaled so that `e0 = 1`, or the unit quaternion
    /// when `w` is (numerically) zero, i.e. for half-turns.
    pub fn euler_parameters(&self) -> [f64; 4] {
        let q = self.quaternion();
        if q[0].abs() < 1e-12 {
            q
        } else {
            [1.0, q[1] / q[0], q[2] / q[0], q[3] / q[0]]
        }
    }

    /// Rotation matrix from platform frame to base frame.
    pub fn rotation_matrix(&self) -> Matrix3<f64> {
        self.orientation.to_rotation_matrix().into_inner()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_turn_round_trip() {
        let m = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        let q = matrix_to_quaternion(&m).unwrap();
        assert!((q[1].abs() - 1.0).abs() < 1e-12 && q[0].abs() < 1e-12);
        assert!((quaternion_to_matrix(q).unwrap() - m).norm() < 1e-12);
        let p = Pose::new(Vector3::zeros(), q).unwrap();
        assert_eq!(p.euler_parameters(), p.quaternion());
    }

    #[test]
    fn rotation_about_y_matches_paper_mode_one() {
        // Paper eq. 21: R_I = [[c, 0, s], [0, 1, 0], [-s, 0, c]].
        let t: f64 = 0.4401;
        let q = [(t / 2.0).cos(), 0.0, (t / 2.0).sin(), 0.0];
        let m = quaternion_to_matrix(q).unwrap();
        let expect = Matrix3::new(t.cos(), 0.0, t.sin(), 0.0, 1.0, 0.0, -t.sin(), 0.0, t.cos());
        assert!((m - expect).norm() < 1e-14);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(normalize_quaternion([0.0; 4]).is_err());
        assert!(normalize_quaternion([f64::NAN, 0.0, 0.0, 1.0]).is_err());
        assert!(matrix_to_quaternion(&Matrix3::from_diagonal_element(2.0)).is_err());
        let reflection = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        assert!(matrix_to_quaternion(&reflection).is_err());
        assert!(Pose::new(Vector3::new(f64::NAN, 0.0, 0.0), [1.0, 0.0, 0.0, 0.0]).is_err());
    }

    #[test]
    fn a_quaternion_of_any_scale_is_normalised() {
        let q = [1.0, -3.355398, 0.542536, 1.711023];
        let unit = normalize_quaternion(q).unwrap();
        for scale in [1e300, 1e-300, f64::MAX / 4.0] {
            let big = normalize_quaternion(q.map(|c| c * scale)).unwrap();
            for k in 0..4 {
                assert!((big[k] - unit[k]).abs() < 1e-15, "{scale:e}: {big:?}");
            }
        }
        assert_eq!(
            normalize_quaternion([5e-324, 0.0, 0.0, 0.0]).unwrap(),
            [1.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(
            normalize_quaternion([0.0, f64::MAX, 0.0, 0.0]).unwrap(),
            [0.0, 1.0, 0.0, 0.0]
        );
        let msg = normalize_quaternion([0.0, 0.0, f64::INFINITY, 0.0])
            .unwrap_err()
            .0;
        assert_eq!(msg, "quaternion must be finite (got [0, 0, inf, 0])");
    }

    #[test]
    fn positions_are_bounded() {
        let q = [1.0, 0.0, 0.0, 0.0];
        assert!(Pose::new(Vector3::new(MAX_POSITION, -MAX_POSITION, 0.0), q).is_ok());
        let above = f64::from_bits(MAX_POSITION.to_bits() + 1);
        for x in [above, -1e300, f64::MAX] {
            let msg = Pose::new(Vector3::new(0.0, x, 0.0), q).unwrap_err().0;
            assert!(
                msg.starts_with("position coordinates must be at most 1e30 in magnitude (got [0, "),
                "{msg}"
            );
            assert!(msg.len() < 120, "{msg}");
        }
        assert!(check_position("x", &[-MAX_POSITION]).is_ok());
        let msg = check_position("x", &[-1e31]).unwrap_err().0;
        assert_eq!(msg, "x must be at most 1e30 in magnitude (got -1e31)");
    }
}

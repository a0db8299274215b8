//! Platform pose: position of the centre of mass `G` and orientation as a unit quaternion.
//!
//! Quaternions are scalar first, `(w, x, y, z)`, Hamilton convention, with the standard rotation
//! matrix. The paper's Euler parameters `(e0, e1, e2, e3)` are the same quaternion, unnormalised
//! (its tables print `e0 = 1`).

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

use crate::error::{pose_err, PoseError};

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

/// Normalise a quaternion given as `(w, x, y, z)`.
///
/// Errors on non-finite components or a zero quaternion.
pub fn normalize_quaternion(q: [f64; 4]) -> Result<[f64; 4], PoseError> {
    if !q.iter().all(|c| c.is_finite()) {
        return Err(pose_err(format!(
            "quaternion must be finite (got [{}, {}, {}, {}])",
            q[0], q[1], q[2], q[3]
        )));
    }
    let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    if !n.is_finite() || n <= 0.0 {
        return Err(pose_err("quaternion must be non-zero"));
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
    pub fn new(position: Vector3<f64>, quaternion: [f64; 4]) -> Result<Pose, PoseError> {
        if !position.iter().all(|c| c.is_finite()) {
            return Err(pose_err(format!(
                "position must be finite (got [{}, {}, {}])",
                position[0], position[1], position[2]
            )));
        }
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
}

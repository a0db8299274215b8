//! The inverse-problem system of `m` taut cables (`3 <= m <= 5`) with the position of `G`
//! assigned.
//!
//! Unknowns `z = (e, lambda)`: a quaternion `e = (w, x, y, z)` on the affine chart `c . e = 1`
//! (4) and the multipliers `lambda_i = tau_i / rho_i` (`m`), so `4 + m` unknowns. With
//! `d_i = x - a_i` (known: the position is assigned) and `r_i = R(e) b_i`, the equations are, in
//! this order:
//!
//! ```text
//! c . e - 1 = 0                              chart                      (1)
//! f_j . e = 0,  j = 0..m-3                   orientation conditions     (m - 3)
//! sum_i lambda_i (d_i + r_i) - g = 0         force                      (3)
//! sum_i lambda_i r_i x d_i = 0               moment about G             (3)
//! ```
//!
//! `R(e) = Rhat(e) / (e . e)` as in the direct problem ([`crate::systems::mm`]), so that the
//! spurious points `e . e = 0` are not solutions. The cable lengths are outputs:
//! `rho_i = |d_i + r_i|`. Parameters `p = (d_i, b_i, g, c, f_j)`, `10 m - 5` complex numbers.

use nalgebra::{DMatrix, Vector4};

use crate::homotopy::ParameterPoint;
use crate::linalg::{CVector3, C64};
use crate::systems::mm::{rotate_unnormalized, rotate_with_derivatives};

/// Largest number of taut cables of the inverse-problem system.
pub const MAX_IGP_TAUT: usize = 5;
/// Smallest number of taut cables of the inverse-problem system.
pub const MIN_IGP_TAUT: usize = 3;

/// Parameters of the inverse-problem system. Entries of index `>= m` (`>= m - 3` for the
/// conditions) are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IgpParams {
    m: usize,
    /// `d_i = x - a_i`, from each anchor to the assigned position of `G` (base frame).
    pub offsets: [CVector3; MAX_IGP_TAUT],
    /// Attach points `b_i` (platform frame, relative to `G`).
    pub attach: [CVector3; MAX_IGP_TAUT],
    /// Load vector `g`.
    pub load: CVector3,
    /// Chart vector `c` of the quaternion chart `c . e = 1`.
    pub chart: Vector4<C64>,
    /// The linear orientation conditions `f_j . e = 0` (`m - 3` of them).
    pub conditions: [Vector4<C64>; MAX_IGP_TAUT - MIN_IGP_TAUT],
}

fn c0() -> C64 {
    C64::new(0.0, 0.0)
}

impl IgpParams {
    /// Parameters of the system; `offsets` and `attach` must have `m` entries (`3 <= m <= 5`)
    /// and `conditions` `m - 3`.
    ///
    /// # Panics
    /// If the slices have inconsistent lengths or `m` is out of range.
    pub fn new(
        offsets: &[CVector3],
        attach: &[CVector3],
        load: CVector3,
        chart: Vector4<C64>,
        conditions: &[Vector4<C64>],
    ) -> IgpParams {
        let m = offsets.len();
        assert!(
            (MIN_IGP_TAUT..=MAX_IGP_TAUT).contains(&m),
            "m must be in 3..=5"
        );
        assert!(
            attach.len() == m && conditions.len() == m - 3,
            "inconsistent sizes"
        );
        let mut p = IgpParams::zeros(m);
        p.offsets[..m].copy_from_slice(offsets);
        p.attach[..m].copy_from_slice(attach);
        p.conditions[..m - 3].copy_from_slice(conditions);
        p.load = load;
        p.chart = chart;
        p
    }

    /// All-zero parameters for `m` cables.
    pub fn zeros(m: usize) -> IgpParams {
        IgpParams {
            m,
            offsets: [CVector3::zeros(); MAX_IGP_TAUT],
            attach: [CVector3::zeros(); MAX_IGP_TAUT],
            load: CVector3::zeros(),
            chart: Vector4::zeros(),
            conditions: [Vector4::zeros(); MAX_IGP_TAUT - MIN_IGP_TAUT],
        }
    }

    /// Number of taut cables `m`.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Number of unknowns and of equations, `4 + m`.
    pub fn dim(&self) -> usize {
        4 + self.m
    }

    /// Number of parameters, `10 m - 5`.
    pub fn n_params(m: usize) -> usize {
        6 * m + 7 + 4 * (m - 3)
    }

    /// Parameters as a flat vector: offsets (`3 m`), attach points (`3 m`), load (3), chart (4),
    /// conditions (`4 (m - 3)`).
    pub fn to_flat(&self) -> Vec<C64> {
        let m = self.m;
        let mut out = Vec::with_capacity(Self::n_params(m));
        for d in &self.offsets[..m] {
            out.extend(d.iter());
        }
        for b in &self.attach[..m] {
            out.extend(b.iter());
        }
        out.extend(self.load.iter());
        out.extend(self.chart.iter());
        for f in &self.conditions[..m - 3] {
            out.extend(f.iter());
        }
        out
    }

    /// Inverse of [`IgpParams::to_flat`]; `None` if `m` or the length is wrong.
    pub fn from_flat(m: usize, v: &[C64]) -> Option<IgpParams> {
        if !(MIN_IGP_TAUT..=MAX_IGP_TAUT).contains(&m) || v.len() != Self::n_params(m) {
            return None;
        }
        let mut p = IgpParams::zeros(m);
        let v3 = |o: usize| CVector3::new(v[o], v[o + 1], v[o + 2]);
        let v4 = |o: usize| Vector4::new(v[o], v[o + 1], v[o + 2], v[o + 3]);
        for i in 0..m {
            p.offsets[i] = v3(3 * i);
            p.attach[i] = v3(3 * m + 3 * i);
        }
        p.load = v3(6 * m);
        p.chart = v4(6 * m + 3);
        for j in 0..m - 3 {
            p.conditions[j] = v4(6 * m + 7 + 4 * j);
        }
        Some(p)
    }

    /// `r_i = R(e) b_i` for every cable, and (if asked) `d r_i / d e_j`.
    fn rotated(&self, e: &Vector4<C64>, with_derivatives: bool) -> Vec<(CVector3, [CVector3; 4])> {
        let inv = C64::new(1.0, 0.0) / e.dot(e);
        (0..self.m)
            .map(|i| {
                if with_derivatives {
                    let (rb, mut dr) = rotate_with_derivatives(e, &self.attach[i]);
                    let r = rb * inv;
                    for (j, d) in dr.iter_mut().enumerate() {
                        *d = *d * inv - r * (e[j] * inv * 2.0);
                    }
                    (r, dr)
                } else {
                    (
                        rotate_unnormalized(e, &self.attach[i]) * inv,
                        [CVector3::zeros(); 4],
                    )
                }
            })
            .collect()
    }

    fn fill_residual(&self, z: &[C64], r: &[(CVector3, [CVector3; 4])], out: &mut [C64]) {
        let m = self.m;
        let e = Vector4::new(z[0], z[1], z[2], z[3]);
        out[0] = self.chart.dot(&e) - 1.0;
        for j in 0..m - 3 {
            out[1 + j] = self.conditions[j].dot(&e);
        }
        let mut force = -self.load;
        let mut moment = CVector3::zeros();
        for i in 0..m {
            let lam = z[4 + i];
            force += (self.offsets[i] + r[i].0) * lam;
            moment += r[i].0.cross(&self.offsets[i]) * lam;
        }
        for k in 0..3 {
            out[m - 2 + k] = force[k];
            out[m + 1 + k] = moment[k];
        }
    }

    /// `F(z; p)` into `out` (length `4 + m`).
    pub fn residual(&self, z: &[C64], out: &mut [C64]) {
        let e = Vector4::new(z[0], z[1], z[2], z[3]);
        let r = self.rotated(&e, false);
        self.fill_residual(z, &r, out);
    }

    /// `F(z; p)` into `out` and `dF/dz` into `jac` (`(4 + m) x (4 + m)`).
    pub fn residual_and_jacobian(&self, z: &[C64], out: &mut [C64], jac: &mut DMatrix<C64>) {
        let m = self.m;
        let e = Vector4::new(z[0], z[1], z[2], z[3]);
        let r = self.rotated(&e, true);
        self.fill_residual(z, &r, out);
        jac.fill(c0());
        for j in 0..4 {
            jac[(0, j)] = self.chart[j];
            for c in 0..m - 3 {
                jac[(1 + c, j)] = self.conditions[c][j];
            }
        }
        let (fr, mr) = (m - 2, m + 1);
        for i in 0..m {
            let lam = z[4 + i];
            let (ri, dr) = &r[i];
            let d = &self.offsets[i];
            for (j, drj) in dr.iter().enumerate() {
                let dm = drj.cross(d);
                for k in 0..3 {
                    jac[(fr + k, j)] += drj[k] * lam;
                    jac[(mr + k, j)] += dm[k] * lam;
                }
            }
            let s = d + ri;
            let mom = ri.cross(d);
            for k in 0..3 {
                jac[(fr + k, 4 + i)] = s[k];
                jac[(mr + k, 4 + i)] = mom[k];
            }
        }
    }

    /// Directional derivative `dF/dp (z; p) . dir` into `out`.
    pub fn parameter_derivative(&self, z: &[C64], dir: &IgpParams, out: &mut [C64]) {
        let m = self.m;
        let e = Vector4::new(z[0], z[1], z[2], z[3]);
        let inv = C64::new(1.0, 0.0) / e.dot(&e);
        out[0] = dir.chart.dot(&e);
        for j in 0..m - 3 {
            out[1 + j] = dir.conditions[j].dot(&e);
        }
        let mut force = -dir.load;
        let mut moment = CVector3::zeros();
        for i in 0..m {
            let lam = z[4 + i];
            let r = rotate_unnormalized(&e, &self.attach[i]) * inv;
            let dr = rotate_unnormalized(&e, &dir.attach[i]) * inv;
            force += (dir.offsets[i] + dr) * lam;
            moment += (dr.cross(&self.offsets[i]) + r.cross(&dir.offsets[i])) * lam;
        }
        for k in 0..3 {
            out[m - 2 + k] = force[k];
            out[m + 1 + k] = moment[k];
        }
    }

    /// Largest `|F_k(z; p)|`.
    pub fn residual_norm(&self, z: &[C64]) -> f64 {
        let mut out = vec![c0(); self.dim()];
        self.residual(z, &mut out);
        out.iter().map(|v| v.norm()).fold(0.0, f64::max)
    }

    /// The complex cable lengths squared `(d_i + r_i) . (d_i + r_i)` at `z`.
    pub fn lengths_squared(&self, z: &[C64]) -> Vec<C64> {
        let e = Vector4::new(z[0], z[1], z[2], z[3]);
        self.rotated(&e, false)
            .iter()
            .zip(&self.offsets)
            .map(|((r, _), d)| {
                let s = d + r;
                s.dot(&s)
            })
            .collect()
    }
}

impl ParameterPoint for IgpParams {
    fn dim(&self) -> usize {
        IgpParams::dim(self)
    }

    fn to_flat(&self) -> Vec<C64> {
        IgpParams::to_flat(self)
    }

    fn with_flat(&self, flat: &[C64]) -> Self {
        IgpParams::from_flat(self.m, flat).expect("same length")
    }

    fn axpy(&self, t: C64, dir: &Self) -> Self {
        let mut p = *self;
        for i in 0..self.m {
            p.offsets[i] += dir.offsets[i] * t;
            p.attach[i] += dir.attach[i] * t;
        }
        for j in 0..self.m - 3 {
            p.conditions[j] += dir.conditions[j] * t;
        }
        p.load += dir.load * t;
        p.chart += dir.chart * t;
        p
    }

    fn pole_distance(&self, z: &[C64]) -> f64 {
        let ee: C64 = z[..4].iter().map(|v| v * v).sum();
        let norm2: f64 = z[..4].iter().map(|v| v.norm_sqr()).sum();
        if norm2 == 0.0 {
            0.0
        } else {
            ee.norm() / norm2
        }
    }

    fn residual(&self, z: &[C64], out: &mut [C64]) {
        IgpParams::residual(self, z, out)
    }

    fn residual_and_jacobian(&self, z: &[C64], out: &mut [C64], jac: &mut DMatrix<C64>) {
        IgpParams::residual_and_jacobian(self, z, out, jac)
    }

    fn parameter_derivative(&self, z: &[C64], dir: &Self, out: &mut [C64]) {
        IgpParams::parameter_derivative(self, z, dir, out)
    }
}

/// `|e . e| / |e|^2` of a point `z = (e, lambda)`: 1 for a real quaternion, 0 on the spurious
/// set `e . e = 0`.
pub fn isotropy(z: &[C64]) -> f64 {
    let e = &z[..4];
    let ee: C64 = e.iter().map(|v| v * v).sum();
    let norm2: f64 = e.iter().map(|v| v.norm_sqr()).sum();
    if norm2 == 0.0 {
        0.0
    } else {
        ee.norm() / norm2
    }
}

/// The real unit quaternion (largest component positive) represented by `z = (e, lambda)`, if
/// `e` is a complex multiple of a real quaternion to `tol`.
pub fn real_quaternion(z: &[C64], tol: f64) -> Option<[f64; 4]> {
    let e = &z[..4];
    let big = (0..4).max_by(|&i, &j| e[i].norm().total_cmp(&e[j].norm()))?;
    let size = e[big].norm();
    if size == 0.0 || !size.is_finite() {
        return None;
    }
    let phase = e[big] / size;
    let q: Vec<C64> = e.iter().map(|v| v / phase).collect();
    if q.iter().any(|v| v.im.abs() > tol * size) {
        return None;
    }
    let n = q.iter().map(|v| v.re * v.re).sum::<f64>().sqrt();
    Some([q[0].re / n, q[1].re / n, q[2].re / n, q[3].re / n])
}

/// The real unit quaternion (as [`real_quaternion`]) and real multipliers represented by `z`,
/// if it is real to `tol`.
pub fn real_point(z: &[C64], tol: f64) -> Option<([f64; 4], Vec<f64>)> {
    let lam = &z[4..];
    let scale = lam.iter().map(|v| v.norm()).fold(1.0f64, f64::max);
    if lam.iter().any(|v| v.im.abs() > tol * scale) {
        return None;
    }
    let q = real_quaternion(z, tol)?;
    Some((q, lam.iter().map(|v| v.re).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::homotopy::parameter::assert_derivatives_match_finite_differences;

    fn stream(seed: u64) -> impl FnMut() -> C64 {
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        move || {
            let mut next = || {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((state >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
            };
            C64::new(next(), next())
        }
    }

    #[test]
    fn jacobian_and_parameter_derivative_match_finite_differences() {
        for m in 3..=5 {
            let mut r = stream(40 + m as u64);
            let n_p = IgpParams::n_params(m);
            let p = IgpParams::from_flat(m, &(0..n_p).map(|_| r()).collect::<Vec<_>>()).unwrap();
            let dir = IgpParams::from_flat(m, &(0..n_p).map(|_| r()).collect::<Vec<_>>()).unwrap();
            assert_eq!(IgpParams::from_flat(m, &p.to_flat()).unwrap(), p);
            let n = p.dim();
            let z: Vec<C64> = (0..n).map(|_| r()).collect();
            assert_derivatives_match_finite_differences(&p, &dir, &z, &format!("m {m}"));
        }
    }
}

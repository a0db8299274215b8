//! The m-m equilibrium system of a platform hanging from `m` taut cables (`2 <= m <= 6`).
//!
//! Unknowns `z = (x, e, lambda)`: the position `x` of `G` (3), a quaternion `e = (w, x, y, z)` on
//! the affine chart `c . e = 1` (4) and the multipliers `lambda_i = tau_i / rho_i` (`m`), so
//! `7 + m` unknowns. Equations, in this order:
//!
//! ```text
//! c . e - 1 = 0                                  chart                      (1)
//! s_i . s_i - rho_i^2 = 0,  i = 0..m              cables                     (m)
//! sum_i lambda_i s_i - g = 0                      force                      (3)
//! sum_i lambda_i r_i x (x - a_i) = 0              moment about G             (3)
//! ```
//!
//! with `r_i = R(e) b_i`, `s_i = x + r_i - a_i` and `R(e) = Rhat(e) / (e . e)`, `Rhat` the quadratic
//! rotation matrix of a quaternion: `Rhat(e) b = (w^2 - v.v) b + 2 (v.b) v + 2 w (v x b)`,
//! `v = (x, y, z)`. (In the moment, `r_i x s_i = r_i x (x - a_i)` since `r_i x r_i = 0`.) All dot
//! products are plain sums of products, never Hermitian, so the system is holomorphic in `z` and
//! in the parameters. The rational form keeps the spurious points `e . e = 0` out of the solution
//! set: [`quaternion_isotropy`] measures how close a point is to them.
//!
//! Parameters `p = (a_i, b_i, rho_i^2, g, c)`, `7 m + 7` complex numbers ([`MmParams`]).

use nalgebra::{Complex, DMatrix, Vector3, Vector4};

/// Complex double.
pub type C64 = Complex<f64>;
/// Complex 3-vector.
pub type CVector3 = Vector3<C64>;

/// Largest number of taut cables of an m-m system.
pub const MAX_TAUT: usize = 6;

/// Parameters of an m-m system. Entries of index `>= m` of the per-cable arrays are zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MmParams {
    m: usize,
    /// Anchors `a_i` (base frame).
    pub anchors: [CVector3; MAX_TAUT],
    /// Attach points `b_i` (platform frame, relative to `G`).
    pub attach: [CVector3; MAX_TAUT],
    /// Squared lengths `rho_i^2`.
    pub rho2: [C64; MAX_TAUT],
    /// Load vector `g` (weight times the unit gravity direction for a real robot).
    pub load: CVector3,
    /// Chart vector `c` of the quaternion chart `c . e = 1`.
    pub chart: Vector4<C64>,
}

/// Per-cable quantities at a point `z`.
struct CableGeometry {
    /// `r_i = R(e) b_i`.
    r: CVector3,
    /// `s_i = x + r_i - a_i`.
    s: CVector3,
    /// `u_i = x - a_i`.
    u: CVector3,
    /// `d r_i / d e_j`, `j = 0..4`.
    dr: [CVector3; 4],
}

fn c0() -> C64 {
    C64::new(0.0, 0.0)
}

/// `Rhat(e) b`, the quaternion rotation of `b` without the division by `e . e`.
pub fn rotate_unnormalized(e: &Vector4<C64>, b: &CVector3) -> CVector3 {
    let w = e[0];
    let v = CVector3::new(e[1], e[2], e[3]);
    let two = C64::new(2.0, 0.0);
    b * (w * w - v.dot(&v)) + v * (two * v.dot(b)) + v.cross(b) * (two * w)
}

/// `Rhat(e) b` and its partial derivatives with respect to `e_0..e_3`.
fn rotate_with_derivatives(e: &Vector4<C64>, b: &CVector3) -> (CVector3, [CVector3; 4]) {
    let w = e[0];
    let v = CVector3::new(e[1], e[2], e[3]);
    let two = C64::new(2.0, 0.0);
    let vb = v.dot(b);
    let vxb = v.cross(b);
    let value = b * (w * w - v.dot(&v)) + v * (two * vb) + vxb * (two * w);
    let mut d = [CVector3::zeros(); 4];
    d[0] = (b * w + vxb) * two;
    for j in 0..3 {
        let mut unit = CVector3::zeros();
        unit[j] = C64::new(1.0, 0.0);
        d[j + 1] = (-b * v[j] + v * b[j] + unit * vb + unit.cross(b) * w) * two;
    }
    (value, d)
}

/// `|e . e| / |e|^2`: 1 for a real quaternion, 0 on the spurious set `e . e = 0`.
///
/// `z` is a point of an m-m system (`e = z[3..7]`).
pub fn quaternion_isotropy(z: &[C64]) -> f64 {
    let e = &z[3..7];
    let ee: C64 = e.iter().map(|v| v * v).sum();
    let norm2: f64 = e.iter().map(|v| v.norm_sqr()).sum();
    if norm2 == 0.0 {
        0.0
    } else {
        ee.norm() / norm2
    }
}

/// A real solution of an m-m system (in the units of the system).
#[derive(Debug, Clone, PartialEq)]
pub struct RealPoint {
    /// Position of `G`.
    pub position: [f64; 3],
    /// Unit quaternion `(w, x, y, z)`, sign chosen so that its largest component is positive.
    pub quaternion: [f64; 4],
    /// Multipliers `lambda_i`.
    pub lambda: Vec<f64>,
}

/// The real point represented by `z`, if it is one: `x` and `lambda` real and `e` a complex
/// multiple of a real quaternion (with a complex chart `c . e = 1`, a real orientation has a
/// complex `e`). Imaginary parts up to `tol` relative to the size of each group are accepted.
pub fn real_point(z: &[C64], tol: f64) -> Option<RealPoint> {
    let scale = z[..3]
        .iter()
        .chain(&z[7..])
        .map(|v| v.norm())
        .fold(1.0f64, f64::max);
    if z[..3]
        .iter()
        .chain(&z[7..])
        .any(|v| v.im.abs() > tol * scale)
    {
        return None;
    }
    let e = &z[3..7];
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
    Some(RealPoint {
        position: [z[0].re, z[1].re, z[2].re],
        quaternion: [q[0].re / n, q[1].re / n, q[2].re / n, q[3].re / n],
        lambda: z[7..].iter().map(|v| v.re).collect(),
    })
}

impl MmParams {
    /// Parameters of an m-m system; `anchors`, `attach` and `rho2` must have `m` entries,
    /// `2 <= m <= 6`.
    ///
    /// # Panics
    /// If the slices have different lengths or `m` is out of range.
    pub fn new(
        anchors: &[CVector3],
        attach: &[CVector3],
        rho2: &[C64],
        load: CVector3,
        chart: Vector4<C64>,
    ) -> MmParams {
        let m = anchors.len();
        assert!((1..=MAX_TAUT).contains(&m), "m must be in 1..=6");
        assert!(
            attach.len() == m && rho2.len() == m,
            "inconsistent cable counts"
        );
        let mut p = MmParams::zeros(m);
        p.anchors[..m].copy_from_slice(anchors);
        p.attach[..m].copy_from_slice(attach);
        p.rho2[..m].copy_from_slice(rho2);
        p.load = load;
        p.chart = chart;
        p
    }

    /// All-zero parameters for `m` cables (a valid direction, not a valid system).
    pub fn zeros(m: usize) -> MmParams {
        MmParams {
            m,
            anchors: [CVector3::zeros(); MAX_TAUT],
            attach: [CVector3::zeros(); MAX_TAUT],
            rho2: [c0(); MAX_TAUT],
            load: CVector3::zeros(),
            chart: Vector4::zeros(),
        }
    }

    /// Number of taut cables `m`.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Number of unknowns and of equations, `7 + m`.
    pub fn dim(&self) -> usize {
        7 + self.m
    }

    /// Number of parameters of an m-m system, `7 m + 7`.
    pub fn n_params(m: usize) -> usize {
        7 * m + 7
    }

    /// Parameters as a flat vector: anchors (`3 m`), attach points (`3 m`), `rho^2` (`m`), load
    /// (3), chart (4).
    pub fn to_flat(&self) -> Vec<C64> {
        let m = self.m;
        let mut out = Vec::with_capacity(Self::n_params(m));
        for a in &self.anchors[..m] {
            out.extend(a.iter());
        }
        for b in &self.attach[..m] {
            out.extend(b.iter());
        }
        out.extend(&self.rho2[..m]);
        out.extend(self.load.iter());
        out.extend(self.chart.iter());
        out
    }

    /// Inverse of [`MmParams::to_flat`]; `None` if the length is not `7 m + 7`.
    pub fn from_flat(m: usize, v: &[C64]) -> Option<MmParams> {
        if !(1..=MAX_TAUT).contains(&m) || v.len() != Self::n_params(m) {
            return None;
        }
        let mut p = MmParams::zeros(m);
        for i in 0..m {
            p.anchors[i] = CVector3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
            let o = 3 * m + 3 * i;
            p.attach[i] = CVector3::new(v[o], v[o + 1], v[o + 2]);
            p.rho2[i] = v[6 * m + i];
        }
        let o = 7 * m;
        p.load = CVector3::new(v[o], v[o + 1], v[o + 2]);
        p.chart = Vector4::new(v[o + 3], v[o + 4], v[o + 5], v[o + 6]);
        Some(p)
    }

    /// `self + t * dir`.
    pub fn axpy(&self, t: C64, dir: &MmParams) -> MmParams {
        let mut p = *self;
        for i in 0..self.m {
            p.anchors[i] += dir.anchors[i] * t;
            p.attach[i] += dir.attach[i] * t;
            p.rho2[i] += dir.rho2[i] * t;
        }
        p.load += dir.load * t;
        p.chart += dir.chart * t;
        p
    }

    /// `self - other`, the direction from `other` to `self`.
    pub fn minus(&self, other: &MmParams) -> MmParams {
        self.axpy(C64::new(-1.0, 0.0), other)
    }

    fn geometry(&self, z: &[C64], with_derivatives: bool) -> ([CableGeometry; MAX_TAUT], C64) {
        let x = CVector3::new(z[0], z[1], z[2]);
        let e = Vector4::new(z[3], z[4], z[5], z[6]);
        let ee = e.dot(&e);
        let inv = C64::new(1.0, 0.0) / ee;
        let geo = std::array::from_fn(|i| {
            if i >= self.m {
                return CableGeometry {
                    r: CVector3::zeros(),
                    s: CVector3::zeros(),
                    u: CVector3::zeros(),
                    dr: [CVector3::zeros(); 4],
                };
            }
            let u = x - self.anchors[i];
            let (rb, mut dr) = if with_derivatives {
                rotate_with_derivatives(&e, &self.attach[i])
            } else {
                (
                    rotate_unnormalized(&e, &self.attach[i]),
                    [CVector3::zeros(); 4],
                )
            };
            let r = rb * inv;
            if with_derivatives {
                // d(Rhat b / q)/de_j = (d Rhat b / de_j) / q - r (2 e_j / q).
                for (j, d) in dr.iter_mut().enumerate() {
                    *d = *d * inv - r * (e[j] * inv * 2.0);
                }
            }
            CableGeometry { r, s: u + r, u, dr }
        });
        (geo, inv)
    }

    /// `F(z; p)` into `out` (length `7 + m`).
    pub fn residual(&self, z: &[C64], out: &mut [C64]) {
        let (geo, _) = self.geometry(z, false);
        self.fill_residual(z, &geo, out);
    }

    fn fill_residual(&self, z: &[C64], geo: &[CableGeometry; MAX_TAUT], out: &mut [C64]) {
        let m = self.m;
        let e = Vector4::new(z[3], z[4], z[5], z[6]);
        out[0] = self.chart.dot(&e) - 1.0;
        let mut force = -self.load;
        let mut moment = CVector3::zeros();
        for i in 0..m {
            let g = &geo[i];
            let lam = z[7 + i];
            out[1 + i] = g.s.dot(&g.s) - self.rho2[i];
            force += g.s * lam;
            moment += g.r.cross(&g.u) * lam;
        }
        for k in 0..3 {
            out[1 + m + k] = force[k];
            out[4 + m + k] = moment[k];
        }
    }

    /// `F(z; p)` into `out` and its Jacobian `dF/dz` into `jac` (`(7 + m) x (7 + m)`).
    pub fn residual_and_jacobian(&self, z: &[C64], out: &mut [C64], jac: &mut DMatrix<C64>) {
        let m = self.m;
        let (geo, _) = self.geometry(z, true);
        self.fill_residual(z, &geo, out);
        jac.fill(c0());
        for j in 0..4 {
            jac[(0, 3 + j)] = self.chart[j];
        }
        let mut sum_lambda = c0();
        for i in 0..m {
            let g = &geo[i];
            let lam = z[7 + i];
            sum_lambda += lam;
            let row = 1 + i;
            for k in 0..3 {
                jac[(row, k)] = g.s[k] * 2.0;
            }
            for j in 0..4 {
                jac[(row, 3 + j)] = g.s.dot(&g.dr[j]) * 2.0;
                let dmom = g.dr[j].cross(&g.u);
                for k in 0..3 {
                    jac[(1 + m + k, 3 + j)] += g.dr[j][k] * lam;
                    jac[(4 + m + k, 3 + j)] += dmom[k] * lam;
                }
            }
            // d (r x u) / d u_l = r x E_l.
            for l in 0..3 {
                let mut unit = CVector3::zeros();
                unit[l] = C64::new(1.0, 0.0);
                let col = g.r.cross(&unit);
                for k in 0..3 {
                    jac[(4 + m + k, l)] += col[k] * lam;
                }
            }
            let rxu = g.r.cross(&g.u);
            for k in 0..3 {
                jac[(1 + m + k, 7 + i)] = g.s[k];
                jac[(4 + m + k, 7 + i)] = rxu[k];
            }
        }
        for k in 0..3 {
            jac[(1 + m + k, k)] = sum_lambda;
        }
    }

    /// Directional derivative `dF/dp (z; p) . dir` into `out`: the `s`-derivative of
    /// `F(z; p + s dir)`.
    pub fn parameter_derivative(&self, z: &[C64], dir: &MmParams, out: &mut [C64]) {
        let m = self.m;
        let (geo, inv) = self.geometry(z, false);
        let e = Vector4::new(z[3], z[4], z[5], z[6]);
        out[0] = dir.chart.dot(&e);
        let mut force = -dir.load;
        let mut moment = CVector3::zeros();
        for i in 0..m {
            let g = &geo[i];
            let lam = z[7 + i];
            let dr = rotate_unnormalized(&e, &dir.attach[i]) * inv;
            let ds = dr - dir.anchors[i];
            out[1 + i] = g.s.dot(&ds) * 2.0 - dir.rho2[i];
            force += ds * lam;
            moment += (dr.cross(&g.u) - g.r.cross(&dir.anchors[i])) * lam;
        }
        for k in 0..3 {
            out[1 + m + k] = force[k];
            out[4 + m + k] = moment[k];
        }
    }

    /// Largest `|F_k(z; p)|` (the max-norm of the residual).
    pub fn residual_norm(&self, z: &[C64]) -> f64 {
        let mut out = [c0(); 7 + MAX_TAUT];
        self.residual(z, &mut out[..self.dim()]);
        out[..self.dim()]
            .iter()
            .map(|v| v.norm())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::systems::parameter::assert_derivatives_match_finite_differences;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    /// A deterministic pseudo-random complex number stream (tests only).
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
            c(next(), next())
        }
    }

    fn random_params(m: usize, seed: u64) -> MmParams {
        let mut r = stream(seed);
        let flat: Vec<C64> = (0..MmParams::n_params(m)).map(|_| r()).collect();
        MmParams::from_flat(m, &flat).unwrap()
    }

    #[test]
    fn real_unit_quaternion_gives_rotation() {
        let e = Vector4::new(c(0.5, 0.0), c(0.5, 0.0), c(-0.5, 0.0), c(0.5, 0.0));
        let b = CVector3::new(c(1.0, 0.0), c(2.0, 0.0), c(3.0, 0.0));
        let rb = rotate_unnormalized(&e, &b);
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            0.5, 0.5, -0.5, 0.5,
        ));
        let expect = q * Vector3::new(1.0, 2.0, 3.0);
        for k in 0..3 {
            assert!((rb[k].re - expect[k]).abs() < 1e-14 && rb[k].im == 0.0);
        }
    }

    #[test]
    fn flat_round_trip_and_direction() {
        let p = random_params(4, 3);
        let q = random_params(4, 4);
        assert_eq!(MmParams::from_flat(4, &p.to_flat()).unwrap(), p);
        let d = q.minus(&p);
        let back = p.axpy(c(1.0, 0.0), &d);
        let err: f64 = back
            .to_flat()
            .iter()
            .zip(q.to_flat())
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        assert!(err < 1e-15);
    }

    #[test]
    fn jacobian_and_parameter_derivative_match_finite_differences() {
        for m in 2..=6 {
            let p = random_params(m, 10 + m as u64);
            let dir = random_params(m, 20 + m as u64);
            let n = p.dim();
            let mut r = stream(30 + m as u64);
            let z: Vec<C64> = (0..n).map(|_| r()).collect();
            assert_derivatives_match_finite_differences(&p, &dir, &z, &format!("m {m}"));
        }
    }
}

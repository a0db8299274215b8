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

use nalgebra::{DMatrix, Vector4};

use crate::double_double::DdComplex;
use crate::linalg::{CVector3, C64};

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

/// `Rhat(e) b` and its partial derivatives with respect to `e_0..e_3`, written out: with
/// `e = (w, v)`,
///
/// ```text
/// d/dw   Rhat b = 2 (w b + v x b)
/// d/dv_j Rhat b = 2 (b_j v - v_j b + (v . b) E_j + w E_j x b)
/// ```
///
/// (`E_j` the unit vectors; `E_0 x b = (0, -b_2, b_1)` and cyclically).
pub fn rotate_with_derivatives(e: &Vector4<C64>, b: &CVector3) -> (CVector3, [CVector3; 4]) {
    let (w, v0, v1, v2) = (e[0], e[1], e[2], e[3]);
    let (b0, b1, b2) = (b[0], b[1], b[2]);
    let vb = v0 * b0 + v1 * b1 + v2 * b2;
    let vxb = CVector3::new(v1 * b2 - v2 * b1, v2 * b0 - v0 * b2, v0 * b1 - v1 * b0);
    let q = w * w - (v0 * v0 + v1 * v1 + v2 * v2);
    let (w2, vb2) = (w * 2.0, vb * 2.0);
    let value = CVector3::new(
        b0 * q + v0 * vb2 + vxb[0] * w2,
        b1 * q + v1 * vb2 + vxb[1] * w2,
        b2 * q + v2 * vb2 + vxb[2] * w2,
    );
    // 2 (b_j v - v_j b), then the diagonal term 2 (v . b) and the cross term 2 w E_j x b.
    let (bb0, bb1, bb2) = (b0 * 2.0, b1 * 2.0, b2 * 2.0);
    let (vv0, vv1, vv2) = (v0 * 2.0, v1 * 2.0, v2 * 2.0);
    let (wb0, wb1, wb2) = (b0 * w2, b1 * w2, b2 * w2);
    let d = [
        CVector3::new(wb0 + vxb[0] * 2.0, wb1 + vxb[1] * 2.0, wb2 + vxb[2] * 2.0),
        CVector3::new(vb2, bb0 * v1 - vv0 * b1 - wb2, bb0 * v2 - vv0 * b2 + wb1),
        CVector3::new(bb1 * v0 - vv1 * b0 + wb2, vb2, bb1 * v2 - vv1 * b2 - wb0),
        CVector3::new(bb2 * v0 - vv2 * b0 - wb1, bb2 * v1 - vv2 * b1 + wb0, vb2),
    ];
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

    /// `F(z; p)` into `out` (length `7 + m`).
    pub fn residual(&self, z: &[C64], out: &mut [C64]) {
        let m = self.m;
        let x = CVector3::new(z[0], z[1], z[2]);
        let e = Vector4::new(z[3], z[4], z[5], z[6]);
        let inv = C64::new(1.0, 0.0) / e.dot(&e);
        out[0] = self.chart.dot(&e) - 1.0;
        let mut force = -self.load;
        let mut moment = CVector3::zeros();
        for i in 0..m {
            let u = x - self.anchors[i];
            let r = rotate_unnormalized(&e, &self.attach[i]) * inv;
            let s = u + r;
            let lam = z[7 + i];
            out[1 + i] = s.dot(&s) - self.rho2[i];
            force += s * lam;
            moment += r.cross(&u) * lam;
        }
        for k in 0..3 {
            out[1 + m + k] = force[k];
            out[4 + m + k] = moment[k];
        }
    }

    /// `F(z; p)` into `out` and its Jacobian `dF/dz` into `jac` (`(7 + m) x (7 + m)`).
    ///
    /// Straight-line code on the column-major storage of `jac`. Per cable, with `r = R(e) b`,
    /// `u = x - a`, `s = u + r` and `dr_j = d r / d e_j`:
    ///
    /// ```text
    /// cable row      d/dx = 2 s            d/de_j = 2 s . dr_j
    /// force rows     d/dx = (sum lambda) I d/de_j = sum lambda dr_j       d/dlambda = s
    /// moment rows    d/dx = sum lambda [r]x d/de_j = sum lambda dr_j x u  d/dlambda = r x u
    /// ```
    ///
    /// where `[r]x` is the matrix of `v -> r x v`.
    pub fn residual_and_jacobian(&self, z: &[C64], out: &mut [C64], jac: &mut DMatrix<C64>) {
        let m = self.m;
        let n = 7 + m;
        assert!(jac.nrows() == n && jac.ncols() == n && out.len() == n);
        let x = CVector3::new(z[0], z[1], z[2]);
        let e = Vector4::new(z[3], z[4], z[5], z[6]);
        let inv = C64::new(1.0, 0.0) / e.dot(&e);
        // 2 e_j / (e . e), for the derivative of the division by e . e.
        let de = e * (inv * 2.0);
        let (f0, mo) = (1 + m, 4 + m);
        let jac = jac.as_mut_slice();
        jac.fill(c0());
        out[0] = self.chart.dot(&e) - 1.0;
        for j in 0..4 {
            jac[(3 + j) * n] = self.chart[j];
        }
        let mut force = -self.load;
        let mut moment = CVector3::zeros();
        let mut sum_lambda = c0();
        // Sums over the cables of lambda [r]x (columns of x) and of the e-columns.
        let mut lr = CVector3::zeros();
        for i in 0..m {
            let lam = z[7 + i];
            let u = x - self.anchors[i];
            let (rb, drb) = rotate_with_derivatives(&e, &self.attach[i]);
            let r = rb * inv;
            let s = u + r;
            let rxu = r.cross(&u);
            out[1 + i] = s.dot(&s) - self.rho2[i];
            force += s * lam;
            moment += rxu * lam;
            sum_lambda += lam;
            lr += r * lam;
            let row = 1 + i;
            for k in 0..3 {
                jac[k * n + row] = s[k] * 2.0;
            }
            for j in 0..4 {
                // d(Rhat b / q)/de_j = (d Rhat b / de_j) / q - r (2 e_j / q).
                let dr = drb[j] * inv - r * de[j];
                let col = (3 + j) * n;
                jac[col + row] = s.dot(&dr) * 2.0;
                let dmom = dr.cross(&u);
                for k in 0..3 {
                    jac[col + f0 + k] += dr[k] * lam;
                    jac[col + mo + k] += dmom[k] * lam;
                }
            }
            let col = (7 + i) * n;
            for k in 0..3 {
                jac[col + f0 + k] = s[k];
                jac[col + mo + k] = rxu[k];
            }
        }
        for k in 0..3 {
            out[f0 + k] = force[k];
            out[mo + k] = moment[k];
            jac[k * n + f0 + k] = sum_lambda;
        }
        // d (r x u) / d u_l = r x E_l, summed with the multipliers: the matrix [lr]x.
        jac[n + mo] = -lr[2];
        jac[2 * n + mo] = lr[1];
        jac[mo + 1] = lr[2];
        jac[2 * n + mo + 1] = -lr[0];
        jac[mo + 2] = -lr[1];
        jac[n + mo + 2] = lr[0];
    }

    /// Directional derivative `dF/dp (z; p) . dir` into `out`: the `s`-derivative of
    /// `F(z; p + s dir)`.
    pub fn parameter_derivative(&self, z: &[C64], dir: &MmParams, out: &mut [C64]) {
        let m = self.m;
        let x = CVector3::new(z[0], z[1], z[2]);
        let e = Vector4::new(z[3], z[4], z[5], z[6]);
        let inv = C64::new(1.0, 0.0) / e.dot(&e);
        out[0] = dir.chart.dot(&e);
        let mut force = -dir.load;
        let mut moment = CVector3::zeros();
        for i in 0..m {
            let lam = z[7 + i];
            let u = x - self.anchors[i];
            let r = rotate_unnormalized(&e, &self.attach[i]) * inv;
            let s = u + r;
            let dr = rotate_unnormalized(&e, &dir.attach[i]) * inv;
            let ds = dr - dir.anchors[i];
            out[1 + i] = s.dot(&ds) * 2.0 - dir.rho2[i];
            force += ds * lam;
            moment += (dr.cross(&u) - r.cross(&dir.anchors[i])) * lam;
        }
        for k in 0..3 {
            out[1 + m + k] = force[k];
            out[4 + m + k] = moment[k];
        }
    }

    /// `F(z; p)` evaluated in double-double arithmetic at the double-double point `z`: the same
    /// equations as [`MmParams::residual`], accurate to about `1e-32` relative to the size of
    /// their terms instead of `1e-16`. For the refinement of ill-conditioned endpoints
    /// ([`crate::double_double`]).
    pub fn residual_extended(&self, z: &[DdComplex], out: &mut [DdComplex]) {
        type V = [DdComplex; 3];
        let dd = DdComplex::from;
        let lift = |p: &CVector3| -> V { [0, 1, 2].map(|k| dd(p[k])) };
        let dot = |a: &V, b: &V| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let cross = |a: &V, b: &V| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        let m = self.m;
        let x: V = [z[0], z[1], z[2]];
        let (w, v): (DdComplex, V) = (z[3], [z[4], z[5], z[6]]);
        let vv = dot(&v, &v);
        let inv = (w * w + vv).recip();
        let chart = (0..4).fold(dd(C64::new(-1.0, 0.0)), |acc, k| {
            acc + dd(self.chart[k]) * z[3 + k]
        });
        out[0] = chart;
        let mut force: V = lift(&-self.load);
        let mut moment = V::default();
        for i in 0..m {
            let (a, b) = (lift(&self.anchors[i]), lift(&self.attach[i]));
            // Rhat(e) b = (w^2 - v.v) b + 2 (v.b) v + 2 w (v x b), then divided by e . e.
            let (c0, c1) = (w * w - vv, dot(&v, &b) * 2.0);
            let vb = cross(&v, &b);
            let r: V = [0, 1, 2].map(|k| (c0 * b[k] + c1 * v[k] + w * vb[k] * 2.0) * inv);
            let u: V = [0, 1, 2].map(|k| x[k] - a[k]);
            let s: V = [0, 1, 2].map(|k| u[k] + r[k]);
            let lam = z[7 + i];
            out[1 + i] = dot(&s, &s) - dd(self.rho2[i]);
            let ru = cross(&r, &u);
            for k in 0..3 {
                force[k] = force[k] + s[k] * lam;
                moment[k] = moment[k] + ru[k] * lam;
            }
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
    use crate::homotopy::parameter::assert_derivatives_match_finite_differences;
    use nalgebra::Vector3;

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
    fn the_double_double_residual_is_the_residual_to_higher_precision() {
        for m in 2..=6 {
            let p = random_params(m, 40 + m as u64);
            let n = p.dim();
            let mut r = stream(50 + m as u64);
            let z: Vec<C64> = (0..n).map(|_| r()).collect();
            let mut plain = vec![c0(); n];
            let mut extended = vec![DdComplex::default(); n];
            p.residual(&z, &mut plain);
            let zd: Vec<DdComplex> = z.iter().map(|&v| DdComplex::from(v)).collect();
            p.residual_extended(&zd, &mut extended);
            for k in 0..n {
                assert!(
                    (plain[k] - extended[k].to_c64()).norm() < 1e-13,
                    "m {m}, row {k}"
                );
            }
            // A displacement far below double precision, carried in the trailing doubles,
            // moves the double-double residual by the Jacobian times it.
            let delta: Vec<C64> = (0..n).map(|_| r() * 1e-20).collect();
            let shifted: Vec<DdComplex> = zd
                .iter()
                .zip(&delta)
                .map(|(a, d)| *a + DdComplex::from(*d))
                .collect();
            let mut moved = vec![DdComplex::default(); n];
            p.residual_extended(&shifted, &mut moved);
            let mut jac = DMatrix::zeros(n, n);
            p.residual_and_jacobian(&z, &mut plain, &mut jac);
            let predicted = &jac * nalgebra::DVector::from_column_slice(&delta);
            for k in 0..n {
                let diff = (moved[k] - extended[k]).to_c64();
                let err = (diff - predicted[k]).norm();
                assert!(err <= 1e-8 * predicted[k].norm(), "m {m}, row {k}: {err:e}");
            }
        }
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

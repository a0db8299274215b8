//! The real m-m equilibrium system of [`super`] and its evaluation, in floating point for Newton's
//! method and in interval arithmetic for the enclosures of the Krawczyk test. One generic
//! evaluation serves both, so the two cannot drift apart.

use nalgebra::DMatrix;

use crate::check::validate_taut;
use crate::interval::Interval;
use crate::robot::Robot;
use crate::systems::mm::MAX_TAUT;
use crate::systems::Scaling;

/// Largest number of unknowns, `7 + 6`.
pub(super) const MAX_DIM: usize = 7 + MAX_TAUT;

/// The arithmetic the system is evaluated in: `f64` for Newton's method, [`Interval`] for the
/// enclosures.
trait Scalar:
    Copy
    + std::ops::Add<Output = Self>
    + std::ops::Sub<Output = Self>
    + std::ops::Mul<Output = Self>
    + std::ops::Div<Output = Self>
    + std::ops::Neg<Output = Self>
{
    fn cst(v: f64) -> Self;
    fn sqr(self) -> Self;
    /// `2 x` (exact in floating point, so cheaper than a product).
    #[inline]
    fn twice(self) -> Self {
        self + self
    }
}

impl Scalar for f64 {
    #[inline]
    fn cst(v: f64) -> f64 {
        v
    }
    #[inline]
    fn sqr(self) -> f64 {
        self * self
    }
}

impl Scalar for Interval {
    #[inline]
    fn cst(v: f64) -> Interval {
        Interval::point(v)
    }
    #[inline]
    fn sqr(self) -> Interval {
        Interval::sqr(&self)
    }
}

type V3<T> = [T; 3];

#[inline]
fn add3<T: Scalar>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline]
fn sub3<T: Scalar>(a: V3<T>, b: V3<T>) -> V3<T> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline]
fn scale3<T: Scalar>(a: V3<T>, t: T) -> V3<T> {
    [a[0] * t, a[1] * t, a[2] * t]
}

#[inline]
fn dot3<T: Scalar>(a: V3<T>, b: V3<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
fn cross3<T: Scalar>(a: V3<T>, b: V3<T>) -> V3<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

type M3<T> = [V3<T>; 3];

#[inline]
fn mat_vec<T: Scalar>(a: &M3<T>, b: V3<T>) -> V3<T> {
    [dot3(a[0], b), dot3(a[1], b), dot3(a[2], b)]
}

/// `R(e) = Rhat(e) / (e . e)` and, if asked, its partial derivatives with respect to `e_0..e_3`,
/// rows first. `Rhat` is the quadratic rotation matrix of the quaternion `(w, x, y, z)`,
///
/// ```text
/// [ w^2+x^2-y^2-z^2   2(xy - wz)        2(xz + wy)      ]
/// [ 2(xy + wz)        w^2-x^2+y^2-z^2   2(yz - wx)      ]
/// [ 2(xz - wy)        2(yz + wx)        w^2-x^2-y^2+z^2 ]
/// ```
///
/// (the same as `(w^2 - v.v) b + 2 (v.b) v + 2 w (v x b)` of [`crate::systems::mm`]), and
/// `dR/de_j = (dRhat/de_j) / q - R (2 e_j / q)` with `q = e . e`.
fn rotation<T: Scalar>(e: [T; 4], with_derivatives: bool) -> (M3<T>, [M3<T>; 4]) {
    let [w, x, y, z] = e;
    let (ww, xx, yy, zz) = (w.sqr(), x.sqr(), y.sqr(), z.sqr());
    let inv = T::cst(1.0) / (ww + xx + yy + zz);
    let (xy, xz, yz) = (x * y, x * z, y * z);
    let (wx, wy, wz) = (w * x, w * y, w * z);
    let hat = [
        [ww + xx - yy - zz, (xy - wz).twice(), (xz + wy).twice()],
        [(xy + wz).twice(), ww - xx + yy - zz, (yz - wx).twice()],
        [(xz - wy).twice(), (yz + wx).twice(), ww - xx - yy + zz],
    ];
    let rot = hat.map(|row| row.map(|v| v * inv));
    let zero = [[T::cst(0.0); 3]; 3];
    if !with_derivatives {
        return (rot, [zero; 4]);
    }
    // dRhat/de_j: entries +-2 e_k.
    let [w2, x2, y2, z2] = e.map(|v| v.twice());
    let d_hat = [
        [[w2, -z2, y2], [z2, w2, -x2], [-y2, x2, w2]],
        [[x2, y2, z2], [y2, -x2, -w2], [z2, w2, -x2]],
        [[-y2, x2, w2], [x2, y2, z2], [-w2, z2, -y2]],
        [[-z2, -w2, x2], [w2, -z2, y2], [x2, y2, z2]],
    ];
    let mut d = [zero; 4];
    for j in 0..4 {
        let t = [w2, x2, y2, z2][j] * inv;
        for a in 0..3 {
            for b in 0..3 {
                d[j][a][b] = d_hat[j][a][b] * inv - rot[a][b] * t;
            }
        }
    }
    (rot, d)
}

/// Parameters of the real system in one arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Coefficients<T> {
    anchors: [V3<T>; MAX_TAUT],
    attach: [V3<T>; MAX_TAUT],
    rho2: [T; MAX_TAUT],
    load: V3<T>,
    chart: [T; 4],
}

pub(super) type Jacobian<T> = [[T; MAX_DIM]; MAX_DIM];

impl<T: Scalar> Coefficients<T> {
    /// `F(z)` into `f` and, if asked, `F'(z)` into `jac` (first `7 + m` rows and columns).
    fn evaluate(&self, m: usize, z: &[T], f: &mut [T], mut jac: Option<&mut Jacobian<T>>) {
        let zero = T::cst(0.0);
        let x = [z[0], z[1], z[2]];
        let e = [z[3], z[4], z[5], z[6]];
        let (rot, d_rot) = rotation(e, jac.is_some());
        let c = &self.chart;
        f[0] = c[0] * e[0] + c[1] * e[1] + c[2] * e[2] + c[3] * e[3] - T::cst(1.0);
        let mut force = [-self.load[0], -self.load[1], -self.load[2]];
        let mut moment = [zero; 3];
        let mut sum_lambda = zero;
        if let Some(jac) = jac.as_deref_mut() {
            for row in jac.iter_mut() {
                row.fill(zero);
            }
            jac[0][3..7].copy_from_slice(c);
        }
        for i in 0..m {
            let lam = z[7 + i];
            let u = sub3(x, self.anchors[i]);
            let r = mat_vec(&rot, self.attach[i]);
            let s = add3(u, r);
            let rxu = cross3(r, u);
            f[1 + i] = dot3(s, s) - self.rho2[i];
            force = add3(force, scale3(s, lam));
            moment = add3(moment, scale3(rxu, lam));
            sum_lambda = sum_lambda + lam;
            let Some(jac) = jac.as_deref_mut() else {
                continue;
            };
            for k in 0..3 {
                jac[1 + i][k] = s[k].twice();
                jac[1 + m + k][7 + i] = s[k];
                jac[4 + m + k][7 + i] = rxu[k];
            }
            for (j, d) in d_rot.iter().enumerate() {
                let dr = mat_vec(d, self.attach[i]);
                jac[1 + i][3 + j] = dot3(s, dr).twice();
                let dmom = cross3(dr, u);
                for k in 0..3 {
                    jac[1 + m + k][3 + j] = jac[1 + m + k][3 + j] + lam * dr[k];
                    jac[4 + m + k][3 + j] = jac[4 + m + k][3 + j] + lam * dmom[k];
                }
            }
            // d (r x u) / d x_l = r x E_l: (0, r_z, -r_y), (-r_z, 0, r_x), (r_y, -r_x, 0).
            let (lx, ly, lz) = (lam * r[0], lam * r[1], lam * r[2]);
            let row = |k: usize| 4 + m + k;
            jac[row(1)][0] = jac[row(1)][0] + lz;
            jac[row(2)][0] = jac[row(2)][0] - ly;
            jac[row(0)][1] = jac[row(0)][1] - lz;
            jac[row(2)][1] = jac[row(2)][1] + lx;
            jac[row(0)][2] = jac[row(0)][2] + ly;
            jac[row(1)][2] = jac[row(1)][2] - lx;
        }
        for k in 0..3 {
            f[1 + m + k] = force[k];
            f[4 + m + k] = moment[k];
        }
        if let Some(jac) = jac {
            for k in 0..3 {
                jac[1 + m + k][k] = sum_lambda;
            }
        }
    }
}

/// The real m-m equilibrium system of `m` taut cables (`2 <= m <= 6`) with a real chart, with its
/// parameters known as intervals (degenerate for exact parameters).
#[derive(Debug, Clone, PartialEq)]
pub struct RealSystem {
    m: usize,
    /// Midpoints of the parameters: the system Newton's method works on.
    point: Coefficients<f64>,
    /// Enclosures of the parameters: the systems the certificate is about.
    enclosure: Coefficients<Interval>,
}

pub(super) fn check_m(m: usize) -> Result<(), String> {
    if (2..=MAX_TAUT).contains(&m) {
        Ok(())
    } else {
        Err(format!(
            "certification needs 2 to {MAX_TAUT} taut cables (got {m})"
        ))
    }
}

impl RealSystem {
    /// The system with exact parameters: anchors `a_i`, attach points `b_i` (relative to `G`),
    /// squared lengths `rho_i^2`, load `g` and chart `c` (in any consistent units, ideally the
    /// scaled ones). Errors if the counts differ, `m` is not in `2..=6` or a number is not finite.
    pub fn new(
        anchors: &[[f64; 3]],
        attach: &[[f64; 3]],
        rho2: &[f64],
        load: [f64; 3],
        chart: [f64; 4],
    ) -> Result<RealSystem, String> {
        let m = anchors.len();
        check_m(m)?;
        if attach.len() != m || rho2.len() != m {
            return Err("anchors, attach points and lengths: different counts".into());
        }
        let p = |v: f64| Interval::point(v);
        let p3 = |v: [f64; 3]| v.map(p);
        let mut c = Coefficients {
            anchors: [[Interval::ZERO; 3]; MAX_TAUT],
            attach: [[Interval::ZERO; 3]; MAX_TAUT],
            rho2: [Interval::ZERO; MAX_TAUT],
            load: p3(load),
            chart: chart.map(p),
        };
        for i in 0..m {
            c.anchors[i] = p3(anchors[i]);
            c.attach[i] = p3(attach[i]);
            c.rho2[i] = p(rho2[i]);
        }
        RealSystem::from_enclosure(m, c)
    }

    /// The scaled system of the taut cables `taut` of `robot` ([`Scaling::of_robot`]) with the
    /// real chart `chart`, in the order of `taut`. The scaled parameters are enclosed in
    /// intervals, so the system is the robot's exactly. Errors on a bad taut set or a robot
    /// without lengths.
    pub fn of_robot(robot: &Robot, taut: &[usize], chart: [f64; 4]) -> Result<RealSystem, String> {
        check_m(taut.len())?;
        validate_taut(robot, taut).map_err(|e| e.0)?;
        let sc = Scaling::of_robot(robot);
        let len = Interval::point(sc.length);
        let scaled = |v: nalgebra::Vector3<f64>, shift: nalgebra::Vector3<f64>| {
            [0, 1, 2].map(|k| (Interval::point(v[k]) - Interval::point(shift[k])) / len)
        };
        let g = robot.gravity();
        let mut c = Coefficients {
            anchors: [[Interval::ZERO; 3]; MAX_TAUT],
            attach: [[Interval::ZERO; 3]; MAX_TAUT],
            rho2: [Interval::ZERO; MAX_TAUT],
            load: [g[0], g[1], g[2]].map(Interval::point),
            chart: chart.map(Interval::point),
        };
        for (k, &i) in taut.iter().enumerate() {
            let rho = robot
                .length(i)
                .ok_or_else(|| "the robot has no cable lengths".to_string())?;
            c.anchors[k] = scaled(robot.anchor(i), sc.center);
            c.attach[k] = scaled(robot.attach_from_g(i), nalgebra::Vector3::zeros());
            c.rho2[k] = (Interval::point(rho) / len).sqr();
        }
        RealSystem::from_enclosure(taut.len(), c)
    }

    fn from_enclosure(m: usize, enclosure: Coefficients<Interval>) -> Result<RealSystem, String> {
        let all = enclosure
            .anchors
            .iter()
            .chain(&enclosure.attach)
            .flatten()
            .chain(&enclosure.rho2)
            .chain(&enclosure.load)
            .chain(&enclosure.chart);
        let mut finite = true;
        for v in all {
            finite &= v.is_finite();
        }
        if !finite {
            return Err("a parameter of the system is not finite".into());
        }
        let mid3 = |v: V3<Interval>| v.map(|c| c.mid());
        let point = Coefficients {
            anchors: enclosure.anchors.map(mid3),
            attach: enclosure.attach.map(mid3),
            rho2: enclosure.rho2.map(|c| c.mid()),
            load: mid3(enclosure.load),
            chart: enclosure.chart.map(|c| c.mid()),
        };
        Ok(RealSystem {
            m,
            point,
            enclosure,
        })
    }

    /// Number of taut cables `m`.
    pub fn m(&self) -> usize {
        self.m
    }

    /// Number of unknowns and equations, `7 + m`.
    pub fn dim(&self) -> usize {
        7 + self.m
    }

    /// `F(z)` in floating point (midpoint parameters) into `out` (length `7 + m`).
    pub fn residual(&self, z: &[f64], out: &mut [f64]) {
        self.point.evaluate(self.m, z, out, None);
    }

    /// `F'(z)` in floating point (midpoint parameters).
    pub fn jacobian(&self, z: &[f64]) -> DMatrix<f64> {
        let n = self.dim();
        let mut f = [0.0; MAX_DIM];
        let mut jac = [[0.0; MAX_DIM]; MAX_DIM];
        self.point.evaluate(self.m, z, &mut f, Some(&mut jac));
        DMatrix::from_fn(n, n, |i, j| jac[i][j])
    }

    /// An enclosure of `{F(z; p) : z in Z, p in P}` into `out` (length `7 + m`), `Z` a box
    /// (length `7 + m`) and `P` the parameter enclosure.
    pub fn residual_enclosure(&self, z: &[Interval], out: &mut [Interval]) {
        self.enclosure.evaluate(self.m, z, out, None);
    }

    /// An enclosure of the Jacobians `{F'(z; p) : z in Z, p in P}`, row-major
    /// (`(7 + m)^2` entries).
    pub fn jacobian_enclosure(&self, z: &[Interval]) -> Vec<Interval> {
        let n = self.dim();
        let jac = self.interval_jacobian(z);
        (0..n * n).map(|k| jac[k / n][k % n]).collect()
    }

    pub(super) fn interval_jacobian(&self, z: &[Interval]) -> Box<Jacobian<Interval>> {
        let mut f = [Interval::ZERO; MAX_DIM];
        let mut jac = Box::new([[Interval::ZERO; MAX_DIM]; MAX_DIM]);
        self.enclosure.evaluate(self.m, z, &mut f, Some(&mut jac));
        jac
    }

    pub(super) fn residual_norm(&self, z: &[f64]) -> f64 {
        let mut f = [0.0; MAX_DIM];
        self.residual(z, &mut f);
        f[..self.dim()]
            .iter()
            .map(|v| v.abs())
            .fold(
                0.0,
                |a: f64, b| if b.is_nan() { f64::NAN } else { a.max(b) },
            )
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    pub(in crate::certify) fn random_system(m: usize, seed: u64) -> RealSystem {
        let mut r = stream(seed);
        let mut v3 = || [r(), r(), r()];
        let anchors: Vec<[f64; 3]> = (0..m).map(|_| v3()).collect();
        let attach: Vec<[f64; 3]> = (0..m).map(|_| v3()).collect();
        let load = v3();
        let mut r = stream(seed + 100);
        let rho2: Vec<f64> = (0..m).map(|_| 1.0 + r().abs()).collect();
        let chart = [r(), r(), r(), r()];
        RealSystem::new(&anchors, &attach, &rho2, load, chart).unwrap()
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        for m in 2..=6 {
            let sys = random_system(m, m as u64);
            let n = sys.dim();
            let mut r = stream(50 + m as u64);
            let z: Vec<f64> = (0..n).map(|_| r()).collect();
            let jac = sys.jacobian(&z);
            let h = 1e-6;
            let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
            for j in 0..n {
                let (mut zp, mut zm) = (z.clone(), z.clone());
                zp[j] += h;
                zm[j] -= h;
                sys.residual(&zp, &mut fp);
                sys.residual(&zm, &mut fm);
                for i in 0..n {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    assert!((fd - jac[(i, j)]).abs() < 1e-6 * (1.0 + fd.abs()), "m {m}");
                }
            }
            // The interval Jacobian at a point contains the floating-point one.
            let zi: Vec<Interval> = z.iter().map(|&v| Interval::point(v)).collect();
            let enc = sys.jacobian_enclosure(&zi);
            for i in 0..n {
                for j in 0..n {
                    let e = enc[i * n + j];
                    assert!(e.width() < 1e-12 * (1.0 + e.mag()));
                    assert!(e.lo - 1e-13 <= jac[(i, j)] && jac[(i, j)] <= e.hi + 1e-13);
                }
            }
        }
    }
}

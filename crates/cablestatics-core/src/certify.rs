//! Interval Krawczyk certification of real equilibria (docs/design.md, "Solving", its
//! "Certification" part).
//!
//! A real equilibrium with the taut subset `S` (`m = |S|`, `2 <= m <= 6`) is a zero of the
//! **real** m-m system of [`crate::systems::mm`], in the scaled units of
//! [`Scaling`] (`a' = (a - center) / L`, `b' = b / L`, `rho' = rho / L`, `x' = (x - center) / L`,
//! unit load along the unit gravity vector, `lambda' = lambda L / Q`). Unknowns
//! `z = (x, e, lambda)`, `7 + m` of them, and equations
//!
//! ```text
//! c . e - 1 = 0                                  chart                      (1)
//! s_i . s_i - rho_i^2 = 0                        cables                     (m)
//! sum_i lambda_i s_i - g = 0                     force                      (3)
//! sum_i lambda_i r_i x (x - a_i) = 0             moment about G             (3)
//! ```
//!
//! with `r_i = R(e) b_i`, `s_i = x + r_i - a_i`, `R(e) = Rhat(e) / (e . e)` and `lambda_i =
//! tau_i / rho_i`, so that positive multipliers are pulling cables. The chart is real:
//! `c = e* / |e*|^2` for the approximate unit quaternion `e*`, which therefore lies on it. An
//! orientation is a line of multiples of a quaternion, which meets the chart once (unless
//! `c . e = 0`, far from `e*`), so zeros of the system are equilibria, one for one.
//!
//! **Krawczyk test.** For a box `X` (here a cube of radius `r` in the max-norm) with midpoint `y`,
//! `Y ~ F'(y)^{-1}` computed in floating point and `F'(X)` an interval enclosure of the Jacobian
//! over `X`,
//!
//! ```text
//! K(X) = y - Y F(y) + (I - Y F'(X)) (X - y).
//! ```
//!
//! If `K(X)` lies in the interior of `X`, then `X` contains exactly one zero of `F` (the
//! existence and uniqueness theorem of the Krawczyk operator for strict inclusion; it also
//! implies that `Y` and every matrix in `F'(X)` are nonsingular). Everything is evaluated in
//! outward-rounded interval arithmetic ([`crate::interval`]), including the scaled parameters (so
//! the proof is about the robot exactly as stored in floating point, not about its rounded scaled
//! copy); the division by `e . e` is an interval division, valid because `e . e` is close to 1 on
//! the box (a box on which it could vanish gets an unbounded enclosure and fails). The product
//! `Y F'(X)` is enclosed in midpoint-radius form with an a-priori rounding-error bound
//! (see `contraction_matrix` in the source).
//!
//! The contraction reported is an upper bound of `|| I - Y F'(X) ||_inf`: small values (well
//! below 1) mean the box could be much larger.
//!
//! Configurations that cannot be certified because they are not isolated, such as the free
//! rotation of the paper's Fig. 5 robot (taut attach points collinear with `G`: a curve of
//! equilibria), or statically indeterminate ones, have a singular Jacobian and are reported so.

use nalgebra::DMatrix;

mod system;

pub use system::RealSystem;
use system::{check_m, Jacobian, MAX_DIM};

use crate::check::validate_taut;
use crate::interval::{next_up, Interval};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::statics::statics;
use crate::systems::Scaling;

/// Box radii tried, in order, relative to `max(1, |y|_inf)` (scaled units). The first radius at
/// which the Krawczyk test succeeds (and whose box contains the given point) is reported.
pub const RADII: [f64; 7] = [1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4];

/// Below this reciprocal condition number (`1 / (|J|_inf |J^-1|_inf)`, scaled units) the Jacobian
/// counts as singular: the Krawczyk test would need a box smaller than rounding allows.
pub const SINGULAR_RCOND: f64 = 1e-10;

/// Largest number of Newton steps taken before the Krawczyk test.
const NEWTON_STEPS: usize = 8;

/// Newton's method stops after a step shorter than this (relative to `max(1, |y|_inf)`).
const NEWTON_SMALL: f64 = 1e-9;

/// Outcome of [`certify`] or [`certify_point`].
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// `true` proves that the box of radius `radius` (max-norm, scaled units of `(x, e, lambda)`
    /// with `e` on the chart) around the Newton-refined point contains exactly one equilibrium
    /// with these taut cables, and also contains the position and quaternion given.
    pub certified: bool,
    /// Radius of the certified box (scaled units; multiply by [`Robot::size`] for the position
    /// in the robot's length unit). 0 when not certified.
    pub radius: f64,
    /// Upper bound of `|| I - Y F'(X) ||_inf` for the certified box, or the smallest one met in
    /// the failed attempts (infinite if no attempt got that far).
    pub contraction: f64,
    /// Why the point was not certified (`None` when certified).
    pub reason: Option<String>,
}

impl Certificate {
    fn failed(reason: impl Into<String>, contraction: f64) -> Certificate {
        Certificate {
            certified: false,
            radius: 0.0,
            contraction,
            reason: Some(reason.into()),
        }
    }
}

/// Result of one Krawczyk test ([`krawczyk`]).
#[derive(Debug, Clone, PartialEq)]
pub struct KrawczykTest {
    /// Whether `K(X)` lies in the interior of `X`: a unique zero in `X`.
    pub certified: bool,
    /// Upper bound of `|| I - Y F'(X) ||_inf`.
    pub contraction: f64,
    /// The box `X` (center `+-` radius, outward rounded).
    pub domain: Vec<Interval>,
    /// `K(X)`.
    pub image: Vec<Interval>,
}

/// `max |v_i|` (NaN if any entry is NaN).
fn max_abs(v: &[f64]) -> f64 {
    v.iter().map(|x| x.abs()).fold(
        0.0,
        |a: f64, b| if b.is_nan() { f64::NAN } else { a.max(b) },
    )
}

/// `max_i |a_i - b_i|`.
fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// `Y ~ F'(y)^{-1}` and the reciprocal condition number `1 / (|J|_inf |Y|_inf)`.
fn preconditioner(system: &RealSystem, y: &[f64]) -> Result<(DMatrix<f64>, f64), String> {
    let jac = system.jacobian(y);
    if jac.iter().any(|v| !v.is_finite()) {
        return Err("the Jacobian is not finite (NaN)".into());
    }
    let norm = |a: &DMatrix<f64>| {
        a.row_iter()
            .map(|r| r.iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let singular = |rcond: f64| {
        format!(
            "singular Jacobian (reciprocal condition {rcond:.1e}): the equilibrium is not \
             isolated (a continuous family, e.g. a free rotation) or is a multiple root"
        )
    };
    let Some(inv) = jac.clone().lu().try_inverse() else {
        return Err(singular(0.0));
    };
    let rcond = 1.0 / (norm(&jac) * norm(&inv));
    if rcond.is_nan() || rcond < SINGULAR_RCOND {
        return Err(singular(if rcond.is_nan() { 0.0 } else { rcond }));
    }
    Ok((inv, rcond))
}

/// An enclosure of `{I - Y J : J in jac}` (first `n` rows and columns) for a floating-point `Y`.
///
/// In midpoint-radius form, to replace `n^3` interval operations by floating-point ones with an
/// a-priori rounding-error bound. With `J_lj` in `c_lj +- rho_lj` (`c` = midpoint, `rho` =
/// [`Interval::rad`]), `(Y J)_ij` is in `S_ij +- sum_l |Y_il| rho_lj` where
/// `S_ij = sum_l Y_il c_lj` exactly. The floating-point dot product `fl(S_ij)` (recursive
/// summation, `n` terms, unit roundoff `u`, `gamma_n = n u / (1 - n u) <= (n + 1) u`) errs by at
/// most `gamma_n sum_l |Y_il| |c_lj| + n eta` (`eta` the least subnormal, for underflow). So
///
/// ```text
/// (Y J)_ij in fl(S_ij) +- (sum_l |Y_il| w_lj + n eta),   w_lj >= rho_lj + (n + 1) u |c_lj|.
/// ```
///
/// `w_lj` is computed rounded upwards. The nonnegative sum `T = fl(sum_l |Y_il| w_lj)` is at least
/// `(1 - gamma_n)` times the exact one less `n eta`, so the exact one is at most
/// `T (1 + 2 (n + 1) u) + n eta`, computed rounded upwards. The final `1 - (S +- R)` is an interval
/// operation.
fn contraction_matrix(
    pre: &DMatrix<f64>,
    jac: &Jacobian<Interval>,
    n: usize,
) -> Jacobian<Interval> {
    let u = f64::EPSILON / 2.0;
    let eta = f64::from_bits(1);
    let gamma = (n + 1) as f64 * u;
    let grow = 1.0 + 2.0 * (n + 1) as f64 * u;
    let underflow = (2 * n + 1) as f64 * eta;
    let mut c = [[0.0; MAX_DIM]; MAX_DIM];
    let mut w = [[0.0; MAX_DIM]; MAX_DIM];
    let mut finite = true;
    for l in 0..n {
        for j in 0..n {
            let e = jac[l][j];
            finite &= e.is_finite();
            c[l][j] = e.mid();
            w[l][j] = next_up(e.rad() + next_up(gamma * c[l][j].abs()));
        }
    }
    let mut m = [[Interval::ENTIRE; MAX_DIM]; MAX_DIM];
    if !finite {
        return m;
    }
    for i in 0..n {
        let y: [f64; MAX_DIM] = std::array::from_fn(|l| if l < n { pre[(i, l)] } else { 0.0 });
        for j in 0..n {
            let (mut s, mut t) = (0.0, 0.0);
            for l in 0..n {
                s += y[l] * c[l][j];
                t += y[l].abs() * w[l][j];
            }
            let r = next_up(next_up(t * grow) + underflow);
            let delta = Interval::point(if i == j { 1.0 } else { 0.0 });
            m[i][j] = delta - Interval::around(s, r);
        }
    }
    m
}

/// The Krawczyk test with preconditioner `pre` on the cube of radius `radius` around `center`.
fn krawczyk_with(
    system: &RealSystem,
    center: &[f64],
    pre: &DMatrix<f64>,
    radius: f64,
) -> KrawczykTest {
    let n = system.dim();
    let mut yi = [Interval::ZERO; MAX_DIM];
    let mut x = [Interval::ZERO; MAX_DIM];
    let mut dx = [Interval::ZERO; MAX_DIM];
    for k in 0..n {
        yi[k] = Interval::point(center[k]);
        x[k] = Interval::around(center[k], radius);
        dx[k] = x[k] - yi[k];
    }
    let mut fy = [Interval::ZERO; MAX_DIM];
    system.residual_enclosure(&yi[..n], &mut fy[..n]);
    let jac = system.interval_jacobian(&x[..n]);
    let m = contraction_matrix(pre, &jac, n);
    let mut image = Vec::with_capacity(n);
    let mut contraction: f64 = 0.0;
    let mut certified = true;
    for i in 0..n {
        let mut k = yi[i];
        let mut row_sum = 0.0;
        for j in 0..n {
            k -= pre[(i, j)] * fy[j];
            k += m[i][j] * dx[j];
            row_sum = next_up(row_sum + m[i][j].mag());
        }
        contraction = if row_sum.is_nan() || contraction.is_nan() {
            f64::NAN
        } else {
            contraction.max(row_sum)
        };
        certified &= !k.is_nan() && k.is_subset_interior_of(&x[i]);
        image.push(k);
    }
    if contraction.is_nan() {
        contraction = f64::INFINITY;
    }
    KrawczykTest {
        certified,
        contraction,
        domain: x[..n].to_vec(),
        image,
    }
}

/// The Krawczyk test on the cube of radius `radius` (max-norm) around `center`, with
/// `Y = F'(center)^{-1}`. Errors if the Jacobian at `center` is singular to working accuracy
/// (reciprocal condition below [`SINGULAR_RCOND`]) or not finite, or on wrong lengths.
pub fn krawczyk(system: &RealSystem, center: &[f64], radius: f64) -> Result<KrawczykTest, String> {
    if center.len() != system.dim() {
        return Err(format!(
            "the point has {} coordinates, the system {}",
            center.len(),
            system.dim()
        ));
    }
    if !(radius.is_finite() && radius >= 0.0) || center.iter().any(|v| !v.is_finite()) {
        return Err("the point or the radius is not finite (NaN)".into());
    }
    let (pre, _) = preconditioner(system, center)?;
    Ok(krawczyk_with(system, center, &pre, radius))
}

/// Refine `z` by Newton's method on `system` and certify the refined point: the Krawczyk test on
/// cubes of the radii [`RADII`] (times `max(1, |y|_inf)`) around the refined point `y`, smallest
/// first, each enlarged if needed to 1.5 times the distance from `y` to the pose part `(x, e)` of
/// `z`, so that the box holds the position and quaternion given (the multipliers are auxiliary
/// unknowns and may move farther). Returns the certificate and `y`.
///
/// Not certified (with a reason) when `z` has the wrong length or is not finite, the Jacobian is
/// singular to working accuracy, Newton's method moves the point farther than the largest radius
/// or does not converge (the point is not close to an equilibrium), or no radius passes.
pub fn certify_point(system: &RealSystem, z: &[f64]) -> (Certificate, Vec<f64>) {
    let n = system.dim();
    if z.len() != n {
        let msg = format!("the point has {} coordinates, the system {n}", z.len());
        return (Certificate::failed(msg, f64::INFINITY), z.to_vec());
    }
    if z.iter().any(|v| !v.is_finite()) {
        let msg = "the point is not finite (NaN)";
        return (Certificate::failed(msg, f64::INFINITY), z.to_vec());
    }
    let mut y = z.to_vec();
    let mut res = system.residual_norm(&y);
    let mut pre = None;
    for _ in 0..NEWTON_STEPS {
        let p = match preconditioner(system, &y) {
            Ok((p, _)) => p,
            Err(msg) => return (Certificate::failed(msg, f64::INFINITY), y),
        };
        let mut f = [0.0; MAX_DIM];
        system.residual(&y, &mut f);
        let step = &p * nalgebra::DVector::from_column_slice(&f[..n]);
        let trial: Vec<f64> = y.iter().zip(step.iter()).map(|(a, d)| a - d).collect();
        let trial_res = system.residual_norm(&trial);
        if trial_res.is_nan() || trial_res >= res {
            pre = Some(p);
            break;
        }
        y = trial;
        res = trial_res;
        if max_abs(step.as_slice()) <= NEWTON_SMALL * max_abs(&y).max(1.0) {
            // The inverse Jacobian at the last point serves as `Y` at the new one.
            pre = Some(p);
            break;
        }
    }
    let pre = match pre.map_or_else(|| preconditioner(system, &y).map(|p| p.0), Ok) {
        Ok(p) => p,
        Err(msg) => return (Certificate::failed(msg, f64::INFINITY), y),
    };
    let scale = max_abs(&y).max(1.0);
    let largest = RADII[RADII.len() - 1] * scale;
    // The multipliers are auxiliary unknowns: only the pose given must be in the box.
    let moved = dist(&y[..7], &z[..7]);
    if res.is_nan() || res > 1e-6 || moved > largest {
        let msg = format!(
            "not close to an equilibrium: Newton's method moved the point by {moved:.1e} to a \
             residual of {res:.1e} (scaled units; the largest box radius is {largest:.1e})"
        );
        return (Certificate::failed(msg, f64::INFINITY), y);
    }
    let mut best = f64::INFINITY;
    let mut tried = 0.0;
    for r in RADII.map(|r| (r * scale).max(1.5 * moved).min(largest)) {
        if r <= tried {
            continue;
        }
        tried = r;
        let test = krawczyk_with(system, &y, &pre, r);
        best = best.min(test.contraction);
        if test.certified {
            let cert = Certificate {
                certified: true,
                radius: r,
                contraction: test.contraction,
                reason: None,
            };
            return (cert, y);
        }
    }
    let msg = format!(
        "the Krawczyk test failed for every box radius up to {largest:.1e} (scaled units; \
         smallest contraction {best:.2e})"
    );
    (Certificate::failed(msg, best), y)
}

/// Certify that `pose` is (within a tiny box) a unique equilibrium of `robot` with the cables
/// `taut` taut (2 to 6 distinct indices, any order).
///
/// The point `(x', e*, lambda')` is built from the pose in the scaled units of
/// [`Scaling::of_robot`], with the least-squares multipliers of [`statics()`] and the real chart
/// through `e*`, refined by a few Newton steps and tested by [`certify_point`]. Never panics on bad
/// input: `certified` is `false` and `reason` says why (wrong number of taut cables, a bad index,
/// no cable lengths, a singular Jacobian, a pose not close to an equilibrium, NaN).
///
/// ```
/// use cablestatics_core::{certify, polish, Cable, Pose, Robot};
/// use nalgebra::Vector3;
/// // The paper's Table III robot and its row 1, printed to 6 digits.
/// let cable = |a: [f64; 3], b: [f64; 3], l| {
///     Cable::new("", Vector3::from(a), Vector3::from(b), Some(l))
/// };
/// let mut cables = vec![
///     cable([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 7.5),
///     cable([10.0, 0.0, 0.0], [0.0, 1.0, 0.0], 10.0),
///     cable([0.0, 12.0, 0.0], [0.0, 0.0, 1.0], 9.5),
/// ];
/// for (i, c) in cables.iter_mut().enumerate() {
///     c.name = (i + 1).to_string();
/// }
/// let robot = Robot::new("Table III", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// let printed = Pose::new(Vector3::new(2.931333, 4.076890, 6.045191),
///                         [1.0, -3.355398, 0.542536, 1.711023]).unwrap();
/// let pose = polish(&robot, &printed, &[0, 1, 2], 1e-13, 30).pose;
/// let cert = certify(&robot, &pose, &[0, 1, 2]);
/// assert!(cert.certified, "{:?}", cert.reason);
/// assert!(cert.radius <= 1e-4 && cert.contraction < 1.0);
/// // 0.05 away (half a percent of the robot's size) is not close to an equilibrium.
/// let far = Pose::new(pose.position + Vector3::new(0.05, 0.0, 0.0), pose.quaternion()).unwrap();
/// let no = certify(&robot, &far, &[0, 1, 2]);
/// assert!(!no.certified && no.reason.is_some());
/// ```
pub fn certify(robot: &Robot, pose: &Pose, taut: &[usize]) -> Certificate {
    let fail = |msg: String| Certificate::failed(msg, f64::INFINITY);
    if let Err(msg) = check_m(taut.len()) {
        return fail(msg);
    }
    let taut = match validate_taut(robot, taut) {
        Ok(t) => t,
        Err(e) => return fail(e.0),
    };
    if robot.lengths().is_none() {
        return fail("the robot has no cable lengths".into());
    }
    let e = pose.quaternion();
    let ee: f64 = e.iter().map(|v| v * v).sum();
    let chart = e.map(|v| v / ee);
    let system = match RealSystem::of_robot(robot, &taut, chart) {
        Ok(s) => s,
        Err(msg) => return fail(msg),
    };
    let sc = Scaling::of_robot(robot);
    let st = statics(robot, pose, &taut);
    let x = (pose.position - sc.center) / sc.length;
    let mut z = vec![x[0], x[1], x[2], e[0], e[1], e[2], e[3]];
    z.extend(st.lambda.iter().map(|l| l * sc.length / sc.weight));
    certify_point(&system, &z).0
}

#[cfg(test)]
mod tests {
    use super::system::tests::random_system;
    use super::*;

    /// The midpoint-radius enclosure of `I - Y J` contains the interval-arithmetic value of
    /// `I - Y J_p` at points `J_p` of `J`, and is not much wider than the plain interval product.
    #[test]
    fn contraction_matrix_encloses_sampled_products() {
        let mut state = 7u64;
        let mut r = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
        };
        // Point matrices (n = 13) leave only the rounding-error term of the enclosure.
        for (n, width) in [(9, 1e-6), (13, 0.0), (10, 1e-12)] {
            let pre = DMatrix::from_fn(n, n, |_, _| 10.0 * r());
            let mut jac = [[Interval::ZERO; MAX_DIM]; MAX_DIM];
            for row in jac.iter_mut().take(n) {
                for e in row.iter_mut().take(n) {
                    let c = 5.0 * r();
                    *e = Interval::around(c, width * r().abs());
                }
            }
            let m = contraction_matrix(&pre, &jac, n);
            for _ in 0..20 {
                let t = r().abs();
                let point: Vec<Vec<f64>> = (0..n)
                    .map(|l| {
                        (0..n)
                            .map(|j| jac[l][j].lo + t * (jac[l][j].hi - jac[l][j].lo))
                            .collect()
                    })
                    .collect();
                for i in 0..n {
                    for j in 0..n {
                        let mut naive = Interval::point(if i == j { 1.0 } else { 0.0 });
                        let mut plain = naive;
                        for l in 0..n {
                            naive -= pre[(i, l)] * Interval::point(point[l][j]);
                            plain -= pre[(i, l)] * jac[l][j];
                        }
                        assert!(m[i][j].contains_interval(&naive), "{} {naive}", m[i][j]);
                        assert!(m[i][j].width() <= 2.0 * plain.width() + 1e-12);
                    }
                }
            }
        }
    }

    #[test]
    fn bad_sizes_are_reported() {
        assert!(RealSystem::new(&[[0.0; 3]], &[[0.0; 3]], &[1.0], [0.0; 3], [1.0; 4]).is_err());
        let sys = random_system(3, 1);
        assert!(krawczyk(&sys, &[0.0; 3], 1e-6).is_err());
        let (c, _) = certify_point(&sys, &[f64::NAN; 10]);
        assert!(!c.certified && c.reason.unwrap().contains("NaN"));
    }
}

//! Newton refinement of an equilibrium on the full spatial equations.
//!
//! Unknowns: the position `x`, a rotation increment `phi` (`R <- exp(~phi) R`) and the multipliers
//! `lambda_i` of the `m` taut cables. Equations, scaled to be dimensionless:
//!
//! ```text
//! (|s_i|^2 - rho_i^2) / (2 rho_i L)     m cable lengths
//! (sum lambda_i s_i - g) / Q             force
//! (sum lambda_i r_i x s_i) / (Q L)       moment about G
//! ```
//!
//! Steps are least-squares solutions (SVD with a relative cut-off), so that a configuration in a
//! continuous family (free rotation) converges to a member of the family instead of failing.
//!
//! A statically indeterminate pose (dependent wrenches, such as a square platform hanging level
//! from four equal cables) is a singular root of the equations of all its taut cables: Newton's
//! method converges there only linearly, and can stop some 1e-8 away with a residual below 1e-12.
//! [`polish_at_lengths`] refines a pose near it instead on a subset of cables with independent
//! wrenches, whose root is isolated, and checks that the other cables are at their lengths there.

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

use crate::linalg::{PivotedQr, MAX_ROWS};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::statics::Workspace;

/// Choosing the cables to refine on, wrenches this close to dependent (pivot of the QR
/// factorisation over the first) count as dependent: a pose 1e-8 off a statically indeterminate
/// one makes them independent by about that much. [`polish_at_lengths`] verifies the result.
const BASIS_RANK_TOL: f64 = 1e-6;

/// Result of [`polish`].
#[derive(Debug, Clone, PartialEq)]
pub struct Polished {
    /// Refined pose.
    pub pose: Pose,
    /// Largest scaled residual at the refined pose.
    pub residual: f64,
    /// Newton iterations used.
    pub iterations: usize,
    /// Whether the residual fell below the requested tolerance.
    pub converged: bool,
}

fn residuals(
    robot: &Robot,
    ws: &Workspace,
    taut: &[usize],
    lambda: &[f64],
    out: &mut DVector<f64>,
) {
    let q = robot.weight();
    let l = robot.length_scale();
    let m = taut.len();
    let mut f = -robot.load();
    let mut mo = Vector3::zeros();
    for (k, &i) in taut.iter().enumerate() {
        let c = &ws.cables()[i];
        let rho = robot.length(i).unwrap_or(c.distance);
        out[k] = (c.s.norm_squared() - rho * rho) / (2.0 * rho * l);
        f += lambda[k] * c.s;
        mo += lambda[k] * c.r.cross(&c.s);
    }
    for a in 0..3 {
        out[m + a] = f[a] / q;
        out[m + 3 + a] = mo[a] / (q * l);
    }
}

/// Refine `pose` as an equilibrium with the cables `taut` at their lengths.
///
/// Returns the refined pose whether or not it converged; `converged` says which.
pub fn polish(robot: &Robot, pose: &Pose, taut: &[usize], tol: f64, max_iter: usize) -> Polished {
    let m = taut.len();
    let dim = 6 + m;
    let q = robot.weight();
    let l = robot.length_scale();
    let mut ws = Workspace::new();
    let mut pose = *pose;
    ws.set_pose(robot, &pose);
    ws.solve_tensions(robot, taut);
    let mut lambda = ws.lambda.clone();
    let mut res = DVector::zeros(dim);
    residuals(robot, &ws, taut, &lambda, &mut res);
    let mut best = res.amax();
    let mut iterations = 0;
    while best > tol && iterations < max_iter {
        iterations += 1;
        // Jacobian with respect to (dx, dphi, dlambda).
        let mut jac = DMatrix::<f64>::zeros(dim, dim);
        let mut ft = nalgebra::Matrix3::zeros(); // d force / d phi
        let mut mx = nalgebra::Matrix3::zeros(); // d moment / d x
        let mut mp = nalgebra::Matrix3::zeros(); // d moment / d phi
        for (k, &i) in taut.iter().enumerate() {
            let c = &ws.cables()[i];
            let rho = robot.length(i).unwrap_or(c.distance);
            let rxs = c.r.cross(&c.s);
            for a in 0..3 {
                jac[(k, a)] = c.s[a] / (rho * l);
                jac[(k, 3 + a)] = rxs[a] / (rho * l);
                jac[(m + a, 6 + k)] = c.s[a] / q;
                jac[(m + 3 + a, 6 + k)] = rxs[a] / (q * l);
            }
            let rt = c.r.cross_matrix();
            let st = c.s.cross_matrix();
            ft += -lambda[k] * rt;
            mx += lambda[k] * rt;
            mp += lambda[k] * (st * rt - rt * rt);
        }
        let sum_lambda: f64 = lambda.iter().sum();
        for a in 0..3 {
            jac[(m + a, a)] = sum_lambda / q;
            for b in 0..3 {
                jac[(m + a, 3 + b)] = ft[(a, b)] / q;
                jac[(m + 3 + a, b)] = mx[(a, b)] / (q * l);
                jac[(m + 3 + a, 3 + b)] = mp[(a, b)] / (q * l);
            }
        }
        let Some(svd) = nalgebra::SVD::try_new(
            jac,
            true,
            true,
            crate::linalg::SVD_EPS,
            crate::linalg::DECOMPOSITION_ITERATIONS,
        ) else {
            break;
        };
        let cut = 1e-12 * svd.singular_values.max();
        let Ok(step) = svd.solve(&(-&res), cut) else {
            break;
        };
        let dx = Vector3::new(step[0], step[1], step[2]);
        let dphi = Vector3::new(step[3], step[4], step[5]);
        let trial = Pose {
            position: pose.position + dx,
            orientation: UnitQuaternion::from_scaled_axis(dphi) * pose.orientation,
        };
        let trial_lambda: Vec<f64> = lambda
            .iter()
            .enumerate()
            .map(|(k, v)| v + step[6 + k])
            .collect();
        ws.set_pose(robot, &trial);
        let mut trial_res = DVector::zeros(dim);
        residuals(robot, &ws, taut, &trial_lambda, &mut trial_res);
        let r = trial_res.amax();
        if !(r < best * 2.0 || r < tol) {
            // Newton is diverging: keep the best point found.
            ws.set_pose(robot, &pose);
            break;
        }
        pose = trial;
        lambda = trial_lambda;
        res = trial_res;
        best = r;
    }
    Polished {
        pose,
        residual: best,
        iterations,
        converged: best <= tol,
    }
}

/// The cables of `taut` with independent wrenches at `pose` that [`polish_at_lengths`] refines
/// on: the cables of `prefer` first, then the other cables of `taut` in order, each kept if it
/// raises the rank of the wrenches kept so far (wrenches within a relative 1e-6 of dependent
/// count as dependent), ascending.
pub fn independent_cables(
    robot: &Robot,
    pose: &Pose,
    taut: &[usize],
    prefer: &[usize],
) -> Vec<usize> {
    let mut ws = Workspace::new();
    ws.set_pose(robot, pose);
    let l = robot.length_scale();
    let column = |i: usize| {
        let c = &ws.cables()[i];
        let m = c.r.cross(&c.s) / l;
        [c.s[0], c.s[1], c.s[2], m[0], m[1], m[2]]
    };
    let order = prefer
        .iter()
        .copied()
        .chain(taut.iter().copied().filter(|i| !prefer.contains(i)));
    let mut kept: Vec<usize> = Vec::new();
    let mut columns: Vec<[f64; MAX_ROWS]> = Vec::new();
    let mut qr = PivotedQr::new();
    for i in order {
        columns.push(column(i));
        qr.factor(MAX_ROWS, &columns, BASIS_RANK_TOL);
        if qr.rank() == columns.len() {
            kept.push(i);
        } else {
            columns.pop();
        }
    }
    kept.sort_unstable();
    kept
}

/// Refine `pose` as an equilibrium with every cable of `taut` at its length, their wrenches
/// possibly dependent: Newton's method ([`polish`]) on [`independent_cables`] of `taut` (with
/// `prefer` first), the residual reported being the larger of that polish's and of the scaled
/// length residuals `(|s_i|^2 - rho_i^2) / (2 rho_i L)` of the other cables of `taut`. When that
/// leaves a cable of `taut` off its length (the wrenches were independent after all), Newton's
/// method on all of `taut` decides.
///
/// The multipliers of the cables refined on balance the weight; the other cables' tensions are
/// those of the statically indeterminate pose's distributions
/// ([`crate::distribution::tension_range`]).
///
/// ```
/// use cablestatics_core::{polish, polish_at_lengths, Cable, Pose, Robot};
/// use nalgebra::{UnitQuaternion, Vector3};
/// // A square platform under a square base, four equal cables: it hangs level.
/// let corner = |x: f64, y: f64| (Vector3::new(4.25 + 4.25 * x, 4.25 + 4.25 * y, 0.0),
///                                Vector3::new(0.5 * x, 0.5 * y, 0.0));
/// let cables = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)].iter().enumerate()
///     .map(|(k, &(x, y))| {
///         let (a, b) = corner(x, y);
///         Cable::new(format!("{}", k + 1), a, b, Some(6.0))
///     }).collect();
/// let robot = Robot::new("square", cables, 10.0, -Vector3::z(), Vector3::zeros()).unwrap();
/// let h = (36.0f64 - 2.0 * 3.75 * 3.75).sqrt();
/// // Where Newton's method on the four cables stops, 3e-8 off the level pose.
/// let tilted = Pose {
///     position: Vector3::new(4.25, 4.25, -h),
///     orientation: UnitQuaternion::from_scaled_axis(Vector3::new(1.0, 1.0, 0.0) * 1e-3),
/// };
/// let all = polish(&robot, &tilted, &[0, 1, 2, 3], 1e-12, 30);
/// assert!(all.converged && all.pose.orientation.angle() > 1e-8);
/// // Refined on three of them, it lands on it.
/// let p = polish_at_lengths(&robot, &all.pose, &[0, 1, 2, 3], &[], 1e-12, 30);
/// assert!(p.converged);
/// assert!(p.pose.orientation.angle() < 1e-12);
/// assert!((p.pose.position - Vector3::new(4.25, 4.25, -h)).norm() < 1e-12);
/// ```
pub fn polish_at_lengths(
    robot: &Robot,
    pose: &Pose,
    taut: &[usize],
    prefer: &[usize],
    tol: f64,
    max_iter: usize,
) -> Polished {
    let basis = independent_cables(robot, pose, taut, prefer);
    let mut p = polish(robot, pose, &basis, tol, max_iter);
    if basis.len() == taut.len() {
        return p;
    }
    let l = robot.length_scale();
    let mut ws = Workspace::new();
    ws.set_pose(robot, &p.pose);
    for &i in taut.iter().filter(|i| !basis.contains(i)) {
        let c = &ws.cables()[i];
        let rho = robot.length(i).unwrap_or(c.distance);
        let r = ((c.s.norm_squared() - rho * rho) / (2.0 * rho * l)).abs();
        p.residual = p.residual.max(r);
    }
    p.converged = p.residual <= tol;
    if p.converged {
        p
    } else {
        polish(robot, pose, taut, tol, max_iter)
    }
}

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

use nalgebra::{DMatrix, DVector, UnitQuaternion, Vector3};

use crate::pose::Pose;
use crate::robot::Robot;
use crate::statics::Workspace;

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

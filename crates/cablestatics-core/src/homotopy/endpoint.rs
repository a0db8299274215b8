//! How a path ends: Newton's method on the target system at `s = 1`, the classification of the
//! endpoint, and the endgame of a path that stalls near `s = 1`.

use nalgebra::DMatrix;

use super::status::{FailReason, PathResult, PathStatus};
use super::tracker::Tracker;
use super::{norm, Homotopy, POLE_TOL};
use crate::linalg::C64;

/// A path whose endpoint does not converge within this of a pole of the system is going to the
/// pole (see [`Homotopy::pole_distance`]).
const POLE_NEAR: f64 = 1e-3;

/// A power-series prediction is used when successive extrapolations agree to this (relative).
const PREDICTION_TOL: f64 = 1e-6;

impl<H: Homotopy> Tracker<'_, H> {
    /// A path that cannot go on at `s`: the endgame near `s = 1`, failure elsewhere.
    pub(super) fn stalled(
        &mut self,
        z: Vec<C64>,
        s: f64,
        steps: usize,
        rejected: usize,
        reason: FailReason,
    ) -> PathResult {
        // The power-series endgame: the samples taken since s = 1 - endgame_start extrapolate
        // to the endpoint, in the variable (1 - s)^(1/c) of the path's winding number c.
        if let Some(p) = self.series.predict().filter(|p| p.error <= PREDICTION_TOL) {
            if norm(&p.z) <= self.options.endgame_max_norm {
                let mut end = self.endpoint(p.z.clone(), steps, rejected, Some((reason, 1.0)));
                if matches!(end.status, PathStatus::Failed(_)) && p.winding > 1 {
                    // Newton's method does not converge to a multiple root: the extrapolated
                    // point is the endpoint.
                    end = self.result(p.z, 1.0, PathStatus::Singular, steps, rejected);
                    end.condition = f64::INFINITY;
                }
                if !matches!(end.status, PathStatus::Failed(_)) {
                    end.winding_number = p.winding;
                    return end;
                }
            }
        }
        if 1.0 - s < self.options.endgame_zone {
            if norm(&z) > self.options.endgame_max_norm {
                return self.result(z, s, PathStatus::AtInfinity, steps, rejected);
            }
            let growing = self.valuations.growing();
            let end = self.endpoint(z.clone(), steps, rejected, Some((reason, s)));
            if matches!(end.status, PathStatus::Failed(_) | PathStatus::Singular) && growing {
                return self.result(z, s, PathStatus::AtInfinity, steps, rejected);
            }
            return end;
        }
        self.result(z, s, PathStatus::Failed(reason), steps, rejected)
    }

    /// Refine `z` on the target system `H(., 1)` by Newton's method and classify the endpoint.
    /// `stall` is set, with where it happened, when the path did not reach `s = 1` by tracking.
    pub(super) fn endpoint(
        &mut self,
        mut z: Vec<C64>,
        steps: usize,
        rejected: usize,
        stall: Option<(FailReason, f64)>,
    ) -> PathResult {
        let mut previous = f64::INFINITY;
        let mut converged = false;
        let mut last = z.clone();
        // Residual of H(., 1) at the point the tracker brought.
        let mut arrival = f64::INFINITY;
        for k in 0..12 {
            if !self.factor_at(&z, 1.0) {
                break;
            }
            if k == 0 {
                arrival = norm(&self.value);
            }
            let mut dz = std::mem::take(&mut self.value);
            for v in dz.iter_mut() {
                *v = -*v;
            }
            self.lu.solve(&mut dz);
            let d = norm(&dz);
            if !d.is_finite() || d > 2.0 * previous {
                // Newton diverges: keep the last good point.
                self.value = dz;
                z.clone_from(&last);
                break;
            }
            last.clone_from(&z);
            for (zi, di) in z.iter_mut().zip(dz.iter()) {
                *zi += *di;
            }
            self.value = dz;
            let scale = norm(&z).max(1.0);
            converged = d <= 1e-8 * scale;
            if d <= 1e-14 * scale || (converged && d > 0.5 * previous) {
                break;
            }
            previous = d;
        }
        // (`condition` evaluates H(z, 1) into `self.value` as well.)
        let condition = self.condition(&z);
        let residual = norm(&self.value).min(arrival);
        let opts = &self.options;
        // Stopped (by tracking or by this refinement) so close to s = 1, on a nearly singular
        // point of H(., 1), that the path has converged there as far as rounding allows.
        let near_end = stall.map_or(true, |(_, s)| 1.0 - s < opts.stall_end);
        let converging_to_singular = near_end
            && condition > opts.stall_singular_condition
            && residual <= 1e-4 * norm(&z).max(1.0);
        let reason = stall.map_or(FailReason::EndpointNotConverged, |(r, _)| r);
        let status = if !z.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
            PathStatus::Failed(reason)
        } else if opts.poles && self.homotopy.pole_distance(&z) < POLE_TOL {
            // The path ends on a pole of the rational system (for the m-m system, a quaternion
            // with e . e = 0, where the rotation is infinite): not a solution.
            PathStatus::AtInfinity
        } else if norm(&z) > opts.max_norm {
            PathStatus::AtInfinity
        } else if condition > opts.singular_condition {
            PathStatus::Singular
        } else if converged {
            PathStatus::Success
        } else if converging_to_singular {
            PathStatus::Singular
        } else if opts.poles && self.homotopy.pole_distance(&z) < POLE_NEAR {
            // Newton's method does not converge this close to a pole: the path goes to it.
            PathStatus::AtInfinity
        } else {
            PathStatus::Failed(reason)
        };
        let mut r = self.result(z, 1.0, status, steps, rejected);
        if matches!(status, PathStatus::Success | PathStatus::Singular) {
            r.condition = condition;
        }
        r
    }

    /// `|A|_F |A^-1|_F` of the square matrix `a`, with the tracker's LU workspace (which it
    /// overwrites); `None` if `a` is singular to working precision.
    fn frobenius_condition(&mut self, a: &DMatrix<C64>) -> Option<f64> {
        let n = self.n;
        let norm_a = a.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        self.lu.matrix_mut().copy_from(a);
        if !self.lu.factor() {
            return None;
        }
        let mut inverse = 0.0;
        let mut column = vec![C64::new(0.0, 0.0); n];
        for j in 0..n {
            column.iter_mut().for_each(|v| *v = C64::new(0.0, 0.0));
            column[j] = C64::new(1.0, 0.0);
            self.lu.solve(&mut column);
            inverse += column.iter().map(|v| v.norm_sqr()).sum::<f64>();
        }
        let bound = norm_a * inverse.sqrt();
        bound.is_finite().then_some(bound)
    }

    /// Condition number of `H_z(z, 1)` after equilibration: columns scaled by `max(1, |z_j|)`
    /// (relative changes of large coordinates), then rows scaled to unit 2-norm, so that the
    /// estimate does not depend on the size of the solution or the scaling of the equations.
    /// The 2-norm condition number by an SVD, unless the cheaper Frobenius bound is already
    /// below every threshold it is compared with (see [`PathResult::condition`]).
    fn condition(&mut self, z: &[C64]) -> f64 {
        let n = self.n;
        let mut a = DMatrix::zeros(n, n);
        self.homotopy
            .value_and_jacobian(z, 1.0, &mut self.value, &mut a);
        for j in 0..n {
            let cj = z[j].norm().max(1.0);
            for i in 0..n {
                a[(i, j)] *= cj;
            }
        }
        for i in 0..n {
            let r = (0..n).map(|j| a[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            if r > 0.0 {
                for j in 0..n {
                    a[(i, j)] /= r;
                }
            }
        }
        // A bound first: with the LU factors of the equilibrated matrix, the Frobenius
        // condition number `|A|_F |A^-1|_F` is at least the 2-norm one and at most `n` times
        // it. Below the smallest threshold the classification cannot depend on the difference,
        // and the SVD (most of an endpoint's cost on a short path) is not needed.
        if let Some(bound) = self.frobenius_condition(&a) {
            if bound
                <= self
                    .options
                    .stall_singular_condition
                    .min(self.options.singular_condition)
            {
                return bound;
            }
        }
        let Some(svd) = nalgebra::SVD::try_new(
            a,
            false,
            false,
            crate::linalg::SVD_EPS,
            crate::linalg::DECOMPOSITION_ITERATIONS,
        ) else {
            return f64::INFINITY;
        };
        let sv = svd.singular_values;
        let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        if lo > 0.0 {
            hi / lo
        } else {
            f64::INFINITY
        }
    }
}

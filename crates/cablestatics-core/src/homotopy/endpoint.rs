//! How a path ends: Newton's method on the target system at `s = 1`, the classification of the
//! endpoint, and the endgame of a path that stalls near `s = 1`.

use nalgebra::DMatrix;

use super::status::{FailReason, PathResult, PathStatus};
use super::tracker::Tracker;
use super::{norm, Homotopy, POLE_TOL};
use crate::double_double::DdComplex;
use crate::linalg::C64;

/// A path whose endpoint does not converge within this of a pole of the system is going to the
/// pole (see [`Homotopy::pole_distance`]).
const POLE_NEAR: f64 = 1e-3;

/// Newton steps of the refinement with a double-double residual ([`Tracker::refine_extended`]).
const EXTENDED_ITERATIONS: usize = 6;

/// That refinement has converged to a regular solution when a correction is below this,
/// relative to the solution's size...
const EXTENDED_CONVERGED: f64 = 1e-10;

/// ... and at least this many times smaller than the one before it (a double root halves it).
const EXTENDED_CONTRACTION: f64 = 8.0;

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
        if !converged && z.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
            // Stalled above the accuracy double precision allows: an ill-conditioned regular
            // solution, or a multiple one. Refinement with an accurate residual tells them apart.
            if let Some(refined) = self.refine_extended(&z) {
                z = refined;
                converged = true;
            }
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

    /// Newton's method on `H(., 1)` with the residual in double-double precision (mixed-precision
    /// iterative refinement, [`crate::double_double`]) from `z`: the refined point if the
    /// corrections contract at least [`EXTENDED_CONTRACTION`] times per step down to
    /// [`EXTENDED_CONVERGED`] relative, `None` if they do not or the homotopy has no such residual.
    ///
    /// In double precision Newton's method stalls at about `k eps` relative on a solution of
    /// equilibrated condition number `k`, 1e-8 to 1e-5 for `k` from 1e8 to 1e11: from the
    /// corrections alone such a regular solution looks like a multiple one, to which Newton's
    /// method converges only linearly, halving the error per step at a double root. With an
    /// accurate residual the error of a regular solution shrinks by about `k eps` per step, far
    /// faster than that, while at a multiple root the rate stays linear.
    fn refine_extended(&mut self, z: &[C64]) -> Option<Vec<C64>> {
        let mut zd: Vec<DdComplex> = z.iter().map(|&v| DdComplex::from(v)).collect();
        let mut rounded = z.to_vec();
        let mut previous = f64::INFINITY;
        for _ in 0..EXTENDED_ITERATIONS {
            if !self.factor_at(&rounded, 1.0)
                || !self.homotopy.target_value_extended(&zd, &mut self.value)
            {
                return None;
            }
            let mut dz: Vec<C64> = self.value.iter().map(|v| -v).collect();
            self.lu.solve(&mut dz);
            let d = norm(&dz);
            if !d.is_finite() {
                return None;
            }
            for ((zi, di), ri) in zd.iter_mut().zip(&dz).zip(rounded.iter_mut()) {
                *zi = *zi + DdComplex::from(*di);
                *ri = zi.to_c64();
            }
            let scale = norm(&rounded).max(1.0);
            if d <= EXTENDED_CONVERGED * scale && d <= previous / EXTENDED_CONTRACTION {
                return Some(rounded);
            }
            previous = d;
        }
        None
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::homotopy::TrackerOptions;

    /// `F(z) = (z1 + z2 - 3/4, z1 + (1 + delta) z2 - 3/4 - delta/4) + (t(z), 0)`, constant in
    /// `s`, with `t(z) = (z1 + c)^2 - (z1^2 + 2 c z1 + c^2)` and `c` the double nearest 1/3:
    /// zero, but evaluated as terms of size about 1 that cancel, as the terms of an m-m system
    /// far out do. One regular root `(1/2, 1/4)` of condition number about `4 / delta`; the
    /// rounding of `t` limits Newton's method in double precision.
    struct IllConditioned {
        delta: f64,
        extended: bool,
    }

    const THIRD: f64 = 1.0 / 3.0;

    impl Homotopy for IllConditioned {
        fn dim(&self) -> usize {
            2
        }
        fn value(&self, z: &[C64], _s: f64, out: &mut [C64]) {
            let (u, c) = (z[0], C64::new(THIRD, 0.0));
            let t = (u + c) * (u + c) - (u * u + u * c * 2.0 + c * c);
            out[0] = z[0] + z[1] - 0.75 + t;
            out[1] = z[0] + z[1] * (1.0 + self.delta) - (0.75 + 0.25 * self.delta);
        }
        fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
            self.value(z, s, out);
            jac.copy_from_slice(&[1.0, 1.0, 1.0, 1.0 + self.delta].map(|v| C64::new(v, 0.0)));
        }
        fn derivative_s(&self, _z: &[C64], _s: f64, out: &mut [C64]) {
            out.fill(C64::new(0.0, 0.0));
        }
        fn target_value_extended(&self, z: &[DdComplex], out: &mut [C64]) -> bool {
            if self.extended {
                let c = |v: f64| DdComplex::from(C64::new(v, 0.0));
                let u = z[0];
                let t = (u + c(THIRD)) * (u + c(THIRD))
                    - (u * u + u * c(THIRD) * 2.0 + c(THIRD) * c(THIRD));
                out[0] = (z[0] + z[1] - c(0.75) + t).to_c64();
                let rhs = c(0.75) + c(0.25 * self.delta);
                out[1] = (z[0] + z[1] * (1.0 + self.delta) - rhs).to_c64();
            }
            self.extended
        }
    }

    /// `F(z) = ((z1 - a)^k + z2 - b, z2 - b)`: a root of multiplicity `k` at `(a, b)`, where
    /// Newton's method converges linearly, by `(k - 1) / k` per step; the residual is exact in
    /// either precision (`z1 - a` is exact near `a`).
    struct Multiple {
        k: i32,
    }

    const A: f64 = 0.3;
    const B: f64 = -0.7;

    impl Homotopy for Multiple {
        fn dim(&self) -> usize {
            2
        }
        fn value(&self, z: &[C64], _s: f64, out: &mut [C64]) {
            out[0] = (z[0] - A).powi(self.k) + z[1] - B;
            out[1] = z[1] - B;
        }
        fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
            self.value(z, s, out);
            let d = (z[0] - A).powi(self.k - 1) * f64::from(self.k);
            let (zero, one) = (C64::new(0.0, 0.0), C64::new(1.0, 0.0));
            jac.copy_from_slice(&[d, zero, one, one]);
        }
        fn derivative_s(&self, _z: &[C64], _s: f64, out: &mut [C64]) {
            out.fill(C64::new(0.0, 0.0));
        }
        fn target_value_extended(&self, z: &[DdComplex], out: &mut [C64]) -> bool {
            let b = DdComplex::from(C64::new(B, 0.0));
            let u = z[0] - DdComplex::from(C64::new(A, 0.0));
            let power = (1..self.k).fold(u, |p, _| p * u);
            out[0] = (power + z[1] - b).to_c64();
            out[1] = (z[1] - b).to_c64();
            true
        }
    }

    fn end_of<H: Homotopy>(h: &H, z: [f64; 2]) -> PathResult {
        let mut tracker = Tracker::new(h, TrackerOptions::default());
        tracker.endpoint(z.map(|v| C64::new(v, 0.0)).to_vec(), 0, 0, None)
    }

    #[test]
    fn an_ill_conditioned_regular_root_is_refined_with_an_accurate_residual() {
        let delta = 2f64.powi(-33);
        let start = [0.5 + 3e-7, 0.25 - 2e-7];
        let r = end_of(
            &IllConditioned {
                delta,
                extended: true,
            },
            start,
        );
        assert_eq!(r.status, PathStatus::Success);
        assert!(r.condition > 1e10 && r.condition < 1e12, "{}", r.condition);
        let error = (r.endpoint[0] - 0.5).norm() + (r.endpoint[1] - 0.25).norm();
        assert!(error < 1e-14, "{error:e}");
        // In double precision alone Newton's corrections stall near `4 eps / delta`, 1e-6, and
        // the root looks like a multiple one.
        let r = end_of(
            &IllConditioned {
                delta,
                extended: false,
            },
            start,
        );
        assert_eq!(r.status, PathStatus::Singular);
    }

    #[test]
    fn a_multiple_root_stays_singular_with_an_accurate_residual() {
        for k in [2, 3] {
            let r = end_of(&Multiple { k }, [A + 1e-3, B]);
            assert_eq!(r.status, PathStatus::Singular, "multiplicity {k}: {r:?}");
        }
    }
}

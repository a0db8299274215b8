//! Predictor-corrector path tracking of `H(z, s) = 0` from `s = 0` to `s = 1`.
//!
//! One step from `(z, s)` with step size `h`:
//!
//! 1. **Predictor**: the classical fourth-order Runge-Kutta method on the Davidenko equation
//!    `dz/ds = -H_z^{-1} H_s`, which gives `z_pred` at `s + h`.
//! 2. **Corrector**: at most `max_corrector_iterations` Newton iterations on `H(., s + h)` from
//!    `z_pred`. The step is accepted when the Newton correction falls below
//!    `corrector_tolerance * max(1, |z|)` and every correction is at most `max_contraction` times
//!    the previous one (so Newton is in its quadratic regime and has stayed on the path it started
//!    near). Otherwise the step is rejected and `h` halved.
//! 3. **Step control**: after an accepted step that needed at most two corrections (the predictor
//!    was accurate), `h` doubles, up to `max_step`.
//!
//! A path whose norm exceeds `max_norm` is [`PathStatus::AtInfinity`]. A path whose step size falls
//! below `min_step` fails, except in the endgame zone `1 - s < endgame_zone`, where the tracker
//! goes to the endpoint directly: Newton at `s = 1` from the last point, then the endpoint is
//! classified by its norm and the condition number of `H_z` there ([`PathStatus::Singular`] above
//! `singular_condition`). Every path that reaches `s = 1` is refined by Newton's method on the
//! target system and classified the same way. The tracker is deterministic.

use nalgebra::DMatrix;

use super::status::{FailReason, PathResult, PathStatus};
use super::{max_norm, norm, solve_in_place, Homotopy};
use crate::systems::mm::C64;

/// Tuning of the [`Tracker`]. Norms are relative to `max(1, |z|)`, so the unknowns should be
/// scaled to order one (see [`crate::systems::Scaling`]).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerOptions {
    /// First step size in `s`.
    pub initial_step: f64,
    /// Largest step size in `s`.
    pub max_step: f64,
    /// Smallest step size in `s`; below it the path fails (or enters the endgame near `s = 1`).
    pub min_step: f64,
    /// Largest number of steps (accepted plus rejected) per path.
    pub max_steps: usize,
    /// Relative size of the last Newton correction for a step to be accepted.
    pub corrector_tolerance: f64,
    /// Newton iterations allowed per step.
    pub max_corrector_iterations: usize,
    /// Largest allowed ratio of successive Newton corrections.
    pub max_contraction: f64,
    /// A corrector that stops contracting is still accepted if its previous correction was below
    /// this relative size (the rounding-error floor of an ill-conditioned Jacobian).
    pub noise_tolerance: f64,
    /// Norm above which a path is declared at infinity.
    pub max_norm: f64,
    /// Near `s = 1`, the width of the zone where a stalled path goes to its endpoint directly.
    pub endgame_zone: f64,
    /// Condition number of `H_z` above which an endpoint is singular.
    pub singular_condition: f64,
    /// In the endgame, norm above which a stalled path is declared at infinity.
    pub endgame_max_norm: f64,
}

impl Default for TrackerOptions {
    fn default() -> Self {
        TrackerOptions {
            initial_step: 0.02,
            max_step: 0.1,
            min_step: 1e-13,
            max_steps: 3_000,
            corrector_tolerance: 1e-10,
            max_corrector_iterations: 3,
            max_contraction: 0.25,
            noise_tolerance: 1e-6,
            max_norm: 1e8,
            endgame_zone: 1e-3,
            singular_condition: 1e10,
            endgame_max_norm: 1e5,
        }
    }
}

/// A path tracker for one homotopy, with its scratch buffers. Reuse it for many paths.
pub struct Tracker<'a, H: Homotopy> {
    homotopy: &'a H,
    options: TrackerOptions,
    n: usize,
    value: Vec<C64>,
    jac: DMatrix<C64>,
    k: [Vec<C64>; 4],
    tmp: Vec<C64>,
}

/// Outcome of the corrector.
enum Correction {
    /// Converged after this many Newton iterations.
    Converged(usize),
    /// Did not converge or did not contract.
    Rejected,
}

impl<'a, H: Homotopy> Tracker<'a, H> {
    /// A tracker for `homotopy`.
    pub fn new(homotopy: &'a H, options: TrackerOptions) -> Self {
        let n = homotopy.dim();
        Tracker {
            homotopy,
            options,
            n,
            value: vec![C64::new(0.0, 0.0); n],
            jac: DMatrix::zeros(n, n),
            k: std::array::from_fn(|_| vec![C64::new(0.0, 0.0); n]),
            tmp: vec![C64::new(0.0, 0.0); n],
        }
    }

    /// The options in use.
    pub fn options(&self) -> &TrackerOptions {
        &self.options
    }

    /// `dz/ds = -H_z^{-1} H_s` at `(z, s)` into `self.k[slot]`.
    fn tangent(&mut self, z: &[C64], s: f64, slot: usize) -> bool {
        self.homotopy
            .value_and_jacobian(z, s, &mut self.value, &mut self.jac);
        let out = &mut self.k[slot];
        self.homotopy.derivative_s(z, s, out);
        for v in out.iter_mut() {
            *v = -*v;
        }
        solve_in_place(&mut self.jac, out)
            && out.iter().all(|v| v.re.is_finite() && v.im.is_finite())
    }

    /// Runge-Kutta prediction from `(z, s)` to `s + h` into `pred`.
    fn predict(&mut self, z: &[C64], s: f64, h: f64, pred: &mut [C64]) -> bool {
        let n = self.n;
        if !self.tangent(z, s, 0) {
            return false;
        }
        let stages = [(0.5, 0usize, 1usize), (0.5, 1, 2), (1.0, 2, 3)];
        for &(frac, from, to) in &stages {
            let mut zt = std::mem::take(&mut self.tmp);
            for i in 0..n {
                zt[i] = z[i] + self.k[from][i] * (frac * h);
            }
            let ok = self.tangent(&zt, s + frac * h, to);
            self.tmp = zt;
            if !ok {
                return false;
            }
        }
        for i in 0..n {
            pred[i] = z[i]
                + (self.k[0][i] + self.k[1][i] * 2.0 + self.k[2][i] * 2.0 + self.k[3][i])
                    * (h / 6.0);
        }
        true
    }

    /// Newton corrector at `s` from `z` (updated in place).
    fn correct(&mut self, z: &mut [C64], s: f64) -> Correction {
        let opts = &self.options;
        let (tol, max_it, max_c) = (
            opts.corrector_tolerance,
            opts.max_corrector_iterations,
            opts.max_contraction,
        );
        let mut previous = f64::INFINITY;
        // Weighted norm: each coordinate relative to max(1, |z_i|) at the predicted point, so that
        // small coordinates keep their accuracy when others are large.
        let weights: Vec<f64> = z.iter().map(|v| 1.0 / v.norm().max(1.0)).collect();
        let scale = 1.0;
        for it in 0..max_it {
            self.homotopy
                .value_and_jacobian(z, s, &mut self.value, &mut self.jac);
            let dz = &mut self.value;
            for v in dz.iter_mut() {
                *v = -*v;
            }
            if !solve_in_place(&mut self.jac, dz) {
                return Correction::Rejected;
            }
            let d = dz
                .iter()
                .zip(&weights)
                .map(|(v, w)| (v * w).norm_sqr())
                .sum::<f64>()
                .sqrt();
            if !d.is_finite() {
                return Correction::Rejected;
            }
            if it > 0 && d > max_c * previous {
                // Not contracting: a failure, unless the previous correction was already at the
                // noise floor of an ill-conditioned Jacobian (then `z` is as good as it gets).
                return if previous <= opts.noise_tolerance * scale {
                    Correction::Converged(it + 1)
                } else {
                    Correction::Rejected
                };
            }
            for (zi, di) in z.iter_mut().zip(dz.iter()) {
                *zi += *di;
            }
            if d <= tol * scale {
                return Correction::Converged(it + 1);
            }
            previous = d;
        }
        Correction::Rejected
    }

    /// Track the path starting at `start` (a solution of `H(., 0) = 0`).
    pub fn track(&mut self, start: &[C64]) -> PathResult {
        assert_eq!(start.len(), self.n, "start point has the wrong dimension");
        let opts = self.options.clone();
        let mut z = start.to_vec();
        let mut pred = z.clone();
        let mut s = 0.0f64;
        let mut h = opts.initial_step;
        let (mut steps, mut rejected) = (0usize, 0usize);
        while s < 1.0 {
            if steps + rejected >= opts.max_steps {
                return self.stalled(z, s, steps, rejected, FailReason::TooManySteps { s });
            }
            let (t, step) = if 1.0 - s <= h * (1.0 + 1e-12) {
                (1.0, 1.0 - s)
            } else {
                (s + h, h)
            };
            let mut accepted = None;
            if self.predict(&z, s, step, &mut pred) {
                if let Correction::Converged(iters) = self.correct(&mut pred, t) {
                    accepted = Some(iters);
                }
            }
            match accepted {
                Some(iters) => {
                    steps += 1;
                    s = t;
                    std::mem::swap(&mut z, &mut pred);
                    if norm(&z) > opts.max_norm {
                        return self.result(z, s, PathStatus::AtInfinity, steps, rejected);
                    }
                    if iters <= 2 {
                        h = (2.0 * h).min(opts.max_step);
                    }
                }
                None => {
                    rejected += 1;
                    h *= 0.5;
                    if h < opts.min_step {
                        return self.stalled(z, s, steps, rejected, FailReason::MinStepSize { s });
                    }
                }
            }
        }
        self.endpoint(z, steps, rejected, None)
    }

    /// A path that cannot go on at `s`: the endgame near `s = 1`, failure elsewhere.
    fn stalled(
        &mut self,
        z: Vec<C64>,
        s: f64,
        steps: usize,
        rejected: usize,
        reason: FailReason,
    ) -> PathResult {
        if 1.0 - s < self.options.endgame_zone {
            if norm(&z) > self.options.endgame_max_norm {
                return self.result(z, s, PathStatus::AtInfinity, steps, rejected);
            }
            return self.endpoint(z, steps, rejected, Some(reason));
        }
        self.result(z, s, PathStatus::Failed(reason), steps, rejected)
    }

    /// Refine `z` on the target system `H(., 1)` and classify the endpoint. `stall` is set when the
    /// path did not reach `s = 1` by tracking.
    fn endpoint(
        &mut self,
        mut z: Vec<C64>,
        steps: usize,
        rejected: usize,
        stall: Option<FailReason>,
    ) -> PathResult {
        let mut previous = f64::INFINITY;
        let mut converged = false;
        let mut last = z.clone();
        for _ in 0..12 {
            self.homotopy
                .value_and_jacobian(&z, 1.0, &mut self.value, &mut self.jac);
            let dz = &mut self.value;
            for v in dz.iter_mut() {
                *v = -*v;
            }
            if !solve_in_place(&mut self.jac, dz) {
                break;
            }
            let d = norm(dz);
            if !d.is_finite() || d > 2.0 * previous {
                // Newton diverges: keep the last good point.
                z.clone_from(&last);
                break;
            }
            last.clone_from(&z);
            for (zi, di) in z.iter_mut().zip(dz.iter()) {
                *zi += *di;
            }
            let scale = norm(&z).max(1.0);
            converged = d <= 1e-8 * scale;
            if d <= 1e-14 * scale || (converged && d > 0.5 * previous) {
                break;
            }
            previous = d;
        }
        let condition = self.condition(&z);
        let status = if !z.iter().all(|v| v.re.is_finite() && v.im.is_finite()) {
            PathStatus::Failed(stall.unwrap_or(FailReason::EndpointNotConverged))
        } else if norm(&z) > self.options.max_norm {
            PathStatus::AtInfinity
        } else if condition > self.options.singular_condition {
            PathStatus::Singular
        } else if converged {
            PathStatus::Success
        } else {
            PathStatus::Failed(stall.unwrap_or(FailReason::EndpointNotConverged))
        };
        let mut r = self.result(z, 1.0, PathStatus::AtInfinity, steps, rejected);
        r.status = status;
        if matches!(status, PathStatus::Success | PathStatus::Singular) {
            r.condition = condition;
        }
        r
    }

    /// Condition number of `H_z(z, 1)` after equilibration: columns scaled by `max(1, |z_j|)`
    /// (relative changes of large coordinates), then rows scaled to unit 2-norm, so that the
    /// estimate does not depend on the size of the solution or the scaling of the equations.
    fn condition(&mut self, z: &[C64]) -> f64 {
        self.homotopy
            .value_and_jacobian(z, 1.0, &mut self.value, &mut self.jac);
        let n = self.n;
        let mut a = self.jac.clone();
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
        let sv = a.singular_values();
        let (lo, hi) = sv.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        if lo > 0.0 {
            hi / lo
        } else {
            f64::INFINITY
        }
    }

    fn result(
        &mut self,
        z: Vec<C64>,
        s: f64,
        status: PathStatus,
        steps: usize,
        rejected: usize,
    ) -> PathResult {
        self.homotopy.value(&z, s, &mut self.value);
        let residual = max_norm(&self.value);
        PathResult {
            endpoint: z,
            status,
            s,
            steps,
            rejected,
            condition: f64::NAN,
            residual,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `H(z, s) = gamma (1 - s) (z^3 - 1) + s (z^3 - 8 z)`, with the "gamma trick" so that no
    /// singular point lies on the path; its endpoints are `0` and `+-sqrt(8)`.
    struct Cubic;

    const GAMMA: C64 = C64::new(0.6, 0.8);

    impl Homotopy for Cubic {
        fn dim(&self) -> usize {
            1
        }
        fn value(&self, z: &[C64], s: f64, out: &mut [C64]) {
            let z = z[0];
            out[0] = (z * z * z - 1.0) * GAMMA * (1.0 - s) + (z * z * z - z * 8.0) * s;
        }
        fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
            self.value(z, s, out);
            let z = z[0];
            jac[(0, 0)] = z * z * 3.0 * (GAMMA * (1.0 - s) + s) - 8.0 * s;
        }
        fn derivative_s(&self, z: &[C64], _s: f64, out: &mut [C64]) {
            let z = z[0];
            out[0] = z * z * z * (C64::new(1.0, 0.0) - GAMMA) - z * 8.0 + GAMMA;
        }
    }

    #[test]
    fn tracks_a_univariate_homotopy() {
        let mut t = Tracker::new(&Cubic, TrackerOptions::default());
        let mut ends = Vec::new();
        for k in 0..3 {
            let a = std::f64::consts::TAU * k as f64 / 3.0;
            let r = t.track(&[C64::from_polar(1.0, a)]);
            assert!(r.is_success(), "{r:?}");
            ends.push(r.endpoint[0]);
        }
        let s8 = 8f64.sqrt();
        for root in [0.0, s8, -s8] {
            assert!(ends.iter().any(|z| (z - root).norm() < 1e-12), "{ends:?}");
        }
    }
}

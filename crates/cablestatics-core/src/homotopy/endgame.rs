//! Divergence detection near `s = 1` from the growth rate of the path.
//!
//! Near the end of a path, with `t = 1 - s`, a solution path behaves like a Puiseux series
//! `z(t) ~ a t^(v)` in each coordinate. A path that converges has every valuation `v >= 0`; a path
//! that diverges has a coordinate with `v < 0`, so its norm grows like `t^v`. The norm is sampled
//! every half decade of `t`, and the local valuation estimate
//! `v ~ (log|z(t_k)| - log|z(t_(k-1))|) / (log t_k - log t_(k-1))` decides: a run of clearly
//! negative, mutually consistent estimates means the path goes to infinity, however slowly (a
//! growth like `t^(-1/5)` reaches only `|z| ~ 100` at `t = 1e-9`, long after a plain norm bound
//! would have caught it).

/// Sampling step in `log t`: half a decade.
const SAMPLE_STEP: f64 = 0.5 * std::f64::consts::LN_10;

/// Valuation estimates up to this value are "clearly negative".
const NEGATIVE: f64 = -0.05;

/// Successive estimates agree when they differ by at most this fraction of their size.
const AGREEMENT: f64 = 0.15;

/// Number of consecutive agreeing negative estimates that prove divergence.
const RUN: usize = 4;

/// Growth of the norm since the first sample needed, with the estimates, to prove divergence. A
/// path that ends at a finite point can show a few agreeing negative estimates while its norm
/// grows by a few percent towards that point; a diverging one keeps growing.
const PROOF_GROWTH: f64 = 100.0;

/// Growth of the norm since the first sample that counts as weak evidence of divergence.
const WEAK_GROWTH: f64 = 10.0;

/// The norm of a path sampled in `log t` near `s = 1`, with its valuation estimates.
#[derive(Debug, Clone, Default)]
pub struct Valuations {
    /// `(log t, log |z|)` at the samples.
    samples: Vec<(f64, f64)>,
    /// Valuation estimates between consecutive samples.
    estimates: Vec<f64>,
}

impl Valuations {
    /// Forget every sample (a new path).
    pub fn clear(&mut self) {
        self.samples.clear();
        self.estimates.clear();
    }

    /// Record the path at `t = 1 - s` with norm `norm`, if `t` is half a decade below the last
    /// sample.
    pub fn record(&mut self, t: f64, norm: f64) {
        if t <= 0.0 || norm <= 0.0 || !norm.is_finite() {
            return;
        }
        let (lt, lz) = (t.ln(), norm.ln());
        match self.samples.last() {
            Some(&(pt, pz)) if pt - lt >= SAMPLE_STEP => {
                self.estimates.push((lz - pz) / (lt - pt));
                self.samples.push((lt, lz));
            }
            None => self.samples.push((lt, lz)),
            _ => {}
        }
    }

    /// The latest valuation estimate of the norm, if there are two samples.
    pub fn latest(&self) -> Option<f64> {
        self.estimates.last().copied()
    }

    /// The ratio of the last sampled norm to the first (1 without samples).
    pub fn growth(&self) -> f64 {
        match (self.samples.first(), self.samples.last()) {
            (Some(a), Some(b)) => (b.1 - a.1).exp(),
            _ => 1.0,
        }
    }

    /// Whether the last four estimates are all clearly negative and agree with each other, and
    /// the norm has grown a hundredfold since the first sample: the path diverges.
    pub fn diverging(&self) -> bool {
        if self.estimates.len() < RUN || self.growth() < PROOF_GROWTH {
            return false;
        }
        let run = &self.estimates[self.estimates.len() - RUN..];
        run.iter().all(|&v| v <= NEGATIVE)
            && run
                .windows(2)
                .all(|w| (w[1] - w[0]).abs() <= AGREEMENT * w[1].abs())
    }

    /// Whether the norm grew over the last two estimates with clearly negative valuations, and
    /// tenfold since the first sample: the weaker evidence used when a path stalls before
    /// [`Valuations::diverging`] is proven and Newton's method does not converge at its end.
    pub fn growing(&self) -> bool {
        self.growth() >= WEAK_GROWTH
            && self.estimates.len() >= 2
            && self.estimates[self.estimates.len() - 2..]
                .iter()
                .all(|&v| v <= NEGATIVE)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sampled(f: impl Fn(f64) -> f64) -> Valuations {
        let mut v = Valuations::default();
        let mut t: f64 = 0.1;
        while t > 1e-12 {
            v.record(t, f(t));
            t *= 0.8;
        }
        v
    }

    #[test]
    fn slow_divergence_is_detected() {
        let v = sampled(|t| 3.0 * t.powf(-0.2) + 1.0);
        assert!(v.diverging() && v.growing());
        assert!((v.latest().unwrap() + 0.2).abs() < 0.01);
    }

    #[test]
    fn convergence_to_a_finite_point_is_not_divergence() {
        // |z*| = 5 approached from below like t^(1/3) (a triple root).
        let v = sampled(|t| 5.0 - 4.0 * t.powf(1.0 / 3.0));
        assert!(!v.diverging());
        assert!(!v.growing());
        let w = sampled(|t| 2.0 + t);
        assert!(!w.diverging());
        // A norm growing steadily but only by three quarters over eleven decades, as seen on a
        // path that ends at a finite point: no divergence.
        let u = sampled(|t| 5.0 * (t / 0.1).powf(-0.022));
        assert!(!u.diverging() && !u.growing());
    }
}

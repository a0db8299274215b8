//! The endgame near `s = 1`: divergence detection from the growth rate of the path
//! ([`Valuations`]) and the power-series extrapolation of its endpoint ([`PowerSeries`]).
//!
//! Near the end of a path, with `t = 1 - s`, a solution path behaves like a Puiseux series
//! `z(t) ~ a t^(v)` in each coordinate. A path that converges has every valuation `v >= 0`; a path
//! that diverges has a coordinate with `v < 0`, so its norm grows like `t^v`. The norm is sampled
//! every half decade of `t`, and the local valuation estimate
//! `v ~ (log|z(t_k)| - log|z(t_(k-1))|) / (log t_k - log t_(k-1))` decides: a run of clearly
//! negative, mutually consistent estimates means the path goes to infinity, however slowly (a
//! growth like `t^(-1/5)` reaches only `|z| ~ 100` at `t = 1e-9`, long after a plain norm bound
//! would have caught it).

use crate::linalg::C64;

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

/// Estimates in a row, one per half decade of `t`, that make a steady valuation.
pub const STEADY_RUN: usize = 4;

/// A steady valuation is at most this.
pub const STEADY: f64 = -0.1;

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
    /// tenfold since the first sample; or the last [`STEADY_RUN`] estimates (two decades of `t`)
    /// are at most [`STEADY`], each at most the one before, the last two agreeing, as for a path
    /// that diverges like `t^(-1/4)` and has grown only fivefold by `t = 1e-7`. This is the
    /// weaker evidence used when a path stalls before [`Valuations::diverging`] is proven and
    /// Newton's method does not converge at its end. A path that converges has estimates that
    /// go to 0 as its norm settles.
    pub fn growing(&self) -> bool {
        let e = &self.estimates;
        let recent = e.len() >= 2 && e[e.len() - 2..].iter().all(|&v| v <= NEGATIVE);
        if recent && self.growth() >= WEAK_GROWTH {
            return true;
        }
        if e.len() < STEADY_RUN {
            return false;
        }
        let run = &e[e.len() - STEADY_RUN..];
        let last = run[STEADY_RUN - 1];
        run.iter().all(|&v| v <= STEADY)
            && run.windows(2).all(|w| w[1] <= w[0])
            && (last - run[STEADY_RUN - 2]).abs() <= AGREEMENT * last.abs()
    }
}

/// Each power-series sample is at most this fraction of the previous one's `t`.
const SERIES_RATIO: f64 = 0.5;

/// Samples kept by [`PowerSeries`].
const SERIES_SAMPLES: usize = 4;

/// Largest winding number tried by [`PowerSeries::predict`].
pub const MAX_WINDING: usize = 4;

/// The power-series endgame: samples of a path `z(t)`, `t = 1 - s`, with their derivatives, at
/// geometrically decreasing `t` near `s = 1`.
///
/// A path that ends at a point of multiplicity `> 1` is not analytic in `t` there, but it is in
/// `sigma = t^(1/c)` for its winding number `c` (a Puiseux series), so a cubic Hermite
/// interpolant in `sigma` through two samples extrapolates it to `sigma = 0`. With the wrong
/// `c` the extrapolations of successive sample pairs keep moving; with the right one they
/// converge like `sigma^4`. [`PowerSeries::predict`] tries `c = 1..=MAX_WINDING` and keeps the
/// one whose last two extrapolations agree best.
#[derive(Debug, Clone, Default)]
pub struct PowerSeries {
    /// `(t, z, dz/dt)`, oldest first.
    samples: Vec<(f64, Vec<C64>, Vec<C64>)>,
}

/// An extrapolated endpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// The endpoint.
    pub z: Vec<C64>,
    /// The winding number whose extrapolations agree best.
    pub winding: usize,
    /// Relative difference of the last two extrapolations.
    pub error: f64,
}

impl PowerSeries {
    /// Forget every sample (a new path).
    pub fn clear(&mut self) {
        self.samples.clear();
    }

    /// Record the path at `t = 1 - s` with its point `z` and its tangent `dz/ds`, if `t` is at
    /// most half the last sample's.
    pub fn record(&mut self, t: f64, z: &[C64], dz_ds: &[C64]) {
        if t <= 0.0 || self.samples.last().is_some_and(|l| t > SERIES_RATIO * l.0) {
            return;
        }
        if self.samples.len() == SERIES_SAMPLES {
            self.samples.remove(0);
        }
        self.samples
            .push((t, z.to_vec(), dz_ds.iter().map(|v| -v).collect()));
    }

    /// The extrapolated endpoint, if there are three samples.
    pub fn predict(&self) -> Option<Prediction> {
        let k = self.samples.len();
        if k < 3 {
            return None;
        }
        let (a, b, c) = (
            &self.samples[k - 3],
            &self.samples[k - 2],
            &self.samples[k - 1],
        );
        (1..=MAX_WINDING)
            .map(|w| {
                let older = extrapolate(a, b, w);
                let newer = extrapolate(b, c, w);
                let size = newer.iter().map(|v| v.norm()).fold(1.0, f64::max);
                let error = older
                    .iter()
                    .zip(&newer)
                    .map(|(x, y)| (x - y).norm())
                    .fold(0.0, f64::max)
                    / size;
                Prediction {
                    z: newer,
                    winding: w,
                    error,
                }
            })
            .filter(|p| p.error.is_finite())
            .min_by(|p, q| p.error.total_cmp(&q.error))
    }
}

/// The cubic Hermite interpolant in `sigma = t^(1/w)` through the samples `p` and `q` (values
/// and `t`-derivatives), at `sigma = 0`.
fn extrapolate(p: &(f64, Vec<C64>, Vec<C64>), q: &(f64, Vec<C64>, Vec<C64>), w: usize) -> Vec<C64> {
    let wf = w as f64;
    let (sp, sq) = (p.0.powf(1.0 / wf), q.0.powf(1.0 / wf));
    // dz/dsigma = dz/dt * w sigma^(w - 1).
    let (fp, fq) = (wf * sp.powi(w as i32 - 1), wf * sq.powi(w as i32 - 1));
    let h = sp - sq;
    // Hermite basis on [sq, sp] (u = 0 at q, u = 1 at p), at sigma = 0.
    let u = -sq / h;
    let (u2, u3) = (u * u, u * u * u);
    let h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    let h10 = u3 - 2.0 * u2 + u;
    let h01 = -2.0 * u3 + 3.0 * u2;
    let h11 = u3 - u2;
    (0..q.1.len())
        .map(|i| q.1[i] * h00 + q.2[i] * (fq * h * h10) + p.1[i] * h01 + p.2[i] * (fp * h * h11))
        .collect()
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

    #[test]
    fn a_steady_negative_valuation_is_growth_however_slight_the_growth() {
        // A path going to infinity like t^(-1/4) behind a constant, seen from t = 0.1 to 1e-7:
        // it has grown sevenfold when it stalls.
        let mut v = Valuations::default();
        let mut t: f64 = 0.1;
        while t > 1e-7 {
            v.record(t, 2.0 + 0.3 * t.powf(-0.25));
            t *= 0.8;
        }
        assert!(v.growth() < WEAK_GROWTH);
        assert!(!v.diverging());
        assert!(v.growing());
    }
}

#[cfg(test)]
mod series_tests {
    use super::*;

    /// Samples of `z(t) = z0 + a t^(1/w) + b t^(2/w)` at halving `t`.
    fn sampled(w: f64, z0: C64, a: C64, b: C64) -> PowerSeries {
        let mut series = PowerSeries::default();
        let mut t: f64 = 0.05;
        while t > 1e-8 {
            let z = z0 + a * t.powf(1.0 / w) + b * t.powf(2.0 / w);
            let dzdt =
                a * (1.0 / w) * t.powf(1.0 / w - 1.0) + b * (2.0 / w) * t.powf(2.0 / w - 1.0);
            // record takes dz/ds = -dz/dt.
            series.record(t, &[z], &[-dzdt]);
            t *= 0.5;
        }
        series
    }

    #[test]
    fn the_winding_number_and_the_endpoint_of_a_puiseux_path_are_found() {
        let z0 = C64::new(0.3, -0.7);
        for w in 1..=MAX_WINDING {
            let s = sampled(w as f64, z0, C64::new(1.0, 0.5), C64::new(-0.4, 0.2));
            let p = s.predict().unwrap();
            assert_eq!(p.winding, w, "winding number {w}");
            assert!((p.z[0] - z0).norm() < 1e-6, "w {w}: {:?}", p.z[0]);
            assert!(p.error < 1e-5);
        }
    }

    #[test]
    fn fewer_than_three_samples_predict_nothing() {
        let mut s = PowerSeries::default();
        s.record(0.1, &[C64::new(1.0, 0.0)], &[C64::new(1.0, 0.0)]);
        // Too close to the last sample: not recorded.
        s.record(0.09, &[C64::new(1.0, 0.0)], &[C64::new(1.0, 0.0)]);
        s.record(0.05, &[C64::new(1.0, 0.0)], &[C64::new(1.0, 0.0)]);
        assert!(s.predict().is_none());
    }
}

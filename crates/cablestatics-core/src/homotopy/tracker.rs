//! Predictor-corrector path tracking of `H(z, s) = 0` from `s = 0` to `s = 1`.
//!
//! One step from `(z, s)` with step size `h`, to `t = s + h`:
//!
//! 1. **Predictor**: a Hermite interpolant through the last three accepted points and their
//!    tangents `dz/ds = -H_z^{-1} H_s`, evaluated at `t`; on the first steps, with fewer points,
//!    one of lower order, or an Euler step. By default ([`Predictor::Rational`]) each coordinate
//!    is interpolated by a rational function with one pole (see [`Predictor`]), which follows a
//!    path that passes near infinity, where a polynomial needs many small steps; otherwise by the
//!    Hermite polynomial (degree 5). Either has a local error of order `h^6` and costs no
//!    evaluation beyond the tangents.
//! 2. **Corrector**: simplified Newton on `H(., t)` from the prediction, with the Jacobian
//!    evaluated and factored once, at the prediction. The step is accepted when a correction falls
//!    below `corrector_tolerance` and the corrections contract at least by `max_contraction`
//!    (Newton is in its convergence regime and stays on the path it started near). Otherwise the
//!    step is rejected.
//! 3. **Tangent** at the accepted point, from a new factorisation there (the Jacobian of the
//!    prediction is not accurate enough: the tangent's error would make the predictor's error
//!    linear in `h`).
//! 4. **Step control**: the first correction measures the predictor's error. The next step is
//!    scaled by `(predictor_error / error)^(1/p)` for a predictor of order `p`, at most doubled,
//!    and halved or more on a rejection; it is also kept small enough that the next contraction
//!    stays below a quarter of `max_contraction`. Norms are weighted per coordinate by
//!    `1 / max(1, |z_i|)`.
//!
//! Near `s = 1` the path's norm is sampled every half decade of `1 - s` (see
//! [`super::endgame::Valuations`]): a run of consistent negative valuations proves divergence
//! ([`PathStatus::AtInfinity`]), as does a norm above `max_norm`. A path whose step size falls
//! below `min_step`, or that covers almost none of the rest of the segment over `progress_window`
//! steps, fails, except in the endgame zone `1 - s < endgame_zone`, where its endpoint is
//! classified directly: Newton's method at `s = 1` from the last point; if that does not converge,
//! or converges to a singular point, while the norm was growing (weaker evidence of divergence),
//! the path is at infinity. Every path that reaches `s = 1` is refined by Newton's method on the
//! target system and classified by the condition number of `H_z` there ([`PathStatus::Singular`]
//! above `singular_condition`). A path that ends (by tracking or by stalling within `stall_end` of
//! `s = 1`) where Newton's method converges only slowly, at a point where `H(., 1)` nearly vanishes
//! and `H_z` is ill conditioned (above `stall_singular_condition`), is singular as well: Newton's
//! method converges linearly to a singular root. Before that verdict, where the homotopy can
//! evaluate its target system in double-double precision
//! ([`super::Homotopy::target_value_extended`]), Newton's method is run again with that residual:
//! an ill-conditioned regular root (condition number 1e8 to 1e12, where double precision stalls
//! at `cond eps`) then converges fast and is a success, while at a multiple root the convergence
//! stays linear. The tracker is deterministic.

use super::endgame::{PowerSeries, Valuations};
use super::linear::Lu;
use super::predictor::predict;
use super::status::{FailReason, PathResult, PathStatus};
use super::{max_norm, norm, Homotopy};
use crate::linalg::C64;

/// Tuning of the [`Tracker`]. Norms are relative to `max(1, |z_i|)` per coordinate, so the
/// unknowns should be scaled to order one (see [`crate::systems::Scaling`]).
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
    /// Wanted relative size of the predictor's error (the first Newton correction); the step size
    /// is adapted to it.
    pub predictor_error: f64,
    /// Largest relative predictor error accepted; a larger first correction rejects the step.
    pub max_predictor_error: f64,
    /// Relative size of the error left after the corrector (estimated from the last correction
    /// and the contraction) for a step to be accepted. The accepted points only feed the
    /// predictor (their error enters its error, which is kept about a thousand times larger),
    /// and the endpoint is refined by Newton's method at `s = 1`, so `1e-6` is enough.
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
    /// `1 - s` below which the norm of the path is sampled for divergence.
    pub endgame_start: f64,
    /// Near `s = 1`, the width of the zone where a stalled path goes to its endpoint directly.
    pub endgame_zone: f64,
    /// Condition number of `H_z` above which an endpoint is singular.
    pub singular_condition: f64,
    /// A path that stalls within `stall_end` of `s = 1`, at a point where `H(., 1)` is small
    /// (below `1e-4` relative to the point's size) and `H_z` has a condition number above
    /// `stall_singular_condition`, has converged as far as double precision takes it towards a
    /// singular endpoint: Newton's method converges only slowly there, so it is
    /// [`PathStatus::Singular`], not failed.
    pub stall_end: f64,
    /// See `stall_end`.
    pub stall_singular_condition: f64,
    /// In the endgame, norm above which a stalled path is declared at infinity.
    pub endgame_max_norm: f64,
    /// Whether a run of negative valuation estimates ends the path as diverging (see the module
    /// documentation). Without it, only `max_norm`, or a stall near `s = 1`, does.
    pub valuation_divergence: bool,
    /// Whether an endpoint at a pole of the system ([`super::Homotopy::pole_distance`]) ends the
    /// path at infinity. Off for systems whose solution curves reach the poles (a platform free
    /// to turn about a line: its complex rotations approach `e . e = 0`).
    pub poles: bool,
    /// The predictor's interpolant.
    pub predictor: Predictor,
    /// A path that covers less than `min_progress` of the rest of the segment, `1 - s`, in
    /// `progress_window` steps (accepted plus rejected) fails ([`FailReason::NoProgress`]),
    /// away from the endgame zone: it is crawling with tiny steps (typically past a point
    /// where it nearly goes to infinity), and the step budget would only run out later. Its
    /// retries take another route (see [`super::solve_from_start`]).
    pub progress_window: usize,
    /// See `progress_window`.
    pub min_progress: f64,
}

/// The interpolant of the predictor, through the last `k` accepted points with their tangents
/// (`2 k` conditions per coordinate).
///
/// Rational interpolation pays off where the path nearly goes to infinity: there a coordinate
/// behaves like `c / (s - s*)` with `s*` just off the real axis, a polynomial needs steps much
/// smaller than `|s - s*|`, and a function with one pole follows it. On the 3-3 and 4-4
/// systems of the paper's Table III and IV robots it takes 22 to 27 % fewer accepted steps than
/// the polynomial (`docs/benchmarks.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Predictor {
    /// The Hermite polynomial, of degree `2 k - 1`.
    Polynomial,
    /// Per coordinate, the rational Hermite interpolant `P / Q` with `deg P = 2 k - 2` and
    /// `Q(t) = 1 + q (t - s_k)` (`s_k` the newest node), in its linearised form: `P - f Q` has a
    /// double zero at every node. Then `P` is the Hermite interpolant of `f Q`, whose leading
    /// divided difference must vanish: `q = -D[f] / D[(t - s_k) f]`. Where that quotient is not
    /// defined or `Q(t)` vanishes, the coordinate falls back to the polynomial.
    ///
    /// Where the path is hard (steps far below the radius of convergence, an ill-conditioned
    /// Jacobian), the pole estimate is poor; so after a rejected step the next three attempts
    /// use the polynomial. Without that, paths of the gallery's RoboCrane-like robot fail that
    /// the polynomial tracks.
    Rational,
}

impl Default for TrackerOptions {
    fn default() -> Self {
        TrackerOptions {
            initial_step: 0.01,
            max_step: 0.1,
            min_step: 1e-14,
            max_steps: 1_500,
            predictor_error: 3e-3,
            max_predictor_error: 5e-2,
            corrector_tolerance: 1e-6,
            max_corrector_iterations: 3,
            max_contraction: 0.25,
            noise_tolerance: 1e-5,
            max_norm: 1e8,
            endgame_start: 0.1,
            endgame_zone: 1e-3,
            singular_condition: 1e12,
            stall_end: 1e-9,
            stall_singular_condition: 1e6,
            endgame_max_norm: 1e5,
            valuation_divergence: true,
            poles: true,
            predictor: Predictor::Rational,
            progress_window: 100,
            min_progress: 1e-2,
        }
    }
}

impl TrackerOptions {
    /// The options of a re-tracking: steps ten times smaller, a hundred times smaller predictor
    /// errors, a four times larger step budget and progress window, a corrector tolerance of at
    /// most `1e-8` and the polynomial predictor (a re-tracking should not repeat the first
    /// one's choices).
    pub fn careful(&self) -> TrackerOptions {
        let mut c = self.clone();
        c.progress_window *= 4;
        c.predictor = Predictor::Polynomial;
        c.corrector_tolerance = c.corrector_tolerance.min(1e-8);
        c.max_step /= 10.0;
        c.initial_step = c.initial_step.min(c.max_step);
        c.predictor_error /= 100.0;
        c.max_predictor_error /= 100.0;
        c.max_steps *= 4;
        c
    }
}

/// A path tracker for one homotopy, with its scratch buffers. Reuse it for many paths.
pub struct Tracker<'a, H: Homotopy> {
    pub(super) homotopy: &'a H,
    pub(super) options: TrackerOptions,
    pub(super) n: usize,
    pub(super) lu: Lu,
    pub(super) value: Vec<C64>,
    weights: Vec<f64>,
    pub(super) valuations: Valuations,
    pub(super) series: PowerSeries,
}

/// An accepted point of a path with its tangent.
#[derive(Clone)]
pub(super) struct Node {
    pub(super) s: f64,
    pub(super) z: Vec<C64>,
    pub(super) dz: Vec<C64>,
}

/// Accepted points the predictor interpolates (the newest included).
pub(super) const HISTORY: usize = 3;

/// Attempts that use the polynomial predictor after a rejected rational prediction (see
/// [`Predictor::Rational`]).
const POLYNOMIAL_AFTER_REJECTION: usize = 3;

/// Outcome of the corrector.
enum Correction {
    /// Converged; `error` is the relative size of the first correction and `contraction` the
    /// ratio of the second to the first (0 if one correction sufficed).
    Converged { error: f64, contraction: f64 },
    /// Did not converge or did not contract; `error` as above when known.
    Rejected { error: Option<f64> },
}

impl<'a, H: Homotopy> Tracker<'a, H> {
    /// A tracker for `homotopy`.
    pub fn new(homotopy: &'a H, options: TrackerOptions) -> Self {
        let n = homotopy.dim();
        Tracker {
            homotopy,
            options,
            n,
            lu: Lu::new(n),
            value: vec![C64::new(0.0, 0.0); n],
            weights: vec![1.0; n],
            valuations: Valuations::default(),
            series: PowerSeries::default(),
        }
    }

    /// The options in use.
    pub fn options(&self) -> &TrackerOptions {
        &self.options
    }

    /// Evaluate and factor `H_z(z, s)`; `false` if it is singular.
    pub(super) fn factor_at(&mut self, z: &[C64], s: f64) -> bool {
        self.homotopy
            .value_and_jacobian(z, s, &mut self.value, self.lu.matrix_mut());
        self.lu.factor()
    }

    /// The tangent `-H_z^{-1} H_s` at `(z, s)` into `out`, with the current factorisation.
    fn tangent(&mut self, z: &[C64], s: f64, out: &mut [C64]) -> bool {
        self.homotopy.derivative_s(z, s, out);
        for v in out.iter_mut() {
            *v = -*v;
        }
        self.lu.solve(out);
        out.iter().all(|v| v.re.is_finite() && v.im.is_finite())
    }

    /// Weighted norm of a correction, with the weights of the current prediction.
    fn weighted(&self, dz: &[C64]) -> f64 {
        dz.iter()
            .zip(&self.weights)
            .map(|(v, w)| (v * w).norm_sqr())
            .sum::<f64>()
            .sqrt()
    }

    /// Simplified Newton at `t` from `z` (updated in place), with the Jacobian factored once at
    /// the prediction.
    fn correct(&mut self, z: &mut [C64], t: f64) -> Correction {
        for (w, v) in self.weights.iter_mut().zip(z.iter()) {
            // (The modulus by `norm_sqr`: `norm` calls `hypot`, which is several times slower.)
            *w = 1.0 / v.norm_sqr().sqrt().max(1.0);
        }
        if !self.factor_at(z, t) {
            return Correction::Rejected { error: None };
        }
        let opts = &self.options;
        let (tol, max_it, max_c) = (
            opts.corrector_tolerance,
            opts.max_corrector_iterations,
            opts.max_contraction,
        );
        let mut dz = std::mem::take(&mut self.value);
        let mut first = None;
        let mut previous = f64::INFINITY;
        let mut contraction = 0.0;
        let mut outcome = Correction::Rejected { error: None };
        for it in 0..max_it {
            if it > 0 {
                self.homotopy.value(z, t, &mut dz);
            }
            for v in dz.iter_mut() {
                *v = -*v;
            }
            self.lu.solve(&mut dz);
            let d = self.weighted(&dz);
            if !d.is_finite() {
                break;
            }
            if it == 0 {
                first = Some(d);
                if d > self.options.max_predictor_error {
                    break;
                }
            } else if d > max_c * previous && d > tol {
                // Not contracting: a failure, unless the previous correction was already at the
                // rounding-error floor of an ill-conditioned Jacobian (then `z` is as good as it
                // gets).
                if previous <= opts.noise_tolerance {
                    outcome = Correction::Converged {
                        error: first.unwrap_or(previous),
                        contraction,
                    };
                }
                break;
            }
            for (zi, di) in z.iter_mut().zip(dz.iter()) {
                *zi += *di;
            }
            if it == 1 {
                contraction = d / previous;
            }
            // Simplified Newton converges linearly: after this correction the error is about
            // `contraction * d`.
            let remaining = if it == 0 { d } else { d * (d / previous) };
            if remaining <= tol {
                outcome = Correction::Converged {
                    error: first.unwrap_or(d),
                    contraction,
                };
                break;
            }
            previous = d;
        }
        self.value = dz;
        match outcome {
            Correction::Rejected { .. } => Correction::Rejected { error: first },
            c => c,
        }
    }

    /// Step size factor for a predictor error `error` (relative) of a predictor of local error
    /// `O(h^order)`: `(target / error)^(1 / order)`, damped, within `[lo, hi]`.
    fn step_factor(&self, error: f64, order: usize, lo: f64, hi: f64) -> f64 {
        let f = 0.8 * (self.options.predictor_error / error.max(1e-300)).powf(1.0 / order as f64);
        f.clamp(lo, hi)
    }

    /// Track the path starting at `start` (a solution of `H(., 0) = 0`).
    pub fn track(&mut self, start: &[C64]) -> PathResult {
        assert_eq!(start.len(), self.n, "start point has the wrong dimension");
        let opts = self.options.clone();
        self.valuations.clear();
        self.series.clear();
        let zero = C64::new(0.0, 0.0);
        let mut dz = vec![zero; self.n];
        if !self.factor_at(start, 0.0) || !self.tangent(start, 0.0, &mut dz) {
            return self.result(
                start.to_vec(),
                0.0,
                PathStatus::Failed(FailReason::SingularJacobian { s: 0.0 }),
                0,
                0,
            );
        }
        // The accepted points the predictor uses, oldest first, newest last, at most `HISTORY`.
        let mut nodes: Vec<Node> = Vec::with_capacity(HISTORY);
        nodes.push(Node {
            s: 0.0,
            z: start.to_vec(),
            dz: dz.clone(),
        });
        // The buffer of the next prediction (reused from the node that leaves the history).
        let mut z = vec![zero; self.n];
        let mut h = opts.initial_step;
        let (mut steps, mut rejected) = (0usize, 0usize);
        // Where the path was at the start of the current progress window.
        let mut window_start = 0.0;
        // Attempts left that use the polynomial predictor after a rejected rational one.
        let mut cooldown = 0usize;
        loop {
            let s = nodes.last().expect("never empty").s;
            if s >= 1.0 {
                break;
            }
            if steps + rejected >= opts.max_steps {
                let last = nodes.pop().expect("never empty");
                return self.stalled(last.z, s, steps, rejected, FailReason::TooManySteps { s });
            }
            if opts.progress_window > 0
                && steps + rejected > 0
                && (steps + rejected) % opts.progress_window == 0
            {
                if s - window_start < opts.min_progress * (1.0 - window_start)
                    && 1.0 - s >= opts.endgame_zone
                {
                    let last = nodes.pop().expect("never empty");
                    return self.stalled(last.z, s, steps, rejected, FailReason::NoProgress { s });
                }
                window_start = s;
            }
            let t = if 1.0 - s <= h * (1.0 + 1e-12) {
                1.0
            } else {
                s + h
            };
            let predictor = if cooldown > 0 {
                cooldown -= 1;
                Predictor::Polynomial
            } else {
                opts.predictor
            };
            predict(&nodes, predictor, t, &mut z);
            let order = 2 * nodes.len();
            match self.correct(&mut z, t) {
                Correction::Converged { error, contraction } => {
                    if !self.factor_at(&z, t) || !self.tangent(&z, t, &mut dz) {
                        let last = nodes.pop().expect("never empty");
                        return self.stalled(
                            last.z,
                            s,
                            steps,
                            rejected,
                            FailReason::SingularJacobian { s },
                        );
                    }
                    steps += 1;
                    // The new point joins the history; the oldest leaves it once it is full,
                    // and its value buffer becomes the next prediction's.
                    let mut node = if nodes.len() >= HISTORY {
                        nodes.remove(0)
                    } else {
                        Node {
                            s: 0.0,
                            z: vec![zero; self.n],
                            dz: vec![zero; self.n],
                        }
                    };
                    node.s = t;
                    std::mem::swap(&mut node.z, &mut z);
                    node.dz.copy_from_slice(&dz);
                    nodes.push(node);
                    let last = nodes.last().expect("just pushed");
                    let size = norm(&last.z);
                    let mut diverged = size > opts.max_norm;
                    if !diverged && 1.0 - t < opts.endgame_start {
                        self.valuations.record(1.0 - t, size);
                        self.series.record(1.0 - t, &last.z, &last.dz);
                        diverged = opts.valuation_divergence && self.valuations.diverging();
                    }
                    if diverged {
                        let last = nodes.pop().expect("never empty");
                        return self.result(last.z, t, PathStatus::AtInfinity, steps, rejected);
                    }
                    let f = self.step_factor(error, order, 0.5, 2.0);
                    // Keep the next contraction (about proportional to the predictor's error)
                    // below a quarter of the limit.
                    let g = if contraction > 0.0 {
                        (0.25 * opts.max_contraction / contraction)
                            .powf(1.0 / order as f64)
                            .clamp(0.5, 2.0)
                    } else {
                        2.0
                    };
                    h = ((t - s) * f.min(g)).min(opts.max_step);
                }
                Correction::Rejected { error } => {
                    rejected += 1;
                    if predictor == Predictor::Rational {
                        cooldown = POLYNOMIAL_AFTER_REJECTION;
                    }
                    let factor = error.map_or(0.5, |e| self.step_factor(e, order, 0.1, 0.5));
                    h = (t - s) * factor;
                    if h < opts.min_step {
                        let last = nodes.pop().expect("never empty");
                        return self.stalled(
                            last.z,
                            s,
                            steps,
                            rejected,
                            FailReason::MinStepSize { s },
                        );
                    }
                }
            }
        }
        let last = nodes.pop().expect("never empty");
        self.endpoint(last.z, steps, rejected, None)
    }

    pub(super) fn result(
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
            winding_number: 1,
        }
    }
}

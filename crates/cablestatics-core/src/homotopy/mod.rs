//! Numerical continuation, generic over the system: a path tracker for homotopies `H(z, s) = 0`,
//! `s` from 0 to 1, the parameter homotopies of any parameterised system with their retries, and
//! the monodromy solver that computes the stored start systems ([`crate::start`]).
//!
//! - [`Homotopy`]: what the tracker needs from a homotopy (value, Jacobian, `s`-derivative);
//! - [`tracker::Tracker`]: adaptive predictor-corrector tracking with an endgame at `s = 1`;
//! - [`track_paths`]: many paths, with a guard against path jumping;
//! - [`parameter`]: [`ParameterPoint`], a point of a system's parameter space, its straight-line
//!   [`ParameterHomotopy`] and the complete solve with retries ([`solve_from_start`]);
//! - [`status`]: [`PathStatus`] and [`PathResult`], one per path;
//! - every tracking of many paths takes a [`RunContext`]: it is checked before each path starts
//!   and counts the paths tracked;
//! - [`monodromy`]: seeded generation of a generic parameter point and all its solutions.
//!
//! Everything here is deterministic: the tracker uses no randomness, and the monodromy solver draws
//! from a ChaCha generator seeded by the caller.

pub mod arc;
pub mod endgame;
mod endpoint;
pub mod linear;
pub mod monodromy;
pub mod parameter;
mod predictor;
pub mod status;
pub mod tracker;
pub mod warm;

use nalgebra::DMatrix;
use rayon::prelude::*;

pub use linear::{solve_in_place, Lu};
pub use parameter::{solve_from_start, ParameterHomotopy, ParameterPoint, Retries};
pub use status::{FailReason, PathCounts, PathResult, PathStatus};
pub use tracker::{Predictor, Tracker, TrackerOptions};

use crate::double_double::DdComplex;
use crate::linalg::C64;
use crate::run::RunContext;

/// A square homotopy `H(z, s)`, holomorphic in `z`, for real `s` in `[0, 1]`.
pub trait Homotopy {
    /// Number of unknowns (and of equations).
    fn dim(&self) -> usize;
    /// `H(z, s)` into `out`.
    fn value(&self, z: &[C64], s: f64, out: &mut [C64]);
    /// `H(z, s)` into `out` and `dH/dz` into `jac`.
    fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>);
    /// `dH/ds (z, s)` into `out`.
    fn derivative_s(&self, z: &[C64], s: f64, out: &mut [C64]);
    /// How far `z` is from the poles of a rational homotopy, relative: near 0 on them, 1 far
    /// from them. The m-m and inverse systems divide by `e . e`; their measure is
    /// `|e . e| / |e|^2` ([`crate::systems::mm::quaternion_isotropy`]). A path that ends
    /// within [`POLE_TOL`] of a pole ends at no solution: it is [`PathStatus::AtInfinity`].
    fn pole_distance(&self, _z: &[C64]) -> f64 {
        1.0
    }
    /// The target system `H(z, 1)` at a double-double point, evaluated in double-double
    /// arithmetic and rounded into `out`, for refining ill-conditioned endpoints beyond double
    /// precision ([`crate::double_double`]); `false` (and `out` untouched) where the homotopy
    /// has no such evaluation.
    fn target_value_extended(&self, _z: &[DdComplex], _out: &mut [C64]) -> bool {
        false
    }
}

/// Points closer than this to a pole of the system ([`Homotopy::pole_distance`]) are not
/// solutions.
pub const POLE_TOL: f64 = 1e-6;

/// Euclidean norm of a complex vector.
pub(crate) fn norm(v: &[C64]) -> f64 {
    v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt()
}

/// Largest modulus of a complex vector.
pub(crate) fn max_norm(v: &[C64]) -> f64 {
    v.iter().map(|c| c.norm()).fold(0.0, f64::max)
}

/// Whether two points agree to `tol` relative to their size (`|a - b| <= tol * max(1, |a|)`).
pub fn same_point(a: &[C64], b: &[C64], tol: f64) -> bool {
    let d = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm_sqr())
        .sum::<f64>()
        .sqrt();
    d <= tol * norm(a).max(1.0)
}

/// Track every start point of `starts` with `options`, then guard against path jumping: when two
/// paths end at the same nonsingular endpoint (one of them jumped), both are tracked again with
/// [`TrackerOptions::careful`] options (applied twice in the second round), up to twice. One
/// result per start, in order.
///
/// Each start point's first tracking counts one step of `run` ([`RunContext::advance`]). No path
/// starts once `run` is stopped: such a path gets [`PathStatus::Untracked`], and so does a path
/// whose re-tracking against path jumping could not start (its first endpoint is not trusted).
///
/// Paths are tracked in parallel on the current rayon thread pool; every path is tracked by its
/// own deterministic tracker, so the results do not depend on the number of threads.
pub fn track_paths<H: Homotopy + Sync>(
    homotopy: &H,
    starts: &[Vec<C64>],
    options: &TrackerOptions,
    run: &RunContext,
) -> Vec<PathResult> {
    let mut results: Vec<PathResult> = starts
        .par_iter()
        .map_init(
            || Tracker::new(homotopy, options.clone()),
            |tracker, z| {
                if run.is_stopped() {
                    return PathResult::untracked(z);
                }
                let r = tracker.track(z);
                run.advance();
                r
            },
        )
        .collect();
    let mut careful = options.clone();
    for _round in 0..2 {
        let clash = colliding_paths(&results);
        if clash.is_empty() {
            break;
        }
        careful = careful.careful();
        let again: Vec<PathResult> = clash
            .par_iter()
            .map_init(
                || Tracker::new(homotopy, careful.clone()),
                |tracker, &i| {
                    if run.is_stopped() {
                        PathResult::untracked(&starts[i])
                    } else {
                        tracker.track(&starts[i])
                    }
                },
            )
            .collect();
        for (i, r) in clash.into_iter().zip(again) {
            results[i] = r;
        }
    }
    results
}

/// Indices of successful paths whose endpoints coincide with another successful path's endpoint
/// ([`same_point`] to `1e-8`), in increasing order.
///
/// Two such endpoints differ by at most `1e-8 max(1, |z|)` in every coordinate, so after sorting
/// by the real part of the first coordinate only neighbours within that window are compared:
/// about `N log N` work instead of `N^2` for `N` paths.
pub fn colliding_paths(results: &[PathResult]) -> Vec<usize> {
    const TOL: f64 = 1e-8;
    let mut order: Vec<usize> = (0..results.len())
        .filter(|&i| results[i].is_success() && !results[i].endpoint.is_empty())
        .collect();
    let key = |i: usize| results[i].endpoint[0].re;
    order.sort_by(|&i, &j| key(i).total_cmp(&key(j)));
    let window = order
        .iter()
        .map(|&i| TOL * norm(&results[i].endpoint).max(1.0))
        .fold(0.0, f64::max);
    let mut hit = vec![false; results.len()];
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if key(j) - key(i) > window {
                break;
            }
            let (a, b) = (&results[i].endpoint, &results[j].endpoint);
            hit[i] |= same_point(a, b, TOL);
            hit[j] |= same_point(b, a, TOL);
        }
    }
    (0..results.len()).filter(|&i| hit[i]).collect()
}

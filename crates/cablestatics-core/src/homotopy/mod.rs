//! Numerical continuation: a path tracker for homotopies `H(z, s) = 0`, `s` from 0 to 1, and the
//! monodromy solver that computes the stored start systems of the parameter homotopies.
//!
//! - [`Homotopy`]: what the tracker needs from a homotopy (value, Jacobian, `s`-derivative);
//! - [`tracker::Tracker`]: adaptive predictor-corrector tracking with an endgame at `s = 1`;
//! - [`track_paths`]: many paths, with a guard against path jumping;
//! - [`status`]: [`PathStatus`] and [`PathResult`], one per path;
//! - [`monodromy`]: seeded generation of a generic parameter point and all its solutions.
//!
//! Everything here is deterministic: the tracker uses no randomness, and the monodromy solver draws
//! from a ChaCha generator seeded by the caller.

pub mod monodromy;
pub mod status;
pub mod tracker;

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::DMatrix;
use rayon::prelude::*;

pub use status::{FailReason, PathResult, PathStatus};
pub use tracker::{Tracker, TrackerOptions};

use crate::systems::mm::C64;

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
}

/// Solve `a y = b` in place by Gaussian elimination with partial pivoting: `b` becomes `y` and `a`
/// is overwritten by its LU factors. Returns `false` (leaving garbage) if a pivot is zero or not
/// finite.
pub fn solve_in_place(a: &mut DMatrix<C64>, b: &mut [C64]) -> bool {
    let n = b.len();
    assert!(a.nrows() == n && a.ncols() == n);
    // Column-major storage: entry (i, j) is data[j * n + i].
    let data = a.as_mut_slice();
    for k in 0..n {
        let col_k = k * n;
        let mut piv = k;
        let mut best = data[col_k + k].norm_sqr();
        for i in k + 1..n {
            let v = data[col_k + i].norm_sqr();
            if v > best {
                best = v;
                piv = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return false;
        }
        if piv != k {
            for j in 0..n {
                data.swap(j * n + k, j * n + piv);
            }
            b.swap(k, piv);
        }
        let inv = C64::new(1.0, 0.0) / data[col_k + k];
        for i in k + 1..n {
            data[col_k + i] *= inv;
        }
        let (left, right) = data.split_at_mut((k + 1) * n);
        let multipliers = &left[col_k + k + 1..col_k + n];
        for j in k + 1..n {
            let col = &mut right[(j - k - 1) * n..(j - k) * n];
            let akj = col[k];
            if akj == C64::new(0.0, 0.0) {
                continue;
            }
            for (x, l) in col[k + 1..].iter_mut().zip(multipliers) {
                *x -= l * akj;
            }
        }
        let bk = b[k];
        for (x, l) in b[k + 1..].iter_mut().zip(multipliers) {
            *x -= l * bk;
        }
    }
    for k in (0..n).rev() {
        let mut acc = b[k];
        for j in k + 1..n {
            acc -= data[j * n + k] * b[j];
        }
        b[k] = acc / data[k * n + k];
    }
    true
}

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
/// paths end at the same nonsingular endpoint (one of them jumped), both are tracked again with a
/// step size ten times smaller and a tighter corrector, up to twice. One result per start, in
/// order.
///
/// Paths are tracked in parallel on the current rayon thread pool; every path is tracked by its
/// own deterministic tracker, so the results do not depend on the number of threads.
pub fn track_paths<H: Homotopy + Sync>(
    homotopy: &H,
    starts: &[Vec<C64>],
    options: &TrackerOptions,
) -> Vec<PathResult> {
    track_paths_counted(homotopy, starts, options, None)
}

/// [`track_paths`], adding one to `counter` (if given) as each start point's first tracking ends.
pub fn track_paths_counted<H: Homotopy + Sync>(
    homotopy: &H,
    starts: &[Vec<C64>],
    options: &TrackerOptions,
    counter: Option<&AtomicUsize>,
) -> Vec<PathResult> {
    let mut results: Vec<PathResult> = starts
        .par_iter()
        .map_init(
            || Tracker::new(homotopy, options.clone()),
            |tracker, z| {
                let r = tracker.track(z);
                if let Some(c) = counter {
                    c.fetch_add(1, Ordering::Relaxed);
                }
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
        careful.max_step /= 10.0;
        careful.initial_step = careful.initial_step.min(careful.max_step);
        careful.max_steps *= 10;
        let again: Vec<PathResult> = clash
            .par_iter()
            .map_init(
                || Tracker::new(homotopy, careful.clone()),
                |tracker, &i| tracker.track(&starts[i]),
            )
            .collect();
        for (i, r) in clash.into_iter().zip(again) {
            results[i] = r;
        }
    }
    results
}

/// Indices of successful paths whose endpoints coincide with another successful path's endpoint.
pub fn colliding_paths(results: &[PathResult]) -> Vec<usize> {
    let mut out = Vec::new();
    for i in 0..results.len() {
        if !results[i].is_success() {
            continue;
        }
        let hit = (0..results.len()).any(|j| {
            j != i
                && results[j].is_success()
                && same_point(&results[i].endpoint, &results[j].endpoint, 1e-8)
        });
        if hit {
            out.push(i);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_elimination_solves() {
        let a = DMatrix::from_fn(4, 4, |i, j| {
            C64::new((i * 4 + j) as f64 % 7.0, (i + 2 * j) as f64 % 3.0 - 1.0)
        });
        let y = [
            C64::new(1.0, 2.0),
            C64::new(-1.0, 0.5),
            C64::new(0.0, 1.0),
            C64::new(3.0, 0.0),
        ];
        let b: Vec<C64> = (0..4)
            .map(|i| (0..4).map(|j| a[(i, j)] * y[j]).sum())
            .collect();
        let mut lu = a.clone();
        let mut x = b.clone();
        assert!(solve_in_place(&mut lu, &mut x));
        assert!(x.iter().zip(y).all(|(u, v)| (u - v).norm() < 1e-12));
    }
}

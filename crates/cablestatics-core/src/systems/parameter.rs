//! Parameterised polynomial systems `F(z; p)` and their straight-line parameter homotopies, with
//! the retry logic of a complete solve (detours, careful re-tracking, suspected divergent paths).
//!
//! The direct problem's m-m system ([`super::mm::MmParams`]) and the inverse problem's system
//! ([`crate::igp::system::IgpParams`]) both implement [`ParameterPoint`], so they share the
//! tracker, [`solve_until`] and the monodromy loops of [`crate::homotopy::monodromy`].

use std::sync::atomic::AtomicUsize;

use nalgebra::DMatrix;

use crate::homotopy::{
    norm, same_point, track_paths_until, Homotopy, PathResult, PathStatus, Stop, TrackerOptions,
};
use crate::systems::mm::C64;

/// A point `p` of the parameter space of a square system `F(z; p) = 0`, holomorphic in `z` and
/// in `p`. Points of one family have the same shape (the same number of unknowns and parameters).
pub trait ParameterPoint: Clone + Send + Sync {
    /// Number of unknowns (and of equations).
    fn dim(&self) -> usize;
    /// The parameters as a flat vector.
    fn to_flat(&self) -> Vec<C64>;
    /// A point of the same shape as `self` with the parameters `flat` (as [`Self::to_flat`]).
    fn with_flat(&self, flat: &[C64]) -> Self;
    /// `self + t * dir`.
    fn axpy(&self, t: C64, dir: &Self) -> Self;
    /// `F(z; p)` into `out`.
    fn residual(&self, z: &[C64], out: &mut [C64]);
    /// `F(z; p)` into `out` and `dF/dz` into `jac`.
    fn residual_and_jacobian(&self, z: &[C64], out: &mut [C64], jac: &mut DMatrix<C64>);
    /// `dF/dp (z; p) . dir` into `out`.
    fn parameter_derivative(&self, z: &[C64], dir: &Self, out: &mut [C64]);

    /// `self - other`, the direction from `other` to `self`.
    fn minus(&self, other: &Self) -> Self {
        self.axpy(C64::new(-1.0, 0.0), other)
    }
}

/// `H(z, s) = F(z; p0 + s (p1 - p0))`: a system along the segment from `start` to `target`.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterHomotopy<P> {
    start: P,
    target: P,
    direction: P,
}

impl<P: ParameterPoint> ParameterHomotopy<P> {
    /// The segment from `start` (`s = 0`) to `target` (`s = 1`).
    pub fn new(start: P, target: P) -> ParameterHomotopy<P> {
        let direction = target.minus(&start);
        ParameterHomotopy {
            start,
            target,
            direction,
        }
    }

    /// Parameters at `s` (exactly `target` at `s = 1`).
    pub fn params_at(&self, s: f64) -> P {
        if s == 1.0 {
            self.target.clone()
        } else {
            self.start.axpy(C64::new(s, 0.0), &self.direction)
        }
    }

    /// The target parameters.
    pub fn target(&self) -> &P {
        &self.target
    }
}

impl<P: ParameterPoint> Homotopy for ParameterHomotopy<P> {
    fn dim(&self) -> usize {
        self.start.dim()
    }

    fn value(&self, z: &[C64], s: f64, out: &mut [C64]) {
        self.params_at(s).residual(z, out);
    }

    fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
        self.params_at(s).residual_and_jacobian(z, out, jac);
    }

    fn derivative_s(&self, z: &[C64], s: f64, out: &mut [C64]) {
        self.params_at(s)
            .parameter_derivative(z, &self.direction, out);
    }
}

/// Detours tried, one after the other, while some straight paths fail.
const DETOURS: usize = 3;

/// Paths declared at infinity by their valuations with a norm up to this are tracked again
/// without that proof (see [`solve_until`]).
const SUSPECT_NORM: f64 = 1e5;

/// The `k`-th detour point between `start` and `target`: the midpoint moved off the segment by a
/// complex multiple of the segment's direction, rotated in each coordinate by a deterministic
/// phase that differs from one detour to the next.
fn detour_point<P: ParameterPoint>(start: &P, target: &P, k: usize) -> P {
    let flat0 = start.to_flat();
    let flat1 = target.to_flat();
    let modulus = [0.5, 0.8, 0.35][k % 3];
    let mid: Vec<C64> = flat0
        .iter()
        .zip(&flat1)
        .enumerate()
        .map(|(j, (a, b))| {
            let phase = C64::from_polar(modulus, 1.0 + 2.399963 * j as f64 + 2.1 * k as f64);
            (a + b) * 0.5 + (b - a) * phase
        })
        .collect();
    start.with_flat(&mid)
}

/// Whether some successful result of `results` ends at `z`.
fn reached(results: &[PathResult], z: &[C64]) -> bool {
    results
        .iter()
        .any(|s| s.is_success() && same_point(&s.endpoint, z, 1e-8))
}

/// Solve `F(z; target) = 0` from a complete start system (`start`, `start_solutions`) by the
/// straight parameter homotopy, one result per start point, starting no path once `stop` says
/// so; also returns whether the solve ran to its end.
///
/// If some paths fail (a straight segment can pass close to the discriminant, or close to a
/// parameter point with a solution at infinity), every start point is tracked again along a
/// detour `p* -> p_mid -> target` through a complex point off the segment; each failed straight
/// path is then replaced by a detour endpoint that no straight path reached (both routes map the
/// start solutions bijectively onto the target solutions, by different permutations). Up to
/// three detours are tried while failures remain. A path that still fails is tracked once more
/// with [`TrackerOptions::careful`] options. Finally a path declared at infinity by its
/// valuations while its norm is still moderate is tracked again without that proof, and a new
/// regular endpoint replaces it. Straight paths never tracked are [`PathStatus::Untracked`].
pub fn solve_until<P: ParameterPoint>(
    start: &P,
    start_solutions: &[Vec<C64>],
    target: &P,
    options: &TrackerOptions,
    counter: Option<&AtomicUsize>,
    stop: &Stop,
) -> (Vec<PathResult>, bool) {
    let mut finished = true;
    let mut track = |h: &ParameterHomotopy<P>,
                     starts: &[Vec<C64>],
                     o: &TrackerOptions,
                     c: Option<&AtomicUsize>| {
        let r = track_paths_until(h, starts, o, c, stop);
        finished &= !r.iter().any(|p| p.status == PathStatus::Untracked);
        r
    };
    let straight = ParameterHomotopy::new(start.clone(), target.clone());
    let mut results = track(&straight, start_solutions, options, counter);
    let failed = |r: &PathResult| matches!(r.status, PathStatus::Failed(_));
    for detour in 0..DETOURS {
        if !results.iter().any(failed) {
            break;
        }
        let mid = detour_point(start, target, detour);
        let first = track(
            &ParameterHomotopy::new(start.clone(), mid.clone()),
            start_solutions,
            options,
            None,
        );
        let points: Vec<Vec<C64>> = first
            .into_iter()
            .filter(|r| r.status == PathStatus::Success)
            .map(|r| r.endpoint)
            .collect();
        let second = track(
            &ParameterHomotopy::new(mid, target.clone()),
            &points,
            options,
            None,
        );
        let mut spare: Vec<PathResult> = second
            .into_iter()
            .filter(|r| r.status == PathStatus::Success && !reached(&results, &r.endpoint))
            .collect();
        spare.reverse();
        for r in results.iter_mut().filter(|r| failed(r)) {
            if let Some(mut replacement) = spare.pop() {
                replacement.steps += r.steps;
                replacement.rejected += r.rejected;
                *r = replacement;
            }
        }
    }
    // Last resort: a straight path that still failed is tracked again with careful options; its
    // endpoint is kept if it is new.
    let still: Vec<usize> = (0..results.len())
        .filter(|&i| failed(&results[i]))
        .collect();
    if !still.is_empty() {
        let careful = options.careful();
        let starts: Vec<Vec<C64>> = still.iter().map(|&i| start_solutions[i].clone()).collect();
        let again = track(&straight, &starts, &careful, None);
        for (i, mut r) in still.into_iter().zip(again) {
            if r.status == PathStatus::Untracked {
                continue;
            }
            let new = r.status != PathStatus::Success || !reached(&results, &r.endpoint);
            if new && !failed(&r) {
                r.steps += results[i].steps;
                r.rejected += results[i].rejected;
                results[i] = r;
            }
        }
    }
    // A path proved divergent by its valuations may still end at a large finite root (nearly
    // straight cables carry tensions of hundreds of weights, and the multipliers grow like a
    // diverging path's for decades of 1 - s): track it again without that proof.
    let suspect: Vec<usize> = (0..results.len())
        .filter(|&i| {
            let r = &results[i];
            r.status == PathStatus::AtInfinity && r.s < 1.0 && norm(&r.endpoint) <= SUSPECT_NORM
        })
        .collect();
    if !suspect.is_empty() {
        let mut patient = options.clone();
        patient.valuation_divergence = false;
        let starts: Vec<Vec<C64>> = suspect
            .iter()
            .map(|&i| start_solutions[i].clone())
            .collect();
        let again = track(&straight, &starts, &patient, None);
        for (i, mut r) in suspect.into_iter().zip(again) {
            if r.status == PathStatus::Success && !reached(&results, &r.endpoint) {
                r.steps += results[i].steps;
                r.rejected += results[i].rejected;
                results[i] = r;
            }
        }
    }
    (results, finished)
}

/// Test helper: the Jacobian `dF/dz` and the parameter derivative `dF/dp . dir` of `p` at `z`
/// agree with central finite differences (step `1e-6`, relative tolerance `1e-6`).
#[cfg(test)]
pub(crate) fn assert_derivatives_match_finite_differences<P: ParameterPoint>(
    p: &P,
    dir: &P,
    z: &[C64],
    label: &str,
) {
    let n = p.dim();
    let zero = C64::new(0.0, 0.0);
    let mut f = vec![zero; n];
    let mut jac = DMatrix::zeros(n, n);
    p.residual_and_jacobian(z, &mut f, &mut jac);
    let h = 1e-6;
    let (mut fp, mut fm) = (vec![zero; n], vec![zero; n]);
    for j in 0..n {
        let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
        zp[j] += h;
        zm[j] -= h;
        p.residual(&zp, &mut fp);
        p.residual(&zm, &mut fm);
        for i in 0..n {
            let fd = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (fd - jac[(i, j)]).norm() < 1e-6 * (1.0 + fd.norm()),
                "{label}"
            );
        }
    }
    let mut dp = vec![zero; n];
    p.parameter_derivative(z, dir, &mut dp);
    p.axpy(C64::new(h, 0.0), dir).residual(z, &mut fp);
    p.axpy(C64::new(-h, 0.0), dir).residual(z, &mut fm);
    for i in 0..n {
        let fd = (fp[i] - fm[i]) / (2.0 * h);
        assert!((fd - dp[i]).norm() < 1e-6 * (1.0 + fd.norm()), "{label}");
    }
}

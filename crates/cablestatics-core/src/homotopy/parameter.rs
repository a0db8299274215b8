//! Parameterised polynomial systems `F(z; p)` and their straight-line parameter homotopies, with
//! the retry logic of a complete solve (detours, careful re-tracking, suspected divergent paths).
//!
//! The direct problem's m-m system ([`crate::systems::mm::MmParams`]) and the inverse problem's system
//! ([`crate::igp::system::IgpParams`]) both implement [`ParameterPoint`], so they share the
//! tracker, [`solve_from_start`] and the monodromy loops of [`crate::homotopy::monodromy`].

use nalgebra::DMatrix;
use rayon::prelude::*;

use super::{norm, same_point, track_paths, Homotopy, PathResult, PathStatus, TrackerOptions};
use crate::double_double::DdComplex;
use crate::linalg::C64;
use crate::run::RunContext;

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

    /// `F(z; p)` at a double-double point, evaluated in double-double arithmetic and rounded
    /// into `out`; `false` (and `out` untouched) for a system without that evaluation. See
    /// [`Homotopy::target_value_extended`].
    fn residual_extended(&self, _z: &[DdComplex], _out: &mut [C64]) -> bool {
        false
    }

    /// How far `z` is from the poles of the system (see [`Homotopy::pole_distance`]); 1 for a
    /// polynomial system.
    fn pole_distance(&self, _z: &[C64]) -> f64 {
        1.0
    }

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

    fn target_value_extended(&self, z: &[DdComplex], out: &mut [C64]) -> bool {
        self.target.residual_extended(z, out)
    }

    fn pole_distance(&self, z: &[C64]) -> f64 {
        self.start.pole_distance(z)
    }
}

/// Which retries [`solve_from_start`] makes for the paths that fail along the straight segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Retries {
    /// Whether failed paths are tried along local detours around where they failed.
    pub local_detours: bool,
    /// Full detours (every start point tracked again through a complex point off the segment)
    /// tried one after the other while some paths still fail, after the local detours.
    pub full_detours: usize,
    /// Whether a path that still fails is tracked again with careful options, and a path
    /// declared at infinity at a moderate norm again without the valuation proof.
    pub careful: bool,
}

impl Default for Retries {
    /// Every retry: what a complete solve needs.
    fn default() -> Self {
        Retries {
            local_detours: true,
            full_detours: 3,
            careful: true,
        }
    }
}

impl Retries {
    /// The local detours only. For seeding a monodromy computation, whose loops find again what
    /// a path that still fails missed ([`crate::dgp::prepare`]).
    pub fn local() -> Retries {
        Retries {
            local_detours: true,
            full_detours: 0,
            careful: false,
        }
    }
}

/// Paths declared at infinity by their valuations with a norm up to this are tracked again
/// without that proof (see [`solve_from_start`]).
const SUSPECT_NORM: f64 = 1e5;

/// The point at `s` of the segment from `start` to `target`, moved off it by `modulus` times
/// the segment's direction, turned in each coordinate `j` by the deterministic phase
/// `1 + angle + 2.399963 j` (so that the offset points out of every real subspace).
fn off_segment<P: ParameterPoint>(start: &P, target: &P, s: f64, modulus: f64, angle: f64) -> P {
    let flat0 = start.to_flat();
    let flat1 = target.to_flat();
    let point: Vec<C64> = flat0
        .iter()
        .zip(&flat1)
        .enumerate()
        .map(|(j, (a, b))| {
            let phase = C64::from_polar(modulus, 1.0 + angle + 2.399963 * j as f64);
            a + (b - a) * s + (b - a) * phase
        })
        .collect();
    start.with_flat(&point)
}

/// The `k`-th detour point between `start` and `target`: the midpoint moved off the segment by a
/// complex multiple of the segment's direction, rotated in each coordinate by a deterministic
/// phase that differs from one detour to the next.
pub(crate) fn detour_point<P: ParameterPoint>(start: &P, target: &P, k: usize) -> P {
    off_segment(start, target, 0.5, [0.5, 0.8, 0.35][k % 3], 2.1 * k as f64)
}

/// Tracks start points along one homotopy with given options (the retries' tracker).
type TrackFn<'a, P> =
    dyn Fn(&ParameterHomotopy<P>, &[Vec<C64>], &TrackerOptions) -> Vec<PathResult> + Sync + 'a;

/// Links followed per failed path by [`local_detours`].
const DETOUR_CHAIN: usize = 12;

/// The local detours tried per failed path, in order: half-width (in `s`) of the stretch of the
/// straight segment they go around, the side of the segment they leave it on (a turn of the
/// offsets by 0 or pi), and the height of their triangle relative to its base. Thin triangles
/// enclose few branch points, so their chains are short: on the paper's robots every failed
/// straight path was recovered by the first or the second.
const LOCAL_DETOURS: [(f64, f64, f64); 4] = [
    (0.05, 0.0, 0.1),
    (0.05, std::f64::consts::PI, 0.1),
    (0.1, 0.0, 0.2),
    (0.1, std::f64::consts::PI, 0.2),
];

/// The route of a local detour around the stretch `[a, b]` of the straight segment: the segment
/// up to `a`, a triangle over `[a, b]` through a complex point off the segment (its offset
/// `height` times the stretch's length, turned by `side`, see [`off_segment`]), the segment
/// from `b`.
fn local_route<P: ParameterPoint>(
    start: &P,
    target: &P,
    a: f64,
    b: f64,
    side: f64,
    height: f64,
) -> Vec<ParameterHomotopy<P>> {
    let pa = off_segment(start, target, a, 0.0, 0.0);
    let pb = off_segment(start, target, b, 0.0, 0.0);
    let m = off_segment(start, target, 0.5 * (a + b), height * (b - a), side);
    let mut legs = Vec::new();
    if a > 0.0 {
        legs.push(ParameterHomotopy::new(start.clone(), pa.clone()));
    }
    legs.push(ParameterHomotopy::new(pa, m.clone()));
    legs.push(ParameterHomotopy::new(m, pb.clone()));
    if b < 1.0 {
        legs.push(ParameterHomotopy::new(pb, target.clone()));
    }
    legs
}

/// Recover the roots of the failed paths of `results` by local detours, without tracking every
/// start point again.
///
/// A straight path fails near some `s`, usually where it passes close to a branch point. The
/// local detour route ([`local_route`]) leaves the segment only around that `s`. Like the
/// straight segment, it maps the start points bijectively onto the roots, by a permutation
/// that differs from the straight one only through the branch points between the two routes,
/// so mostly by short cycles. The route's image of the failed start is either a root that no
/// successful path ends at (it replaces the failed path), or the root of some successful
/// straight path `j`; then the route's image of `j`'s start is tried, and so on along the
/// cycle, which must come back to a root that no straight path reached. Up to
/// [`DETOUR_CHAIN`] links are followed per failed path; a chain that breaks (a path of the
/// route fails) or runs longer leaves the path failed, for the full detours.
fn local_detours<P: ParameterPoint>(
    results: &mut [PathResult],
    failed: &[usize],
    start_solutions: &[Vec<C64>],
    start: &P,
    target: &P,
    track: &TrackFn<'_, P>,
    options: &TrackerOptions,
) {
    // The chains of different failed paths are independent: follow them in parallel against the
    // straight results, then keep each new root once, in the order of the failed paths.
    let found: Vec<Option<PathResult>> = failed
        .par_iter()
        .map(|&i| {
            let s = results[i].s.clamp(0.0, 1.0);
            LOCAL_DETOURS.iter().find_map(|&(half, side, height)| {
                let (a, b) = ((s - half).max(0.0), (s + half).min(1.0));
                let route = local_route(start, target, a, b, side, height);
                follow_chain(results, start_solutions, i, &route, track, options)
            })
        })
        .collect();
    for (&i, r) in failed.iter().zip(found) {
        if let Some(mut r) = r.filter(|r| !reached(results, &r.endpoint)) {
            r.steps += results[i].steps;
            r.rejected += results[i].rejected;
            results[i] = r;
        }
    }
}

/// One local detour route for the failed path `i` (see [`local_detours`]): follow the chain of
/// route images from `i`'s start; the route's path that ends at a root no successful path of
/// `results` reaches, if the chain gets there.
fn follow_chain<P: ParameterPoint>(
    results: &[PathResult],
    start_solutions: &[Vec<C64>],
    i: usize,
    route: &[ParameterHomotopy<P>],
    track: &TrackFn<'_, P>,
    options: &TrackerOptions,
) -> Option<PathResult> {
    let mut cur = i;
    let mut visited = vec![i];
    for _ in 0..DETOUR_CHAIN {
        let mut z = start_solutions[cur].clone();
        let mut last = None;
        for leg in route {
            let leg_result = track(leg, std::slice::from_ref(&z), options)
                .pop()
                .expect("one path");
            if leg_result.status != PathStatus::Success {
                return None;
            }
            z.clone_from(&leg_result.endpoint);
            last = Some(leg_result);
        }
        let r = last.expect("a route has legs");
        let owner = (0..results.len()).find(|&j| {
            results[j].is_success() && same_point(&results[j].endpoint, &r.endpoint, 1e-8)
        });
        let Some(j) = owner else {
            return Some(r);
        };
        if visited.contains(&j) {
            return None;
        }
        visited.push(j);
        cur = j;
    }
    None
}

/// Whether some successful result of `results` ends at `z`.
fn reached(results: &[PathResult], z: &[C64]) -> bool {
    results
        .iter()
        .any(|s| s.is_success() && same_point(&s.endpoint, z, 1e-8))
}

/// Solve `F(z; target) = 0` from a complete start system (`start`, `start_solutions`) by the
/// straight parameter homotopy, one result per start point, starting no path once `run` is
/// stopped; also returns whether the solve ran to its end: no path of the straight segment, of a
/// detour or of a retry was left unstarted. Each straight path counts one step of `run`; the
/// retries count none.
///
/// If some paths fail (a straight segment can pass close to the discriminant, or close to a
/// parameter point with a solution at infinity), every start point is tracked again along a
/// detour `p* -> p_mid -> target` through a complex point off the segment; each failed straight
/// path is then replaced by a detour endpoint that no straight path reached (both routes map the
/// start solutions bijectively onto the target solutions, by different permutations). Up to
/// three detours are tried while failures remain; before the first, the failed paths alone are
/// tried along thin local detours around where they failed (see docs/dgp.md), which usually
/// recovers them at the cost of a few paths instead of every path twice. A path that still
/// fails is tracked once more
/// with [`TrackerOptions::careful`] options. Finally a path declared at infinity by its
/// valuations while its norm is still moderate is tracked again without that proof, and a new
/// regular endpoint replaces it. Straight paths never tracked are [`PathStatus::Untracked`]; when
/// the solve did not run to its end, failed paths whose retries were cut short stay failed.
pub fn solve_from_start<P: ParameterPoint>(
    start: &P,
    start_solutions: &[Vec<C64>],
    target: &P,
    options: &TrackerOptions,
    retries: &Retries,
    run: &RunContext,
) -> (Vec<PathResult>, bool) {
    let retry = run.child();
    let retry = &retry;
    let mut finished = true;
    let mut track =
        |h: &ParameterHomotopy<P>, starts: &[Vec<C64>], o: &TrackerOptions, r: &RunContext| {
            let r = track_paths(h, starts, o, r);
            finished &= !r.iter().any(|p| p.status == PathStatus::Untracked);
            r
        };
    let straight = ParameterHomotopy::new(start.clone(), target.clone());
    let mut results = track(&straight, start_solutions, options, run);
    let failed = |r: &PathResult| matches!(r.status, PathStatus::Failed(_));
    // Cheap first: local detours around where each failed path failed.
    if retries.local_detours && results.iter().any(failed) {
        let which: Vec<usize> = (0..results.len())
            .filter(|&i| failed(&results[i]))
            .collect();
        local_detours(
            &mut results,
            &which,
            start_solutions,
            start,
            target,
            &|h, z, o| track_paths(h, z, o, retry),
            options,
        );
    }
    for detour in 0..retries.full_detours {
        if !results.iter().any(failed) {
            break;
        }
        let mid = detour_point(start, target, detour);
        let first = track(
            &ParameterHomotopy::new(start.clone(), mid.clone()),
            start_solutions,
            options,
            retry,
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
            retry,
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
    if !retries.careful {
        return (results, finished);
    }
    let still: Vec<usize> = (0..results.len())
        .filter(|&i| failed(&results[i]))
        .collect();
    if !still.is_empty() {
        let careful = options.careful();
        let starts: Vec<Vec<C64>> = still.iter().map(|&i| start_solutions[i].clone()).collect();
        let again = track(&straight, &starts, &careful, retry);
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
    // A path declared at infinity while its norm is still moderate may still end at a large
    // finite root (nearly straight cables carry tensions of hundreds of weights, and the
    // multipliers grow like a diverging path's for decades of 1 - s). Its verdict rests on
    // valuations, or on a stall near s = 1 while the norm grew: track it again without the
    // valuation proof, then, if that does not end it at a new root, along the local detours.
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
        let again = track(&straight, &starts, &patient, retry);
        let mut unresolved = Vec::new();
        for (i, mut r) in suspect.into_iter().zip(again) {
            if r.status == PathStatus::Success && !reached(&results, &r.endpoint) {
                r.steps += results[i].steps;
                r.rejected += results[i].rejected;
                results[i] = r;
            } else if r.status != PathStatus::Untracked {
                unresolved.push(i);
            }
        }
        if !unresolved.is_empty() {
            // A path the detours do not end at a new root keeps its verdict.
            local_detours(
                &mut results,
                &unresolved,
                start_solutions,
                start,
                target,
                &|h, z, o| track_paths(h, z, o, retry),
                options,
            );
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::homotopy::FailReason;
    use crate::start::stored_start;
    use crate::systems::mm::MmParams;
    use std::sync::atomic::AtomicUsize;

    /// A generic complex 3-3 system: `7 m + 7` pseudo-random complex parameters.
    fn complex_target() -> MmParams {
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
        };
        let flat: Vec<C64> = (0..MmParams::n_params(3))
            .map(|_| C64::new(next(), next()))
            .collect();
        MmParams::from_flat(3, &flat).unwrap()
    }

    #[test]
    fn local_detours_recover_the_roots_of_failed_paths_without_retracking_the_others() {
        let data = stored_start(3).unwrap();
        let target = complex_target();
        let options = TrackerOptions::default();
        let (mut results, done) = solve_from_start(
            &data.params,
            &data.solutions,
            &target,
            &options,
            &Retries::default(),
            &RunContext::unbounded(),
        );
        assert!(done && results.iter().all(|r| r.is_success()));
        let roots: Vec<Vec<C64>> = results.iter().map(|r| r.endpoint.clone()).collect();
        // Four paths made to fail where they were, at different s; their roots are forgotten.
        let lost = [(3, 0.3), (40, 0.55), (77, 0.8), (120, 0.97)];
        for (i, s) in lost {
            results[i].status = PathStatus::Failed(FailReason::TooManySteps { s });
            results[i].s = s;
            results[i].endpoint = vec![C64::new(f64::NAN, 0.0); 10];
        }
        let tracked = AtomicUsize::new(0);
        local_detours(
            &mut results,
            &lost.map(|(i, _)| i),
            &data.solutions,
            &data.params,
            &target,
            &|h, z, o| {
                tracked.fetch_add(z.len(), std::sync::atomic::Ordering::Relaxed);
                track_paths(h, z, o, &RunContext::unbounded())
            },
            &options,
        );
        let tracked = tracked.into_inner();
        assert!(results.iter().all(|r| r.is_success()));
        // Every root once: the four forgotten ones found again, none found twice.
        for root in &roots {
            let hits = results
                .iter()
                .filter(|r| same_point(&r.endpoint, root, 1e-8))
                .count();
            assert_eq!(hits, 1);
        }
        // At most a few legs per lost path, far fewer than the 2 x 156 of a full detour.
        assert!(tracked <= 4 * 4 * 3, "{tracked} leg paths tracked");
    }
}

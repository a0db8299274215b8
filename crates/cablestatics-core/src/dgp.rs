//! The direct geometrico-static problem (DGP) of any crane-type robot: every equilibrium for given
//! cable lengths (DESIGN.md section 3).
//!
//! For every subset `S` of taut cables with `2 <= |S| = m <= min(n, 6)`, the stored start
//! solutions of the m-m system ([`stored_start`]) are tracked to the robot's scaled parameters on a
//! random complex chart drawn from the seed ([`solve_mm`]). Every real endpoint (nonsingular or
//! singular) is turned into a pose, refined by Newton's method on the full equations
//! ([`crate::polish()`]) and kept if it is an equilibrium. Subsets of one cable are analytic: the
//! cable hangs vertically, `B_i = A_i + rho_i k`, and `G = B_i -+ |b_i| k`, with a free rotation
//! about the vertical (reported as a family).
//!
//! Each kept configuration gets [`crate::check()`] with `taut = S`. Configurations found by several
//! subsets (a solution of `S` whose cable `j` carries no tension is also a solution of `S \ {j}`
//! with cable `j` exactly at its length) are listed once, with the largest taut set whose tensions
//! are all nonnegative (to the tension tolerance).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use nalgebra::{UnitQuaternion, Vector3, Vector4};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha20Rng;

use crate::check::{check, CheckReport};
use crate::error::{model_err, Error};
use crate::homotopy::monodromy::{complex_normal, stored_start};
use crate::homotopy::{PathStatus, TrackerOptions};
use crate::polish::polish;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::statics::{configuration_points, same_configuration};
use crate::systems::mm::C64;
use crate::systems::{solve_mm, Scaling};
use crate::tolerance::Tolerances;

/// An endpoint is real when its imaginary parts are below this (relative); the polish decides.
const REAL_TOL: f64 = 1e-6;
/// Target of the Newton polish (largest scaled residual).
const POLISH_TOL: f64 = 1e-12;
/// A polished point is accepted as a solution of its subset below this residual.
const ACCEPT_TOL: f64 = 1e-9;
/// Poses closer than this times the robot's size (`G` and every `B_i`) are the same.
const MERGE_TOL: f64 = 1e-7;
/// Angles sampled to choose the representative of a single-cable family.
const FAMILY_SAMPLES: usize = 720;

/// One equilibrium of the DGP.
#[derive(Debug, Clone, PartialEq)]
pub struct DgpSolution {
    /// Taut cables (ascending).
    pub taut: Vec<usize>,
    /// The pose (polished).
    pub pose: Pose,
    /// Statics, stability and feasibility at the pose with `taut` taut.
    pub report: CheckReport,
    /// Number of roots of the subset `taut` behind this configuration.
    pub multiplicity: usize,
    /// The continuous family the configuration belongs to, if any.
    pub family: Option<String>,
    /// Scaled residual of the full equations after the polish.
    pub residual: f64,
}

impl DgpSolution {
    /// Feasible: no taut cable pushes, no cable is stretched.
    pub fn feasible(&self) -> bool {
        self.report.feasible
    }

    /// Stable: an equilibrium, feasible, with a positive definite reduced Hessian (or rigid).
    pub fn stable(&self) -> bool {
        self.report.stable
    }
}

/// What the solve did for one taut subset. Every path is counted in exactly one of `finite`,
/// `singular`, `at_infinity` and `failed`.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsetReport {
    /// The taut cables.
    pub taut: Vec<usize>,
    /// Paths tracked (the generic number of solutions; 0 for one cable).
    pub paths: usize,
    /// Paths ending at a nonsingular finite solution.
    pub finite: usize,
    /// Of those, the real ones.
    pub real: usize,
    /// Paths ending at a singular solution.
    pub singular: usize,
    /// Paths going to infinity.
    pub at_infinity: usize,
    /// Paths the tracker gave up on.
    pub failed: usize,
    /// Wall time, seconds.
    pub seconds: f64,
}

impl SubsetReport {
    /// Whether the counts add up to the paths.
    pub fn is_complete(&self) -> bool {
        self.finite + self.singular + self.at_infinity + self.failed == self.paths
    }
}

/// What [`solve_subset`] returns.
type SubsetOutcome = Result<(Vec<Candidate>, SubsetReport), Error>;

/// A configuration before merging.
struct Candidate {
    taut: Vec<usize>,
    pose: Pose,
    report: CheckReport,
    multiplicity: usize,
    family: Option<String>,
    residual: f64,
}

/// The subsets of `0..n` of size `m`, in lexicographic order.
fn subsets(n: usize, m: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    let mut cur: Vec<usize> = (0..m).collect();
    if m > n {
        return out;
    }
    loop {
        out.push(cur.clone());
        let mut k = m;
        while k > 0 && cur[k - 1] == n - m + k - 1 {
            k -= 1;
        }
        if k == 0 {
            return out;
        }
        cur[k - 1] += 1;
        for j in k..m {
            cur[j] = cur[j - 1] + 1;
        }
    }
}

/// A random complex chart `c` for `c . e = 1`.
fn chart(rng: &mut ChaCha20Rng) -> Vector4<C64> {
    Vector4::new(
        complex_normal(rng),
        complex_normal(rng),
        complex_normal(rng),
        complex_normal(rng),
    )
}

/// Track the subset `taut` (2 to 6 cables); the real equilibria found and the report.
fn solve_subset(
    robot: &Robot,
    scaling: &Scaling,
    taut: &[usize],
    chart: Vector4<C64>,
    tol: &Tolerances,
) -> SubsetOutcome {
    let start = Instant::now();
    let m = taut.len();
    let data = stored_start(m).ok_or_else(|| model_err(format!("no start system for m = {m}")))?;
    let target = scaling.params(robot, taut, chart)?;
    let results = solve_mm(
        &data.params,
        &data.solutions,
        &target,
        &TrackerOptions::default(),
    );
    let mut report = SubsetReport {
        taut: taut.to_vec(),
        paths: results.len(),
        finite: 0,
        real: 0,
        singular: 0,
        at_infinity: 0,
        failed: 0,
        seconds: 0.0,
    };
    let size = robot.size();
    let mut found: Vec<(Vec<Vector3<f64>>, Candidate)> = Vec::new();
    for r in &results {
        match r.status {
            PathStatus::Success => report.finite += 1,
            PathStatus::Singular => report.singular += 1,
            PathStatus::AtInfinity => report.at_infinity += 1,
            PathStatus::Failed(_) => report.failed += 1,
        }
        if !matches!(r.status, PathStatus::Success | PathStatus::Singular) {
            continue;
        }
        let Some((pose, _lambda)) = scaling.real_solution(&r.endpoint, REAL_TOL) else {
            continue;
        };
        if r.status == PathStatus::Success {
            report.real += 1;
        }
        let p = polish(robot, &pose, taut, POLISH_TOL, 30);
        if !(p.converged || p.residual <= ACCEPT_TOL) {
            continue;
        }
        let rep = check(robot, &p.pose, Some(taut), tol)?;
        if !rep.equilibrium || !rep.short.is_empty() {
            continue;
        }
        let pts = configuration_points(robot, &p.pose);
        if let Some((_, c)) = found
            .iter_mut()
            .find(|(q, _)| same_configuration(q, &pts, MERGE_TOL * size))
        {
            c.multiplicity += 1;
            continue;
        }
        found.push((
            pts,
            Candidate {
                taut: taut.to_vec(),
                pose: p.pose,
                report: rep,
                multiplicity: 1,
                family: None,
                residual: p.residual,
            },
        ));
    }
    report.seconds = start.elapsed().as_secs_f64();
    Ok((found.into_iter().map(|(_, c)| c).collect(), report))
}

/// The configurations with the single taut cable `i`: the cable hangs vertically,
/// `B_i = A_i + rho_i k` (`k` the direction of gravity; `B_i = A_i - rho_i k` would push), and
/// `G = B_i - r_i` with `r_i = +-|b_i| k`. The orientation is the shortest rotation taking `b_i`
/// to `r_i` followed by a rotation by `phi` about the vertical; `phi` is free (a family). The
/// representative member minimises the largest relative stretch of the other cables (sampled on
/// [`FAMILY_SAMPLES`] angles, then refined by golden-section search).
fn single_cable(robot: &Robot, i: usize, tol: &Tolerances) -> Result<Vec<Candidate>, Error> {
    let k = robot.gravity();
    let rho = robot
        .length(i)
        .ok_or_else(|| model_err("the robot has no cable lengths"))?;
    let bi = robot.anchor(i) + rho * k;
    let b = robot.attach_from_g(i);
    let norm_b = b.norm();
    let point_attach = norm_b <= 1e-12 * robot.size();
    let signs: &[f64] = if point_attach { &[1.0] } else { &[1.0, -1.0] };
    let lengths = robot.lengths().unwrap_or_default();
    let family = format!(
        "rotation about the vertical through cable {}",
        robot.cables()[i].name
    );
    let mut out = Vec::new();
    for &sign in signs {
        let r = sign * norm_b * k;
        let g = bi - r;
        let base = if point_attach {
            UnitQuaternion::identity()
        } else {
            UnitQuaternion::rotation_between(&b, &r).unwrap_or_else(|| {
                // b and r opposite: a half-turn about any axis orthogonal to b.
                let axis = b
                    .cross(&Vector3::x())
                    .try_normalize(1e-6)
                    .unwrap_or_else(|| b.cross(&Vector3::y()).normalize());
                UnitQuaternion::from_scaled_axis(axis * std::f64::consts::PI)
            })
        };
        let pose_at = |phi: f64| Pose {
            position: g,
            orientation: UnitQuaternion::from_scaled_axis(k * phi) * base,
        };
        let stretch = |phi: f64| -> f64 {
            let pose = pose_at(phi);
            let rot = pose.rotation_matrix();
            (0..robot.n_cables())
                .filter(|&j| j != i)
                .map(|j| {
                    let d = (g + rot * robot.attach_from_g(j) - robot.anchor(j)).norm();
                    (d - lengths[j]) / lengths[j]
                })
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let phi = if robot.n_cables() == 1 {
            0.0
        } else {
            let h = std::f64::consts::TAU / FAMILY_SAMPLES as f64;
            let best = (0..FAMILY_SAMPLES)
                .map(|s| s as f64 * h)
                .min_by(|a, b| stretch(*a).total_cmp(&stretch(*b)))
                .unwrap_or(0.0);
            golden_min(&stretch, best - h, best + h)
        };
        let pose = pose_at(phi);
        let rep = check(robot, &pose, Some(&[i]), tol)?;
        if !rep.equilibrium {
            continue;
        }
        out.push(Candidate {
            taut: vec![i],
            pose,
            residual: rep.statics.relative_residual,
            report: rep,
            multiplicity: 1,
            family: Some(family.clone()),
        });
    }
    Ok(out)
}

/// Solve every job (taut subset and chart) on the available cores; results in job order.
fn run_subsets(
    robot: &Robot,
    scaling: &Scaling,
    jobs: &[(Vec<usize>, Vector4<C64>)],
    tol: &Tolerances,
) -> Vec<SubsetOutcome> {
    let threads = std::thread::available_parallelism()
        .map(|t| t.get())
        .unwrap_or(1)
        .min(jobs.len())
        .max(1);
    let next = AtomicUsize::new(0);
    let mut slots: Vec<Option<SubsetOutcome>> = (0..jobs.len()).map(|_| None).collect();
    let done: Vec<Vec<(usize, SubsetOutcome)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let k = next.fetch_add(1, Ordering::Relaxed);
                        let Some((taut, chart)) = jobs.get(k) else {
                            break;
                        };
                        mine.push((k, solve_subset(robot, scaling, taut, *chart, tol)));
                    }
                    mine
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a subset solve panicked"))
            .collect()
    });
    for (k, outcome) in done.into_iter().flatten() {
        slots[k] = Some(outcome);
    }
    slots
        .into_iter()
        .map(|o| o.expect("every job ran"))
        .collect()
}

/// Golden-section search for a minimum of `f` on `[a, b]`.
fn golden_min(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    for _ in 0..60 {
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - g * (b - a);
        d = a + g * (b - a);
    }
    (a + b) / 2.0
}

/// Every equilibrium of a robot with cable lengths, for every taut subset of 1 to `min(n, 6)`
/// cables, with one report per subset.
///
/// Equilibria are returned whatever the sign of their tensions (see
/// [`DgpSolution::feasible`]); the feasible ones come first, then by decreasing number of taut
/// cables. `seed` draws the complex charts (deterministic).
pub fn solve(
    robot: &Robot,
    seed: u64,
    tol: &Tolerances,
) -> Result<(Vec<DgpSolution>, Vec<SubsetReport>), Error> {
    let n = robot.n_cables();
    if robot.lengths().is_none() {
        return Err(model_err("the direct problem needs cable lengths").into());
    }
    let scaling = Scaling::of_robot(robot);
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut reports = Vec::new();
    // Charts are drawn in subset order before any work starts, so that the result does not
    // depend on the number of threads.
    let jobs: Vec<(Vec<usize>, Vector4<C64>)> = (2..=n.min(6))
        .rev()
        .flat_map(|m| subsets(n, m))
        .map(|taut| (taut, chart(&mut rng)))
        .collect();
    for result in run_subsets(robot, &scaling, &jobs, tol) {
        let (found, report) = result?;
        candidates.extend(found);
        reports.push(report);
    }
    for i in 0..n {
        let start = Instant::now();
        candidates.extend(single_cable(robot, i, tol)?);
        reports.push(SubsetReport {
            taut: vec![i],
            paths: 0,
            finite: 0,
            real: 0,
            singular: 0,
            at_infinity: 0,
            failed: 0,
            seconds: start.elapsed().as_secs_f64(),
        });
    }
    let merged = merge(robot, candidates, tol);
    let mut out: Vec<DgpSolution> = merged
        .into_iter()
        .map(|c| DgpSolution {
            taut: c.taut,
            pose: c.pose,
            report: c.report,
            multiplicity: c.multiplicity,
            family: c.family,
            residual: c.residual,
        })
        .collect();
    out.sort_by(|a, b| {
        let key = |s: &DgpSolution| (!s.feasible(), !s.stable(), n - s.taut.len());
        key(a).cmp(&key(b))
    });
    Ok((out, reports))
}

/// Whether every taut tension of a report is nonnegative to the tolerance.
fn nonnegative(report: &CheckReport) -> bool {
    report.pushing.is_empty()
}

/// Merge the same pose found by several subsets: keep the candidate with the largest taut set
/// whose tensions are all nonnegative (or, if none, the largest taut set).
fn merge(robot: &Robot, candidates: Vec<Candidate>, tol: &Tolerances) -> Vec<Candidate> {
    let _ = tol;
    let eps = MERGE_TOL * robot.size();
    let mut groups: Vec<(Vec<Vector3<f64>>, Vec<Candidate>)> = Vec::new();
    for c in candidates {
        let pts = configuration_points(robot, &c.pose);
        // Members of a family are represented by an arbitrary member: never merge them.
        let slot = if c.family.is_some() {
            None
        } else {
            groups
                .iter_mut()
                .find(|(q, g)| g[0].family.is_none() && same_configuration(q, &pts, eps))
        };
        match slot {
            Some((_, g)) => g.push(c),
            None => groups.push((pts, vec![c])),
        }
    }
    groups
        .into_iter()
        .filter_map(|(_, g)| {
            g.into_iter().max_by(|a, b| {
                let key = |c: &Candidate| (nonnegative(&c.report), c.taut.len());
                key(a).cmp(&key(b))
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subsets_are_all_combinations() {
        assert_eq!(subsets(4, 2).len(), 6);
        assert_eq!(subsets(8, 6).len(), 28);
        assert_eq!(subsets(3, 3), vec![vec![0, 1, 2]]);
        assert!(subsets(2, 3).is_empty());
        assert_eq!(subsets(3, 1), vec![vec![0], vec![1], vec![2]]);
    }
}

//! The direct geometrico-static problem (DGP) of any crane-type robot: every equilibrium for given
//! cable lengths (docs/design.md, "Solving").
//!
//! For every subset `S` of taut cables with `1 <= |S| = m <= min(n, 6)`:
//!
//! - `m >= 2`: the stored start solutions of the m-m system are tracked to the robot's scaled
//!   parameters on a random complex chart drawn from the seed ([`crate::systems::solve_mm()`]);
//!   every real endpoint (nonsingular or singular) is refined by Newton's method on the full
//!   equations ([`crate::polish()`]) and kept if it is an equilibrium. Degenerate designs are
//!   recognised first ([`subset::SubsetKind`]): attach points collinear with `G` give families of
//!   rotations about that line, attach points at `G` (a point mass) are solved in closed form;
//! - `m = 1`: the cable hangs vertically, `B_i = A_i + rho_i k`, and `G = B_i -+ |b_i| k`, with a
//!   free rotation about the vertical ([`family::Family`], with its feasible arcs).
//!
//! Each kept configuration gets [`crate::check()`] with `taut = S`. The same physical pose found
//! by several subsets is listed once (the private `merge` module): with every cable at its length
//! taut (a cable with no tension at 0 N, left out of the stability test), a statically
//! indeterminate pose with the polytope of its tension distributions
//! ([`crate::CheckReport::tension_range`]), and a configuration of a larger subset that is a
//! member of a family merged into the family.
//!
//! Paths are tracked in parallel (rayon) on [`DgpOptions::threads`] threads. Every random choice
//! (the complex charts) is drawn from the seed before any work starts and every path is tracked
//! independently, so the result does not depend on the number of threads.

pub mod family;
mod merge;
pub mod pendulum;
pub mod prepare;
pub mod start_system;
pub mod subset;
pub mod warm;

use std::time::Instant;

use nalgebra::Vector4;
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha20Rng;
use rayon::prelude::*;

use crate::check::CheckReport;
use crate::distribution::{combinations, TensionRange};
use crate::error::{model_err, Error};
use crate::homotopy::monodromy::complex_normal;
use crate::homotopy::{PathCounts, PathStatus};
use crate::linalg::C64;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::run::{RunContext, Stopped};
use crate::start::generic_count;
use crate::systems::Scaling;
use crate::tolerance::Tolerances;

pub use family::Family;
pub use start_system::{GeometryKey, StartKind, StartSystem, SubsetStart};
pub use subset::{subset_kind, SubsetKind};
pub use warm::WarmStart;

/// An endpoint is real when its imaginary parts are below this (relative); the polish decides.
pub(crate) const REAL_TOL: f64 = 1e-6;
/// Target of the Newton polish (largest scaled residual).
pub(crate) const POLISH_TOL: f64 = 1e-12;
/// A polished point is accepted as a solution of its subset below this residual.
pub(crate) const ACCEPT_TOL: f64 = 1e-9;
/// Poses closer than this times the robot's size (`G` and every `B_i`) are the same.
pub(crate) const MERGE_TOL: f64 = 1e-7;
/// A cable whose distance matches its length to this (relative) at a polished pose is at its
/// length, hence taut (see the `merge` module).
pub(crate) const AT_LENGTH_TOL: f64 = 1e-8;

/// One equilibrium of the DGP.
#[derive(Debug, Clone, PartialEq)]
pub struct DgpSolution {
    /// Taut cables (ascending): every cable at its length.
    pub taut: Vec<usize>,
    /// The pose (polished).
    pub pose: Pose,
    /// Statics, stability and feasibility at the pose with `taut` taut.
    pub report: CheckReport,
    /// Number of roots of the subset `taut` behind this configuration.
    pub multiplicity: usize,
    /// The continuous family the configuration belongs to, if any.
    pub family: Option<Family>,
    /// Scaled residual of the full equations after the polish.
    pub residual: f64,
    /// Whether an interval Krawczyk test proved a unique equilibrium of the subset that found
    /// this configuration in a small box around it ([`crate::certify()`]): `Some(true)` for a
    /// certified isolated solution, `Some(false)` when the test failed (a singular or
    /// ill-conditioned solution, a family), `None` when it does not apply (one taut cable, or
    /// taut cables all attached at `G`: solved in closed form).
    pub certified: Option<bool>,
}

impl DgpSolution {
    /// Feasible: no taut cable pushes, no cable is stretched.
    pub fn feasible(&self) -> bool {
        self.report.feasible
    }

    /// Stable: an equilibrium, feasible, with a positive definite reduced Hessian (or rigid); see
    /// [`CheckReport::stable`] for a statically indeterminate pose.
    pub fn stable(&self) -> bool {
        self.report.stable
    }

    /// The admissible tension distributions when the taut cables' wrenches are dependent
    /// (statically indeterminate); `report` then holds the listed one, the mean of the vertices.
    pub fn tension_range(&self) -> Option<&TensionRange> {
        self.report.tension_range.as_ref()
    }
}

/// What the solve did for one taut subset.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsetReport {
    /// The taut cables.
    pub taut: Vec<usize>,
    /// How the paths ended, from their statuses: `paths` is the generic number of solutions (0
    /// when solved in closed form), `success` the nonsingular finite solutions, `untracked` the
    /// paths not tracked because the solve stopped. A nearly real singular endpoint that does
    /// not polish to an equilibrium counts as `failed`, not `singular`: the subset may then miss
    /// equilibria. Every path is counted once ([`PathCounts::is_complete`]).
    pub counts: PathCounts,
    /// Real endpoints (of a collinear subset: endpoints on a real family).
    pub real: usize,
    /// Whether the subset was solved to its end: every path, detour and retry was tracked.
    /// `false` when the solve stopped first; its equilibria may then be missing.
    pub done: bool,
    /// The status of every path, in the order of the stored start solutions.
    pub statuses: Vec<PathStatus>,
    /// Real configurations found in closed form (one cable, or every taut cable attached at
    /// `G`); 0 for a subset solved by homotopy.
    pub analytic: usize,
    /// The start solutions of the homotopy: the robot's own (prepared) or the generic ones;
    /// `None` for a subset solved in closed form.
    pub start: Option<StartKind>,
    /// Wall time, seconds.
    pub seconds: f64,
}

impl SubsetReport {
    /// Whether the counts add up to the paths ([`PathCounts::is_complete`]).
    pub fn is_complete(&self) -> bool {
        self.counts.is_complete()
    }
}

/// Options of [`solve`]; the default is seed 0, every core, default tolerances.
#[derive(Debug, Clone, Copy, Default)]
pub struct DgpOptions<'a> {
    /// Seed of the random complex charts.
    pub seed: u64,
    /// Worker threads; 0 uses every core.
    pub threads: usize,
    /// Tolerances of the statics and stability tests.
    pub tolerances: Tolerances,
    /// Track pairs of cables whose attach points are collinear with `G` by homotopy, as other
    /// subsets, instead of the closed form of the 2-2 robot (the default). The homotopy ends on
    /// curves of solutions and can lose some; this is for cross-checking the two methods.
    pub collinear_pairs_by_homotopy: bool,
    /// The robot's own start system ([`prepare::prepare`]): the subsets it holds are tracked from
    /// it, in the lengths only; the others from the generic start solutions. It must have been
    /// prepared for the robot's geometry.
    pub start_system: Option<&'a StartSystem>,
    /// The complete solution sets of a solve of the same robot at nearby lengths, from the same
    /// `start_system` ([`DgpOutcome::warm`]): the subsets it holds are tracked from there
    /// first, and from `start_system` where its checks fail ([`warm`]).
    pub warm: Option<&'a WarmStart>,
    /// Return the complete solution sets of this solve in [`DgpOutcome::warm`], for a solve at
    /// nearby lengths.
    pub keep_warm: bool,
}

/// Everything a solve returns: the equilibria, one report per taut subset, and why the solve
/// stopped early, if it did.
#[derive(Debug, Clone, PartialEq)]
pub struct DgpOutcome {
    /// The equilibria, in the order of [`solve`].
    pub solutions: Vec<DgpSolution>,
    /// One report per taut subset (largest subsets first).
    pub subsets: Vec<SubsetReport>,
    /// `None` for a full solve; otherwise the cause, and some subsets are not `done`.
    pub stopped: Option<Stopped>,
    /// The key of the robot's own start system used, if one was.
    pub start_system: Option<GeometryKey>,
    /// With [`DgpOptions::keep_warm`] and a start system: the subsets whose paths ended at a
    /// complete solution set, to start a solve at nearby lengths from.
    pub warm: Option<WarmStart>,
}

impl DgpOutcome {
    /// Whether every subset was solved to its end.
    pub fn complete(&self) -> bool {
        self.stopped.is_none() && self.subsets.iter().all(|s| s.done)
    }
}

impl DgpSolution {
    /// A configuration found by the subset `taut`, before merging: multiplicity 1, not
    /// certified.
    pub(crate) fn new(
        taut: &[usize],
        pose: Pose,
        report: CheckReport,
        residual: f64,
        family: Option<Family>,
    ) -> DgpSolution {
        DgpSolution {
            taut: taut.to_vec(),
            pose,
            report,
            multiplicity: 1,
            family,
            residual,
            certified: None,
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

/// Every equilibrium of a robot with cable lengths, for every taut subset of 1 to `min(n, 6)`
/// cables, with one report per subset (largest subsets first).
///
/// Equilibria are returned whatever the sign of their tensions (see
/// [`DgpSolution::feasible`]); the feasible ones come first, the stable ones first among them,
/// then by decreasing number of taut cables, by taut set, and from the lowest pose (the least
/// potential energy) up: an order that does not depend on the start solutions.
///
/// `run` counts the homotopy paths (its total is set as the solve starts) and is checked before
/// each path starts. Once it is stopped (its deadline passed, or it was cancelled), no path
/// starts (paths being tracked end), subsets solved in closed form are still solved, and the
/// equilibria found so far are returned, with [`DgpOutcome::stopped`] saying why; every subset
/// with a path left untracked has `done == false` and counts those paths as `untracked`. With
/// [`RunContext::unbounded`], the result is that of a full solve, whatever the number of threads.
///
/// # Errors
/// [`Error::Model`] if the robot has no lengths or a thread pool cannot be built.
pub fn solve(robot: &Robot, options: &DgpOptions, run: &RunContext) -> Result<DgpOutcome, Error> {
    let n = robot.n_cables();
    if robot.lengths().is_none() {
        return Err(model_err("the direct problem needs cable lengths").into());
    }
    let tol = options.tolerances;
    let scaling = Scaling::of_robot(robot);
    if let Some(s) = options.start_system {
        if !s.matches(robot) {
            return Err(model_err(format!(
                "the start system {} was prepared for another geometry (anchors, attach points, \
                 centre of mass or gravity differ)",
                s.key.hex()
            ))
            .into());
        }
    }
    if let Some(w) = options.warm {
        if options.start_system.map(|s| s.key) != Some(w.key) {
            return Err(model_err(
                "a warm start goes with the start system of the solve it came from",
            )
            .into());
        }
    }
    let prepared = |t: &[usize]| options.start_system.and_then(|s| s.subset(t));
    let mut rng = ChaCha20Rng::seed_from_u64(options.seed);
    // Charts are drawn in subset order before any work starts, so that the result does not
    // depend on the number of threads.
    let jobs: Vec<(Vec<usize>, Vector4<C64>)> = (2..=n.min(6))
        .rev()
        .flat_map(|m| combinations(n, m))
        .map(|taut| (taut, chart(&mut rng)))
        .collect();
    let closed_form_pair = |t: &[usize]| {
        t.len() == 2
            && !options.collinear_pairs_by_homotopy
            && matches!(subset_kind(robot, t), SubsetKind::Collinear { .. })
    };
    let total: usize = jobs
        .iter()
        .filter(|(t, _)| {
            !matches!(
                subset_kind(robot, t),
                SubsetKind::PointMass | SubsetKind::Pendulum { .. }
            ) && !closed_form_pair(t)
        })
        .map(|(t, _)| match prepared(t) {
            Some(s) => s.start.solutions.len(),
            None => generic_count(t.len()).unwrap_or(0),
        })
        .sum();
    run.set_total(total);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| model_err(format!("cannot start {} threads: {e}", options.threads)))?;
    let outcomes: Vec<subset::HomotopyOutcome> = pool.install(|| {
        jobs.par_iter()
            .map(|(taut, chart)| {
                let how = subset::Method {
                    chart: *chart,
                    closed_form_pair: closed_form_pair(taut),
                    start: prepared(taut).map(|s| (s, options.start_system.expect("prepared"))),
                    warm: options.warm.and_then(|w| w.subset(taut)),
                    keep_warm: options.keep_warm,
                };
                subset::homotopy_subset(robot, &scaling, taut, &how, &tol, run)
            })
            .collect()
    });
    let mut candidates: Vec<DgpSolution> = Vec::new();
    let mut reports = Vec::new();
    let mut warm = Vec::new();
    for result in outcomes {
        let (found, report, complete) = result?;
        candidates.extend(found);
        reports.push(report);
        warm.extend(complete);
    }
    for i in 0..n {
        let start = Instant::now();
        let found = subset::single_cable(robot, i, &tol)?;
        let mut report = subset::empty_report(&[i], 0);
        report.analytic = found.len();
        report.seconds = start.elapsed().as_secs_f64();
        candidates.extend(found);
        reports.push(report);
    }
    let mut out = merge::merge(robot, candidates, &tol)?;
    // An order that depends on the equilibria alone, not on the start solutions or the order of
    // the paths: feasible, stable and more taut cables first, then by taut set, then the lowest
    // (least potential energy) first.
    let down = robot.gravity();
    out.sort_by(|a, b| {
        let key = |s: &DgpSolution| (!s.feasible(), !s.stable(), n - s.taut.len());
        let lower = |s: &DgpSolution| -s.pose.position.dot(&down);
        key(a)
            .cmp(&key(b))
            .then_with(|| a.taut.cmp(&b.taut))
            .then_with(|| lower(a).total_cmp(&lower(b)))
            .then_with(|| {
                let (p, q) = (a.pose.position, b.pose.position);
                (0..3)
                    .map(|k| p[k].total_cmp(&q[k]))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
    });
    Ok(DgpOutcome {
        solutions: out,
        subsets: reports,
        stopped: run.stopped(),
        start_system: options.start_system.map(|s| s.key),
        warm: options
            .start_system
            .filter(|_| options.keep_warm)
            .map(|s| WarmStart {
                key: s.key,
                subsets: warm,
            }),
    })
}

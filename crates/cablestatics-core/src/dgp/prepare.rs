//! Preparing a robot's own start system ([`super::start_system`]).
//!
//! For every taut subset `S` that the direct problem solves by homotopy (the generic kind of
//! [`super::subset::SubsetKind`]), with the robot's geometry fixed:
//!
//! 1. **Base point.** Draw a random complex quaternion chart and random complex squared lengths
//!    `rho_i^2 = 1 + w_i` (`w_i` standard complex normal; lengths are of order one in the
//!    scaled units of [`super::start_system::geometry_scaling`]): the point `p_R` of the robot's
//!    own parameter space where the start solutions live.
//! 2. **Seeds.** Track the generic start solutions (24, 156, 216, 140 or 40, [`stored_start`])
//!    from the generic point to `p_R`; a path that fails is retried along local detours, then
//!    with careful options ([`PrepareOptions::retries`]); the full detours of a solve, which
//!    track every path again, are costly here, where most paths go to infinity. The paths
//!    that did not end at a seed are tracked to another random point of the robot's length
//!    space, where rounding treats them differently, and those that fail again, up to
//!    [`RESEEDS`] times in all, alternately to a point of the generic parameter space off their
//!    segment (for a path that fails before it nears the robot's family) and to another point
//!    of the family; what they reach is brought back to `p_R`.
//!    Every isolated solution at `p_R` is the end of one of these paths; many others end at
//!    infinity or on degenerate sets (a special design is a special point of the generic
//!    parameter space). The distinct regular endpoints away from `e . e = 0` are the seeds.
//! 3. **Monodromy loops in the lengths.** Every known solution is tracked around a triangle
//!    `p_R -> p_1 -> p_2 -> p_R` whose corners differ from `p_R` in the squared lengths only;
//!    an endpoint that is a new regular solution at `p_R` is added. A loop permutes the isolated
//!    solutions of each irreducible component of the robot's solution variety, so the loops
//!    complete every component that has a seed, and the seeds reach every component (step 2).
//!    The loops stop when [`PrepareOptions::quiet_loops`] loops in a row found nothing new: the
//!    completeness check. Where the seeds are as many as the generic count, they are complete
//!    already (no parameter point has more regular isolated solutions), and the loops stop as
//!    soon as every seed has been reached again: usually after one. A loop path that fails is
//!    tracked once more with careful options. A seed that no loop path reaches again is not a
//!    regular solution of the robot's family and is left out: on the octahedral crane such
//!    seeds are huge (`|z|` in the thousands) and ill-conditioned approximations of solutions
//!    at infinity.
//!
//! 4. **Nearly degenerate geometry.** Where the robot is within rounding of a degenerate design
//!    for a subset (attach points `1e-9` off a line through `G`, say), its isolated solutions
//!    come in clusters: two generic paths end at one point at `p_R` although path jumping was
//!    ruled out, or two solutions are closer than [`CLUSTER_TOL`]. Such a subset is left out of
//!    the start system, and a solve tracks it from the generic start solutions, as before.
//!
//! A generic subset of a generic robot keeps all its generic solutions; a special one keeps fewer
//! (a shared pulley: 40 of the 156 of a 3-3 system), and a solve then tracks exactly those, along
//! a path on which only the lengths change, so that no path runs into the degenerate sets.
//!
//! Every random choice is drawn from the seed before any work starts, and each subset is
//! prepared independently, so the start system does not depend on the number of threads.

use std::time::Instant;

use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use rayon::prelude::*;

use super::start_system::{geometry_scaling, Preparation, StartSystem, SubsetStart};
use super::subset::{subset_kind, SubsetKind};
use crate::distribution::combinations;
use crate::error::{method_err, model_err, Error};
use crate::homotopy::monodromy::complex_normal;
use crate::homotopy::parameter::detour_point;
use crate::homotopy::{
    same_point, track_paths, PathCounts, PathResult, PathStatus, TrackerOptions,
};
use crate::homotopy::{solve_from_start, ParameterHomotopy, Retries};
use crate::linalg::{CVector3, C64};
use crate::robot::Robot;
use crate::run::RunContext;
use crate::start::{stored_start, StartData};
use crate::systems::mm::{quaternion_isotropy, MmParams};
use crate::systems::Scaling;

/// A solution with `|e . e| / |e|^2` below this is spurious (the rotation is not defined there).
const ISOTROPY_TOL: f64 = 1e-6;
/// Two solutions closer than this (relative, see [`same_point`]) are the same.
const SAME_TOL: f64 = 1e-7;
/// A solution at `p_R` has a residual below this times the square of its size.
const RESIDUAL_TOL: f64 = 1e-9;
/// Other base points the generic paths that failed are tracked to (step 2).
pub const RESEEDS: usize = 3;
/// Two distinct solutions at `p_R` closer than this (relative) are a cluster: the geometry is
/// nearly degenerate for that subset.
pub const CLUSTER_TOL: f64 = 1e-4;

/// Options of [`prepare`].
#[derive(Debug, Clone, Copy)]
pub struct PrepareOptions {
    /// Seed of the random base points and loops.
    pub seed: u64,
    /// Worker threads; 0 uses every core.
    pub threads: usize,
    /// Loops in a row that must find nothing new before a subset is complete. Where the seeds
    /// already number the generic count, the loops stop once every seed has been reached again.
    pub quiet_loops: usize,
    /// Most loops per subset.
    pub max_loops: usize,
    /// Retries of the generic paths that fail on their way to `p_R`: by default the local
    /// detours, which recover most failed paths cheaply, then careful options for the paths that
    /// still fail, but no full detours (which track every path again). The loops find again
    /// what a path that still fails would have reached only if that solution shares a
    /// monodromy orbit with another seed: loops in the lengths alone do not act transitively.
    pub retries: Retries,
}

impl Default for PrepareOptions {
    fn default() -> Self {
        PrepareOptions {
            seed: 0,
            threads: 0,
            quiet_loops: 3,
            max_loops: 40,
            retries: Retries {
                careful: true,
                ..Retries::local()
            },
        }
    }
}

/// The taut subsets of `robot` whose equilibria the direct problem finds by homotopy: 2 to
/// `min(n, 6)` cables, of the generic kind, largest first, then in lexicographic order.
pub fn homotopy_subsets(robot: &Robot) -> Vec<Vec<usize>> {
    let n = robot.n_cables();
    (2..=n.min(6))
        .rev()
        .flat_map(|m| combinations(n, m))
        .filter(|t| subset_kind(robot, t) == SubsetKind::Generic)
        .collect()
}

/// The random choices of one subset, drawn in subset order before any work starts.
struct Draw {
    chart: [C64; 4],
    rho2: Vec<C64>,
    loops: u64,
}

/// Prepare the start system of `robot`'s geometry (see the module documentation). The cable
/// lengths of `robot`, if any, play no role.
///
/// # Errors
/// [`Error::Model`] if a thread pool cannot be built; [`Error::Method`] if the preparation was
/// stopped (`run`'s deadline passed, or it was cancelled) before it finished.
///
/// `run` counts the prepared subsets (`done` of `total`), not the paths.
///
/// ```
/// use cablestatics_core::dgp::prepare::{prepare, PrepareOptions};
/// use cablestatics_core::{Cable, Robot, RunContext};
/// use nalgebra::Vector3;
/// // Two cables from one pulley and a third one: the pair hangs like a pendulum (closed form),
/// // the two other pairs and the triple are prepared.
/// let c = |n: &str, a: [f64; 3], b: [f64; 3]| {
///     Cable::new(n, Vector3::from(a), Vector3::from(b), None)
/// };
/// let cables = vec![
///     c("1", [0.0, 0.0, 5.0], [-0.4, 0.2, 0.1]),
///     c("2", [0.0, 0.0, 5.0], [0.4, 0.25, 0.0]),
///     c("3", [4.0, 3.0, 5.0], [0.05, -0.4, 0.05]),
/// ];
/// let robot = Robot::new("pulley", cables, 100.0, -Vector3::z(), Vector3::zeros()).unwrap();
/// let start = prepare(&robot, &PrepareOptions::default(), &RunContext::unbounded()).unwrap();
/// assert_eq!(start.subsets.len(), 3);
/// // Fewer solutions than the 156 of a generic 3-3 system.
/// assert!(start.subsets[0].start.solutions.len() < 156);
/// ```
pub fn prepare(
    robot: &Robot,
    options: &PrepareOptions,
    run: &RunContext,
) -> Result<StartSystem, Error> {
    let subsets = homotopy_subsets(robot);
    let scaling = geometry_scaling(robot);
    let mut rng = ChaCha20Rng::seed_from_u64(options.seed);
    let draws: Vec<Draw> = subsets
        .iter()
        .map(|t| Draw {
            chart: [(); 4].map(|_| complex_normal(&mut rng)),
            rho2: t
                .iter()
                .map(|_| C64::new(1.0, 0.0) + complex_normal(&mut rng))
                .collect(),
            loops: rng.next_u64(),
        })
        .collect();
    run.set_total(subsets.len());
    // The paths stop with `run` but do not count in it.
    let paths = run.child();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.threads)
        .build()
        .map_err(|e| model_err(format!("cannot start {} threads: {e}", options.threads)))?;
    let prepared: Vec<SubsetStart> = pool.install(|| {
        subsets
            .par_iter()
            .zip(&draws)
            .map(|(taut, draw)| {
                let s = prepare_subset(robot, &scaling, taut, draw, options, &paths);
                run.advance();
                s
            })
            .collect::<Vec<_>>()
            .into_iter()
            .flatten()
            .collect()
    });
    if let Some(why) = run.stopped() {
        return Err(method_err(format!(
            "the preparation of the start system was stopped ({}) before it finished",
            why.name()
        ))
        .into());
    }
    Ok(StartSystem::new(robot, options.seed, prepared))
}

/// The base point `p_R` of the subset `taut`: the robot's geometry in the units of `scaling`,
/// the chart and the squared lengths of `draw`.
fn base_point(robot: &Robot, scaling: &Scaling, taut: &[usize], draw: &Draw) -> MmParams {
    let real = |v: nalgebra::Vector3<f64>| v.map(|c| C64::new(c, 0.0));
    let anchors: Vec<CVector3> = taut
        .iter()
        .map(|&i| real((robot.anchor(i) - scaling.center) / scaling.length))
        .collect();
    let attach: Vec<CVector3> = taut
        .iter()
        .map(|&i| real(robot.attach_from_g(i) / scaling.length))
        .collect();
    let chart = nalgebra::Vector4::from_column_slice(&draw.chart);
    MmParams::new(&anchors, &attach, &draw.rho2, real(robot.gravity()), chart)
}

/// Whether `z` is a solution of `F(.; p)` that a start system keeps: a small residual, finite,
/// away from `e . e = 0`.
fn acceptable(p: &MmParams, z: &[C64]) -> bool {
    let size = z.iter().map(|v| v.norm()).fold(1.0f64, f64::max);
    size.is_finite()
        && quaternion_isotropy(z) > ISOTROPY_TOL
        && p.residual_norm(z) <= RESIDUAL_TOL * size * size
}

/// Steps 2 to 4 of the module documentation for one subset; `None` where the geometry is
/// nearly degenerate for it.
fn prepare_subset(
    robot: &Robot,
    scaling: &Scaling,
    taut: &[usize],
    draw: &Draw,
    options: &PrepareOptions,
    run: &RunContext,
) -> Option<SubsetStart> {
    let start = Instant::now();
    let m = taut.len();
    let base = base_point(robot, scaling, taut, draw);
    let generic = stored_start(m).expect("stored start data for m = 2..=6");
    let tracker = TrackerOptions::default();
    let careful = tracker.careful();
    let (results, _) = solve_from_start(
        &generic.params,
        &generic.solutions,
        &base,
        &tracker,
        &options.retries,
        run,
    );
    let counts = PathCounts::of(results.iter().map(|r| &r.status));
    let mut known: Vec<Vec<C64>> = Vec::new();
    let mut collisions = 0;
    // The start points whose paths gave no seed.
    let mut failed: Vec<Vec<C64>> = Vec::new();
    for (r, z) in results.iter().zip(&generic.solutions) {
        if r.status == PathStatus::Success && acceptable(&base, &r.endpoint) {
            if known.iter().any(|k| same_point(k, &r.endpoint, SAME_TOL)) {
                collisions += 1;
            } else {
                known.push(r.endpoint.clone());
            }
        } else {
            failed.push(z.clone());
        }
    }
    let mut rng = ChaCha20Rng::seed_from_u64(draw.loops);
    let corner = |rng: &mut ChaCha20Rng| {
        let mut p = base;
        for k in 0..m {
            p.rho2[k] = C64::new(1.0, 0.0) + complex_normal(rng);
        }
        p
    };
    // The generic paths that did not end at a seed (failed, declared at infinity or singular, or
    // at a point not kept) are tracked to other base points. Whether a generic path ends at an isolated solution is
    // the same at every general point of the robot's length space, so a path that lost its
    // root at `p_R` to rounding reaches it elsewhere; what they reach there is brought to
    // `p_R` in the lengths. A root alone in its monodromy orbit is found only this way if its
    // own path was lost.
    for attempt in 0..RESEEDS {
        if failed.is_empty() || run.is_stopped() {
            break;
        }
        // Even attempts: another base point of the robot's length space, where the path ends
        // in the robot's family. Odd ones: a point of the generic parameter space off the
        // segment, for a path that fails before it nears the family.
        let (other, in_family) = if attempt % 2 == 0 {
            (corner(&mut rng), true)
        } else {
            (detour_point(&generic.params, &base, attempt / 2), false)
        };
        let (there, _) = solve_from_start(
            &generic.params,
            &failed,
            &other,
            &tracker,
            &options.retries,
            run,
        );
        let usable = |r: &PathResult| {
            r.status == PathStatus::Success && (!in_family || acceptable(&other, &r.endpoint))
        };
        let reached: Vec<Vec<C64>> = there
            .iter()
            .filter(|r| usable(r))
            .map(|r| r.endpoint.clone())
            .collect();
        let back = track_paths(
            &ParameterHomotopy::new(other, base),
            &reached,
            &tracker,
            run,
        );
        for r in back {
            if r.status == PathStatus::Success
                && acceptable(&base, &r.endpoint)
                && !known.iter().any(|k| same_point(k, &r.endpoint, SAME_TOL))
            {
                known.push(r.endpoint);
            }
        }
        // The next attempts take the paths that failed again; one that ends at infinity or
        // singular at a second point of the family does so at every point.
        failed = failed
            .into_iter()
            .zip(&there)
            .filter(|(_, r)| matches!(r.status, PathStatus::Failed(_)))
            .map(|(z, _)| z)
            .collect();
    }
    let seeds = known.len();
    // A point of the parameter space has at most the generic count of regular isolated
    // solutions, so seeds that many are all of them (a generic subset of a generic robot): the
    // loops only check that each is reached again, and stop once every one has been.
    let complete = seeds >= generic.solutions.len();
    let mut reached = vec![false; known.len()];
    let (mut loops, mut quiet, mut loop_failures) = (0, 0, 0);
    let mut history = Vec::new();
    while quiet < options.quiet_loops
        && !(complete && quiet > 0 && reached.iter().all(|&r| r))
        && loops < options.max_loops
        && !run.is_stopped()
    {
        loops += 1;
        let (p1, p2) = (corner(&mut rng), corner(&mut rng));
        let mut points = known.clone();
        for (a, b) in [(base, p1), (p1, p2), (p2, base)] {
            let h = ParameterHomotopy::new(a, b);
            let mut legs = track_paths(&h, &points, &tracker, run);
            // A leg that fails is tracked once more with careful options.
            let failed: Vec<usize> = (0..legs.len())
                .filter(|&i| matches!(legs[i].status, PathStatus::Failed(_)))
                .collect();
            if !failed.is_empty() {
                let again: Vec<Vec<C64>> = failed.iter().map(|&i| points[i].clone()).collect();
                let retried = track_paths(&h, &again, &careful, run);
                for (i, r) in failed.into_iter().zip(retried) {
                    legs[i] = r;
                }
            }
            points = Vec::with_capacity(legs.len());
            for r in legs {
                if r.status == PathStatus::Success {
                    points.push(r.endpoint);
                } else if r.status != PathStatus::Untracked {
                    loop_failures += 1;
                }
            }
        }
        let mut added = 0;
        for z in points {
            if !acceptable(&base, &z) {
                loop_failures += 1;
                continue;
            }
            match known.iter().position(|k| same_point(k, &z, SAME_TOL)) {
                Some(j) => reached[j] = true,
                None => {
                    known.push(z);
                    reached.push(true);
                    added += 1;
                }
            }
        }
        history.push(known.len());
        quiet = if added == 0 { quiet + 1 } else { 0 };
    }
    let solutions: Vec<Vec<C64>> = known
        .into_iter()
        .zip(&reached)
        .filter_map(|(z, &r)| r.then_some(z))
        .collect();
    let dropped = history.last().copied().unwrap_or(seeds) - solutions.len();
    if collisions > 0 || clustered(&solutions) {
        return None;
    }
    Some(SubsetStart {
        taut: taut.to_vec(),
        start: StartData {
            seed: options.seed,
            params: base,
            solutions,
        },
        preparation: Preparation {
            generic: counts,
            seeds,
            loops,
            history,
            dropped,
            loop_failures,
            seconds: start.elapsed().as_secs_f64(),
        },
    })
}

/// Whether two of `solutions` are closer than [`CLUSTER_TOL`].
fn clustered(solutions: &[Vec<C64>]) -> bool {
    solutions.iter().enumerate().any(|(i, a)| {
        solutions[i + 1..]
            .iter()
            .any(|b| same_point(a, b, CLUSTER_TOL))
    })
}

//! Warm starts: the complete solution set of one solve as the start of the next solve of the
//! same robot at nearby lengths.
//!
//! A solve from the robot's own start system ([`super::StartSystem`]) tracks, per taut subset,
//! the `N` solutions at the base point `p_R` to the target `p(L)`: `p_R` with its squared
//! lengths replaced by the robot's. When every path ends at a regular solution and no two end
//! at the same one, those `N` endpoints are every isolated solution of `p(L)` (there are `N` for
//! a generic point of the family), so `p(L)` with them is a start system as good as `p_R`. The
//! next solve, at lengths `L'`, tracks them from `p(L)` to `p(L')`: a much shorter path.
//!
//! Why the set is complete: the number of isolated solutions of any member of the family,
//! counted with multiplicity, is at most `N`, the number at a generic member. So `N` distinct
//! regular solutions at `p(L')` are all of them, whichever path each came along; a path that
//! jumps onto another one's ends at a duplicate, and the check below catches it.
//!
//! Between two real length vectors the straight segment meets the real discriminant wherever
//! two real equilibria meet and turn complex, so the paths follow a complex arc instead
//! ([`ArcHomotopy`]), which meets the discriminant with probability zero. The checks are those
//! of the start: every one of the `N` paths regular and successful, and no two endpoints equal.
//! When they fail (a path lost or jumping onto another), the subset is solved from the robot's
//! start system, as without a warm start.

use super::start_system::{GeometryKey, SubsetStart};
use crate::homotopy::arc::ArcHomotopy;
use crate::homotopy::{colliding_paths, track_paths, PathResult, PathStatus, TrackerOptions};
use crate::linalg::C64;
use crate::run::RunContext;
use crate::systems::mm::MmParams;

/// One subset's complete solution set at the lengths of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct WarmSubset {
    /// The taut cables (ascending).
    pub taut: Vec<usize>,
    /// The parameters solved for: the robot's start point with the solve's squared lengths.
    pub params: MmParams,
    /// Every isolated solution there, one per path of the robot's start system.
    pub solutions: Vec<Vec<C64>>,
}

/// The complete solution sets of one solve, per subset that had one: what a solve at nearby
/// lengths starts from ([`super::DgpOptions::warm`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WarmStart {
    /// The key of the robot's start system the solve used: a warm start goes with it only.
    pub key: GeometryKey,
    /// The subsets whose paths all ended at distinct regular solutions.
    pub subsets: Vec<WarmSubset>,
}

impl WarmStart {
    /// The complete solution set of the subset `taut`, if the solve had one.
    pub fn subset(&self, taut: &[usize]) -> Option<&WarmSubset> {
        self.subsets.iter().find(|s| s.taut == taut)
    }

    /// Number of subsets that can start warm.
    pub fn len(&self) -> usize {
        self.subsets.len()
    }

    /// Whether no subset can start warm.
    pub fn is_empty(&self) -> bool {
        self.subsets.is_empty()
    }
}

/// `results` as a complete solution set at `params`, if they are one: as many as the start
/// system's paths, every one successful (regular), no two at the same point.
pub(crate) fn complete_set(
    taut: &[usize],
    params: &MmParams,
    start: &SubsetStart,
    results: &[PathResult],
) -> Option<WarmSubset> {
    let complete = results.len() == start.start.solutions.len()
        && results.iter().all(|r| r.status == PathStatus::Success)
        && colliding_paths(results).is_empty();
    complete.then(|| WarmSubset {
        taut: taut.to_vec(),
        params: *params,
        solutions: results.iter().map(|r| r.endpoint.clone()).collect(),
    })
}

/// The tracker's options for a short path between two regular points: a first step over the
/// whole path, and steps up to it (the predictor's error and the corrector's contraction still
/// set them: on Table III's robot, a hundredth of the lengths takes 1.5 steps), and no watch for
/// divergence (a path that leaves the regular solutions fails the checks anyway).
fn short_path_options(options: &TrackerOptions) -> TrackerOptions {
    TrackerOptions {
        initial_step: 1.0,
        max_step: 1.0,
        valuation_divergence: false,
        ..options.clone()
    }
}

/// The paths from a complete solution set at `warm.params` to `target`, along a complex arc
/// between them; `None` if they are not a complete set there (a path failed,
/// ended singular or at infinity, or two ended at the same point), or the run stopped. Each path
/// counts one step of `run` only when the set is complete: otherwise the subset is solved
/// again, and counted, from the robot's start system.
pub(crate) fn track_warm(
    warm: &WarmSubset,
    start: &SubsetStart,
    target: &MmParams,
    options: &TrackerOptions,
    run: &RunContext,
) -> Option<Vec<PathResult>> {
    let quiet = run.child();
    let options = &short_path_options(options);
    let results = track_paths(
        &ArcHomotopy::new(warm.params, *target),
        &warm.solutions,
        options,
        &quiet,
    );
    complete_set(&warm.taut, target, start, &results)?;
    for _ in &results {
        run.advance();
    }
    Some(results)
}

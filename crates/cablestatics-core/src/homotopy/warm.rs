//! Warm starts: the complete solution set of a parameter point as the start of a solve at a
//! nearby point of the same family.
//!
//! A family `F(z; p)` has `N` isolated solutions at a generic point `p`, and at most `N`
//! (counted with multiplicity) at any point. So when `N` paths end at `N` distinct regular
//! solutions of `p`, those are every isolated solution there, whichever path each came along: a
//! path that jumps onto another one's ends at a duplicate, which the check catches. Such a set
//! ([`WarmSet`]) starts a solve at a nearby point `p'` as well as the family's start system
//! does, along a much shorter path.
//!
//! Between two real parameter points the straight segment meets the real discriminant wherever
//! two real solutions meet and turn complex, so the paths follow a complex arc instead
//! ([`ArcHomotopy`]). The checks at `p'` are those at `p`; when they fail (a path lost or
//! jumping onto another), the caller solves `p'` from the family's start system instead.

use super::arc::ArcHomotopy;
use super::parameter::ParameterPoint;
use super::{colliding_paths, track_paths, PathResult, PathStatus, TrackerOptions};
use crate::linalg::C64;
use crate::run::RunContext;

/// Every isolated solution at a parameter point, one per path of the family's start system.
#[derive(Debug, Clone, PartialEq)]
pub struct WarmSet<P> {
    /// The parameter point.
    pub params: P,
    /// Its solutions.
    pub solutions: Vec<Vec<C64>>,
}

impl<P: ParameterPoint> WarmSet<P> {
    /// The endpoints of `results` at `params` as a complete set, if they are one: `expected`
    /// paths (the family's count), every one successful (regular), no two at the same point.
    pub fn of(params: &P, results: &[PathResult], expected: usize) -> Option<WarmSet<P>> {
        let complete = results.len() == expected
            && results.iter().all(|r| r.status == PathStatus::Success)
            && colliding_paths(results).is_empty();
        complete.then(|| WarmSet {
            params: params.clone(),
            solutions: results.iter().map(|r| r.endpoint.clone()).collect(),
        })
    }

    /// The paths from this set to `target` along a complex arc, if they end at a complete set
    /// there ([`WarmSet::of`]); `None` otherwise, or if the run stopped. Each path counts one
    /// step of `run` only when the set is complete: otherwise the caller solves `target` again,
    /// and counts it, from the family's start system.
    pub fn track_to(
        &self,
        target: &P,
        options: &TrackerOptions,
        run: &RunContext,
    ) -> Option<Vec<PathResult>> {
        let quiet = run.child();
        let homotopy = ArcHomotopy::new(self.params.clone(), target.clone());
        let results = track_paths(
            &homotopy,
            &self.solutions,
            &short_path_options(options),
            &quiet,
        );
        WarmSet::of(target, &results, self.solutions.len())?;
        for _ in &results {
            run.advance();
        }
        Some(results)
    }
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

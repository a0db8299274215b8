//! Outcome of tracking one path: [`PathStatus`] and [`PathResult`].

use crate::linalg::C64;

/// Why a path failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FailReason {
    /// The step size fell below the minimum away from the endgame zone near `s = 1`.
    MinStepSize {
        /// Where the path stopped.
        s: f64,
    },
    /// The step budget ran out.
    TooManySteps {
        /// Where the path stopped.
        s: f64,
    },
    /// The path crawled: over a window of steps it covered almost none of the rest of the
    /// segment (see [`super::TrackerOptions::progress_window`]).
    NoProgress {
        /// Where the path stopped.
        s: f64,
    },
    /// The Jacobian became exactly singular (or non-finite) during tracking.
    SingularJacobian {
        /// Where the path stopped.
        s: f64,
    },
    /// The path reached `s = 1` but Newton's method on the target system did not converge from
    /// its endpoint although the Jacobian there is well conditioned.
    EndpointNotConverged,
}

/// Final status of a path. Every tracked path gets exactly one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PathStatus {
    /// A nonsingular solution of the target system, refined by Newton's method.
    Success,
    /// The path ends at a singular point of the target system (ill-conditioned Jacobian): a
    /// multiple root, or a point of a positive-dimensional solution set.
    Singular,
    /// The path diverges (its norm grows without bound as `s -> 1`), or ends on a pole of the
    /// system (for the m-m system a quaternion with `e . e = 0`): no solution at its end.
    AtInfinity,
    /// The tracker gave up.
    Failed(FailReason),
    /// Not tracked to its end: the solve stopped (deadline or cancel) before this path started,
    /// or before the re-tracking that guards it against path jumping (see
    /// [`crate::run::RunContext`]).
    Untracked,
}

impl PathStatus {
    /// Whether the status is [`PathStatus::Success`].
    pub fn is_success(&self) -> bool {
        matches!(self, PathStatus::Success)
    }

    /// Short lowercase name: `success`, `singular`, `at_infinity`, `failed` or `untracked`.
    pub fn name(&self) -> &'static str {
        match self {
            PathStatus::Success => "success",
            PathStatus::Singular => "singular",
            PathStatus::AtInfinity => "at_infinity",
            PathStatus::Failed(_) => "failed",
            PathStatus::Untracked => "untracked",
        }
    }
}

/// Result of tracking one path from `s = 0` towards `s = 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct PathResult {
    /// Last point of the path: the refined solution at `s = 1` for [`PathStatus::Success`] and
    /// [`PathStatus::Singular`], the last tracked point otherwise.
    pub endpoint: Vec<C64>,
    /// Final status.
    pub status: PathStatus,
    /// Value of `s` at `endpoint` (1 unless the path stopped early).
    pub s: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Condition number of the Jacobian `H_z` at the endpoint after equilibration (columns scaled
    /// by `max(1, |z_j|)`, rows to unit norm); infinite if singular, NaN for paths that did not
    /// reach `s = 1`. Below [`super::TrackerOptions::stall_singular_condition`] it is the
    /// Frobenius condition number, an upper bound within a factor `n` of the 2-norm one, which
    /// decides the same; above, the 2-norm condition number.
    pub condition: f64,
    /// Max-norm of `H(endpoint, s)`.
    pub residual: f64,
    /// Winding number of the path about `s = 1`, found by the power-series endgame (the
    /// endpoint is then extrapolated in `(1 - s)^(1/c)`); 1 for a path that reached its end by
    /// tracking.
    pub winding_number: usize,
}

impl PathResult {
    /// The result of a path that was not tracked from the start point `start`.
    pub fn untracked(start: &[C64]) -> PathResult {
        PathResult {
            endpoint: start.to_vec(),
            status: PathStatus::Untracked,
            s: 0.0,
            steps: 0,
            rejected: 0,
            condition: f64::NAN,
            residual: f64::NAN,
            winding_number: 1,
        }
    }

    /// Whether the path ended at a nonsingular target solution.
    pub fn is_success(&self) -> bool {
        self.status.is_success()
    }

    /// Whether every coordinate of the endpoint is real up to `tol` relative to the endpoint's
    /// norm (`|Im z_k| <= tol * max(1, |z|)`).
    pub fn is_real(&self, tol: f64) -> bool {
        let scale = self
            .endpoint
            .iter()
            .map(|v| v.norm())
            .fold(1.0f64, f64::max);
        self.endpoint.iter().all(|v| v.im.abs() <= tol * scale)
    }
}

/// How many paths ended with each status: the statistics of a list of statuses, computed from
/// them once.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PathCounts {
    /// Paths in all.
    pub paths: usize,
    /// [`PathStatus::Success`].
    pub success: usize,
    /// [`PathStatus::Singular`].
    pub singular: usize,
    /// [`PathStatus::AtInfinity`].
    pub at_infinity: usize,
    /// [`PathStatus::Failed`], whatever the reason.
    pub failed: usize,
    /// [`PathStatus::Untracked`].
    pub untracked: usize,
}

impl PathCounts {
    /// Whether every path is counted once: the counts of the statuses add up to the paths.
    pub fn is_complete(&self) -> bool {
        self.success + self.singular + self.at_infinity + self.failed + self.untracked == self.paths
    }

    /// The counts of `statuses`.
    pub fn of<'a>(statuses: impl IntoIterator<Item = &'a PathStatus>) -> PathCounts {
        let mut c = PathCounts::default();
        for s in statuses {
            c.paths += 1;
            match s {
                PathStatus::Success => c.success += 1,
                PathStatus::Singular => c.singular += 1,
                PathStatus::AtInfinity => c.at_infinity += 1,
                PathStatus::Failed(_) => c.failed += 1,
                PathStatus::Untracked => c.untracked += 1,
            }
        }
        c
    }
}

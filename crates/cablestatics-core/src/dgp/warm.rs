//! Warm starts of the direct problem: the complete solution sets of one solve as the start of
//! the next solve of the same robot at nearby lengths ([`crate::homotopy::warm`]).
//!
//! A solve from the robot's own start system ([`super::StartSystem`]) tracks, per taut subset,
//! the `N` solutions at the base point `p_R` to the target `p(L)`: `p_R` with its squared
//! lengths replaced by the robot's. When they end at a complete set, `p(L)` with them starts
//! the next solve, at lengths `L'`, along a short complex arc to `p(L')`; a subset whose set
//! is not complete, or whose warm paths fail the checks, is solved from `p_R` as without a warm
//! start.

use super::start_system::GeometryKey;
use crate::homotopy::warm::WarmSet;
use crate::systems::mm::MmParams;

/// One subset's complete solution set at the lengths of a solve.
#[derive(Debug, Clone, PartialEq)]
pub struct WarmSubset {
    /// The taut cables (ascending).
    pub taut: Vec<usize>,
    /// The robot's start point with the solve's squared lengths, and every solution there.
    pub set: WarmSet<MmParams>,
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

//! The read-only views of [`Aes`] (a pure move out of `aes.rs`): its
//! configuration, state, last path set and evaluations, the active and
//! fine paths, and the replan count.

use super::{Aes, AesConfig};
use crate::geometry::Pose2;
use crate::path::Path;
use crate::planner::PathSet;
use crate::ranking::PathEvaluation;
use crate::selection::FinePath;
use crate::state_machine::AesState;

impl Aes {
    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &AesConfig {
        &self.config
    }

    /// The current state.
    #[must_use]
    pub fn state(&self) -> AesState {
        self.sm_state.state
    }

    /// The path set planned in the last cycle that planned (road-aligned
    /// frame of that cycle); empty after a cycle in which the threat gate
    /// ([`crate::threat`]) skipped the planning.
    #[must_use]
    pub fn path_set(&self) -> &PathSet {
        &self.path_set
    }

    /// The evaluations of [`Aes::path_set`], in the same order.
    #[must_use]
    pub fn evaluations(&self) -> &[PathEvaluation] {
        &self.evaluations
    }

    /// The path being driven and the pose of its frame in the odometry frame.
    #[must_use]
    pub fn active_path(&self) -> Option<(&Path, Pose2)> {
        self.manoeuvre
            .as_ref()
            .map(|m| (&m.path, m.odometry_from_path))
    }

    /// The fine samples of the active path (empty outside regulation).
    #[must_use]
    pub fn fine_path(&self) -> &FinePath {
        &self.fine_path
    }

    /// Replans since the last reset.
    #[must_use]
    pub fn replans(&self) -> u32 {
        self.replans
    }
}

//! Errors raised on bad input. Every message is one line that names the offending field.

use thiserror::Error;

/// An invalid robot description (geometry, weight, gravity or cable lengths).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{0}")]
pub struct ModelError(pub String);

/// An invalid pose or an invalid request at a pose (non-finite numbers, zero quaternion,
/// a matrix that is not a rotation, cable indices out of range).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{0}")]
pub struct PoseError(pub String);

/// A robot outside the scope of a method (for example the closed-form 2-2 method applied to a
/// robot with three cables, or to one that violates the paper's assumption A).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{0}")]
pub struct MethodError(pub String);

/// Any error of the public API.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// See [`ModelError`].
    #[error(transparent)]
    Model(#[from] ModelError),
    /// See [`PoseError`].
    #[error(transparent)]
    Pose(#[from] PoseError),
    /// See [`MethodError`].
    #[error(transparent)]
    Method(#[from] MethodError),
}

pub(crate) fn model_err(msg: impl Into<String>) -> ModelError {
    ModelError(msg.into())
}

pub(crate) fn pose_err(msg: impl Into<String>) -> PoseError {
    PoseError(msg.into())
}

pub(crate) fn method_err(msg: impl Into<String>) -> MethodError {
    MethodError(msg.into())
}

//! Errors of the swimmer analysis.

use crate::continuation::ContinuationError;
use crate::model::ModelError;
use thiserror::Error;

/// Why an analysis of the swimmer failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AnalysisError {
    /// Invalid model parameters or state.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The continuation engine failed (bad settings, Newton failure, ...).
    #[error(transparent)]
    Continuation(#[from] ContinuationError),
    /// A closed-form branch computation failed.
    #[error(transparent)]
    Branch(#[from] crate::branches::BranchError),
    /// A time integration failed (boxed: the simulation error is large).
    #[error(transparent)]
    Simulation(Box<crate::simulate::SimError>),
    /// Invalid analysis settings.
    #[error("invalid analysis setting `{field}`: {reason}")]
    InvalidSettings {
        /// Field name.
        field: &'static str,
        /// What is wrong.
        reason: &'static str,
    },
    /// There is no planar tumbling branch for these parameters (e.g. `h != 0` or `alpha = 0`).
    #[error("no planar tumbling branch: {reason}")]
    NoTumbling {
        /// Why.
        reason: &'static str,
    },
}

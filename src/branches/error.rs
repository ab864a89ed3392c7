//! Errors of the closed-form branch solvers.

use crate::model::ModelError;
use thiserror::Error;

/// Why a synchronous solution could not be produced.
///
/// Every public function of [`crate::branches`] returns this instead of
/// panicking; invalid input (NaN, `omega <= 0`, `alpha < 0`, a joint angle
/// outside `(0, pi)`) is reported as [`BranchError::InvalidInput`] or
/// [`BranchError::OutOfDomain`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BranchError {
    /// The underlying model rejected the parameters or the state.
    #[error("model error: {0}")]
    Model(#[from] ModelError),
    /// An argument is NaN, infinite or has the wrong sign.
    #[error("invalid input `{name}` = {value}: {reason}")]
    InvalidInput {
        /// Argument name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What is required.
        reason: &'static str,
    },
    /// The requested solution does not exist at this point (an existence
    /// condition is violated), e.g. `|omega a_3| > 1` for tumbling.
    #[error("no solution: {condition} violated at {name} = {value}")]
    OutOfDomain {
        /// The violated condition.
        condition: &'static str,
        /// Which variable.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// The solution family does not exist for these parameters at all
    /// (e.g. planar tumbling with `h != 0`).
    #[error("not available: {reason}")]
    NotAvailable {
        /// Why.
        reason: &'static str,
    },
    /// The bracketed root finder did not produce a root with a small residual.
    #[error("root finding failed on [{a}, {b}]: {reason} (residual {residual:e})")]
    RootNotFound {
        /// Bracket start.
        a: f64,
        /// Bracket end.
        b: f64,
        /// Residual at the best point found.
        residual: f64,
        /// Why.
        reason: &'static str,
    },
}

pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<f64, BranchError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(BranchError::InvalidInput { name, value, reason: "must be finite" })
    }
}

pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64, BranchError> {
    check_finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(BranchError::InvalidInput { name, value, reason: "must be > 0" })
    }
}

/// Joint angle must lie in the open interval `(0, pi)`.
pub(crate) fn check_delta(value: f64) -> Result<f64, BranchError> {
    check_finite("delta", value)?;
    if value > 0.0 && value < std::f64::consts::PI {
        Ok(value)
    } else {
        Err(BranchError::OutOfDomain { condition: "0 < delta < pi", name: "delta", value })
    }
}

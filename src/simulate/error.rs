//! Errors of the simulation layer.

use crate::model::ModelError;
use thiserror::Error;

/// Everything that can go wrong when integrating, classifying or sweeping.
///
/// No function of [`crate::simulate`] panics on bad input: invalid settings,
/// non-finite starts, empty time spans and integrator failures are all
/// reported here.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A setting (tolerance, output step, window length, ...) is out of range.
    #[error("setting `{name}` = {value} is invalid: {reason}")]
    InvalidSetting {
        /// Setting name.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// What the setting must satisfy.
        reason: &'static str,
    },
    /// A start coordinate is NaN or infinite.
    #[error("start coordinate `{name}` must be finite, got {value}")]
    NonFiniteStart {
        /// Coordinate name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// The start orientation is not a rotation matrix.
    #[error("start orientation is not a rotation (|R^T R - I| = {deviation}, det = {det})")]
    NotARotation {
        /// Frobenius norm of `R^T R - I`.
        deviation: f64,
        /// Determinant.
        det: f64,
    },
    /// The end time is not after the start time (or either is not finite).
    #[error("time span [{t0}, {t_end}] is empty or not finite: t_end must be > t0")]
    EmptySpan {
        /// Start time (`t_m`).
        t0: f64,
        /// End time (`t_m`).
        t_end: f64,
    },
    /// The model refused a state or parameter set.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The ODE integrator failed (step limit, step-size underflow).
    #[error("integrator failed at t = {t}: {reason}")]
    Integrator {
        /// Time reached (`t_m`).
        t: f64,
        /// The integrator's message.
        reason: String,
    },
    /// The lab-frame integration is first-principles only
    /// ([`crate::model::ModelVariant::PaperPrinted`] exists only in the rotating frame).
    #[error("the lab-frame model is first-principles only; integrate the paper-printed variant in the rotating frame")]
    LabFrameVariant,
    /// A trajectory holds too few samples to analyse.
    #[error("trajectory too short for analysis: {reason}")]
    TooShort {
        /// What is missing.
        reason: &'static str,
    },
    /// A size (number of frequencies, samples, steps) is beyond the limit that
    /// keeps a call bounded in memory and time.
    #[error("`{name}` = {value:e} exceeds the limit {limit:e}: {reason}")]
    TooLarge {
        /// What is counted.
        name: &'static str,
        /// The requested (or implied) count.
        value: f64,
        /// The largest accepted count.
        limit: f64,
        /// Why, and what to change.
        reason: &'static str,
    },
    /// The run would take too long to integrate; refused before starting.
    /// The message gives the cause (field period, fastest rate) and a remedy.
    #[error("{cause}")]
    TooCostly {
        /// The cause, in the user's units where known.
        cause: String,
    },
    /// The ends given to [`crate::simulate::bisect`] do not have the regimes claimed.
    #[error("bisection end at f = {f_hz:e} Hz is {found}, not {claimed} as given")]
    BracketMismatch {
        /// The end's frequency (Hz).
        f_hz: f64,
        /// The regime given by the caller.
        claimed: super::regime::Regime,
        /// The regime simulated there.
        found: super::regime::Regime,
    },
    /// The field does not rotate (`omega = 0`): no field period to average over.
    #[error("the field frequency is zero: regimes and period means need omega != 0")]
    StaticField,
}

pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64, SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(SimError::InvalidSetting { name, value, reason: "must be finite and > 0" })
    }
}

/// `count <= limit`, else [`SimError::TooLarge`].
pub(crate) fn check_count(name: &'static str, count: f64, limit: f64, reason: &'static str) -> Result<(), SimError> {
    if count <= limit {
        Ok(())
    } else {
        Err(SimError::TooLarge { name, value: count, limit, reason })
    }
}

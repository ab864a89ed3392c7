//! Errors of the physical model.

use thiserror::Error;

/// Invalid parameters, or a state outside the model's domain.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A parameter is NaN or infinite.
    #[error("parameter `{name}` must be finite, got {value}")]
    NonFinite {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter that must be `>= 0` is negative (e.g. a stiffness `k < 0`).
    #[error("parameter `{name}` must be >= 0, got {value}")]
    Negative {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A parameter that must be `> 0` is not (e.g. `eta <= 0`, a length, a viscosity).
    #[error("parameter `{name}` must be > 0, got {value}")]
    NonPositive {
        /// Parameter name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A state coordinate is NaN or infinite.
    #[error("state coordinate `{name}` must be finite, got {value}")]
    NonFiniteState {
        /// Coordinate name.
        name: &'static str,
        /// Offending value.
        value: f64,
    },
    /// A minor radius is not smaller than the semi-major axis (the body is not prolate).
    #[error("link {link}: minor radius {radius} m must be < half the length {half_length} m (prolate spheroid)")]
    NotProlate {
        /// 1 (head) or 2 (tail).
        link: u8,
        /// Minor radius in metres.
        radius: f64,
        /// Half length in metres.
        half_length: f64,
    },
    /// The mobility problem is singular at this state (for example the ZXZ chart
    /// at `sin(theta) = 0`, or aligned links with `d_t = 0`).
    #[error("the model is singular at this state: {reason}")]
    Singular {
        /// What is singular.
        reason: &'static str,
    },
    /// The requested model variant is not defined for these parameters.
    #[error("model variant `{variant}` is not defined here: {reason}")]
    VariantUnavailable {
        /// Variant name.
        variant: &'static str,
        /// Why.
        reason: &'static str,
    },
}

pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ModelError::NonFinite { name, value })
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, ModelError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::NonPositive { name, value })
    }
}

pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, ModelError> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::Negative { name, value })
    }
}

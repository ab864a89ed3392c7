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
    /// An orientation that must be a rotation matrix is not one
    /// (`|Q^T Q - I|_F >= 1e-6` or `det Q <= 0`).
    #[error("the orientation is not a rotation (|Q^T Q - I| = {deviation:e}, det = {det:e})")]
    NotARotation {
        /// Frobenius norm of `Q^T Q - I`.
        deviation: f64,
        /// Determinant of `Q`.
        det: f64,
    },
    /// The joint angle reached `|delta| = pi`: the links overlap, outside the model's domain.
    #[error("joint angle |delta| = {delta:.4} rad reached pi (links overlap): outside the model's domain")]
    LinksOverlap {
        /// The joint angle reached (rad).
        delta: f64,
    },
    /// A quantity derived from valid inputs is not a usable number: it
    /// overflowed to infinity, became NaN, or underflowed to zero or a subnormal.
    #[error("{quantity} = {value:e} is out of floating-point range (from {inputs}): {hint}")]
    OutOfRange {
        /// The derived quantity (e.g. "the magnetic time t_m (s)").
        quantity: &'static str,
        /// Its computed value.
        value: f64,
        /// The inputs it came from, with their values.
        inputs: String,
        /// Which way the inputs are extreme.
        hint: &'static str,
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

/// `value` finite and, unless exactly zero is allowed (`zero_ok`), a normal
/// (not subnormal, not zero) number; else [`ModelError::OutOfRange`].
pub(crate) fn usable(
    quantity: &'static str,
    value: f64,
    zero_ok: bool,
    inputs: impl FnOnce() -> String,
    hint: &'static str,
) -> Result<f64, ModelError> {
    let ok = value.is_finite() && (value.is_normal() || (zero_ok && value == 0.0));
    if ok {
        Ok(value)
    } else {
        Err(ModelError::OutOfRange { quantity, value, inputs: inputs(), hint })
    }
}

/// `m` is a rotation matrix to `1e-6` (`|m^T m - I|_F < 1e-6`, `det m > 0`);
/// else [`ModelError::NotARotation`].
pub(crate) fn check_rotation(m: &nalgebra::Matrix3<f64>) -> Result<(), ModelError> {
    let deviation = (m.transpose() * m - nalgebra::Matrix3::identity()).norm();
    let det = m.determinant();
    if deviation < 1e-6 && det > 0.0 {
        Ok(())
    } else {
        Err(ModelError::NotARotation { deviation, det })
    }
}

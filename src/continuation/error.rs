//! The single error type of the continuation engine.

use thiserror::Error;

/// Every failure of the continuation engine, as a typed value.
///
/// No public function of [`crate::continuation`] panics or silently returns a
/// NaN on bad input: invalid settings, non-finite start data, a singular start,
/// a start off the solution branch, a collapsed step, or a failed eigenvalue
/// computation all come back as one of these variants.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContinuationError {
    /// A field of [`crate::continuation::ContinuationSettings`] is out of range.
    #[error("invalid settings: `{field}` {reason}")]
    InvalidSettings {
        /// Name of the offending field.
        field: &'static str,
        /// Human-readable reason.
        reason: String,
    },
    /// A NaN or infinity was met (in the start data, the residual, a Jacobian, ...).
    #[error("non-finite value in {context}")]
    NonFinite {
        /// Where the non-finite value was found.
        context: &'static str,
    },
    /// A vector of the wrong length was supplied (dynamic-size problems only).
    #[error("dimension mismatch: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Dimension reported by [`crate::continuation::Problem::dim`].
        expected: usize,
        /// Dimension of the supplied vector.
        got: usize,
    },
    /// The problem's own domain check ([`crate::continuation::Problem::validate`]) refused a state.
    #[error("state rejected by the problem: {0}")]
    Domain(String),
    /// Newton's method did not converge.
    #[error("Newton failed to converge after {iterations} iterations (residual {residual:e})")]
    NewtonFailed {
        /// Number of Newton iterations performed.
        iterations: usize,
        /// Max-norm of the residual at the last iterate (may be infinite).
        residual: f64,
    },
    /// The start point could not be corrected onto the branch at fixed parameter.
    #[error("start point is off the branch: Newton at fixed p = {p} failed (residual {residual:e})")]
    StartOffBranch {
        /// The (fixed) parameter value of the start.
        p: f64,
        /// Max-norm of the residual at the last Newton iterate.
        residual: f64,
    },
    /// The adaptive step size dropped below `ds_min`.
    #[error("step size collapsed below ds_min at p = {p} (ds = {ds:e})")]
    StepCollapsed {
        /// Parameter value of the last accepted point.
        p: f64,
        /// The rejected step size.
        ds: f64,
    },
    /// A linear system that must be regular was (numerically) singular.
    #[error("singular Jacobian: {context}")]
    SingularJacobian {
        /// Which matrix was singular.
        context: &'static str,
    },
    /// The eigenvalue solver failed (did not converge).
    #[error("eigenvalue computation failed: {reason}")]
    EigenFailed {
        /// Reason reported by the solver.
        reason: String,
    },
    /// `±iω` are not eigenvalues of `f_x` at the given point (to the relative
    /// tolerance stated by the function that returns it), so it is not a
    /// Hopf point with frequency `ω`.
    #[error("not a Hopf point: smallest singular value of f_x - i omega I is {residual:e} relative to the scale of f_x (omega = {omega})")]
    NotAHopfPoint {
        /// The frequency that was supplied or reached.
        omega: f64,
        /// `σ_min(f_x − iωI) / (‖f_x‖_F + ω)`.
        residual: f64,
    },
    /// Newton on the Hopf defining system did not converge.
    #[error("Hopf location failed: {reason}")]
    HopfLocationFailed {
        /// Why it failed.
        reason: String,
    },
    /// Branch switching at a branch point failed.
    #[error("branch switching failed: {reason}")]
    BranchSwitchFailed {
        /// Why it failed.
        reason: String,
    },
}

/// Shorthand result type of the engine.
pub type Result<T> = std::result::Result<T, ContinuationError>;

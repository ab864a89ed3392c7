//! Settings of a periodic-orbit continuation: one plain struct with
//! `Default` and `validate()`.

use super::super::error::{ContinuationError, Result};
use super::super::settings::Direction;

/// Which cycle bifurcations are monitored (all need the multipliers except the fold).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CycleDetection {
    /// Compute the Floquet multipliers at every point.
    pub floquet: bool,
    /// Fold of cycles: sign change of `dp/ds` (a multiplier through `+1`).
    pub fold: bool,
    /// Period doubling: a real multiplier through `−1`.
    pub period_doubling: bool,
    /// Neimark–Sacker: a complex pair through the unit circle.
    pub neimark_sacker: bool,
}

impl Default for CycleDetection {
    fn default() -> Self {
        CycleDetection { floquet: true, fold: true, period_doubling: true, neimark_sacker: true }
    }
}

/// All numerical settings of a periodic-orbit continuation.
///
/// Norm of an unknown `X = (u, T, p)`:
/// `‖X‖² = ∫₀¹ |u(τ)|² dτ + w_T T² + θ² p²` (the integral by the node
/// spacing), `w_T = period_weight`.
#[derive(Clone, Debug, PartialEq)]
pub struct OrbitSettings {
    /// Mesh intervals `NTST` (≥ 2).
    pub ntst: usize,
    /// Collocation points per interval `NCOL` (1..=7).
    pub ncol: usize,
    /// Initial arclength step (> 0).
    pub ds: f64,
    /// Smallest step; below it the run stops with `StepCollapsed`.
    pub ds_min: f64,
    /// Largest step.
    pub ds_max: f64,
    /// Maximum number of continuation steps after the start.
    pub max_steps: usize,
    /// Lower bound on `p` (the run stops at the first point below).
    pub p_min: f64,
    /// Upper bound on `p`.
    pub p_max: f64,
    /// The run stops at the first orbit with period above this.
    pub period_max: f64,
    /// Newton: weighted norm of the update `≤ newton_tol`.
    pub newton_tol: f64,
    /// Newton: `‖F‖_∞ ≤ residual_tol (1 + T)` at the accepted iterate.
    pub residual_tol: f64,
    /// Maximum Newton iterations per correction.
    pub newton_max_iter: usize,
    /// Maximum angle (radians) between successive tangents.
    pub max_angle: f64,
    /// Step growth after an easy correction (≥ 1).
    pub step_growth: f64,
    /// Parameter weight `θ > 0` in the norm.
    pub theta: f64,
    /// Weight `w_T ≥ 0` of the period in the norm.
    pub period_weight: f64,
    /// Which bifurcations to monitor.
    pub detect: CycleDetection,
    /// Arclength tolerance of the bifurcation location.
    pub location_tol: f64,
    /// A multiplier counts as unstable when `|μ| > 1 + max(stability_tol, 10 |μ_triv − 1|)`.
    pub stability_tol: f64,
    /// Initial direction in `p` (starts from an orbit or a time series; a
    /// Hopf or period-doubling start goes out in amplitude).
    pub direction: Direction,
    /// `u(T) − u(0)`: `2π k` in the angular components of a rotation
    /// (length `n`); empty for an ordinary periodic orbit.
    pub rotation: Vec<f64>,
    /// Redistribute the mesh every this many steps (0: never).
    pub adapt_every: usize,
}

impl Default for OrbitSettings {
    fn default() -> Self {
        OrbitSettings {
            ntst: 20,
            ncol: 4,
            ds: 0.01,
            ds_min: 1e-9,
            ds_max: 0.5,
            max_steps: 200,
            p_min: f64::NEG_INFINITY,
            p_max: f64::INFINITY,
            period_max: f64::INFINITY,
            newton_tol: 1e-10,
            residual_tol: 1e-9,
            newton_max_iter: 12,
            max_angle: 0.5,
            step_growth: 1.5,
            theta: 1.0,
            period_weight: 1.0,
            detect: CycleDetection::default(),
            location_tol: 1e-9,
            stability_tol: 1e-9,
            direction: Direction::Forward,
            rotation: Vec::new(),
            adapt_every: 0,
        }
    }
}

fn bad(field: &'static str, reason: &str) -> ContinuationError {
    ContinuationError::InvalidSettings { field, reason: reason.to_string() }
}

fn positive_finite(field: &'static str, v: f64) -> Result<()> {
    if !v.is_finite() || v <= 0.0 {
        return Err(bad(field, "must be finite and > 0"));
    }
    Ok(())
}

impl OrbitSettings {
    /// Check every field ([`ContinuationError::InvalidSettings`] on the first
    /// violation): `ntst ≥ 2`, `1 ≤ ncol ≤ 7`, `0 < ds_min ≤ ds ≤ ds_max`,
    /// `max_steps ≥ 1`, `p_min < p_max`, `period_max > 0`, tolerances > 0,
    /// `newton_max_iter ≥ 1`, `0 < max_angle ≤ π`, `step_growth ≥ 1`,
    /// `theta > 0`, `period_weight ≥ 0`, `stability_tol ≥ 0`, finite rotation.
    pub fn validate(&self) -> Result<()> {
        if self.ntst < 2 {
            return Err(bad("ntst", "must be >= 2"));
        }
        if self.ncol == 0 || self.ncol > 7 {
            return Err(bad("ncol", "must lie in 1..=7"));
        }
        positive_finite("ds", self.ds)?;
        positive_finite("ds_min", self.ds_min)?;
        positive_finite("ds_max", self.ds_max)?;
        if self.ds < self.ds_min || self.ds > self.ds_max {
            return Err(bad("ds", "must lie in [ds_min, ds_max]"));
        }
        if self.max_steps == 0 {
            return Err(bad("max_steps", "must be >= 1"));
        }
        if self.p_min.is_nan() || self.p_max.is_nan() || self.p_min >= self.p_max {
            return Err(bad("p_min", "must be < p_max (not NaN)"));
        }
        if self.period_max.is_nan() || self.period_max <= 0.0 {
            return Err(bad("period_max", "must be > 0"));
        }
        positive_finite("newton_tol", self.newton_tol)?;
        positive_finite("residual_tol", self.residual_tol)?;
        if self.newton_max_iter == 0 {
            return Err(bad("newton_max_iter", "must be >= 1"));
        }
        positive_finite("max_angle", self.max_angle)?;
        if self.max_angle > std::f64::consts::PI {
            return Err(bad("max_angle", "must be <= pi"));
        }
        if !self.step_growth.is_finite() || self.step_growth < 1.0 {
            return Err(bad("step_growth", "must be finite and >= 1"));
        }
        positive_finite("theta", self.theta)?;
        if !self.period_weight.is_finite() || self.period_weight < 0.0 {
            return Err(bad("period_weight", "must be finite and >= 0"));
        }
        positive_finite("location_tol", self.location_tol)?;
        if !self.stability_tol.is_finite() || self.stability_tol < 0.0 {
            return Err(bad("stability_tol", "must be finite and >= 0"));
        }
        if self.rotation.iter().any(|v| !v.is_finite()) {
            return Err(bad("rotation", "must be finite"));
        }
        Ok(())
    }
}

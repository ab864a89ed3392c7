//! Continuation settings: one plain struct with `Default` and `validate()`.

use super::error::{ContinuationError, Result};

/// Initial direction of the continuation: the sign of the `p`-component of the
/// first tangent.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Start with `dp/ds > 0`.
    Forward,
    /// Start with `dp/ds < 0`.
    Backward,
}

impl Direction {
    /// `+1.0` for [`Direction::Forward`], `-1.0` for [`Direction::Backward`].
    pub fn sign(self) -> f64 {
        match self {
            Direction::Forward => 1.0,
            Direction::Backward => -1.0,
        }
    }
}

/// The variable the engine continues in, as a function of the parameter `p`
/// (a parameter map): the corrector, the tangent, the arclength `s`, the step
/// sizes `ds`, `ds_min`, `ds_max` and the norm weight `θ` all refer to it.
/// Every reported value ([`crate::continuation::Point::p`], the tangent, the
/// bifurcations, [`crate::continuation::Accuracy::p`]) is in `p` itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ParameterMap {
    /// Continue in `p` (the default).
    #[default]
    Linear,
    /// Continue in `q = ln p` (`p > 0`): the field seen by the engine is
    /// `g(x, q) = f(x, e^q)` with `g_q = p f_p`. A branch over decades of `p`
    /// then takes a number of steps proportional to the number of decades.
    /// Requires `p_min ≥ 0` and a start with `p > 0`.
    Log,
}

/// How an accepted step sets the size of the next one
/// (see [`crate::continuation::Continuation`], step 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum StepControl {
    /// From the corrector's iteration count only: grow by `step_growth`
    /// after an easy correction (≤ 3 Newton-equivalent iterations), halve
    /// after a hard one (≥ 70 % of `newton_max_iter`), else keep (the default).
    #[default]
    Iterations,
    /// From the corrector's contraction rate and the branch's curvature (as
    /// Deuflhard's Newton-contraction control and AUTO's / BifurcationKit's
    /// angle control): `Δs ← Δs · r`, `r = min(step_growth,
    /// sqrt(contraction_target / θ), (max_angle / 2) / α)`, at least `1/2`,
    /// `θ` the corrector's second update over its first (`∝ Δs²`), `α` the
    /// angle between the two tangents (`∝ Δs`); halved after a hard
    /// correction. Straight stretches grow to `ds_max` at once, curved ones
    /// keep about `max_angle / 2` per step.
    Contraction,
}

/// Which test functions are monitored along the branch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Detection {
    /// Compute the eigenvalues of `f_x` at every point (stability). Required by `hopf`.
    pub stability: bool,
    /// Fold (limit point): sign change of the `p`-component `τ_p` of the tangent.
    pub fold: bool,
    /// Branch point: sign change of `det [[f_x, f_p], [τᵀ]]`.
    pub branch_point: bool,
    /// Hopf: a complex pair crosses the imaginary axis.
    pub hopf: bool,
}

impl Default for Detection {
    fn default() -> Self {
        Detection { stability: true, fold: true, branch_point: true, hopf: true }
    }
}

/// All numerical settings of a continuation run (the "algorithm" side of the
/// problem / settings / algorithm split).
///
/// Norm used everywhere (AUTO-style, with parameter weight `θ = theta`):
/// `‖(x, p)‖²_w = (1/n) Σᵢ wᵢ xᵢ² + θ² p²`, with `wᵢ` from
/// [`crate::continuation::Problem::state_weights`].
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuationSettings {
    /// Initial (positive) arclength step.
    pub ds: f64,
    /// Smallest allowed step; going below gives [`ContinuationError::StepCollapsed`].
    pub ds_min: f64,
    /// Largest allowed step.
    pub ds_max: f64,
    /// Maximum number of continuation steps (points after the start).
    pub max_steps: usize,
    /// Lower bound on `p`: the run stops at the first point with `p < p_min`.
    ///
    /// **Required** together with [`ContinuationSettings::p_max`]: the
    /// defaults are `-inf` and `+inf`, and [`ContinuationSettings::validate`]
    /// refuses a run with both bounds infinite (it would only end after
    /// `max_steps`). Set the interval with [`ContinuationSettings::within`]
    /// or the two fields; one of them may stay infinite.
    pub p_min: f64,
    /// Upper bound on `p`: the run stops at the first point with `p > p_max`
    /// (required, see [`ContinuationSettings::p_min`]).
    pub p_max: f64,
    /// Newton convergence, update test (AUTO's `EPSU`/`EPSL`), relative to
    /// the state's size: the last update satisfies
    /// `‖Δx‖_w ≤ newton_tol · (1 + ‖x‖_w)` and `|Δp| ≤ newton_tol · (1 + |p|)`
    /// (`‖x‖²_w = (1/n) Σ wᵢ xᵢ²`).
    pub newton_tol: f64,
    /// Newton convergence, residual test, relative to the size of `f`'s
    /// linear terms: `‖f‖_∞ ≤ residual_tol · (‖f_x‖_∞ (‖x‖_∞ + 1) + ‖f_p‖_∞ (|p| + 1))`
    /// at the accepted iterate. Both tests are invariant under `f → s f`;
    /// neither is an absolute bound on `‖f‖`.
    pub residual_tol: f64,
    /// Maximum Newton iterations per correction.
    pub newton_max_iter: usize,
    /// Maximum angle (radians) between successive unit tangents; larger turns are
    /// rejected and the step is halved. [`StepControl::Contraction`] aims at
    /// half of it.
    pub max_angle: f64,
    /// Step growth factor from one step to the next, `≥ 1` (after an easy
    /// correction with [`StepControl::Iterations`], the cap of the proposal
    /// with [`StepControl::Contraction`]).
    pub step_growth: f64,
    /// Target contraction rate of the corrector, in `(0, 1)`, for
    /// [`StepControl::Contraction`]: the step control
    /// scales the next step by `sqrt(contraction_target / θ)`, `θ` the ratio of the
    /// corrector's second to its first update (Deuflhard's Newton-contraction
    /// step control: `θ ∝ Δs²`).
    pub contraction_target: f64,
    /// Which variable is continued: `p` or `ln p` ([`ParameterMap`]).
    pub parameter_map: ParameterMap,
    /// The step-size rule ([`StepControl`]).
    pub step_control: StepControl,
    /// Requested parameter values (AUTO's `UZR`): when a step crosses one,
    /// the run yields a point with `p` equal to it bit for bit (Newton at
    /// fixed `p` from the interpolation between the two points), and the next
    /// step starts from there. A value whose fixed-`p` correction fails (at a
    /// fold exactly) is skipped. Must be finite. Default: none.
    pub user_values: Vec<f64>,
    /// Parameter weight `θ > 0` in the norm.
    pub theta: f64,
    /// Which test functions to monitor.
    pub detect: Detection,
    /// Absolute arclength tolerance of the bifurcation location.
    pub location_tol: f64,
    /// Absolute floor of the stability threshold (≥ 0, units of `f_x`,
    /// 1/time): an eigenvalue counts as unstable when
    /// `Re λ > max(stability_tol, stability_rounding · ε · ‖f_x,bal‖_F)`
    /// ([`crate::continuation::stability_scaled`]). Default `0`:
    /// the threshold is the relative one alone, so the unstable counts do not
    /// depend on the scale of `f`.
    pub stability_tol: f64,
    /// Relative stability threshold, in units of the rounding level
    /// `ε ‖f_x,bal‖_F` of the computed eigenvalues (`f_x,bal` the
    /// Parlett–Reinsch balanced Jacobian, `ε` the machine epsilon), `≥ 0`;
    /// default `64`. A real part within it is not resolved: it counts as
    /// stable, and a Hopf test function whose critical factor is within twice
    /// it at both ends of a step is not read as a sign change (a
    /// [`crate::continuation::BranchWarning::Precision`] instead).
    pub stability_rounding: f64,
    /// Initial direction in `p`.
    pub direction: Direction,
    /// Maximum allowed weighted distance between the user's start point and
    /// its Newton correction at fixed `p` (`f64::INFINITY` disables the check).
    pub max_start_correction: f64,
}

impl Default for ContinuationSettings {
    fn default() -> Self {
        ContinuationSettings {
            ds: 0.01,
            ds_min: 1e-8,
            ds_max: 0.1,
            max_steps: 1000,
            p_min: f64::NEG_INFINITY,
            p_max: f64::INFINITY,
            newton_tol: 1e-11,
            residual_tol: 1e-10,
            newton_max_iter: 10,
            max_angle: 0.3,
            step_growth: 1.5,
            contraction_target: 0.05,
            parameter_map: ParameterMap::Linear,
            step_control: StepControl::Iterations,
            user_values: Vec::new(),
            theta: 1.0,
            detect: Detection::default(),
            location_tol: 1e-11,
            stability_tol: 0.0,
            stability_rounding: 64.0,
            direction: Direction::Forward,
            max_start_correction: f64::INFINITY,
        }
    }
}

fn bad(field: &'static str, reason: &str) -> ContinuationError {
    ContinuationError::InvalidSettings { field, reason: reason.to_string() }
}

fn positive_finite(field: &'static str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(bad(field, "must be finite"));
    }
    if v <= 0.0 {
        return Err(bad(field, "must be > 0"));
    }
    Ok(())
}

impl ContinuationSettings {
    /// The default settings on the parameter interval `[p_min, p_max]`
    /// (the one part of the settings without a default).
    pub fn within(p_min: f64, p_max: f64) -> Self {
        ContinuationSettings { p_min, p_max, ..Default::default() }
    }

    /// Check every field; returns the first violation as
    /// [`ContinuationError::InvalidSettings`].
    ///
    /// Requirements: `0 < ds_min ≤ ds ≤ ds_max` (all finite), `max_steps ≥ 1`,
    /// `p_min < p_max` (not NaN, at most one of them infinite), tolerances finite and `> 0`,
    /// `newton_max_iter ≥ 1`, `0 < max_angle ≤ π`, `step_growth ≥ 1`, `theta > 0`,
    /// `0 < contraction_target < 1`,
    /// `stability_tol ≥ 0`, `stability_rounding ≥ 0`, `max_start_correction > 0` (may be infinite),
    /// `detect.hopf ⇒ detect.stability`, and with [`ParameterMap::Log`]
    /// `p_min ≥ 0`.
    pub fn validate(&self) -> Result<()> {
        positive_finite("ds", self.ds)?;
        positive_finite("ds_min", self.ds_min)?;
        positive_finite("ds_max", self.ds_max)?;
        if self.ds_min > self.ds_max {
            return Err(bad("ds_min", "must be <= ds_max"));
        }
        if self.ds < self.ds_min || self.ds > self.ds_max {
            return Err(bad("ds", "must lie in [ds_min, ds_max]"));
        }
        if self.max_steps == 0 {
            return Err(bad("max_steps", "must be >= 1"));
        }
        if self.p_min.is_nan() {
            return Err(bad("p_min", "must not be NaN"));
        }
        if self.p_max.is_nan() {
            return Err(bad("p_max", "must not be NaN"));
        }
        if self.p_min >= self.p_max {
            return Err(bad("p_min", "must be < p_max"));
        }
        if self.p_min == f64::NEG_INFINITY && self.p_max == f64::INFINITY {
            return Err(bad(
                "p_min/p_max",
                "the parameter interval is required: set p_min and/or p_max (with both infinite a run ends only after max_steps)",
            ));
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
        if self.user_values.iter().any(|v| !v.is_finite()) {
            return Err(bad("user_values", "must be finite"));
        }
        if !(self.contraction_target > 0.0 && self.contraction_target < 1.0) {
            return Err(bad("contraction_target", "must lie in (0, 1)"));
        }
        if self.parameter_map == ParameterMap::Log && !(self.p_min >= 0.0) {
            return Err(bad("p_min", "must be >= 0 with ParameterMap::Log (p = e^q > 0)"));
        }
        positive_finite("theta", self.theta)?;
        positive_finite("location_tol", self.location_tol)?;
        if !self.stability_tol.is_finite() || self.stability_tol < 0.0 {
            return Err(bad("stability_tol", "must be finite and >= 0"));
        }
        if !self.stability_rounding.is_finite() || self.stability_rounding < 0.0 {
            return Err(bad("stability_rounding", "must be finite and >= 0"));
        }
        if self.max_start_correction.is_nan() || self.max_start_correction <= 0.0 {
            return Err(bad("max_start_correction", "must be > 0"));
        }
        if self.detect.hopf && !self.detect.stability {
            return Err(bad("detect.hopf", "requires detect.stability"));
        }
        Ok(())
    }
}

//! The printed model's fold-of-cycles curve `omega_c(alpha)`: where the
//! unstable orbits born at a subcritical (hard) Hopf step-out turn, which
//! bounds the hysteresis region in `(alpha, omega)`.
//!
//! Near a generalised Hopf point of the step-out curve `omega_s(alpha)`
//! (`l1 = 0`, [`super::generalized_hopf_points`]) the curve of folds of
//! cycles leaves the Hopf curve tangentially on the side where `l1 > 0`.
//! It is started from the orbit family of the Hopf step-out at an `alpha`
//! on that side ([`super::orbit::hopf_orbit_family`]'s orbits, continued
//! until their first located fold of cycles) and continued in
//! `(ln omega, ln alpha)` by the generic engine
//! ([`crate::continuation::periodic::continue_cycle_fold`]) on the fold
//! orbit's mesh, in the exponential chart centred at the start's Hopf point.

use super::curves::{stop_reason, SwimmerProblem2};
use super::error::AnalysisError;
use super::orbit::step_out_hopf;
use super::problem::SwimmerProblem;
use crate::continuation::codim2::CurveSettings;
use crate::continuation::periodic::{continue_cycle_fold, CycleBifurcationKind, CycleFoldPoint, Orbit, OrbitContinuation, OrbitSettings};
use crate::continuation::ContinuationSettings;
use crate::model::Swimmer;

/// Settings of [`cycle_fold_curve`].
#[derive(Debug, Clone, PartialEq)]
pub struct CycleFoldSettings {
    /// `alpha` range `[from, to]` of the curve (`0 < from < to`).
    pub from: f64,
    /// See `from`.
    pub to: f64,
    /// Values of `alpha` with a point placed exactly on the curve.
    pub at: Vec<f64>,
    /// The orbit family from the Hopf step-out at the start `alpha`
    /// (mesh `ntst`, `ncol`: also the curve's mesh; steps; `p_min`/`p_max`
    /// bound `omega`).
    pub orbit: OrbitSettings,
    /// RMS amplitude of the family's first orbit.
    pub amplitude: f64,
    /// Highest `omega` searched for the Hopf step-out at the start `alpha`.
    pub omega_max: f64,
    /// Step control of the curve in `ln alpha` (`ds`, `ds_max`, `max_steps` per sense, default 100; the bounds are set from `from`, `to`).
    pub continuation: ContinuationSettings,
}

impl CycleFoldSettings {
    /// The range `[from, to]` with NTST = 10, NCOL = 4 meshes and the default steps.
    pub fn new(from: f64, to: f64) -> Self {
        let orbit = OrbitSettings { ntst: 10, ncol: 4, max_steps: 400, ds: 1e-3, ds_max: 0.05, p_min: 0.0, p_max: 1e4, ..Default::default() };
        let continuation = ContinuationSettings { ds: 0.01, ds_max: 0.05, ds_min: 1e-9, max_steps: 100, ..ContinuationSettings::within(0.0, 1.0) };
        CycleFoldSettings { from, to, at: Vec::new(), orbit, amplitude: 1e-3, omega_max: 1000.0, continuation }
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(self.from) && ok(self.to) && self.from < self.to) {
            return Err(AnalysisError::InvalidSettings { field: "from/to", reason: "alpha bounds must be finite, > 0, from < to" });
        }
        if self.at.iter().any(|v| !(v.is_finite() && *v >= self.from && *v <= self.to)) {
            return Err(AnalysisError::InvalidSettings { field: "at", reason: "requested values must lie in [from, to]" });
        }
        if !(self.amplitude.is_finite() && self.amplitude > 0.0) || !(self.omega_max > 0.0) {
            return Err(AnalysisError::InvalidSettings { field: "amplitude/omega_max", reason: "must be finite and > 0" });
        }
        Ok(())
    }
}

/// One fold of cycles of the printed model.
#[derive(Debug, Clone, PartialEq)]
pub struct CycleFoldPointSw {
    /// Joint stiffness `alpha`.
    pub alpha: f64,
    /// Field frequency `omega = Omega t_m` of the fold.
    pub omega: f64,
    /// Period of the orbit (units `t_m`).
    pub period: f64,
    /// Range of the joint angle `delta` over the orbit's nodes (rad).
    pub delta_range: (f64, f64),
}

/// The fold-of-cycles curve over `alpha`.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerCycleFoldCurve {
    /// The `alpha` the curve was started at, and the Hopf step-out there.
    pub start_alpha: f64,
    /// `omega_s` at `start_alpha`.
    pub omega_s: f64,
    /// The first fold of cycles of the Hopf family at `start_alpha` (its `omega`).
    pub start_omega: f64,
    /// Points along the curve, in order of arclength.
    pub points: Vec<CycleFoldPointSw>,
    /// One point exactly at each requested `alpha` reached.
    pub at: Vec<CycleFoldPointSw>,
    /// Why each end stopped short of the range, if it did (backward, forward).
    pub search_limit: (Option<String>, Option<String>),
}

fn convert(p: &CycleFoldPoint) -> CycleFoldPointSw {
    CycleFoldPointSw { alpha: p.p2.exp(), omega: p.orbit.p.exp(), period: p.orbit.period, delta_range: p.orbit.range(3) }
}

/// The first located fold of cycles of the orbit family born at the Hopf
/// step-out of `sw` (an orbit of [`SwimmerProblem`] in the chart of the Hopf
/// point, `p = omega`), `omega_s`, and that chart's problem.
pub fn first_cycle_fold(sw: &Swimmer, settings: &CycleFoldSettings) -> Result<(Orbit, f64, crate::model::ExpChart), AnalysisError> {
    let (bif, _) = step_out_hopf(sw, settings.omega_max)?;
    let problem = SwimmerProblem::new(*sw, bif.chart);
    let family = OrbitContinuation::from_hopf_bifurcation(&problem, &bif.raw, settings.amplitude, settings.orbit.clone())?;
    for pt in family {
        let pt = pt?;
        if let Some(b) = pt.bifurcations.iter().find(|b| b.kind == CycleBifurcationKind::Fold && b.located) {
            return Ok((b.orbit.clone(), bif.raw.p, bif.chart));
        }
    }
    Err(AnalysisError::InvalidSettings { field: "start_alpha", reason: "the Hopf family has no fold of cycles within the orbit settings" })
}

/// The fold-of-cycles curve of `sw` (the printed model or any variant with
/// a Hopf step-out) over `alpha ∈ [from, to]`, started at the first fold of
/// cycles of the Hopf family at `start_alpha` (module docs): both senses
/// in `alpha`, each until it leaves the range or stops (the reason in
/// [`SwimmerCycleFoldCurve::search_limit`]).
///
/// Errors: bad settings, a start with no Hopf step-out or no fold of cycles
/// on its family, a start that does not correct onto the curve.
pub fn cycle_fold_curve(sw: &Swimmer, start_alpha: f64, settings: &CycleFoldSettings) -> Result<SwimmerCycleFoldCurve, AnalysisError> {
    settings.validate()?;
    if !(start_alpha >= settings.from && start_alpha <= settings.to) {
        return Err(AnalysisError::InvalidSettings { field: "start_alpha", reason: "must lie in [from, to]" });
    }
    let sw0 = super::CurveParam::Alpha.swimmer_at(sw, start_alpha)?;
    let (fold, omega_s, chart) = first_cycle_fold(&sw0, settings)?;
    // the same orbit in (ln omega, ln alpha)
    let start = Orbit { p: fold.p.ln(), ..fold.clone() };
    let problem = SwimmerProblem2::new(sw, chart)?;
    let mut cs = CurveSettings::default();
    cs.continuation = ContinuationSettings { detect: cs.continuation.detect, ..settings.continuation.clone() };
    let pad = 1e-9 * (1.0 + settings.from.ln().abs().max(settings.to.ln().abs()));
    (cs.continuation.p_min, cs.continuation.p_max) = (settings.from.ln() - pad, settings.to.ln() + pad);
    cs.at_p2 = settings.at.iter().map(|v| v.ln()).collect();
    let curve = continue_cycle_fold(&problem, &start, start_alpha.ln(), &cs, true)?;
    Ok(SwimmerCycleFoldCurve {
        start_alpha,
        omega_s,
        start_omega: fold.p,
        points: curve.points.iter().map(convert).collect(),
        at: curve.at.iter().map(convert).collect(),
        search_limit: (curve.stop_backward.as_ref().and_then(stop_reason), stop_reason(&curve.stop)),
    })
}

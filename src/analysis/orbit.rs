//! The swimmer's periodic orbits in the rotating frame, continued by the
//! generic collocation engine ([`crate::continuation::periodic`]):
//!
//! * the family born at the printed model's Hopf step-out
//!   ([`hopf_orbit_family`], exponential chart, no slip);
//! * the asynchronous orbits in which the head falls behind the field, one
//!   turn per slip ([`crate::analysis::asynchronous`], twist-swing chart
//!   [`SlipChart`]: the twist advances by `-2 pi` per slip, a rotation);
//! * any family continued from one orbit ([`continue_orbit_family`]).
//!
//! An orbit of the rotating-frame field is a periodic motion of the swimmer
//! relative to the field; its observables are averaged by the collocation
//! quadrature: the mean swimming speed `⟨V_z⟩ = (1/T) ∫₀ᵀ V_z(x(t)) dt`
//! (units `l_1/t_m`, the sign convention of the equilibrium branches: the
//! `+` twin has `V_z > 0`), the ranges of the joint angle `delta` and of the
//! nutation angle `theta` (ZXZ Euler angle of the head relative to the
//! rotating frame), the Floquet multipliers and the stability.

use super::diagram::{bifurcation_diagram, DiagramSettings, StepOut};
use super::branch::SwimmerBifurcation;
use super::error::AnalysisError;
use super::problem::{SlipProblem, SwimmerProblem};
use crate::continuation::periodic::{floquet_multipliers, CycleBifurcation, Multipliers, Orbit, OrbitContinuation, OrbitPoint, OrbitSettings, OrbitStopReason};
use crate::continuation::{BifurcationKind, HopfInfo};
use crate::model::chart::EulerAngles;
use crate::model::{ExpChart, SlipChart, Swimmer};
use nalgebra::{Complex, Matrix3, Vector3, Vector4};
use std::f64::consts::PI;

/// The orientation chart an orbit is written in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OrbitChart {
    /// Exponential coordinates `x = (u, delta)`, `Q = Q_0 exp([u]_x)` (orbits without slip).
    Exp(ExpChart),
    /// Twist-swing coordinates `x = (gamma, a, b, delta)` (orbits that slip).
    Slip(SlipChart),
}

impl OrbitChart {
    /// The head orientation relative to the rotating frame at a state `x`.
    pub fn rotation(&self, x: &[f64]) -> Matrix3<f64> {
        match self {
            OrbitChart::Exp(c) => c.rotation(&Vector3::new(x[0], x[1], x[2])),
            OrbitChart::Slip(c) => c.rotation(x[0], x[1], x[2]),
        }
    }

    /// Floquet multipliers of `orbit` of `sw` in this chart.
    pub fn multipliers(&self, sw: &Swimmer, orbit: &Orbit) -> Result<Multipliers, AnalysisError> {
        Ok(match self {
            OrbitChart::Exp(c) => floquet_multipliers(&SwimmerProblem::new(*sw, *c), orbit)?,
            OrbitChart::Slip(c) => floquet_multipliers(&SlipProblem::new(*sw, *c), orbit)?,
        })
    }
}

/// One periodic orbit of the swimmer with its observables.
#[derive(Debug, Clone)]
pub struct SwimmerOrbit {
    /// `omega = Omega t_m`.
    pub omega: f64,
    /// Period `T` (units `t_m`).
    pub period: f64,
    /// Turns of the head about the field axis relative to the field per period (slips, `>= 0`).
    pub slips: u32,
    /// Slip rate `-slips / T` in turns per `t_m` (negative: the head falls
    /// behind the field; the sign convention of the simulations' slip rate).
    pub slip_rate: f64,
    /// `⟨V_z⟩ t_m / l_1` over one period.
    pub mean_vz: f64,
    /// Nontrivial Floquet multipliers, largest modulus first.
    pub multipliers: Vec<Complex<f64>>,
    /// `|μ_trivial − 1|` (accuracy check).
    pub trivial_multiplier_error: f64,
    /// All nontrivial multipliers inside the unit circle.
    pub stable: bool,
    /// `(min, max)` of `delta` (rad) over the orbit's nodes.
    pub delta_range: (f64, f64),
    /// `(min, max)` of `theta` (rad) over the orbit's nodes.
    pub theta_range: (f64, f64),
    /// The discretised orbit (state in the chart `chart`).
    pub orbit: Orbit,
    /// The orientation chart of `orbit`.
    pub chart: OrbitChart,
}

/// Instantaneous `V_z t_m / l_1` at a state `x` of the chart.
pub fn orbit_vz(sw: &Swimmer, chart: &OrbitChart, x: &[f64], omega: f64) -> Result<f64, AnalysisError> {
    let q = chart.rotation(x);
    let r = sw.body_rates_at(&q, x[3], omega)?;
    Ok((q * r.v_body)[2])
}

/// Observables and multipliers of a corrected orbit of `sw` in `chart`.
pub fn summarize(sw: &Swimmer, chart: &OrbitChart, orbit: &Orbit) -> Result<SwimmerOrbit, AnalysisError> {
    summarize_with(sw, chart, orbit, None)
}

/// [`summarize`] with the orbit's multipliers when the continuation already
/// computed them (`None`: computed here).
fn summarize_with(sw: &Swimmer, chart: &OrbitChart, orbit: &Orbit, multipliers: Option<&Multipliers>) -> Result<SwimmerOrbit, AnalysisError> {
    let m = match multipliers {
        Some(m) => m.clone(),
        None => chart.multipliers(sw, orbit)?,
    };
    let mut err = None;
    let mean_vz = orbit.mean(|x| match orbit_vz(sw, chart, x, orbit.p) {
        Ok(v) => v,
        Err(e) => {
            err = Some(e);
            f64::NAN
        }
    });
    if let Some(e) = err {
        return Err(e);
    }
    let mut th = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, x) in orbit.time_series() {
        let t = EulerAngles::from_rotation(&chart.rotation(&x)).theta;
        th = (th.0.min(t), th.1.max(t));
    }
    let turns = match chart {
        OrbitChart::Exp(_) => 0.0,
        OrbitChart::Slip(_) => orbit.rotation[0] / (2.0 * PI),
    };
    Ok(SwimmerOrbit {
        omega: orbit.p,
        period: orbit.period,
        slips: turns.abs().round() as u32,
        slip_rate: turns / orbit.period,
        mean_vz,
        stable: m.unstable(OrbitSettings::default().stability_tol) == 0,
        trivial_multiplier_error: m.trivial_error(),
        multipliers: m.nontrivial,
        delta_range: orbit.range(3),
        theta_range: th,
        orbit: orbit.clone(),
        chart: *chart,
    })
}

/// A continued family of swimmer orbits.
#[derive(Debug, Clone)]
pub struct SwimmerOrbitFamily {
    /// The orbits in continuation order.
    pub orbits: Vec<SwimmerOrbit>,
    /// Located bifurcations of cycles along the family (fold of cycles,
    /// period doubling, Neimark–Sacker), `omega` at `orbit.p`.
    pub bifurcations: Vec<CycleBifurcation>,
    /// Why the continuation ended.
    pub stop: OrbitStopReason,
}

/// Continue the family through `start` in `omega` with `settings`
/// (direction, bounds `p_min`/`p_max` in `omega`, mesh); the orbit keeps
/// its chart and rotation.
///
/// Errors: engine errors at the start (a start that does not correct);
/// later failures end the family ([`SwimmerOrbitFamily::stop`]).
pub fn continue_orbit_family(sw: &Swimmer, start: &SwimmerOrbit, settings: OrbitSettings) -> Result<SwimmerOrbitFamily, AnalysisError> {
    let branch = match start.chart {
        OrbitChart::Exp(c) => OrbitContinuation::from_orbit(&SwimmerProblem::new(*sw, c), &start.orbit, settings)?.run(),
        OrbitChart::Slip(c) => OrbitContinuation::from_orbit(&SlipProblem::new(*sw, c), &start.orbit, settings)?.run(),
    };
    let orbits = summarize_points(sw, &start.chart, &branch.points)?;
    Ok(SwimmerOrbitFamily { orbits, bifurcations: branch.bifurcations, stop: branch.stop_reason })
}

/// [`summarize`] every point of a family (with the multipliers the continuation computed).
fn summarize_points(sw: &Swimmer, chart: &OrbitChart, points: &[OrbitPoint]) -> Result<Vec<SwimmerOrbit>, AnalysisError> {
    points.iter().map(|p| summarize_with(sw, chart, &p.orbit, p.multipliers.as_ref())).collect()
}

/// The state `x(0)` of an orbit as a 4-vector.
pub fn orbit_start(o: &SwimmerOrbit) -> Vector4<f64> {
    let x = o.orbit.eval(0.0);
    Vector4::new(x[0], x[1], x[2], x[3])
}

/// The orbit family born at the Hopf step-out of the stable helical branch.
#[derive(Debug, Clone)]
pub struct HopfOrbitFamily {
    /// `omega_s` and the Hopf data (`omega` here is the crossing frequency `|Im λ|`).
    pub omega_s: f64,
    /// Crossing frequency and first Lyapunov coefficient.
    pub hopf: HopfInfo,
    /// The orbits in continuation order.
    pub orbits: Vec<SwimmerOrbit>,
    /// Located bifurcations of cycles along the family.
    pub bifurcations: Vec<CycleBifurcation>,
    /// Why the continuation ended.
    pub stop: OrbitStopReason,
}

/// Continue the orbits born at the Hopf step-out of `sw`'s stable helical
/// branch (found by [`bifurcation_diagram`] up to `omega_max`), starting
/// with RMS amplitude `amplitude` (see
/// [`OrbitContinuation::from_hopf`]); the family goes where the normal form
/// sends it (forward in `omega` for `l1 < 0`, backward for `l1 > 0`).
///
/// Errors: [`AnalysisError::InvalidSettings`] if the step-out is not a
/// Hopf point; engine and model errors otherwise.
pub fn hopf_orbit_family(sw: &Swimmer, omega_max: f64, amplitude: f64, settings: OrbitSettings) -> Result<HopfOrbitFamily, AnalysisError> {
    let (bif, hopf) = step_out_hopf(sw, omega_max)?;
    let problem = SwimmerProblem::new(*sw, bif.chart);
    let branch = OrbitContinuation::from_hopf_bifurcation(&problem, &bif.raw, amplitude, settings)?.run();
    let orbits = summarize_points(sw, &OrbitChart::Exp(bif.chart), &branch.points)?;
    Ok(HopfOrbitFamily { omega_s: bif.raw.p, hopf, orbits, bifurcations: branch.bifurcations, stop: branch.stop_reason })
}

/// The Hopf step-out of `sw`'s stable helical branch (found by
/// [`bifurcation_diagram`] up to `omega_max`) and its Hopf data.
pub(crate) fn step_out_hopf(sw: &Swimmer, omega_max: f64) -> Result<(SwimmerBifurcation, HopfInfo), AnalysisError> {
    let d = bifurcation_diagram(sw, &DiagramSettings { omega_max, ..DiagramSettings::default() })?;
    let StepOut::Hopf { omega: omega_s, .. } = d.step_out else {
        return Err(AnalysisError::InvalidSettings { field: "swimmer", reason: "the step-out is not a Hopf point" });
    };
    let helical = d.stable_helical().ok_or(AnalysisError::InvalidSettings { field: "swimmer", reason: "no stable helical branch" })?;
    let bif = helical
        .branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Hopf && b.hopf.is_some())
        .min_by(|a, b| (a.raw.p - omega_s).abs().total_cmp(&(b.raw.p - omega_s).abs()))
        .ok_or(AnalysisError::InvalidSettings { field: "swimmer", reason: "the stable helical branch has no Hopf point" })?;
    let hopf = bif.hopf.ok_or(AnalysisError::InvalidSettings { field: "swimmer", reason: "Hopf point without data" })?;
    Ok((bif.clone(), hopf))
}

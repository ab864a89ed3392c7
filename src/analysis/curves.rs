//! The swimmer's curves in two parameters: `omega_0` (the tumbling-to-helical
//! pitchfork) and the step-out (Hopf or fold) as functions of the joint
//! stiffness `alpha`, continued by [`crate::continuation::codim2`].

use super::diagram::{bifurcation_diagram, DiagramSettings, StepOut};
use super::error::AnalysisError;
use super::problem::SwimmerProblem;
use crate::continuation::Problem;
use crate::branches::{omega_0, tumbling_phase, TumblingState};
use crate::continuation::codim2::{
    continue_system, Codim2Kind, Codim2Point, Curve, CurveKind, CurvePoint, CurveSettings, CurveStart, CurveStop, CurveSystem, Freeze, Problem2,
};
use crate::continuation::{BifurcationKind, ContinuationError, ContinuationSettings, Direction, DualScalar};
use crate::model::chart::{rot_x, rot_z};
use crate::model::{ExpChart, Params, Swimmer};
use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector3, Vector4};

/// The swimmer's field as a two-parameter problem in `(ln omega, ln alpha)`:
/// `x' = f(x, omega, alpha)` with `x = (u_1, u_2, u_3, delta)` in an
/// exponential chart ([`super::SwimmerProblem`]), `p1 = ln omega`,
/// `p2 = ln alpha` (both positive and spanning decades).
///
/// The joint stiffness enters the body balance only through the elastic
/// torque `-alpha delta`, and the field is linear in that right-hand side, so
/// `f(x, omega, alpha) = f_0(x, omega) + alpha (f_1(x, omega) - f_0(x, omega))`
/// exactly, with `f_0`, `f_1` the model at `alpha = 0` and `alpha = 1`: the
/// derivatives in `alpha` come from the same dual numbers as those in `x` and
/// `omega`.
#[derive(Debug, Clone, Copy)]
pub struct AlphaProblem {
    zero: Swimmer,
    one: Swimmer,
    /// The orientation chart.
    pub chart: ExpChart,
    /// Return `f / omega` (time in field periods over `2 pi`): the same
    /// equilibria and branch points with residuals of order one at every
    /// `omega` (used for `omega_0`, not for Hopf curves, whose crossing
    /// frequency it would rescale).
    pub per_omega: bool,
}

impl AlphaProblem {
    /// The model of `sw` (its own `alpha` and `omega` are replaced by the parameters) in `chart`.
    pub fn new(sw: &Swimmer, chart: ExpChart) -> Result<Self, AnalysisError> {
        let mut p0: Params = *sw.params();
        p0.alpha = 0.0;
        let mut p1 = p0;
        p1.alpha = 1.0;
        Ok(AlphaProblem { zero: Swimmer::new(p0, sw.variant())?, one: Swimmer::new(p1, sw.variant())?, chart, per_omega: false })
    }

    /// The same problem in another chart.
    pub fn in_chart(&self, chart: ExpChart) -> Self {
        AlphaProblem { chart, ..*self }
    }
}

impl Problem2 for AlphaProblem {
    type N = Const<4>;
    fn dim(&self) -> Const<4> {
        Const::<4>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<4>>, ln_omega: D, ln_alpha: D) -> OVector<D, Const<4>>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        let omega = ln_omega.exp();
        let nan = || Vector4::repeat(D::from(f64::NAN));
        let Ok(f0) = self.zero.regular_field_at(&self.chart, x, omega) else { return nan() };
        let Ok(f1) = self.one.regular_field_at(&self.chart, x, omega) else { return nan() };
        let a = ln_alpha.exp();
        let f = f0 + (f1 - f0) * a;
        if self.per_omega {
            f / omega
        } else {
            f
        }
    }
    fn validate2(&self, x: &OVector<f64, Const<4>>, ln_omega: f64, ln_alpha: f64) -> Result<(), String>
    where
        DefaultAllocator: Allocator<Const<4>>,
    {
        if !ln_alpha.is_finite() {
            return Err("alpha is not finite".into());
        }
        // the one-parameter problem's domain: chart ball, |delta| < pi
        SwimmerProblem::new(self.zero, self.chart).validate(x, ln_omega.exp())
    }
    fn name(&self) -> &str {
        "two-link swimmer in (ln omega, ln alpha)"
    }
}

/// One point of a swimmer curve, in the swimmer's variables.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerCurvePoint {
    /// The curve parameter (`alpha`).
    pub value: f64,
    /// Field frequency `omega = Omega t_m` of the bifurcation.
    pub omega: f64,
    /// Joint angle there (rad).
    pub delta: f64,
    /// `"pitchfork"`, `"hopf"` or `"fold"`.
    pub kind: &'static str,
    /// Hopf points: the crossing frequency `|Im lambda|` (units `1/t_m`).
    pub imag: Option<f64>,
    /// Hopf points: the first Lyapunov coefficient.
    pub l1: Option<f64>,
}

/// A codimension-two point of a swimmer curve.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerSpecialPoint {
    /// `"cusp"`, `"bogdanov-takens"`, `"fold-hopf"`, `"generalized-hopf"`, `"double-hopf"`.
    pub kind: &'static str,
    /// The curve parameter there.
    pub value: f64,
    /// The field frequency there.
    pub omega: f64,
    /// Joint angle there.
    pub delta: f64,
}

/// A continued swimmer curve over `alpha`.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerCurve {
    /// `"omega0"` or `"step-out"`.
    pub kind: &'static str,
    /// Points along the curve, in increasing `alpha` where the curve is a graph.
    pub points: Vec<SwimmerCurvePoint>,
    /// One point exactly at each requested value reached.
    pub at: Vec<SwimmerCurvePoint>,
    /// Codimension-two points.
    pub special: Vec<SwimmerSpecialPoint>,
    /// Where the curve ended short of the range, and why.
    pub search_limit: Option<(f64, String)>,
}

/// Settings of the swimmer curves.
#[derive(Debug, Clone, PartialEq)]
pub struct SwimmerCurveSettings {
    /// `alpha` range `[from, to]`, `0 < from < to`.
    pub from: f64,
    /// See `from`.
    pub to: f64,
    /// Values of `alpha` at which a point is placed exactly.
    pub at: Vec<f64>,
    /// Arclength settings (in `(x, ln omega, ln alpha)`).
    pub continuation: ContinuationSettings,
}

impl SwimmerCurveSettings {
    /// Range `[from, to]` with the default step control.
    pub fn new(from: f64, to: f64) -> Self {
        let bounds = ContinuationSettings::within(from.ln() - 1e-9, to.ln() + 1e-9);
        let continuation = ContinuationSettings { ds: 0.02, ds_max: 0.3, ds_min: 1e-9, max_steps: 2000, ..bounds };
        SwimmerCurveSettings { from, to, at: Vec::new(), continuation }
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        if !(self.from.is_finite() && self.to.is_finite() && self.from > 0.0) {
            return Err(AnalysisError::InvalidSettings { field: "from/to", reason: "alpha bounds must be finite and > 0" });
        }
        if self.from >= self.to {
            return Err(AnalysisError::InvalidSettings { field: "from/to", reason: "from must be < to" });
        }
        if self.at.iter().any(|v| !(v.is_finite() && *v >= self.from && *v <= self.to)) {
            return Err(AnalysisError::InvalidSettings { field: "at", reason: "requested values must lie in [from, to]" });
        }
        Ok(())
    }

    fn curve_settings(&self) -> CurveSettings {
        let mut cs = CurveSettings::default();
        cs.continuation = ContinuationSettings { detect: cs.continuation.detect, ..self.continuation.clone() };
        // stop just past the bounds (the requested values are placed exactly)
        cs.continuation.p_min = self.from.ln() - 1e-9;
        cs.continuation.p_max = self.to.ln() + 1e-9;
        cs.at_p2 = self.at.iter().map(|v| v.ln()).collect();
        cs
    }
}

fn convert(p: &CurvePoint<Const<4>>, kind: &'static str) -> SwimmerCurvePoint {
    SwimmerCurvePoint { value: p.p2.exp(), omega: p.p1.exp(), delta: p.x[3], kind, imag: p.omega, l1: p.l1 }
}

fn stop_reason(stop: &CurveStop) -> Option<String> {
    match stop {
        CurveStop::P2Bound => None,
        CurveStop::P1Bound => Some("omega left its range".into()),
        CurveStop::MaxSteps => Some("step limit reached".into()),
        CurveStop::BogdanovTakens => Some("Bogdanov-Takens point: the Hopf curve ends".into()),
        CurveStop::Error(e) => Some(e.to_string()),
    }
}

/// How the augmented system is built from a problem.
#[derive(Clone, Copy)]
enum SystemKind {
    Full(CurveKind),
    Symmetric,
}

fn make_system(problem: &AlphaProblem, kind: SystemKind) -> Result<CurveSystem<'_, AlphaProblem>, AnalysisError> {
    Ok(match kind {
        SystemKind::Full(k) => CurveSystem::new(problem, k)?,
        SystemKind::Symmetric => CurveSystem::symmetric(problem, vec![2, 3], vec![0, 1])?,
    })
}

/// Most chart re-centrings in one direction of a curve.
const MAX_CHARTS: usize = 40;

type Half = (Vec<CurvePoint<Const<4>>>, Vec<CurvePoint<Const<4>>>, Vec<Codim2Point<Const<4>>>, CurveStop);

/// One sense of the curve from `start`, re-centring the orientation chart at
/// the last point (and continuing from there) whenever the curve leaves it.
fn one_way(problem: &AlphaProblem, kind: SystemKind, start: &CurveStart<Const<4>>, cs: &CurveSettings, dir: Direction) -> Result<Half, AnalysisError> {
    let mut problem = *problem;
    let mut start = start.clone();
    let mut dir = dir;
    let (mut points, mut at, mut special) = (Vec::new(), Vec::new(), Vec::new());
    for chart_no in 0..MAX_CHARTS {
        let sys = make_system(&problem, kind)?;
        let mut s = cs.clone();
        s.continuation.direction = dir;
        let curve: Curve<Const<4>> = continue_system(&sys, &start, &s, false)?;
        let skip = usize::from(chart_no > 0);
        points.extend(curve.points.iter().skip(skip).cloned());
        at.extend(curve.at.iter().cloned());
        special.extend(curve.special.iter().cloned());
        let left_chart = matches!(&curve.stop, CurveStop::Error(ContinuationError::Domain(m)) if m.contains("orientation chart"));
        let n = curve.points.len();
        if !left_chart || n < 2 {
            return Ok((points, at, special, curve.stop));
        }
        // restart from the last point in a chart centred there
        let last = &curve.points[n - 1];
        let prev = &curve.points[n - 2];
        let q = problem.chart.rotation(&Vector3::new(last.x[0], last.x[1], last.x[2]));
        problem = problem.in_chart(ExpChart::new(q));
        start = CurveStart { x: Vector4::new(0.0, 0.0, 0.0, last.x[3]), p1: last.p1, p2: last.p2, omega: last.omega.unwrap_or(0.0) };
        dir = if last.p2 >= prev.p2 { Direction::Forward } else { Direction::Backward };
        points.pop();
    }
    Err(AnalysisError::InvalidSettings { field: "charts", reason: "the curve needed more than 40 orientation charts" })
}

/// Continue from the start both ways (down to `from`, up to `to`) and merge.
fn both_ways(problem: &AlphaProblem, kind: SystemKind, start: &CurveStart<Const<4>>, s: &SwimmerCurveSettings, name: &'static str, point_kind: &'static str) -> Result<SwimmerCurve, AnalysisError> {
    let cs = s.curve_settings();
    let (fp, fa, fs, fstop) = one_way(problem, kind, start, &cs, Direction::Forward)?;
    let (bp, ba, bs, bstop) = one_way(problem, kind, start, &cs, Direction::Backward)?;
    let mut pts: Vec<CurvePoint<Const<4>>> = bp.into_iter().skip(1).rev().collect();
    pts.extend(fp);
    let mut points: Vec<SwimmerCurvePoint> = pts.iter().map(|p| convert(p, point_kind)).collect();
    let lo = s.from * (1.0 - 1e-12);
    let hi = s.to * (1.0 + 1e-12);
    points.retain(|p| p.value >= lo && p.value <= hi);
    let mut at: Vec<SwimmerCurvePoint> = ba.iter().rev().chain(fa.iter()).map(|p| convert(p, point_kind)).collect();
    at.dedup_by(|a, b| (a.value - b.value).abs() <= 1e-12 * a.value.abs());
    let special = bs
        .iter()
        .rev()
        .chain(fs.iter())
        .filter(|c| c.located)
        .map(|c| SwimmerSpecialPoint { kind: c.kind.name(), value: c.point.p2.exp(), omega: c.point.p1.exp(), delta: c.point.x[3] })
        .collect();
    let search_limit = match (stop_reason(&fstop), stop_reason(&bstop)) {
        (Some(r), _) => points.last().map(|p| (p.value, r)),
        (None, Some(r)) => points.first().map(|p| (p.value, r)),
        (None, None) => None,
    };
    Ok(SwimmerCurve { kind: name, points, at, special, search_limit })
}

/// `omega_0(alpha)`: the curve of symmetry-breaking pitchforks where planar
/// tumbling (`theta = pi`, `h = 0`) loses stability to the helical branches,
/// over `alpha ∈ [from, to]`.
///
/// Continued in the invariant subspace of the reflection `z -> -z` (in the
/// chart centred at `R_x(pi)`: `u_1 = u_2 = 0`, the in-plane phase `u_3` and
/// `delta` free) with the bordered test function of the tilt block
/// `(u_1, u_2)` of `f_x`; started at the closed-form junction
/// ([`crate::branches::omega_0`]) at `alpha = from`.
pub fn omega0_curve(sw: &Swimmer, settings: &SwimmerCurveSettings) -> Result<SwimmerCurve, AnalysisError> {
    settings.validate()?;
    if sw.params().h != 0.0 {
        return Err(AnalysisError::NoTumbling { reason: "an axial field h != 0 lifts the swimmer out of the plane" });
    }
    let alpha0 = settings.from;
    let mut p = *sw.params();
    p.alpha = alpha0;
    let sw0 = Swimmer::new(p, sw.variant())?;
    let j = omega_0(&sw0)?;
    // the tumbling state whose tilt block is singular there, in a chart
    // centred at it (`R_x(pi) R_z(beta - psi)` maps z to -z, so the chart
    // keeps the reflection diagonal: u_1, u_2 break it, u_3 and delta do not)
    let mut best: Option<(f64, AlphaProblem)> = None;
    for st in TumblingState::BOTH {
        let phase = tumbling_phase(&sw0, j.delta, j.omega, st)?; // beta - psi
        let chart = ExpChart::new(rot_x(std::f64::consts::PI) * rot_z(-phase));
        let problem = AlphaProblem { per_omega: true, ..AlphaProblem::new(sw, chart)? };
        let x = Vector4::new(0.0, 0.0, 0.0, j.delta);
        let lin = crate::continuation::linearize(&Freeze::first(&problem, alpha0.ln()), &x, j.omega.ln());
        let det = lin.fx[(0, 0)] * lin.fx[(1, 1)] - lin.fx[(0, 1)] * lin.fx[(1, 0)];
        let scale = lin.fx.fixed_view::<2, 2>(0, 0).norm_squared().max(f64::MIN_POSITIVE);
        let r = (det / scale).abs();
        if best.as_ref().is_none_or(|(b, _)| r < *b) {
            best = Some((r, problem));
        }
    }
    let (_, problem) = best.ok_or(AnalysisError::NoTumbling { reason: "no tumbling state at omega_0" })?;
    let x = Vector4::new(0.0, 0.0, 0.0, j.delta);
    let start = CurveStart { x, p1: j.omega.ln(), p2: alpha0.ln(), omega: 0.0 };
    both_ways(&problem, SystemKind::Symmetric, &start, settings, "omega0", "pitchfork")
}

/// The step-out curve `omega_s(alpha)` of the stable helical branch born at
/// `omega_0`: a Hopf curve (with `l1` at every point and the generalised
/// Hopf points located) or a fold curve, whichever the one-parameter diagram
/// finds at `alpha = start_alpha`; continued over `[from, to]`.
pub fn step_out_curve(sw: &Swimmer, start_alpha: f64, settings: &SwimmerCurveSettings) -> Result<SwimmerCurve, AnalysisError> {
    settings.validate()?;
    if !(start_alpha >= settings.from && start_alpha <= settings.to) {
        return Err(AnalysisError::InvalidSettings { field: "start_alpha", reason: "must lie in [from, to]" });
    }
    let mut p = *sw.params();
    p.alpha = start_alpha;
    let sw0 = Swimmer::new(p, sw.variant())?;
    let diagram = bifurcation_diagram(&sw0, &DiagramSettings::default())?;
    let (kind, omega_s) = match diagram.step_out {
        StepOut::Hopf { omega, .. } => (BifurcationKind::Hopf, omega),
        StepOut::Fold { omega, .. } => (BifurcationKind::Fold, omega),
        StepOut::NotFound { .. } => {
            return Err(AnalysisError::InvalidSettings { field: "alpha", reason: "no step-out at the start value of alpha (the stable branch stays stable)" })
        }
    };
    let helical = diagram.stable_helical().ok_or(AnalysisError::InvalidSettings { field: "alpha", reason: "no stable helical branch" })?;
    let bif = helical
        .branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == kind)
        .min_by(|a, b| (a.point.omega - omega_s).abs().total_cmp(&(b.point.omega - omega_s).abs()))
        .ok_or(AnalysisError::InvalidSettings { field: "alpha", reason: "step-out point not on the helical branch" })?;
    let problem = AlphaProblem::new(sw, bif.chart)?;
    let imag = bif.hopf.map(|h| h.omega).unwrap_or(0.0);
    let start = CurveStart { x: bif.raw.x, p1: bif.raw.p.ln(), p2: start_alpha.ln(), omega: imag };
    let (ck, name) = if kind == BifurcationKind::Hopf { (CurveKind::Hopf, "hopf") } else { (CurveKind::Fold, "fold") };
    both_ways(&problem, SystemKind::Full(ck), &start, settings, "step-out", name)
}

/// The generalised Hopf points of a step-out curve (`l1 = 0`).
pub fn generalized_hopf_points(curve: &SwimmerCurve) -> Vec<&SwimmerSpecialPoint> {
    curve.special.iter().filter(|s| s.kind == Codim2Kind::GeneralizedHopf.name()).collect()
}

//! Why the step-out is a Hopf point with the paper's simplified drag and a
//! fold with spheroid drag: the step-out continued through a homotopy of the
//! drag coefficients, `drag(s) = (1 - s) drag_0 + s drag_1`, `s ∈ [0, 1]`
//! ([`CurveParam::Drag`]), in the model variant given (the `a_3` is kept).
//!
//! Two curves in `(s, omega)`:
//!
//! * the Hopf curve through the step-out at `s = 0`, and
//! * the fold curve through the step-out at `s = 1`.
//!
//! Where the Hopf curve turns back in `s` (its largest `s`, [`HopfTurn`]) the
//! two Hopf points of the one-parameter branch meet and leave the imaginary
//! axis together; beyond it the branch stays stable up to the fold. The turn
//! is located as a fold of the Hopf curve's augmented system in its
//! continuation parameter `s` (Newton on the minimally augmented fold system,
//! independent of the steps).

use super::curves::{step_out_curve, CurveParam, SwimmerCurve, SwimmerCurveSettings};
use super::error::AnalysisError;
use crate::model::{DragCoefficients, Swimmer};

/// The turning point of a Hopf curve in `s` (the largest `s` on it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HopfTurn {
    /// `s` there.
    pub s: f64,
    /// The field frequency there.
    pub omega: f64,
}

/// The two step-out curves of the drag homotopy.
#[derive(Debug, Clone, PartialEq)]
pub struct DragHomotopy {
    /// The Hopf curve from the step-out of `sw` (`s = 0`).
    pub hopf: SwimmerCurve,
    /// The fold curve from the step-out with the target drag (`s = 1`).
    pub fold: SwimmerCurve,
    /// Where the Hopf curve turns back in `s`, if it does inside `[0, 1]`:
    /// the located turn of the curve (`ds/d arclength = 0`, a fold of its
    /// augmented system in `s`; [`SwimmerCurve::turns`]) with the largest `s`.
    pub hopf_turn: Option<HopfTurn>,
    /// The same turn estimated from the curve's points alone: the maximum
    /// of the cubic `s(ln omega)` fitted by least squares to the five points
    /// around the largest `s` (the vertex of the parabola through the three
    /// nearest where there are fewer). Accurate to what the steps resolve;
    /// an independent check of `hopf_turn`.
    pub hopf_turn_fit: Option<HopfTurn>,
}

/// Continue the step-out of `sw` through the drag homotopy to `target`
/// (from `s = 0` and from `s = 1`), with points exactly at `at` and the
/// curves cut above `omega_max`.
///
/// Errors: no step-out at `s = 0` or `s = 1`, bad `at` values, and those of [`step_out_curve`].
pub fn drag_homotopy(sw: &Swimmer, target: &DragCoefficients, at: &[f64], omega_max: f64) -> Result<DragHomotopy, AnalysisError> {
    let mut s = SwimmerCurveSettings::for_param(CurveParam::Drag(*target), 0.0, 1.0);
    s.at = at.to_vec();
    s.omega_max = omega_max;
    s.locate_turns = true;
    let hopf = step_out_curve(sw, 0.0, &s)?;
    s.locate_turns = false;
    let fold = step_out_curve(sw, 1.0, &s)?;
    let hopf_turn = hopf.turns.iter().filter(|p| p.value > 0.0 && p.value < 1.0).max_by(|a, b| a.value.total_cmp(&b.value)).map(|p| HopfTurn { s: p.value, omega: p.omega });
    let hopf_turn_fit = turn(&hopf);
    Ok(DragHomotopy { hopf, fold, hopf_turn, hopf_turn_fit })
}

fn turn(c: &SwimmerCurve) -> Option<HopfTurn> {
    let k = (0..c.points.len()).max_by(|&a, &b| c.points[a].value.total_cmp(&c.points[b].value))?;
    if k == 0 || k + 1 >= c.points.len() {
        return None; // the largest s is an end: no turn inside
    }
    let (a, b, d) = (&c.points[k - 1], &c.points[k], &c.points[k + 1]);
    let (x0, x1, x2) = (a.omega.ln(), b.omega.ln(), d.omega.ln());
    let (y0, y1, y2) = (a.value, b.value, d.value);
    // parabola through three points: vertex
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let c2 = (d12 - d01) / (x2 - x0);
    if c2.is_nan() || c2 >= 0.0 {
        return Some(HopfTurn { s: y1, omega: b.omega });
    }
    let xv = 0.5 * (x0 + x1) - d01 / (2.0 * c2);
    let sv = y1 + d01 * (xv - x1) + c2 * (xv - x0) * (xv - x1);
    let parabola = HopfTurn { s: sv, omega: xv.exp() };
    Some(cubic_turn(c, k, xv).unwrap_or(parabola))
}

/// The maximum of the least-squares cubic `s(ln omega)` through the points
/// `k - 2 ..= k + 2` of `c` (`None` with fewer than five, or where Newton on
/// `s' = 0` from `x_start` does not converge inside their span).
fn cubic_turn(c: &SwimmerCurve, k: usize, x_start: f64) -> Option<HopfTurn> {
    use nalgebra::{Matrix4, Vector4};
    if k < 2 || k + 2 >= c.points.len() {
        return None;
    }
    let x1 = c.points[k].omega.ln();
    let pts: Vec<(f64, f64)> = c.points[k - 2..=k + 2].iter().map(|p| (p.omega.ln() - x1, p.value)).collect();
    let (mut m, mut r) = (Matrix4::<f64>::zeros(), Vector4::<f64>::zeros());
    for &(x, y) in &pts {
        let phi = Vector4::new(1.0, x, x * x, x * x * x);
        m += phi * phi.transpose();
        r += phi * y;
    }
    let a = m.lu().solve(&r)?;
    let mut x = x_start - x1;
    for _ in 0..50 {
        let (d1, d2) = (a[1] + 2.0 * a[2] * x + 3.0 * a[3] * x * x, 2.0 * a[2] + 6.0 * a[3] * x);
        if !(d2 < 0.0) {
            return None; // not a maximum
        }
        let dx = d1 / d2;
        x -= dx;
        if dx.abs() <= 1e-14 * (1.0 + x.abs()) {
            let (lo, hi) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.0), hi.max(p.0)));
            if !(x >= lo && x <= hi) {
                return None;
            }
            let s = a[0] + x * (a[1] + x * (a[2] + x * a[3]));
            return Some(HopfTurn { s, omega: (x + x1).exp() });
        }
    }
    None
}

/// The step-out of `sw` (its drag and parameters; the variant is replaced)
/// continued through the `a_3` homotopy ([`CurveParam::A3`]) from the
/// printed model (`t = 1`), where the paper's simplified swimmer steps out
/// by a Hopf point, towards first principles (`t = 0`), with points exactly
/// at `at` and the curve cut above `omega_max`.
///
/// Errors: no step-out of the printed model, bad `at` values, and those of [`step_out_curve`].
pub fn a3_homotopy(sw: &Swimmer, at: &[f64], omega_max: f64) -> Result<SwimmerCurve, AnalysisError> {
    let mut s = SwimmerCurveSettings::for_param(CurveParam::A3, 0.0, 1.0);
    s.at = at.to_vec();
    s.omega_max = omega_max;
    step_out_curve(sw, 1.0, &s)
}

/// A Hopf point of the `a_3` homotopy found by the one-parameter engine at fixed `t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct A3Hopf {
    /// The homotopy parameter `t`.
    pub t: f64,
    /// The field frequency `omega` of the Hopf point.
    pub omega: f64,
}

/// Independent of the curve: the Hopf points of the `a_3` homotopy of `sw`
/// (see [`a3_homotopy`]) at each fixed `t` of `ts` (decreasing, in `(0, 1]`),
/// each by one-parameter continuation in `ln omega` with Hopf detection,
/// started at the previous `t`'s Hopf state (the first at the printed
/// model's step-out, `t = 1`) and searched up to `sqrt(t_prev / t) e^0.5`
/// times the previous frequency (the step-out rises as `t` falls).
///
/// Errors: `ts` not decreasing in `(0, 1]`, no Hopf step-out of the printed
/// model, no Hopf point in the window at some `t`, and those of the engine.
pub fn a3_one_parameter_hopf(sw: &Swimmer, ts: &[f64]) -> Result<Vec<A3Hopf>, AnalysisError> {
    use super::diagram::{bifurcation_diagram, DiagramSettings, StepOut};
    use super::curves::SwimmerProblem2;
    use crate::continuation::codim2::Freeze;
    use crate::continuation::{continuation, BifurcationKind, ContinuationSettings};
    if ts.iter().any(|t| !(*t > 0.0 && *t <= 1.0)) || ts.windows(2).any(|w| w[1] >= w[0]) {
        return Err(AnalysisError::InvalidSettings { field: "ts", reason: "the values of t must decrease within (0, 1]" });
    }
    let printed = Swimmer::new(*sw.params(), crate::model::ModelVariant::PaperPrinted)?;
    let d = bifurcation_diagram(&printed, &DiagramSettings::default())?;
    let StepOut::Hopf { omega: w1, .. } = d.step_out else {
        return Err(AnalysisError::InvalidSettings { field: "sw", reason: "the printed model has no Hopf step-out" });
    };
    let no_hopf = || AnalysisError::InvalidSettings { field: "ts", reason: "no Hopf point in the search window at some t" };
    let bif = d
        .stable_helical()
        .and_then(|h| h.branch.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Hopf).min_by(|a, b| (a.point.omega - w1).abs().total_cmp(&(b.point.omega - w1).abs())))
        .ok_or_else(no_hopf)?;
    let problem = SwimmerProblem2::with_param(&printed, CurveParam::A3, bif.chart)?;
    let (mut x, mut w, mut t_prev) = (bif.raw.x, bif.raw.p, 1.0);
    let mut out = Vec::with_capacity(ts.len());
    for &t in ts {
        if t == 1.0 {
            out.push(A3Hopf { t, omega: w1 });
            continue;
        }
        let frozen = Freeze::first(&problem, t);
        let top = w.ln() + 0.5 * (t_prev / t).ln() + 0.5;
        let cs = ContinuationSettings { p_min: w.ln() - 0.01, p_max: top, ds: 0.01, ds_max: 0.05, ..Default::default() };
        let branch = continuation(&frozen, &x, w.ln(), cs)?;
        let h = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::Hopf).ok_or_else(no_hopf)?;
        (x, w, t_prev) = (h.x, h.p.exp(), t);
        out.push(A3Hopf { t, omega: w });
    }
    Ok(out)
}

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
//! axis together; beyond it the branch stays stable up to the fold.

use super::curves::{step_out_curve, CurveParam, SwimmerCurve, SwimmerCurveSettings};
use super::error::AnalysisError;
use crate::model::{DragCoefficients, Swimmer};

/// The turning point of a Hopf curve in `s` (the largest `s` on it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HopfTurn {
    /// `s` there (vertex of the parabola `s(ln omega)` through the three points around the largest `s`).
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
    /// Where the Hopf curve turns back in `s`, if it does inside `[0, 1]`.
    pub hopf_turn: Option<HopfTurn>,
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
    let hopf = step_out_curve(sw, 0.0, &s)?;
    let fold = step_out_curve(sw, 1.0, &s)?;
    let hopf_turn = turn(&hopf);
    Ok(DragHomotopy { hopf, fold, hopf_turn })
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
    Some(HopfTurn { s: sv, omega: xv.exp() })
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

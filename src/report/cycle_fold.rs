//! Figure `cycle_fold` of `nanoswim paper`: the printed model's Hopf
//! step-out curve `omega_s(alpha)` with its generalised Hopf points, and the
//! fold-of-cycles curve `omega_c(alpha)` ([`crate::analysis::cycle_fold_curve`])
//! from the lower one, which bounds the hysteresis region with `omega_s`.
//!
//! The fold-of-cycles curve costs a dense collocation solve per point (its
//! arclength runs mostly in the orbit's mesh values, so a step moves
//! `ln alpha` by about `0.002` to `0.006` whatever `ds`), so only a short segment is
//! drawn: [`CYCLE_FOLD_STEPS`] steps in each sense from `alpha_GH / 1.01`
//! (`alpha_GH` the lower generalised Hopf point), the upper sense bounded at
//! `alpha_GH / 1.001` where the orbits shrink to the Hopf point and the
//! continuation stalls; the lower sense ends after its steps near `alpha = 0.229`, the
//! bound [`CYCLE_FOLD_FROM`] is not reached.

use super::summary::simplified_swimmer;
use super::ReportError;
use crate::analysis::{
    cycle_fold_curve, generalized_hopf_points, step_out_curve, CycleFoldSettings, SwimmerCurve, SwimmerCurveSettings, SwimmerCycleFoldCurve, SwimmerSpecialPoint,
};
use crate::model::ModelVariant;
use crate::plot::{Band, Chart, Color, Figure, LegendPosition, Marker, MarkerShape, Series};

/// `alpha` range of the Hopf curve drawn (the paper's simplified printed model, `eta = 1`).
pub const HOPF_RANGE: (f64, f64) = (0.03, 1.5);
/// Lower end of the drawn fold-of-cycles segment in `alpha`.
pub const CYCLE_FOLD_FROM: f64 = 0.2;
/// Steps of the fold-of-cycles curve in each sense.
pub const CYCLE_FOLD_STEPS: usize = 6;

/// The data of figure `cycle_fold` and the figure.
#[derive(Debug, Clone)]
pub struct CycleFoldFigure {
    /// The Hopf step-out curve over [`HOPF_RANGE`], started at `alpha = 0.4`.
    pub step_out: SwimmerCurve,
    /// Its generalised Hopf points, in increasing `alpha`.
    pub generalized_hopf: Vec<SwimmerSpecialPoint>,
    /// The fold-of-cycles curve from the lower one (module docs), points in increasing `alpha`.
    pub cycle_fold: SwimmerCycleFoldCurve,
    /// `omega_s` exactly at each `alpha` of `cycle_fold.points` (same order).
    pub omega_s_at_folds: Vec<f64>,
    /// Two panels: the Hopf curve over [`HOPF_RANGE`] (log `alpha`) with both
    /// curves; the segment near `alpha_GH`, `omega / omega_s(alpha) - 1`.
    pub figure: Figure,
}

/// Computes and draws figure `cycle_fold` (module docs).
///
/// Errors: the Hopf curve has no generalised Hopf point below `alpha = 0.4`
/// or any analysis failure.
pub fn cycle_fold_figure() -> Result<CycleFoldFigure, ReportError> {
    let sw = simplified_swimmer(0.4, ModelVariant::PaperPrinted)?;
    let (lo, hi) = HOPF_RANGE;
    let step_out = step_out_curve(&sw, 0.4, &SwimmerCurveSettings::new(lo, hi))?;
    let mut gh: Vec<SwimmerSpecialPoint> = generalized_hopf_points(&step_out).into_iter().cloned().collect();
    gh.sort_by(|a, b| a.value.total_cmp(&b.value));
    let lower = gh.iter().rev().find(|g| g.value < 0.4 && g.value > CYCLE_FOLD_FROM).ok_or(crate::analysis::AnalysisError::InvalidSettings {
        field: "alpha",
        reason: "no generalised Hopf point on the step-out curve between CYCLE_FOLD_FROM and 0.4",
    })?
    .clone();
    let mut s = CycleFoldSettings::new(CYCLE_FOLD_FROM, lower.value / 1.001);
    (s.continuation.ds, s.continuation.ds_max, s.continuation.max_steps) = (0.03, 0.03, CYCLE_FOLD_STEPS);
    // start on the hard side, 1 % below alpha_GH
    let mut cycle_fold = cycle_fold_curve(&sw, lower.value / 1.01, &s)?;
    cycle_fold.points.sort_by(|a, b| a.alpha.total_cmp(&b.alpha));
    // omega_s exactly at each fold's alpha
    let mut ss = SwimmerCurveSettings::new(lo, hi);
    ss.at = cycle_fold.points.iter().map(|p| p.alpha).collect();
    let at_folds = step_out_curve(&sw, 0.4, &ss)?;
    let omega_s_at_folds: Vec<f64> = cycle_fold
        .points
        .iter()
        .map(|p| at_folds.at.iter().find(|q| (q.value - p.alpha).abs() <= 1e-12 * p.alpha).map_or(f64::NAN, |q| q.omega))
        .collect();
    let figure = draw(&step_out, &gh, &lower, &cycle_fold, &omega_s_at_folds);
    Ok(CycleFoldFigure { step_out, generalized_hopf: gh, cycle_fold, omega_s_at_folds, figure })
}

fn draw(step_out: &SwimmerCurve, gh: &[SwimmerSpecialPoint], lower: &SwimmerSpecialPoint, cf: &SwimmerCycleFoldCurve, omega_s: &[f64]) -> Figure {
    let a_min = cf.points.first().map_or(CYCLE_FOLD_FROM, |p| p.alpha);
    let hopf: Vec<(f64, f64)> = step_out.points.iter().map(|p| (p.value, p.omega)).collect();
    let folds: Vec<(f64, f64)> = cf.points.iter().map(|p| (p.alpha, p.omega)).collect();
    let hyst = format!("hysteresis α ∈ [{a_min:.3}, {:.4}]", lower.value);
    let gh_marker = |g: &SwimmerSpecialPoint| {
        Marker::new(g.value, g.omega)
            .shape(MarkerShape::Square)
            .label("GH")
            .legend("generalised Hopf (l₁ = 0)")
            .color(Color::Palette(3))
            .size(7)
    };
    let mut overview = Chart::new("Hopf step-out ω_s(α), printed model, η = 1", "joint stiffness α (log scale)", "ω = Ω t_m")
        .log_x(true)
        .legend(LegendPosition::UpperLeft)
        .with_band(Band::new(a_min, lower.value).label("hysteresis"))
        .with_series(Series::new("Hopf curve ω_s(α)", hopf).color(Color::Palette(0)).width(3))
        .with_series(Series::new(format!("fold of cycles ω_c(α), α ∈ [{a_min:.3}, α_GH]"), folds).color(Color::Palette(1)).width(3));
    for g in gh {
        overview = overview.with_marker(gh_marker(g));
    }
    let rel_fold: Vec<(f64, f64)> = cf.points.iter().zip(omega_s).map(|(p, w)| (p.alpha, p.omega / w - 1.0)).collect();
    let rel_hopf: Vec<(f64, f64)> = cf.points.iter().map(|p| (p.alpha, 0.0)).collect();
    let zoom = Chart::new(format!("Near the lower GH point α_GH = {:.4}, ω = {:.3}", lower.value, lower.omega), "joint stiffness α", "ω / ω_s(α) − 1")
        .legend(LegendPosition::LowerRight)
        .with_band(Band::new(a_min, lower.value).label(hyst))
        .with_series(Series::new("Hopf curve ω_s(α) (hard step-out, l₁ > 0)", rel_hopf).color(Color::Palette(0)).width(3))
        .with_series(Series::new("fold of cycles ω_c(α)", rel_fold).color(Color::Palette(1)).width(3))
        .with_marker(Marker::new(lower.value, 0.0).shape(MarkerShape::Square).label("GH").legend("generalised Hopf (l₁ = 0)").color(Color::Palette(3)).size(7));
    Figure::new(2)
        .title("Folds of cycles bound the hysteresis of the hard step-out (paper-printed model, simplified drag)")
        .panel_size(760, 520)
        .with_panel(overview)
        .with_panel(zoom)
}

//! The Hopf-curve set-up shared by `benches/codim2.rs` and
//! `examples/prof_hopfcurve.rs` (included by `#[path]`): the printed model
//! at alpha = 0.4, its step-out Hopf point from the one-parameter diagram,
//! continued in (ln omega, ln alpha) with ds = ds_max = 0.02.

use nalgebra::Const;
use nanoswim::analysis::{bifurcation_diagram, AlphaProblem, DiagramSettings};
use nanoswim::continuation::codim2::{CurveSettings, CurveStart};
use nanoswim::continuation::BifurcationKind;
use nanoswim::model::{ModelVariant, Params, Swimmer};

/// The swimmer, the two-parameter problem in the chart of the step-out
/// Hopf point, the curve's start there and the curve settings.
pub fn hopf_setup() -> (Swimmer, AlphaProblem, CurveStart<Const<4>>, CurveSettings) {
    let alpha = 0.4;
    let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let d = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
    let w = d.step_out.omega().unwrap();
    let bif = d
        .stable_helical()
        .unwrap()
        .branch
        .bifurcations
        .iter()
        .filter(|b| b.kind == BifurcationKind::Hopf)
        .min_by(|a, b| (a.point.omega - w).abs().total_cmp(&(b.point.omega - w).abs()))
        .unwrap()
        .clone();
    let problem = AlphaProblem::new(&sw, bif.chart).unwrap();
    let start = CurveStart { x: bif.raw.x, p1: bif.raw.p.ln(), p2: alpha.ln(), omega: bif.hopf.unwrap().omega };
    let mut s = CurveSettings::default();
    s.continuation.ds = 0.02;
    s.continuation.ds_max = 0.02;
    (s.continuation.p_min, s.continuation.p_max) = (0.01f64.ln(), 100f64.ln());
    (sw, problem, start, s)
}

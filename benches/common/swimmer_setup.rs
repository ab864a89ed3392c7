//! The swimmer set-up shared by `benches/swimmer.rs` and
//! `examples/prof_step.rs` (included by `#[path]`): alpha = 1, simplified
//! parameters, first principles, the stable helical branch from omega_0.

use nalgebra::Const;
use nanoswim::analysis::{bifurcation_diagram, DiagramSettings, SwimmerBifurcation, SwimmerProblem};
use nanoswim::continuation::{switch_branch, ContinuationSettings, ParameterMap, Side, StartPoint, StepControl};
use nanoswim::model::{ModelVariant, Params, Swimmer};

/// The swimmer, the engine settings (the default diagram settings, stated:
/// continuation in omega with the iteration-count step control, bounds from
/// `omega_start` and `omega_max`) and its omega_0.
pub fn setup() -> (Swimmer, ContinuationSettings, SwimmerBifurcation) {
    let sw = Swimmer::new(Params::paper_simplified(1.0, 0.1).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let ds = DiagramSettings::default();
    let d = bifurcation_diagram(&sw, &ds).unwrap();
    let cs = ContinuationSettings {
        p_min: 0.5 * ds.omega_start,
        p_max: ds.omega_max,
        parameter_map: ParameterMap::Linear,
        step_control: StepControl::Iterations,
        ..ds.continuation.clone()
    };
    (sw, cs, d.omega_0.expect("omega_0"))
}

/// The start on the helical branch switched onto at omega_0, oriented to
/// increasing omega.
pub fn helical_start(sw: &Swimmer, cs: &ContinuationSettings, bp: &SwimmerBifurcation) -> (SwimmerProblem, StartPoint<Const<4>>) {
    let problem = SwimmerProblem::new(*sw, bp.chart);
    let st = switch_branch(&problem, &bp.raw, cs, Side::Positive).unwrap();
    let st = if st.tangent_p < 0.0 { StartPoint { tangent_x: -st.tangent_x, tangent_p: -st.tangent_p, ..st } } else { st };
    (problem, st)
}

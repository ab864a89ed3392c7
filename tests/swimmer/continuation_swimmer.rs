//! The engine on the swimmer: tumbling -> branch point omega_0 -> helical
//! twins up to omega_max (the failure mode that stopped the lead's
//! `scratch_cont`), and chart re-centring next to `R_x(pi)`.

use nalgebra::{Matrix3, Vector3, Vector4};
use nanoswim::analysis::*;
use nanoswim::continuation::{BifurcationKind, Problem, StopReason};
use nanoswim::model::chart::{rot_x, so3_exp};
use nanoswim::model::*;

#[test]
fn recentred_chart_keeps_the_orientation() {
    for u3 in [0.3, 1.0, 1.4531867863555232, 2.0, 3.0] {
        let q: Matrix3<f64> = rot_x(std::f64::consts::PI) * so3_exp(&Vector3::new(1e-17, -3e-17, u3));
        let chart = ExpChart::new(q);
        assert!((chart.base - q).amax() < 1e-14, "u3 = {u3}: {:e}", (chart.base - q).amax());
    }
    let sw = Swimmer::new(Params::paper_simplified(0.4, 0.1).unwrap(), ModelVariant::ALL[0]).unwrap();
    let pr = SwimmerProblem::new(sw, ExpChart::planar());
    let x = Vector4::new(0.02, -0.01, 1.45, 1.2);
    let (pr2, x2) = pr.recentred(&x);
    let (f1, f2) = (pr.residual(&x, 1.2), pr2.residual(&x2, 1.2));
    // same state, same |u'| up to the chart Jacobian at u = 0 vs u: compare delta'
    assert!((f1[3] - f2[3]).abs() < 1e-12, "{f1:?} vs {f2:?}");
}

#[test]
fn tumbling_branch_point_and_helical_twins() {
    for variant in ModelVariant::ALL {
        for alpha in [0.4, 1.0] {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 0.1).unwrap(), variant).unwrap();
            let s = DiagramSettings::default();
            let d = bifurcation_diagram(&sw, &s).unwrap();
            assert!(!matches!(d.tumbling.stop, StopReason::Error(_)), "{variant:?} {alpha}: {:?}", d.tumbling.stop);
            let w0 = d.omega_0.as_ref().expect("omega_0");
            assert_eq!(w0.kind, BifurcationKind::BranchPoint);
            assert!(w0.raw.located);
            assert!(w0.point.omega > 0.5 && w0.point.omega < 1.2, "{}", w0.point.omega);
            let twins: Vec<_> = d.helical.iter().filter(|h| (h.from_omega - w0.point.omega).abs() < 1e-9).collect();
            assert_eq!(twins.len(), 2);
            assert_eq!(twins[0].twin, -twins[1].twin);
            for h in twins {
                assert_eq!(h.branch.stop, StopReason::ParameterBound, "{variant:?} {alpha}");
                // the run ends at the first step past omega_max; the last point kept lies within a step
                // of it: continued in ln omega (the default), |d ln omega| <= ds_max / theta
                let c = &s.continuation;
                assert_eq!(c.parameter_map, nanoswim::continuation::ParameterMap::Log);
                assert!(h.branch.points.last().unwrap().omega.ln() >= s.omega_max.ln() - c.ds_max / c.theta);
                // switched onto the crossing branch: out of the plane at once
                assert!(h.branch.points[1].vz.abs() > 0.0);
            }
        }
    }
}

/// Continued in `ln omega` ([`ParameterMap::Log`]), the helical twins of
/// the first-principles model (alpha = 1) reach omega = 1e5 (a requested
/// value, hit exactly) within the engine's default step budget of 1000, and
/// every point lies on the closed-form branch `omega(delta)`
/// ([`nanoswim::branches::HelicalClosedForm`], explicit in `delta`).
///
/// Tolerance: 1e-9 relative plus the closed form's own rounding error. Its
/// coefficients `r_xx`, `r_xy` are `O(delta)` entries of the rotational
/// resistance assembled from `O(1)` terms (relative error `eps / delta`),
/// and `omega^2 = (1 - K^2) / P^2` with `1 - K^2 = O(delta^2)` amplifies that
/// to about `eps / delta^2` (1e-7 at omega = 1e5, where `delta = 6e-5`; its
/// second differences on a 1e-6 relative grid show that noise). Up to
/// omega = 1e3 the bound is 1.03e-9.
#[test]
fn helical_branch_in_log_omega_reaches_1e5_on_the_closed_form() {
    use nanoswim::branches::{HelicalClosedForm, Twin};
    use nanoswim::continuation::{ContinuationSettings, ParameterMap, StepControl};
    let sw = Swimmer::new(Params::paper_simplified(1.0, 0.1).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    for step_control in [StepControl::Iterations, StepControl::Contraction] {
        let base = DiagramSettings::default();
        let continuation = ContinuationSettings {
            parameter_map: ParameterMap::Log,
            step_control,
            max_steps: ContinuationSettings::default().max_steps,
            user_values: vec![1e3, 1e4, 1e5],
            ..base.continuation.clone()
        };
        let s = DiagramSettings { omega_max: 1e5, search_max: 1e5, continuation, ..base };
        let d = bifurcation_diagram(&sw, &s).unwrap();
        assert_eq!(d.helical.len(), 2, "{step_control:?}");
        for h in &d.helical {
            let b = &h.branch;
            assert_eq!(b.stop, StopReason::ParameterBound, "{step_control:?}");
            assert!(b.points.len() < 1000, "{step_control:?}: {} points", b.points.len());
            for w in [1e3, 1e4, 1e5] {
                assert_eq!(b.points.iter().filter(|p| p.omega == w).count(), 1, "{step_control:?}: omega = {w}");
            }
            assert_eq!(b.points.last().unwrap().omega, 1e5);
            for p in &b.points {
                let om = [Twin::Plus, Twin::Minus]
                    .iter()
                    .filter_map(|&t| HelicalClosedForm::<f64>::new(&sw, p.delta, t).ok().filter(|c| c.exists()).map(|c| c.omega()))
                    .fold(f64::NAN, |a: f64, w| if a.is_nan() || (w - p.omega).abs() < (a - p.omega).abs() { w } else { a });
                let tol = 1e-9 + 4.0 * f64::EPSILON / (p.delta * p.delta);
                assert!((om - p.omega).abs() <= tol * p.omega, "{step_control:?}: omega {} delta {}: closed form {om}, rel {:e} > {tol:e}", p.omega, p.delta, (om - p.omega).abs() / p.omega);
            }
        }
    }
}

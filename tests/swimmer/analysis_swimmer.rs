//! The continuation engine on the swimmer: against the closed forms, a direct
//! linearisation, and time integration.

use nalgebra::{Complex, Matrix4, Vector3, Vector4};
use nanoswim::analysis::{bifurcation_diagram, Diagram, DiagramSettings, StepOut, SwimmerPoint};
use nanoswim::branches::{omega_0, tumbling_omega, tumbling_phase, HelicalClosedForm, TumblingState, Twin};
use nanoswim::continuation::BifurcationKind;
use nanoswim::model::chart::wrap_pi;
use nanoswim::model::{ExpChart, ModelVariant, Params, Swimmer};

fn diagram(alpha: f64, variant: ModelVariant, omega_max: f64) -> (Swimmer, Diagram) {
    let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap();
    let s = DiagramSettings { omega_max, ..DiagramSettings::default() };
    let d = bifurcation_diagram(&sw, &s).unwrap();
    (sw, d)
}

/// Jacobian of the regular-chart field in a chart centred at the point itself
/// (u = 0), by num-dual, and its eigenvalues sorted by real part.
fn direct_eigenvalues(sw: &Swimmer, p: &SwimmerPoint) -> Vec<Complex<f64>> {
    let chart = ExpChart::new(p.rotation);
    let s = sw.with_omega(p.omega).unwrap();
    let (f, j): (Vector4<f64>, Matrix4<f64>) = num_dual::jacobian(|x| s.regular_field(&chart, &x).unwrap(), &Vector4::new(0.0, 0.0, 0.0, p.delta));
    assert!(f.norm() < 1e-9, "not an equilibrium: |f| = {}", f.norm());
    sorted(j.complex_eigenvalues().iter().copied().collect())
}

fn sorted(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
    v.sort_by(|a, b| (a.re, a.im).partial_cmp(&(b.re, b.im)).unwrap());
    v
}

#[test]
fn tumbling_and_helical_match_the_closed_forms() {
    for variant in ModelVariant::ALL {
        for alpha in [0.4, 1.0] {
            let (sw, d) = diagram(alpha, variant, 20.0);
            assert!(d.tumbling.points.len() > 10);
            for p in &d.tumbling.points {
                // on tumbling theta = pi, and omega(delta), phase follow the closed form
                assert!((p.euler.theta - std::f64::consts::PI).abs() < 1e-7, "theta = {}", p.euler.theta);
                let w = tumbling_omega(&sw, p.delta).unwrap();
                assert!((w - p.omega).abs() < 1e-10 * p.omega.max(1.0), "omega {} vs closed form {}", p.omega, w);
                let phase = p.euler.planar_phase();
                let a = tumbling_phase(&sw, p.delta, p.omega, TumblingState::A);
                let b = tumbling_phase(&sw, p.delta, p.omega, TumblingState::B);
                let close = |r: Result<f64, _>| r.map(|x| wrap_pi(x - phase).abs() < 1e-8).unwrap_or(false);
                assert!(close(a) || close(b), "phase {phase} not a closed-form tumbling state");
            }
            assert!(d.helical.len() >= 2);
            for h in &d.helical {
                for p in h.branch.points.iter().skip(1) {
                    let cf = HelicalClosedForm::<f64>::new(&sw, p.delta, Twin::Plus).unwrap();
                    let other = HelicalClosedForm::<f64>::new(&sw, p.delta, Twin::Minus).unwrap();
                    let (w1, w2) = (cf.omega(), other.omega());
                    let err = (w1 - p.omega).abs().min((w2 - p.omega).abs());
                    assert!(err < 1e-10 * p.omega.max(1.0), "helical omega {} vs closed form {} / {}", p.omega, w1, w2);
                    let th = cf.theta().min(other.theta());
                    assert!((p.euler.theta - cf.theta()).abs() < 1e-8 || (p.euler.theta - other.theta()).abs() < 1e-8, "theta {} vs {}", p.euler.theta, th);
                }
            }
        }
    }
}

#[test]
fn pitchfork_is_the_closed_form_omega_0() {
    for variant in ModelVariant::ALL {
        for alpha in [0.266, 0.4, 1.0, 2.0] {
            let (sw, d) = diagram(alpha, variant, 5.0);
            let bp = d.omega_0.as_ref().expect("tumbling loses stability at a branch point");
            assert_eq!(bp.kind, BifurcationKind::BranchPoint);
            let j = omega_0(&sw).unwrap();
            assert!((bp.point.omega - j.omega).abs() < 1e-8 * j.omega, "engine {} vs closed form {}", bp.point.omega, j.omega);
            assert!((bp.point.delta - j.delta).abs() < 1e-7);
            // both mirror twins are found by switching, with opposite speeds
            let born: Vec<_> = d.helical.iter().filter(|h| (h.from_omega - bp.point.omega).abs() < 1e-12).collect();
            assert_eq!(born.len(), 2);
            let v: Vec<f64> = born.iter().map(|h| h.branch.points[5].vz).collect();
            assert!((v[0] + v[1]).abs() < 1e-8 * v[0].abs() && v[0] * v[1] < 0.0);
        }
    }
}

#[test]
fn eigenvalues_equal_a_direct_linearisation() {
    let (sw, d) = diagram(1.0, ModelVariant::FirstPrinciples, 20.0);
    let pts = d.tumbling.points.iter().chain(d.helical.iter().flat_map(|h| h.branch.points.iter()));
    let mut n = 0;
    for p in pts.step_by(3) {
        let direct = direct_eigenvalues(&sw, p);
        let engine = sorted(p.eigenvalues.to_vec());
        let scale = direct.iter().map(|c| c.norm()).fold(1.0, f64::max);
        for (a, b) in direct.iter().zip(engine.iter()) {
            assert!((a - b).norm() < 1e-8 * scale, "{a} vs {b} at omega {}", p.omega);
        }
        let unstable = direct.iter().filter(|c| c.re > 1e-9).count();
        assert_eq!(unstable, p.n_unstable);
        n += 1;
    }
    assert!(n > 20);
}

/// RK4 on the regular-chart field, in a chart centred at the equilibrium.
fn evolve(sw: &Swimmer, chart: &ExpChart, x0: Vector4<f64>, t: f64, dt: f64) -> Vector4<f64> {
    let f = |x: &Vector4<f64>| sw.regular_field(chart, x).unwrap();
    let mut x = x0;
    let n = (t / dt).ceil() as usize;
    let h = t / n as f64;
    for _ in 0..n {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    x
}

/// Below / above every stability change the continuation reports (on
/// tumbling and on the helical branches, both variants, including the printed
/// model's Hopf step-out), a time integration from the neighbouring continued
/// equilibria shows decay / growth of a small perturbation, at the rate of the
/// leading eigenvalue's sign.
#[test]
fn time_integration_confirms_every_stability_change() {
    let mut checked = 0;
    for (alpha, variant) in [(1.0, ModelVariant::FirstPrinciples), (0.266, ModelVariant::PaperPrinted)] {
        let (sw, d) = diagram(alpha, variant, 40.0);
        let branches = std::iter::once(&d.tumbling).chain(d.helical.iter().map(|h| &h.branch));
        for br in branches {
            let pts = &br.points;
            for i in 0..pts.len().saturating_sub(1) {
                if pts[i].n_unstable == pts[i + 1].n_unstable {
                    continue;
                }
                // the nearest continued equilibria on each side whose leading rate is
                // at least 1e-3 / t_m (a Hopf of the printed model is weak), same stability
                let lead = |p: &SwimmerPoint| p.eigenvalues.iter().map(|c| c.re).fold(f64::NEG_INFINITY, f64::max);
                let below = (0..=i).rev().take(60).take_while(|&k| pts[k].n_unstable == pts[i].n_unstable).find(|&k| lead(&pts[k]).abs() > 1e-3);
                let above = (i + 1..pts.len()).take(60).take_while(|&k| pts[k].n_unstable == pts[i + 1].n_unstable).find(|&k| lead(&pts[k]).abs() > 1e-3);
                for k in [below, above].into_iter().flatten() {
                    let p = &pts[k];
                    let s = sw.with_omega(p.omega).unwrap();
                    let chart = ExpChart::new(p.rotation);
                    let x_eq = Vector4::new(0.0, 0.0, 0.0, p.delta);
                    let l = lead(p);
                    let pert = Vector4::new(1e-7, -1e-7, 1e-7, 1e-7);
                    let t = 3.0 / l.abs();
                    let fast = p.eigenvalues.iter().map(|c| c.norm()).fold(1.0, f64::max);
                    // RK4 damps an oscillation at rate ~ (h w)^6/(144 h): keep it far below the rates measured
                    let x = evolve(&s, &chart, x_eq + pert, t, (0.15 / fast).min(0.02));
                    let ratio = (x - x_eq).norm() / pert.norm();
                    if p.stable() {
                        assert!(ratio < 0.5, "{variant:?} omega {}: stable point, ratio {ratio}, lead {l}", p.omega);
                    } else {
                        assert!(ratio > 2.0, "{variant:?} omega {}: unstable point, ratio {ratio}, lead {l}", p.omega);
                    }
                    checked += 1;
                }
            }
        }
    }
    // tumbling's pitchfork and fold in both runs, and the printed model's Hopf on both twins
    assert!(checked >= 10, "checked {checked}");
}

#[test]
fn step_out_is_computed_not_assumed() {
    for variant in ModelVariant::ALL {
        let (_, d) = diagram(1.0, variant, 100.0);
        let h = d.stable_helical().expect("a stable helical branch is born at omega_0");
        // the stable branch was continued to omega_max (the run ends past the bound), or lost stability before
        assert!(h.branch.stop == nanoswim::continuation::StopReason::ParameterBound || !matches!(d.step_out, StepOut::NotFound { .. }));
        match d.step_out {
            StepOut::Hopf { omega, imag, .. } => {
                // the branch is stable before and has an unstable complex pair after
                assert!(omega > d.omega_0.as_ref().unwrap().point.omega && imag > 0.0);
            }
            StepOut::Fold { omega, .. } => assert!(omega > d.omega_0.as_ref().unwrap().point.omega),
            StepOut::NotFound { search_limit } => {
                assert!(search_limit >= 99.0);
                assert!(h.branch.points.iter().all(|p| p.stable()));
            }
        }
        let _ = Vector3::<f64>::zeros();
    }
}

/// The diagram settings of an older default: continued in `omega`, the
/// iteration-count step control; a different step sequence and different
/// chart centres from the default's (`ln omega`, contraction control).
fn settings_in_omega(omega_max: f64) -> DiagramSettings {
    use nanoswim::continuation::{ParameterMap, StepControl};
    let d = DiagramSettings { omega_max, ..DiagramSettings::default() };
    let continuation = nanoswim::continuation::ContinuationSettings { parameter_map: ParameterMap::Linear, step_control: StepControl::Iterations, ..d.continuation.clone() };
    DiagramSettings { continuation, ..d }
}

/// A located Hopf point's first Lyapunov coefficient does not depend on the
/// step history: the printed model's step-out Hopf points (alpha = 0.05,
/// 0.4, 1) continued in `ln omega` with the contraction control and in
/// `omega` with the iteration control (other points, other chart centres)
/// give the same `l1` to 1e-6 relative (the Hopf points agree to their
/// location accuracy, ~1e-9), and the same as `first_lyapunov_coefficient`
/// evaluated directly in a chart centred at that point. (In the chart the
/// continuation was in, the engine's own value differs by up to ~1 %.)
#[test]
fn hopf_l1_does_not_depend_on_the_step_history() {
    use nanoswim::analysis::SwimmerProblem;
    use nanoswim::continuation::first_lyapunov_coefficient;
    for alpha in [0.05, 0.4, 1.0] {
        let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
        let hopf_of = |s: &DiagramSettings| {
            let d = bifurcation_diagram(&sw, s).unwrap();
            let StepOut::Hopf { omega, l1, located, .. } = d.step_out else { panic!("alpha {alpha}: step-out {:?}", d.step_out) };
            assert!(located, "alpha {alpha}");
            let b = d.stable_helical().unwrap().branch.bifurcations.iter().find(|b| b.hopf.is_some() && (b.point.omega - omega).abs() < 1e-6 * omega).unwrap().clone();
            (omega, l1.unwrap(), b)
        };
        let (w_log, l1_log, b) = hopf_of(&DiagramSettings { omega_max: 100.0, ..DiagramSettings::default() });
        let (w_lin, l1_lin, _) = hopf_of(&settings_in_omega(100.0));
        assert!((w_log - w_lin).abs() <= 1e-8 * w_log, "alpha {alpha}: Hopf at {w_log} vs {w_lin}");
        assert!((l1_log - l1_lin).abs() <= 1e-6 * l1_log.abs(), "alpha {alpha}: l1 {l1_log:e} vs {l1_lin:e}");
        // directly, in a chart centred at the state the branch reports
        let pr = SwimmerProblem::new(sw, ExpChart::new(b.point.rotation));
        let x = Vector4::new(0.0, 0.0, 0.0, b.point.delta);
        let direct = first_lyapunov_coefficient(&pr, &x, b.point.omega, b.hopf.unwrap().omega).unwrap();
        assert!((direct - l1_log).abs() <= 1e-9 * l1_log.abs(), "alpha {alpha}: l1 {l1_log:e} vs direct {direct:e}");
    }
}

/// The step-out search bound is a property of the search (the closed-form
/// branch sampled on a fixed grid of joint angles until the asymptotic
/// criterion holds), not of where the continuation put its last point: two
/// different step sequences give the same bound and reason.
#[test]
fn step_out_search_bound_does_not_depend_on_the_steps() {
    // first principles, alpha = 1 and 4: stable to the asymptotic regime
    for alpha in [1.0, 4.0] {
        let variant = ModelVariant::FirstPrinciples;
        let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap();
        let a = bifurcation_diagram(&sw, &DiagramSettings::default()).unwrap();
        let b = bifurcation_diagram(&sw, &settings_in_omega(100.0)).unwrap();
        let last = |d: &Diagram| d.stable_helical().unwrap().branch.points.last().unwrap().omega;
        assert!(last(&a) != last(&b), "alpha {alpha}: the two runs end at different points");
        if let (StepOut::NotFound { search_limit: la }, StepOut::NotFound { search_limit: lb }) = (&a.step_out, &b.step_out) {
            assert!(la.to_bits() == lb.to_bits() && a.search_reason == b.search_reason, "alpha {alpha}: {la} ({:?}) vs {lb} ({:?})", a.search_reason, b.search_reason);
            assert!(*la >= 1e4, "alpha {alpha}: searched to {la}");
        } else {
            panic!("alpha {alpha}: step-outs {:?} / {:?}", a.step_out, b.step_out);
        }
    }
}

//! Closed-form branch points against the model's g(q_a) = 0, against the
//! paper's printed expressions (PaperPrinted variant, after ERRATA), and the
//! helical/tumbling junction.

use crate::common;
use common::Rng;
use nalgebra::Vector4;
use nanoswim::branches::*;
use nanoswim::model::{ExpChart, ModelVariant, Params, Swimmer};
use std::f64::consts::PI;

fn max_abs(v: &Vector4<f64>) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn every_point_satisfies_g_zero_across_parameters() {
    let mut rng = Rng::new(11);
    let mut worst: f64 = 0.0;
    let mut count = 0;
    for case in 0..24 {
        let alpha = rng.uniform(0.05, 5.0);
        let eta = rng.uniform(0.3, 3.0);
        let h = if case % 3 == 0 { 0.0 } else { rng.uniform(0.0, 1.0) };
        let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, h).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        for &w in &[0.3, 0.8, 1.5, 3.0, 7.0] {
            for (_, p) in helical_at(&sw, w).unwrap() {
                let g = sw.with_omega(p.omega).unwrap().euler_g(&p.qa).unwrap();
                worst = worst.max(max_abs(&g));
                count += 1;
            }
            if h == 0.0 {
                for st in TumblingState::BOTH {
                    if let Ok(p) = tumbling_point(&sw, w, st) {
                        let s = sw.with_omega(w).unwrap();
                        let g = s.euler_g(&p.qa).unwrap();
                        let f = s.regular_field(&ExpChart::planar(), &p.regular).unwrap();
                        worst = worst.max(max_abs(&g)).max(max_abs(&f));
                        count += 1;
                    }
                }
            }
        }
    }
    println!("g = 0 check: {count} points, worst |g| = {worst:e}");
    assert!(count > 100, "{count}");
    assert!(worst < 1e-12, "worst residual {worst:e}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let sw = Swimmer::new(Params::paper_simplified(0.4, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    assert!(matches!(helical_at(&sw, f64::NAN), Err(BranchError::InvalidInput { .. })));
    assert!(matches!(helical_at(&sw, -1.0), Err(BranchError::InvalidInput { .. })));
    assert!(matches!(tumbling_omega(&sw, 4.0), Err(BranchError::OutOfDomain { .. })));
    assert!(matches!(tumbling_point(&sw, 50.0, TumblingState::A), Err(BranchError::OutOfDomain { .. })));
    let conic = Swimmer::new(Params::slender(0.4, 1.0, 1.0, 0.2).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    assert!(matches!(tumbling_delta(&conic, 1.0), Err(BranchError::NotAvailable { .. })));
    assert!(matches!(HelicalClosedForm::<f64>::new(&conic, 1.0, Twin::Plus), Err(BranchError::NotAvailable { .. })));
    let zero = Swimmer::new(Params::paper_simplified(0.0, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    assert!(matches!(helical_at(&zero, 1.0), Err(BranchError::InvalidInput { .. })));
    // the root finder rejects a sign change through a pole instead of returning an endpoint
    assert!(find_root(|x| 1.0 / (x - 0.3), 0.0, 1.0, RootTolerance::default()).is_err());
    // and converges on a badly scaled function with a relative tolerance
    let r = find_root(|x| 1e-30 * (x - 1e-20), 0.0, 1.0, RootTolerance { x_abs: 0.0, ..Default::default() }).unwrap();
    assert!((r - 1e-20).abs() < 1e-33, "{r:e}");
}

/// eq. SimEquaAiBi with the printed a_3.
fn printed_coeffs(d: f64) -> (f64, f64, f64, f64, f64, f64) {
    let (sd, cd) = d.sin_cos();
    let a1 = -5.0 / 3.0 * sd;
    let b1 = 5.0 / 3.0 * cd + 1.0;
    let a2 = -0.25 * sd * (1.0 + 5.0 / 3.0 * cd);
    let b2 = 0.25 * (5.0 / 3.0 + cd * (2.0 + 5.0 / 3.0 * cd));
    let a3 = (6.0 + cd * (4.0 + cd / 3.0)) / (9.0 - cd * cd);
    (a1, b1, a2, b2, a3, -a3 / 2.0)
}

#[test]
fn paper_printed_variant_equals_printed_expressions() {
    let mut worst = [0.0f64; 6];
    let mut rhs_as_printed: f64 = 0.0;
    for &alpha in &[0.1, 0.266, 0.4, 1.0, 2.0] {
        let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
        for i in 1..60 {
            let d = PI * i as f64 / 60.0;
            let (a1, b1, a2, b2, a3, a4) = printed_coeffs(d);
            let cd = d.cos();
            // eq. TmOmegaDel with the printed a_3
            let w_t = 2.0 * alpha * d * (9.0 - cd * cd) / (6.0 + cd * (4.0 + cd / 3.0));
            worst[0] = worst[0].max((tumbling_omega(&sw, d).unwrap() - w_t).abs() / w_t);
            for twin in Twin::BOTH {
                let s = twin.sign();
                let cf = HelicalClosedForm::<f64>::new(&sw, d, twin).unwrap();
                if !cf.exists() {
                    continue;
                }
                let n = (a1 * a1 + b1 * b1).sqrt();
                // eq. HePsi with the paper's s_psi
                worst[1] = worst[1].max((cf.psi.sin() - s * b1 / n).abs()).max((cf.psi.cos() + s * a1 / n).abs());
                let w = cf.omega();
                let (sp, cp) = cf.psi.sin_cos();
                // eq. HeTheta
                worst[2] = worst[2].max((cf.theta() - (alpha * d / (w * a4)).acos()).abs());
                // eq. HeBeta (ERRATA 5: omega multiplies both terms)
                worst[3] = worst[3].max((cf.beta().sin() + w * (b2 * cp + a2 * sp)).abs());
                // eq. scalatHe, left side as corrected in ERRATA 14
                let y = a1 * (a1 * b2 - a2 * b1) / (n * n);
                let lhs = -(alpha * d / a4) * (a3 - y);
                let cb = cf.beta().cos();
                worst[4] = worst[4].max((lhs - cb * s * b1 / n).abs());
                rhs_as_printed = rhs_as_printed.max((lhs - cb * (-s * b1 / n)).abs());
                // omega^2 in closed form from it
                let p = s * (b1 * a2 - a1 * b2) / n;
                let k = lhs / (s * b1 / n);
                worst[5] = worst[5].max(((1.0 - k * k) / (p * p) - w * w).abs() / (w * w));
            }
        }
    }
    println!("TmOmegaDel {:e} HePsi {:e} HeTheta {:e} HeBeta {:e} scalatHe {:e} omega^2 {:e}; scalatHe with printed right side off by {:e}",
        worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], rhs_as_printed);
    for (i, w) in worst.iter().enumerate() {
        assert!(*w < 1e-12, "item {i}: {w:e}");
    }
    // the printed right side (-s_psi b_1/N) cos(beta) has the opposite sign
    assert!(rhs_as_printed > 0.1, "{rhs_as_printed}");
}

#[test]
fn helical_meets_tumbling_at_single_omega() {
    for variant in ModelVariant::ALL {
        for &alpha in &[0.1, 0.266, 0.4, 1.0, 2.0] {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap();
            let j = omega_0(&sw).unwrap();
            let rel = (j.omega - j.omega_tumbling).abs() / j.omega;
            // the same omega from the tumbling side: delta_e(omega_0) of tumbling
            let d_t = tumbling_delta(&sw, j.omega).unwrap();
            println!("{:?} alpha {alpha}: omega_0 = {:.12} delta_0 = {:.12} (tumbling side {:.12}), rel {rel:e}", variant, j.omega, j.delta, d_t);
            assert!(rel < 1e-10, "{rel:e}");
            assert!((d_t - j.delta).abs() < 1e-9);
            // approaching the junction: theta -> pi and beta - psi -> a tumbling phase
            let d = j.delta * (1.0 - 1e-12);
            let p = helical_point_at_delta(&sw, d, Twin::Plus).unwrap();
            assert!((p.theta - PI).abs() < 1e-3, "{}", p.theta);
            let ph = nanoswim::model::chart::wrap_pi(p.beta - p.psi);
            let dist = TumblingState::BOTH
                .iter()
                .map(|&st| nanoswim::model::chart::wrap_pi(ph - tumbling_phase(&sw, j.delta, j.omega, st).unwrap()).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(dist < 1e-3, "phase gap {dist}");
        }
    }
}

/// The spheroid-drag swimmer's component 1 folds in omega below its step-out
/// (the fold at 14.71 Hz): at 14 Hz it holds the stable state and the
/// unstable one past the fold. `helical_at` gives both, as the continued
/// branch (requested value exactly at 14 Hz) does.
#[test]
fn a_component_folded_in_omega_gives_every_root() {
    use nanoswim::analysis::{bifurcation_diagram, DiagramSettings};
    use nanoswim::model::PhysicalParams;
    let pp = PhysicalParams::paper_nominal();
    let units = pp.units().unwrap();
    let sw = Swimmer::new(pp.to_params(14.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let w = units.omega(14.0);
    let mut s = DiagramSettings { omega_max: 20.0, ..Default::default() };
    s.continuation.user_values = vec![w];
    let d = bifurcation_diagram(&sw, &s).unwrap();
    let continued: Vec<_> = d.stable_helical().unwrap().branch.points.iter().filter(|p| (p.omega - w).abs() <= 1e-12 * w).collect();
    assert!(continued.len() >= 2, "the continued branch passes 14 Hz before and after its fold: {}", continued.len());
    assert!(continued.iter().any(|p| p.stable()) && continued.iter().any(|p| !p.stable()));
    let roots: Vec<f64> = helical_at(&sw, w)
        .unwrap()
        .into_iter()
        .filter(|(k, _)| *k == BranchKind::Helical { index: 1, twin: Twin::Plus })
        .map(|(_, p)| p.delta)
        .collect();
    assert!(roots.windows(2).all(|r| r[0] < r[1]), "ascending in delta: {roots:?}");
    for p in &continued {
        // the continued twin may carry the mirror sign of delta
        let d0 = p.delta.abs();
        assert!(roots.iter().any(|d| (d - d0).abs() <= 1e-8 * d0), "continued |delta| {d0} among the closed-form roots {roots:?}");
    }
    // the first root is what helical_point gives
    let first = helical_point(&sw, w, 1, Twin::Plus).unwrap();
    assert_eq!(first.delta, roots[0]);
}

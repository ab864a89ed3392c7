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

/// The simplified model's tumbling frequency `omega(delta) = alpha delta / r_dz`
/// with `r_dz = -a_4 = a_3 / 2` in closed form (eq. SimEquaAiBi): first
/// principles `a_3 = 2 (3 + cos d) / (3 (3 - cos d))`, printed
/// `a_3 = (6 + cos d (4 + cos d / 3)) / (9 - cos^2 d)`.
fn tumbling_omega_closed_form(variant: ModelVariant, alpha: f64, d: f64) -> f64 {
    let cd = d.cos();
    match variant {
        ModelVariant::FirstPrinciples => 3.0 * alpha * d * (3.0 - cd) / (3.0 + cd),
        ModelVariant::PaperPrinted => 2.0 * alpha * d * (9.0 - cd * cd) / (6.0 + cd * (4.0 + cd / 3.0)),
    }
}

#[test]
fn tumbling_existence_against_closed_form_and_merged_state() {
    // Simplified model: r_zz = a_3 = 2 r_dz in both variants, so along tumbling
    // omega r_zz = 2 alpha delta and the states merge (|omega r_zz| = 1) at
    // delta_max = 1 / (2 alpha) if that is below pi; otherwise tumbling exists
    // up to omega(pi^-).
    for variant in ModelVariant::ALL {
        for &alpha in &[0.2, 0.4, 1.0, 3.0] {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap();
            let (w, d) = tumbling_existence(&sw).unwrap();
            let d_cf = 0.5 / alpha;
            let w_cf = tumbling_omega_closed_form(variant, alpha, d_cf);
            println!("{variant:?} alpha {alpha}: delta_max {d:.15} (closed form {d_cf}), omega_max {w:.15} ({w_cf:.15})");
            assert!((d - d_cf).abs() <= 1e-12 * d_cf, "{variant:?} alpha {alpha}: {d} vs {d_cf}");
            assert!((w - w_cf).abs() <= 1e-12 * w_cf, "{variant:?} alpha {alpha}: {w} vs {w_cf}");
        }
        for &alpha in &[0.05, 0.1, 0.15] {
            // 1 / (2 alpha) > pi: no merger inside (0, pi); the scan ends 1e-3 below pi
            let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap();
            let (w, d) = tumbling_existence(&sw).unwrap();
            assert!(d < PI && PI - d <= 1.0001e-3, "{variant:?} alpha {alpha}: {d}");
            let w_cf = tumbling_omega_closed_form(variant, alpha, d);
            assert!((w - w_cf).abs() <= 1e-12 * w_cf, "{variant:?} alpha {alpha}: {w} vs {w_cf}");
        }
    }
    // Any tail length: at (omega_max, delta_max) the merged state
    // q_a = (beta - psi, theta, psi, delta) = (-pi/2, pi, 0, delta_max)
    // (psi - beta = asin 1) solves the model's g(q_a) = 0 (rows z' and delta
    // fix omega and delta), and a smaller delta satisfies row z' only with
    // |sin(psi - beta)| < 1.
    for &(alpha, eta) in &[(0.4, 0.5), (0.4, 2.0), (1.5, 0.3), (0.8, 5.0)] {
        let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, 0.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        let (w, d) = tumbling_existence(&sw).unwrap();
        assert!(d > 1e-3 && d < PI - 1e-3, "alpha {alpha} eta {eta}: no merger found ({d})");
        let s = sw.with_omega(w).unwrap();
        let qa = Vector4::new(-PI / 2.0, PI, 0.0, d);
        let g = s.euler_g(&qa).unwrap();
        // g is in units b m; its terms are O(1) and O(alpha delta)
        let scale = 1.0 + alpha * d;
        println!("alpha {alpha} eta {eta}: delta_max {d:.12} omega_max {w:.12}, |g| {:e}", max_abs(&g));
        assert!(max_abs(&g) <= 1e-10 * scale, "alpha {alpha} eta {eta}: g = {g:?}");
        // below delta_max the phase equation has two distinct roots
        let d_in = 0.9 * d;
        let w_in = tumbling_omega(&sw, d_in).unwrap();
        let a = tumbling_phase(&sw, d_in, w_in, TumblingState::A).unwrap();
        let b = tumbling_phase(&sw, d_in, w_in, TumblingState::B).unwrap();
        assert!(nanoswim::model::chart::wrap_pi(a - b).abs() > 1e-3, "{a} {b}");
    }
}

#[test]
fn tumbling_phase_against_asin_and_its_domain_edge() {
    // simplified first-principles model: r_zz = a_3 = 2 (3 + cos d) / (3 (3 - cos d))
    let sw = Swimmer::new(Params::paper_simplified(0.4, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    for &d in &[0.3, 1.0, 2.5] {
        let cd = f64::cos(d);
        let r_zz = 2.0 * (3.0 + cd) / (3.0 * (3.0 - cd));
        for &s in &[0.2, 0.6, 0.95] {
            let w = s / r_zz;
            // sin(psi - beta) = s: A has psi - beta = asin s, B has pi - asin s
            let a = tumbling_phase(&sw, d, w, TumblingState::A).unwrap();
            let b = tumbling_phase(&sw, d, w, TumblingState::B).unwrap();
            assert!((a + s.asin()).abs() <= 1e-12, "d {d} s {s}: A {a} vs {}", -s.asin());
            assert!((b - (s.asin() - PI)).abs() <= 1e-12, "d {d} s {s}: B {b} vs {}", s.asin() - PI);
        }
        // beyond |omega r_zz| = 1 there is no tumbling state
        for st in TumblingState::BOTH {
            assert!(matches!(tumbling_phase(&sw, d, 1.01 / r_zz, st), Err(BranchError::OutOfDomain { .. })), "d {d}");
        }
    }
    // |omega r_zz| = 1 exactly is inside the domain (the two states merge at
    // psi - beta = pi/2): omega = 1 / r_zz with r_zz from the coefficients, at
    // joint angles where the product rounds to exactly 1
    let mut edge = 0;
    for i in 1..40 {
        let d = 3.0 * i as f64 / 40.0;
        let r_zz = Coefficients::<f64>::new(&sw, d).unwrap().r_zz;
        let w = 1.0 / r_zz;
        if w * r_zz != 1.0 {
            continue;
        }
        edge += 1;
        for st in TumblingState::BOTH {
            let ph = tumbling_phase(&sw, d, w, st).unwrap();
            assert!((ph + PI / 2.0).abs() <= 1e-12, "d {d} {st:?}: {ph}");
        }
    }
    assert!(edge >= 10, "{edge} joint angles with omega r_zz = 1 exactly");
}

#[test]
fn tumbling_delta_below_the_scan_limit() {
    // A stiff joint (alpha = 1000) bends less than the scan's 1e-3 rad:
    // delta(omega) against the closed form omega = 3 alpha d (3 - cos d)/(3 + cos d)
    // inverted by bisection here
    for &alpha in &[1000.0, 5e4] {
        let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        for &w in &[0.1, 0.5, 1.2] {
            let f = |d: f64| tumbling_omega_closed_form(ModelVariant::FirstPrinciples, alpha, d) - w;
            let (mut lo, mut hi) = (0.0f64, 1e-3f64);
            assert!(f(hi) > 0.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid) > 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let d_ref = 0.5 * (lo + hi);
            let d = tumbling_delta(&sw, w).unwrap();
            println!("alpha {alpha} omega {w}: delta {d:e} (bisection {d_ref:e})");
            assert!(d < 1e-3);
            assert!((d - d_ref).abs() <= 1e-12 * d_ref, "alpha {alpha} omega {w}: {d:e} vs {d_ref:e}");
            assert_eq!(tumbling_deltas(&sw, w).unwrap().len(), 1);
        }
    }
}

#[test]
fn twin_symbol_is_the_sign_of_s_psi() {
    // The closed-form label names a twin by its internal sign s_psi
    // (`{1} (s_psi = +1)`, docs: BranchKind::name): the symbol followed by
    // "1" reads back as the number s_psi, and the twins differ.
    for twin in Twin::BOTH {
        let read: f64 = format!("{}1", twin.symbol()).parse().unwrap();
        assert_eq!(read, twin.sign(), "{twin:?}");
    }
    assert_eq!(BranchKind::Helical { index: 1, twin: Twin::Plus }.name(), "{1} (s_psi = +1)");
    assert_eq!(BranchKind::Helical { index: 2, twin: Twin::Minus }.name(), "{2} (s_psi = -1)");
    assert_eq!(Twin::Plus.sign(), 1.0);
    assert_eq!(Twin::Minus.sign(), -1.0);
}

#[test]
fn helical_existence_is_where_the_closed_form_state_solves_the_model() {
    // exists() against the model: where it holds, the closed-form state is
    // real (theta in [0, pi]) and solves the model's g(q_a) = 0 at
    // omega(delta); where it fails, there is no real state (K^2 > 1: no real
    // omega; |u| > omega: |cos theta| > 1). The scan crosses both edges of the
    // existence set for each swimmer. margin() = omega - |u| against
    // omega (1 - |cos theta|) of that state, its sign against existence.
    let mut inside = 0;
    let mut outside = 0;
    for (alpha, eta) in [(0.4, 1.0), (1.0, 0.5), (3.0, 2.0), (0.1, 1.0)] {
        let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, 0.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        for i in 1..400 {
            let delta = PI * i as f64 / 400.0;
            for twin in Twin::BOTH {
                let cf = HelicalClosedForm::<f64>::new(&sw, delta, twin).unwrap();
                let q = cf.state();
                let omega = cf.omega();
                let real = omega.is_finite() && q.iter().all(|v| v.is_finite());
                assert_eq!(cf.exists(), real, "alpha {alpha} eta {eta} delta {delta} {twin:?}: state {q}");
                if real {
                    assert!((0.0..=PI).contains(&q[1]));
                    let g = sw.with_omega(omega).unwrap().euler_g(&q).unwrap();
                    assert!(max_abs(&g) <= 1e-11 * (1.0 + omega), "alpha {alpha} delta {delta}: |g| {:e}", max_abs(&g));
                    let want = omega * (1.0 - q[1].cos().abs());
                    assert!((cf.margin() - want).abs() <= 1e-12 * omega, "margin {} vs {want}", cf.margin());
                    assert!(cf.margin() >= -1e-12 * omega);
                    inside += 1;
                } else {
                    // outside: no real omega, or a real omega below |u| (negative margin)
                    assert!(!cf.margin().is_finite() || cf.margin() < 0.0, "alpha {alpha} delta {delta}: margin {}", cf.margin());
                    outside += 1;
                }
            }
        }
    }
    assert!(inside > 100 && outside > 100, "inside {inside} outside {outside}");
}

//! Physical parameters: spheroid drag against textbook limits, the paper's
//! nominal set, and typed errors for every invalid field.

use nanoswim::model::physical::{spheroid_drag, Magnetism};
use nanoswim::model::{ModelError, Params, PhysicalParams};
use std::f64::consts::PI;

#[test]
fn sphere_limit() {
    let (mu, a) = (1.3e-3, 2e-6);
    for r in [a * (1.0 - 1e-10), a * (1.0 - 1e-6), a * 0.999] {
        let d = spheroid_drag(mu, 2.0 * a, r);
        // Stokes: 6 pi mu a and 8 pi mu a^3; the first correction is O(e^2) = O(1 - r/a)
        let tol = 3.0 * (1.0 - r / a) + 1e-12;
        assert!((d.c_t / (6.0 * PI * mu * a) - 1.0).abs() < tol, "{}", d.c_t / (6.0 * PI * mu * a));
        assert!((d.c_n / (6.0 * PI * mu * a) - 1.0).abs() < tol);
        assert!((d.d_t / (8.0 * PI * mu * a.powi(3)) - 1.0).abs() < tol);
        assert!((d.d_n / (8.0 * PI * mu * a.powi(3)) - 1.0).abs() < tol);
    }
}

#[test]
fn slender_limit() {
    // Slender-body theory (Batchelor 1970; Happel & Brenner): with eps = ln(l/r),
    // c_t = 2 pi mu l/(eps - 1/2), c_n = 4 pi mu l/(eps + 1/2),
    // d_n = pi mu l^3 / (3 (eps - 1/2)), and d_t -> (16/3) pi mu a r^2.
    let (mu, l): (f64, f64) = (1e-3, 1e-5);
    for ratio in [1e3f64, 1e5, 1e7] {
        let r = l / ratio;
        let eps = (l / r).ln();
        let d = spheroid_drag(mu, l, r);
        // errors are O((r/l)^2 eps)
        let tol = 100.0 * (r / l).powi(2) * eps + 1e-9;
        assert!((d.c_t / (2.0 * PI * mu * l / (eps - 0.5)) - 1.0).abs() < tol);
        assert!((d.c_n / (4.0 * PI * mu * l / (eps + 0.5)) - 1.0).abs() < tol);
        assert!((d.d_n / (PI * mu * l.powi(3) / (3.0 * (eps - 0.5))) - 1.0).abs() < tol);
        assert!((d.d_t / (16.0 / 3.0 * PI * mu * 0.5 * l * r * r) - 1.0).abs() < tol);
    }
}

#[test]
fn paper_nominal_parameters() {
    let p = PhysicalParams::paper_nominal();
    // moment = M * (4/3) pi a r^2 with a = 3.6 um, r = 0.2 um
    let v = 4.0 / 3.0 * PI * 3.6e-6 * 0.2e-6_f64.powi(2);
    assert!((p.moment() / (9000.0 * v) - 1.0).abs() < 1e-14);
    let alpha = p.alpha();
    assert!((alpha - 3.25e-17 / (15e-3 * 9000.0 * v)).abs() < 1e-12);
    assert!((alpha - 0.3992).abs() < 1e-3, "alpha = {alpha}");
    let u = p.units().unwrap();
    let (h, _) = p.link_drag();
    assert!((u.t_m - h.c_t * 7.2e-6f64.powi(2) / (15e-3 * p.moment())).abs() < 1e-15);
    let dp = p.to_params(10.0).unwrap();
    assert!((dp.omega - 2.0 * PI * 10.0 * u.t_m).abs() < 1e-12);
    assert_eq!(dp.drag.head.c_t, 1.0);
    assert_eq!(dp.eta, 1.0);
    // aspect ratio 18: the slender-body ratios (eps = ln(l/r)) hold to a few percent:
    // c_n/c_t = 2 (eps - 1/2)/(eps + 1/2), d_n/(c_n l^2/12) = (eps + 1/2)/(eps - 1/2)
    let eps = 36.0f64.ln();
    assert!((dp.drag.head.c_n / (2.0 * (eps - 0.5) / (eps + 0.5)) - 1.0).abs() < 0.05, "{}", dp.drag.head.c_n);
    assert!((dp.drag.head.d_n / (dp.drag.head.c_n / 12.0) / ((eps + 0.5) / (eps - 0.5)) - 1.0).abs() < 0.05);
    // round trips of the unit conversions
    assert!((u.hz(u.omega(6.5)) - 6.5).abs() < 1e-12);
    assert!((u.um_per_s(1.0) - 7.2e-6 / u.t_m * 1e6).abs() < 1e-9);
    assert!((u.um(1.0) - 7.2).abs() < 1e-12);
    // a moment given directly is used as is
    let q = PhysicalParams { magnetism: Magnetism::Moment(p.moment()), ..p };
    assert!((q.alpha() - alpha).abs() < 1e-15);
}

#[test]
fn invalid_physical_parameters_are_typed_errors() {
    let p = PhysicalParams::paper_nominal();
    let cases: Vec<(PhysicalParams, &str)> = vec![
        (PhysicalParams { k: -1e-17, ..p }, "k"),
        (PhysicalParams { k: f64::NAN, ..p }, "k"),
        (PhysicalParams { b: 0.0, ..p }, "b"),
        (PhysicalParams { b: f64::INFINITY, ..p }, "b"),
        (PhysicalParams { magnetism: Magnetism::Magnetization(-1.0), ..p }, "magnetization"),
        (PhysicalParams { magnetism: Magnetism::Moment(0.0), ..p }, "moment"),
        (PhysicalParams { l1: 0.0, ..p }, "l1"),
        (PhysicalParams { l2: -1e-6, ..p }, "l2"),
        (PhysicalParams { radius1: 0.0, ..p }, "radius1"),
        (PhysicalParams { radius2: f64::NAN, ..p }, "radius2"),
        (PhysicalParams { mu: 0.0, ..p }, "mu"),
        (PhysicalParams { mu: -1.0, ..p }, "mu"),
        (PhysicalParams { h: f64::NAN, ..p }, "h"),
    ];
    for (bad, name) in cases {
        let e = bad.to_params(5.0).unwrap_err();
        let got = match e {
            ModelError::NonFinite { name, .. } | ModelError::Negative { name, .. } | ModelError::NonPositive { name, .. } => name,
            other => panic!("unexpected {other:?}"),
        };
        assert_eq!(got, name);
    }
    assert!(matches!(PhysicalParams { radius1: 4e-6, ..p }.validate(), Err(ModelError::NotProlate { link: 1, .. })));
    assert!(matches!(p.to_params(f64::NAN), Err(ModelError::NonFinite { name: "f_hz", .. })));
}

#[test]
fn invalid_dimensionless_parameters_are_typed_errors() {
    assert!(matches!(Params::paper_simplified(-0.1, 1.0), Err(ModelError::Negative { name: "alpha", .. })));
    assert!(matches!(Params::paper_simplified(f64::NAN, 1.0), Err(ModelError::NonFinite { name: "alpha", .. })));
    assert!(matches!(Params::paper_simplified(1.0, f64::INFINITY), Err(ModelError::NonFinite { name: "omega", .. })));
    assert!(matches!(Params::slender(1.0, 1.0, 0.0, 0.0), Err(ModelError::NonPositive { name: "eta", .. })));
    assert!(matches!(Params::slender(1.0, 1.0, -2.0, 0.0), Err(ModelError::NonPositive { name: "eta", .. })));
    assert!(matches!(Params::slender(1.0, 1.0, 1.0, f64::NAN), Err(ModelError::NonFinite { name: "h", .. })));
    let mut p = Params::paper_simplified(1.0, 1.0).unwrap();
    p.drag.tail.d_t = -0.1;
    assert!(matches!(p.validate(), Err(ModelError::Negative { name: "tail.d_t", .. })));
    p.drag.tail.d_t = 0.0;
    p.drag.head.c_n = 0.0;
    assert!(matches!(nanoswim::model::Swimmer::first_principles(p), Err(ModelError::NonPositive { name: "head.c_n", .. })));
}

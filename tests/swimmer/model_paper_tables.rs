//! The first-principles reduced model against the paper's printed Table A',
//! eq. SimEqua and Table tab.R2, after exactly the ERRATA corrections; and
//! each uncorrected printed item shown NOT to agree.

use crate::common;
use common::Rng;
use nalgebra::{Matrix3, Matrix4, SMatrix, Vector3, Vector4};
use nanoswim::model::resistance::articulated_resistance;
use nanoswim::model::{DragCoefficients, ModelVariant, Params, Swimmer};

/// Which printed items to leave uncorrected.
#[derive(Default, Clone, Copy)]
struct Printed {
    col_order_as_text: bool, // ERRATA 2
    entry21_1_12: bool,      // ERRATA 3
    entry32_3cos: bool,      // ERRATA 4
    g2_omega_one_term: bool, // ERRATA 5
    a3_printed: bool,        // ERRATA 6
}

/// Table A' (columns theta', beta', psi', delta' once item 2 is applied).
fn table_a(qa: &Vector4<f64>, p: Printed) -> Matrix4<f64> {
    let (_b, t, ps, d) = (qa[0], qa[1], qa[2], qa[3]);
    let (s, c) = (f64::sin, f64::cos);
    let (cd, sd) = (c(d), s(d));
    let mut m = Matrix4::zeros();
    m[(0, 0)] = (5.0 * c(ps) + 3.0 * sd * s(ps) - 5.0 * cd * cd * c(ps) + 5.0 * cd * sd * s(ps)) / 24.0;
    m[(0, 1)] = -s(t) / 24.0 * (3.0 * c(ps) * sd - 5.0 * s(ps) + 5.0 * cd * cd * s(ps) + 5.0 * cd * c(ps) * sd);
    m[(1, 0)] = (3.0 * s(d - ps) - 5.0 * s(2.0 * d + ps) - 9.0 * s(d + ps) - 15.0 * s(ps))
        / if p.entry21_1_12 { 12.0 } else { 48.0 };
    m[(1, 1)] = s(t) / 48.0 * (9.0 * c(d + ps) + 15.0 * c(ps) + 3.0 * c(d - ps) + 5.0 * c(2.0 * d + ps));
    m[(2, 1)] = c(t) * (3.0 + if p.entry32_3cos { 3.0 } else { 1.0 } * cd) / (3.0 * (3.0 - cd));
    m[(2, 2)] = (3.0 + cd) / (3.0 * (3.0 - cd));
    m[(2, 3)] = (3.0 + cd) / (6.0 * (3.0 - cd));
    m[(3, 1)] = c(t) * (3.0 + cd) / (6.0 * (3.0 - cd));
    m[(3, 2)] = (3.0 + cd) / (6.0 * (3.0 - cd));
    m[(3, 3)] = (9.0 + cd * cd) / (6.0 * (9.0 - cd * cd));
    if p.col_order_as_text {
        m
    } else {
        // the columns multiply (theta', beta', psi', delta'): reorder to (beta', theta', psi', delta')
        let mut r = m;
        r.swap_columns(0, 1);
        r
    }
}

/// eq. SimEqua / SimEquaAiBi.
fn printed_g(qa: &Vector4<f64>, alpha: f64, w: f64, p: Printed) -> Vector4<f64> {
    let (b, t, ps, d) = (qa[0], qa[1], qa[2], qa[3]);
    let (s, c) = (f64::sin, f64::cos);
    let (cd, sd) = (c(d), s(d));
    let a1 = -5.0 / 3.0 * sd;
    let b1 = 5.0 / 3.0 * cd + 1.0;
    let a2 = -0.25 * sd * (1.0 + 5.0 / 3.0 * cd);
    let b2 = 0.25 * (5.0 / 3.0 + cd * (2.0 + 5.0 / 3.0 * cd));
    let a3 = if p.a3_printed { (6.0 + cd * (4.0 + cd / 3.0)) / (9.0 - cd * cd) } else { 2.0 * (3.0 + cd) / (3.0 * (3.0 - cd)) };
    let a4 = -a3 / 2.0;
    let g2 = if p.g2_omega_one_term { s(t) * (s(b) + w * b2 * c(ps) + a2 * s(ps)) } else { s(t) * (s(b) + w * (b2 * c(ps) + a2 * s(ps))) };
    Vector4::new(
        w * s(t) * sd * (a1 * s(ps) + b1 * c(ps)),
        g2,
        c(b) * s(ps) + c(t) * (s(b) * c(ps) + w * a3),
        alpha * d - w * c(t) * a4,
    )
}

/// The relation established by these tests: printed A' = A'_fp / 2 (the table
/// is in units of `c_n l^2`, twice `c_t l^2`), printed g = diag(4, -1, -1, -1) g_fp.
const G_ROWS: [f64; 4] = [4.0, -1.0, -1.0, -1.0];

fn random_state(rng: &mut Rng) -> (Vector4<f64>, f64, f64) {
    let qa = Vector4::new(rng.uniform(-3.1, 3.1), rng.uniform(0.05, 3.09), rng.uniform(-3.1, 3.1), rng.uniform(0.05, 3.09));
    (qa, rng.uniform(0.05, 5.0), rng.uniform(0.05, 10.0))
}

fn max_diff_a(p: Printed, n: usize) -> f64 {
    let mut rng = Rng::new(7);
    let mut worst: f64 = 0.0;
    for _ in 0..n {
        let (qa, alpha, w) = random_state(&mut rng);
        let sw = Swimmer::first_principles(Params::paper_simplified(alpha, w).unwrap()).unwrap();
        let a = sw.euler_a_prime(&qa).unwrap();
        worst = worst.max((a * 0.5 - table_a(&qa, p)).abs().max());
    }
    worst
}

fn max_diff_g(p: Printed, variant: ModelVariant, n: usize) -> f64 {
    let mut rng = Rng::new(11);
    let mut worst: f64 = 0.0;
    for _ in 0..n {
        let (qa, alpha, w) = random_state(&mut rng);
        let sw = Swimmer::new(Params::paper_simplified(alpha, w).unwrap(), variant).unwrap();
        let g = sw.euler_g(&qa).unwrap();
        let pg = printed_g(&qa, alpha, w, p);
        for i in 0..4 {
            worst = worst.max((G_ROWS[i] * g[i] - pg[i]).abs());
        }
    }
    worst
}

#[test]
fn a_prime_equals_corrected_table_over_two() {
    assert!(max_diff_a(Printed::default(), 500) < 1e-12);
}

#[test]
fn g_equals_corrected_simequa_up_to_row_signs() {
    assert!(max_diff_g(Printed::default(), ModelVariant::FirstPrinciples, 500) < 1e-12);
}

#[test]
fn determinant_is_sin2delta_sintheta_over_1296() {
    let mut rng = Rng::new(3);
    for _ in 0..200 {
        let (qa, alpha, w) = random_state(&mut rng);
        let sw = Swimmer::first_principles(Params::paper_simplified(alpha, w).unwrap()).unwrap();
        let a = sw.euler_a_prime(&qa).unwrap();
        // printed column order (theta', beta', ...) and printed scale (1/2)
        let mut ap = a * 0.5;
        ap.swap_columns(0, 1);
        let expect = qa[3].sin().powi(2) * qa[1].sin() / 1296.0;
        assert!((ap.determinant() - expect).abs() < 1e-15, "{} vs {}", ap.determinant(), expect);
    }
}

#[test]
fn each_uncorrected_item_disagrees() {
    let base = Printed::default();
    // ERRATA 2: columns in the order the text states
    assert!(max_diff_a(Printed { col_order_as_text: true, ..base }, 50) > 1e-2);
    // ERRATA 3: entry (2,1) = .../12
    assert!(max_diff_a(Printed { entry21_1_12: true, ..base }, 50) > 1e-2);
    // ...and then det A' is not sin^2 d sin t / 1296
    let qa = Vector4::new(0.3, 1.1, 0.7, 1.9);
    let mut t = table_a(&qa, Printed { entry21_1_12: true, ..base });
    t.swap_columns(0, 1);
    assert!((t.determinant() - qa[3].sin().powi(2) * qa[1].sin() / 1296.0).abs() > 1e-5);
    // ERRATA 4: entry (3,2) with 3 + 3 cos d
    assert!(max_diff_a(Printed { entry32_3cos: true, ..base }, 50) > 1e-2);
    // ERRATA 5: omega multiplying only b_2
    assert!(max_diff_g(Printed { g2_omega_one_term: true, ..base }, ModelVariant::FirstPrinciples, 50) > 1e-2);
    // ERRATA 6: printed a_3 is not first principles ...
    assert!(max_diff_g(Printed { a3_printed: true, ..base }, ModelVariant::FirstPrinciples, 50) > 1e-3);
    // ... but is exactly the PaperPrinted variant
    assert!(max_diff_g(Printed { a3_printed: true, ..base }, ModelVariant::PaperPrinted, 500) < 1e-12);
    // and PaperPrinted leaves A' alone
    let sw = Swimmer::new(Params::paper_simplified(0.4, 2.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    assert!((sw.euler_a_prime(&qa).unwrap() * 0.5 - table_a(&qa, base)).abs().max() < 1e-12);
}

#[test]
fn errata_7_row_scaling_is_not_a_common_factor() {
    // g_printed / g_fp differs between rows: no single scale makes the printed
    // A'^{-1} g_printed equal to the model's field.
    let qa = Vector4::new(0.3, 1.1, 0.7, 1.9);
    let sw = Swimmer::first_principles(Params::paper_simplified(0.7, 1.3).unwrap()).unwrap();
    let g = sw.euler_g(&qa).unwrap();
    let pg = printed_g(&qa, 0.7, 1.3, Printed::default());
    let ratios: Vec<f64> = (0..4).map(|i| pg[i] / g[i]).collect();
    assert!((ratios[0] - 4.0).abs() < 1e-10 && (ratios[1] + 1.0).abs() < 1e-10);
    let literal = (table_a(&qa, Printed::default())).lu().solve(&pg).unwrap();
    let field = sw.euler_field(&qa).unwrap();
    assert!((literal - field).norm() > 1e-2 * field.norm());
}

/// Table tab.R2: the rigidised two-link resistance about the joint, from the
/// 6x6 rigid block of the articulated resistance moved to the joint.
/// Established relations: the table is the hydrodynamic wrench (`-R`), its
/// `A_tot` needs an overall minus and `(3,3) = 2 c_n` (ERRATA 15), and its
/// rotation matrix `R = R_z(-delta)` means its `delta` is minus ours.
#[test]
fn rigidised_blocks_match_table_r2() {
    let (ct, cn, dn) = (1.0, 2.0, 1.0 / 6.0);
    let b = 0.5;
    let drag = DragCoefficients::slender(1.0);
    let mut rng = Rng::new(5);
    for _ in 0..100 {
        let d: f64 = rng.uniform(-3.1, 3.1);
        let r = articulated_resistance(&drag, 1.0, -d);
        let rc: SMatrix<f64, 6, 6> = r.fixed_view::<6, 6>(0, 0).into_owned();
        // velocity of the head centre from the joint's: v_c = v_p + w x (r_c - r_p), r_c - r_p = -(1/2) x'
        let mut p = SMatrix::<f64, 6, 6>::identity();
        let dcp = Vector3::new(-0.5, 0.0, 0.0);
        let hat = Matrix3::new(0.0, -dcp[2], dcp[1], dcp[2], 0.0, -dcp[0], -dcp[1], dcp[0], 0.0);
        p.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-hat));
        let q = -(p.transpose() * rc * p); // hydrodynamic wrench about the joint
        let (s, c) = (d.sin(), d.cos());
        let a_tab = -Matrix3::new(
            (1.0 + c * c) * ct + s * s * cn, (cn - ct) * c * s, 0.0,
            (cn - ct) * c * s, s * s * ct + (1.0 + c * c) * cn, 0.0,
            0.0, 0.0, 2.0 * cn,
        );
        let b_tab = Matrix3::new(0.0, 0.0, -b * cn * s, 0.0, 0.0, b * cn * (1.0 - c), b * cn * s, -b * cn * (1.0 - c), 0.0);
        let k = dn + b * b * cn;
        let c_tab = -Matrix3::new((1.0 + c * c) * 0.0 + s * s * k, k * c * s, 0.0, k * c * s, (1.0 + c * c) * k, 0.0, 0.0, 0.0, 2.0 * k);
        let qa: Matrix3<f64> = q.fixed_view::<3, 3>(0, 0).into_owned();
        let qb: Matrix3<f64> = q.fixed_view::<3, 3>(0, 3).into_owned();
        let qbt: Matrix3<f64> = q.fixed_view::<3, 3>(3, 0).into_owned();
        let qc: Matrix3<f64> = q.fixed_view::<3, 3>(3, 3).into_owned();
        assert!((qa - a_tab).abs().max() < 1e-13);
        assert!((qb - b_tab).abs().max() < 1e-13);
        assert!((qbt - b_tab.transpose()).abs().max() < 1e-13);
        assert!((qc - c_tab).abs().max() < 1e-13);
        // and the printed A_tot as it stands (no minus, (3,3) = c_n) does not match
        let a_printed = Matrix3::new(
            (1.0 + c * c) * ct + s * s * cn, (cn - ct) * c * s, 0.0,
            (cn - ct) * c * s, s * s * ct + (1.0 + c * c) * cn, 0.0,
            0.0, 0.0, cn,
        );
        assert!((qa - a_printed).abs().max() > 1.0);
    }
}

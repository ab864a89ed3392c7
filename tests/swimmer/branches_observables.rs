//! Observables (V_z, pitch, gamma) against the model's lab velocity and rotation matrix, the
//! paper's eq. speed, stability by time integration, and the docs table.

use nalgebra::{Matrix4, SVector, Vector3, Vector4};
use nanoswim::branches::*;
use nanoswim::model::chart::euler_zxz;
use nanoswim::model::{ExpChart, ModelVariant, Params, Swimmer};
use num_dual::{jacobian, DualSVec64};
use std::f64::consts::PI;

fn simplified(alpha: f64, v: ModelVariant) -> Swimmer {
    Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), v).unwrap()
}

#[test]
fn vz_gamma_and_twins() {
    let mut worst_v: f64 = 0.0;
    let mut worst_twin: f64 = 0.0;
    let mut worst_g: f64 = 0.0;
    let mut worst_pitch: f64 = 0.0;
    let mut ratio_min = f64::INFINITY;
    let mut ratio_max = f64::NEG_INFINITY;
    for &alpha in &[0.1, 0.266, 1.0] {
        let sw = simplified(alpha, ModelVariant::FirstPrinciples);
        for &w in &[1.2, 2.0, 4.0, 9.0] {
            let pts = helical_at(&sw, w).unwrap();
            for (k, p) in &pts {
                let s = sw.with_omega(p.omega).unwrap();
                let v = s.euler_head_velocity(&p.qa).unwrap()[2];
                worst_v = worst_v.max((v - p.vz).abs());
                // rise per field turn: the lab velocity times the period 2 pi / omega, relative to |Delta z|
                let rise = v * 2.0 * PI / p.omega;
                worst_pitch = worst_pitch.max((p.pitch - rise).abs() / rise.abs().max(f64::MIN_POSITIVE));
                let q = euler_zxz(p.qa[0], p.qa[1], p.qa[2]);
                let t1 = q * Vector3::x();
                let t2 = q * Vector3::new(p.delta.cos(), p.delta.sin(), 0.0);
                worst_g = worst_g.max((p.gamma1.cos() - t1[2]).abs()).max((p.gamma2.cos() - t2[2]).abs());
                // paper eq. speed with c_n1 l_1 := 1 (ERRATA 10)
                let (th, ps, d) = (p.theta, p.psi, p.delta);
                let vp = p.omega * (2.0 * th).sin() * (d.cos() + 1.0) * ((d + ps).cos() - ps.cos()) / (8.0 * (3.0 - d.cos()));
                ratio_min = ratio_min.min(p.vz / vp);
                ratio_max = ratio_max.max(p.vz / vp);
                if let BranchKind::Helical { index, twin: Twin::Plus } = k {
                    let m = pts.iter().find(|(k2, _)| *k2 == BranchKind::Helical { index: *index, twin: Twin::Minus }).unwrap().1;
                    worst_twin = worst_twin.max((m.vz + p.vz).abs());
                    assert!((m.omega - p.omega).abs() < 1e-12 && (m.theta - p.theta).abs() < 1e-12);
                }
            }
            for st in TumblingState::BOTH {
                if let Ok(p) = tumbling_point(&sw, w.min(0.7), st) {
                    let s = sw.with_omega(p.omega).unwrap();
                    assert!(p.vz.abs() < 1e-14 && s.euler_head_velocity(&p.qa).unwrap()[2].abs() < 1e-14, "{}", p.vz);
                    assert!((p.gamma1 - PI / 2.0).abs() < 1e-12 && (p.gamma2 - PI / 2.0).abs() < 1e-12);
                }
            }
        }
    }
    println!("pitch vs V_z 2 pi / omega {worst_pitch:e}");
    println!("V_z vs lab velocity {worst_v:e}; twins |V+ + V-| {worst_twin:e}; gamma vs axes {worst_g:e}; V_z / V_paper in [{ratio_min}, {ratio_max}]");
    assert!(worst_v < 1e-13 && worst_twin < 1e-13 && worst_g < 1e-13);
    assert!(worst_pitch < 1e-12, "{worst_pitch:e}");
    // the model's V_z is exactly minus eq. speed (with c_n1 l_1 = 1)
    assert!((ratio_min + 1.0).abs() < 1e-9 && (ratio_max + 1.0).abs() < 1e-9, "[{ratio_min}, {ratio_max}]");
}

fn jac(sw: &Swimmer, chart: &ExpChart, x: &Vector4<f64>) -> Matrix4<f64> {
    let (_, j) = jacobian(|x: SVector<DualSVec64<4>, 4>| sw.regular_field(chart, &x).unwrap(), x);
    j
}

fn max_re(sw: &Swimmer, p: &BranchPoint) -> f64 {
    let chart = ExpChart::new(euler_zxz(p.qa[0], p.qa[1], p.qa[2]));
    let j = jac(sw, &chart, &Vector4::new(0.0, 0.0, 0.0, p.delta));
    j.complex_eigenvalues().iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max)
}

/// Fixed-step RK4 of the regular-chart field from a perturbed equilibrium.
fn rk4_distance(sw: &Swimmer, p: &BranchPoint, t_end: f64) -> f64 {
    let chart = ExpChart::new(euler_zxz(p.qa[0], p.qa[1], p.qa[2]));
    let mut x = Vector4::new(0.02, -0.015, 0.01, p.delta + 0.02);
    let dt = 0.01;
    let f = |x: &Vector4<f64>| sw.regular_field(&chart, x).unwrap();
    for _ in 0..(t_end / dt) as usize {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (dt / 2.0)));
        let k3 = f(&(x + k2 * (dt / 2.0)));
        let k4 = f(&(x + k3 * dt));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
    }
    (x - Vector4::new(0.0, 0.0, 0.0, p.delta)).norm()
}

#[test]
fn stable_equilibria_attract_time_integration() {
    for &alpha in &[0.266, 1.0] {
        let sw = simplified(alpha, ModelVariant::FirstPrinciples);
        let w0 = omega_0(&sw).unwrap().omega;
        let mut stable_tumbling = 0;
        for st in TumblingState::BOTH {
            let w = 0.6 * w0;
            let p = tumbling_point(&sw, w, st).unwrap();
            let s = sw.with_omega(w).unwrap();
            let re = max_re(&s, &p);
            println!("alpha {alpha} tumbling {st:?} at omega {w:.4}: max Re lambda = {re:.5}");
            if re < 0.0 {
                stable_tumbling += 1;
                let dist = rk4_distance(&s, &p, 25.0 / -re);
                println!("   RK4 distance {dist:e}");
                assert!(dist < 1e-6, "{dist:e}");
            }
        }
        assert_eq!(stable_tumbling, 1);
        for (k, p) in helical_at(&sw, 2.0 * w0).unwrap() {
            let s = sw.with_omega(p.omega).unwrap();
            let re = max_re(&s, &p);
            println!("alpha {alpha} {} at omega {:.4}: max Re lambda = {re:.5}", k.name(), p.omega);
            if let BranchKind::Helical { index: 1, .. } = k {
                assert!(re < 0.0);
                let dist = rk4_distance(&s, &p, 25.0 / -re);
                println!("   RK4 distance {dist:e}");
                assert!(dist < 1e-6, "{dist:e}");
            }
        }
    }
}

/// The docs table: omega_0, omega_v, V_max, omega_z, pitch_max on {1+}.
#[test]
fn docs_table() {
    println!("| variant | alpha | omega_0 | omega_v | V_max | omega_z | pitch_max | stable at omega_v, omega_z |");
    for v in ModelVariant::ALL {
        for &alpha in &[0.266, 0.4, 1.0, 2.0] {
            let sw = simplified(alpha, v);
            let w0 = omega_0(&sw).unwrap().omega;
            let ov = helical_optimum(&sw, 1, Twin::Plus, Quantity::Speed).unwrap();
            let oz = helical_optimum(&sw, 1, Twin::Plus, Quantity::Pitch).unwrap();
            let rv = max_re(&sw.with_omega(ov.omega).unwrap(), &ov.point);
            let rz = max_re(&sw.with_omega(oz.omega).unwrap(), &oz.point);
            println!("| {} | {alpha} | {w0:.5} | {:.5} | {:.5} | {:.5} | {:.5} | {} {} |", v.name(), ov.omega, ov.value, oz.omega, oz.value, rv < 0.0, rz < 0.0);
            assert!(w0 < oz.omega && oz.omega < ov.omega);
            // twin symmetry of the optimum at h = 0
            let om = helical_optimum(&sw, 1, Twin::Minus, Quantity::Speed).unwrap();
            assert!((om.omega - ov.omega).abs() < 1e-8 * ov.omega && (om.value - ov.value).abs() < 1e-12);
            // the exact-derivative optimum beats its neighbours on the branch
            for f in [0.999, 1.001] {
                let p = helical_point(&sw, ov.omega * f, 1, Twin::Plus).unwrap();
                assert!(p.vz.abs() <= ov.value);
            }
        }
    }
}

#[test]
fn conic_branches_lose_mirror_symmetry() {
    let sw = Swimmer::new(Params::slender(0.266, 1.0, 1.0, 0.2).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let bs = helical_branches(&sw, (0.5, 10.0), 40).unwrap();
    let p = bs.iter().find(|b| b.kind == BranchKind::Helical { index: 1, twin: Twin::Plus }).unwrap();
    let m = bs.iter().find(|b| b.kind == BranchKind::Helical { index: 1, twin: Twin::Minus }).unwrap();
    let asym = p.points.iter().zip(&m.points).map(|(a, b)| (a.vz + b.vz).abs()).fold(0.0f64, f64::max);
    println!("h = 0.2: {} branches, max |V(1+) + V(1-)| = {asym:.4}", bs.len());
    assert!(asym > 1e-2);
    let o = optimum_on_branch(p, Quantity::Speed).unwrap();
    println!("h = 0.2 {{1+}}: omega_v = {:.5}, |V|max = {:.5}", o.omega, o.value);
    assert!(o.value >= p.points.iter().map(|q| q.vz.abs()).fold(0.0, f64::max) - 1e-12);
}

/// The mirror twins have the same optimum (both variants, several alpha; at
/// alpha = 0.39912 the twin + search once bracketed the wrong interval).
#[test]
fn optimum_is_the_same_for_both_twins() {
    use nanoswim::branches::{helical_optimum, Quantity, Twin};
    use nanoswim::model::{ModelVariant, Params, Swimmer};
    for variant in ModelVariant::ALL {
        for alpha in [0.266, 0.39912, 1.0] {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), variant).unwrap();
            for q in [Quantity::Speed, Quantity::Pitch] {
                let a = helical_optimum(&sw, 1, Twin::Plus, q).unwrap();
                let b = helical_optimum(&sw, 1, Twin::Minus, q).unwrap();
                assert!((a.omega - b.omega).abs() < 1e-8 * a.omega, "{variant:?} {alpha} {q:?}: {} vs {}", a.omega, b.omega);
                assert!((a.value - b.value).abs() < 1e-10 * a.value);
            }
        }
    }
}

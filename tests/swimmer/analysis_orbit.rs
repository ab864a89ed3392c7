//! The printed model's orbit families from its Hopf step-out, checked against
//! a direct time integration of the rotating-frame field started on them.

use nalgebra::Vector4;
use nanoswim::analysis::orbit::{hopf_orbit_family, orbit_vz, OrbitChart, SwimmerOrbit};
use nanoswim::analysis::SwimmerProblem;
use nanoswim::continuation::periodic::OrbitSettings;
use nanoswim::continuation::Problem;
use nanoswim::model::{ModelVariant, Params, Swimmer};

fn printed(alpha: f64) -> Swimmer {
    Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap()
}

/// RK4 over one period from the orbit's start; returns the end state and the
/// Simpson mean of V_z along the way.
fn integrate(sw: &Swimmer, o: &SwimmerOrbit, steps: usize) -> (Vector4<f64>, f64) {
    let OrbitChart::Exp(chart) = o.chart else { panic!("no-slip orbit") };
    let pb = SwimmerProblem::new(*sw, chart);
    let w = o.omega;
    let h = o.period / steps as f64;
    let x0 = o.orbit.eval(0.0);
    let mut x = Vector4::new(x0[0], x0[1], x0[2], x0[3]);
    let f = |x: &Vector4<f64>| pb.residual(x, w);
    let vz = |x: &Vector4<f64>| orbit_vz(sw, &o.chart, x.as_slice(), w).unwrap();
    let mut acc = vz(&x);
    for k in 0..steps {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        acc += if k + 1 == steps { 1.0 } else if k % 2 == 0 { 4.0 } else { 2.0 } * vz(&x);
    }
    (x, acc * h / 3.0 / o.period)
}

fn check_against_integration(sw: &Swimmer, o: &SwimmerOrbit, vz_scale: f64) {
    assert!(o.trivial_multiplier_error < 1e-8, "omega {}: trivial multiplier off by {}", o.omega, o.trivial_multiplier_error);
    let (x, mean) = integrate(sw, o, 20_000);
    let x0 = o.orbit.eval(0.0);
    let d = (0..4).map(|i| (x[i] - x0[i]).abs()).fold(0.0, f64::max);
    assert!(d < 1e-8, "omega {}: returns to within {d} after one period", o.omega);
    assert!((mean - o.mean_vz).abs() < 1e-7 * vz_scale, "omega {}: mean V_z {} (collocation) vs {mean} (integration)", o.omega, o.mean_vz);
}

#[test]
fn alpha_0_4_soft_step_out_stable_orbits_beyond_omega_s() {
    let sw = printed(0.4);
    let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 8, ds: 0.01, ds_max: 0.05, ..Default::default() };
    let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings).unwrap();
    let l1 = fam.hopf.l1.unwrap();
    assert!(l1 < 0.0, "supercritical at alpha = 0.4: l1 = {l1}");
    let t_hopf = 2.0 * std::f64::consts::PI / fam.hopf.omega;
    let first = &fam.orbits[0];
    assert!((first.period - t_hopf).abs() < 1e-3 * t_hopf, "period {} vs 2 pi / omega_H = {t_hopf}", first.period);
    let vz_scale = fam.orbits.iter().map(|o| o.mean_vz.abs()).fold(0.0, f64::max);
    for o in &fam.orbits {
        assert!(o.omega > fam.omega_s, "forward family: omega {} vs omega_s {}", o.omega, fam.omega_s);
        assert!(o.stable, "stable orbits: {:?}", o.multipliers);
        assert_eq!(o.slips, 0);
    }
    for o in [&fam.orbits[1], fam.orbits.last().unwrap()] {
        check_against_integration(&sw, o, vz_scale);
    }
}

#[test]
fn alpha_1_hard_step_out_unstable_orbits_below_omega_s() {
    let sw = printed(1.0);
    let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 10, ds: 0.01, ds_max: 0.2, ..Default::default() };
    let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings).unwrap();
    let l1 = fam.hopf.l1.unwrap();
    assert!(l1 > 0.0, "subcritical at alpha = 1: l1 = {l1}");
    let vz_scale = fam.orbits.iter().map(|o| o.mean_vz.abs()).fold(0.0, f64::max);
    // The first orbit (RMS amplitude 1e-3, l1 ~ 1e-5) is neutral to the
    // accuracy of its multipliers; from the next on one multiplier is above 1.
    for o in &fam.orbits {
        assert!(o.omega < fam.omega_s, "backward family: omega {} vs omega_s {}", o.omega, fam.omega_s);
    }
    for o in &fam.orbits[1..] {
        assert!(!o.stable, "unstable orbits at omega {}: {:?}", o.omega, o.multipliers);
    }
    check_against_integration(&sw, fam.orbits.last().unwrap(), vz_scale);
}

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

/// The first Lyapunov coefficient against the amplitude law of the computed
/// orbits, an independent route to the same number: near a Hopf point the
/// orbits of RMS amplitude `ε` sit at `p − p0 = κ ε² + O(ε⁴)` with
/// `κ = −ω l1 / (2 Re λ'(p0))` (normal form, `⟨q, q⟩ = 1`). `κ` is fitted
/// from the collocation orbits (RMS distance from the Hopf equilibrium,
/// extrapolated to `ε → 0`), `Re λ'` by a central difference of the
/// eigenvalues along the branch tangent; both printed-model cases.
#[test]
fn swimmer_l1_matches_the_orbit_amplitude_law() {
    use nanoswim::analysis::{bifurcation_diagram, DiagramSettings};
    use nanoswim::continuation::BifurcationKind;
    for alpha in [0.4, 1.0] {
        let sw = printed(alpha);
        let d = bifurcation_diagram(&sw, &DiagramSettings { omega_max: 100.0, ..Default::default() }).unwrap();
        let hb = d.stable_helical().unwrap();
        let bif = hb.branch.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Hopf && b.hopf.is_some()).min_by(|a, b| a.raw.p.total_cmp(&b.raw.p)).unwrap();
        let info = bif.hopf.unwrap();
        let (l1, w) = (info.l1.unwrap(), info.omega);
        let pb = SwimmerProblem::new(sw, bif.chart);
        // Re λ' by a central difference along the unit branch tangent
        let re_crit = |s: f64| {
            let x = bif.raw.x + bif.raw.tangent_x * s;
            let p = bif.raw.p + bif.raw.tangent_p * s;
            let j = pb.linearize(&x, p).fx;
            j.complex_eigenvalues().iter().filter(|c| (c.im.abs() - w).abs() < 0.1 * w).map(|c| c.re).fold(f64::NEG_INFINITY, f64::max)
        };
        let h = 1e-4;
        let dlam = (re_crit(h) - re_crit(-h)) / (2.0 * h * bif.raw.tangent_p);
        let kappa_l1 = -w * l1 / (2.0 * dlam);
        // orbits of small amplitude from the engine
        let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 6, ds: 2e-4, ds_max: 1e-3, ..Default::default() };
        let fam = hopf_orbit_family(&sw, 100.0, 1e-3, settings).unwrap();
        let x0 = bif.raw.x;
        let pts: Vec<(f64, f64)> = fam
            .orbits
            .iter()
            .map(|o| {
                let e2 = o.orbit.mean(|x| (0..4).map(|i| (x[i] - x0[i]).powi(2)).sum::<f64>());
                (e2, o.omega - fam.omega_s)
            })
            .collect();
        // linear fit of (p - p0)/ε² against ε², extrapolated to ε = 0
        let n = pts.len() as f64;
        let xs: Vec<f64> = pts.iter().map(|(e2, _)| *e2).collect();
        let ys: Vec<f64> = pts.iter().map(|(e2, dp)| dp / e2).collect();
        let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
        let slope = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum::<f64>() / xs.iter().map(|x| (x - mx).powi(2)).sum::<f64>();
        let kappa_orbits = my - slope * mx;
        eprintln!("alpha {alpha}: l1 {l1:e}, Re lambda' {dlam:e}, kappa from l1 {kappa_l1:e}, from orbits {kappa_orbits:e} (eps^2 {:e}..{:e})", xs[0], xs[xs.len() - 1]);
        assert!((kappa_orbits - kappa_l1).abs() < 5e-3 * kappa_l1.abs(), "alpha {alpha}: kappa {kappa_orbits} (orbits) vs {kappa_l1} (l1)");
    }
}

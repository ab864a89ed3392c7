//! Regimes at the paper's nominal physical parameters (4, 20, 40 Hz), from the
//! paper's start, with their evidence; and a coarse sweep with bisection.

use nanoswim::branches::{helical_point_at_delta, Twin};
use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};
use nanoswim::simulate::*;

/// The closed-form helical branch through a simulated end state: at the
/// simulated joint angle `|delta|` the closed form gives the equilibrium's
/// frequency `omega(delta)` and state; returns (omega(delta), V_z in um/s,
/// theta) of the twin swimming the same way as `vz`.
fn closed_form_helical(f_hz: f64, delta: f64, vz: f64) -> (f64, f64, f64) {
    let p = PhysicalParams::paper_nominal();
    let units = p.units().unwrap();
    let sw = Swimmer::new(p.to_params(f_hz).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let b = Twin::BOTH
        .iter()
        .filter_map(|&t| helical_point_at_delta(&sw, delta.abs(), t).ok())
        .find(|b| b.vz * vz > 0.0)
        .expect("a closed-form twin swimming that way");
    (b.omega, units.um_per_s(b.vz), b.theta)
}

fn report(f: f64, v: ModelVariant) -> SimulationReport {
    let r = simulate(&PhysicalParams::paper_nominal(), f, v, &RunSettings::default()).unwrap();
    let e = r.evidence;
    println!(
        "{v:?} {f} Hz (omega = {:.4}): {} | V_z = {:.4} um/s ({:.5} l1/t_m) | slip = {:.4} Hz | spans beta {:.2e} theta {:.2e} delta {:.2e} | max|sin theta| {:.3} | delta {:.4} theta {:.4} beta {:?} | window [{:.1}, {:.1}] t_m, {:.0} periods, settled {}",
        r.omega, r.regime.name(), r.vz_um_s, r.vz, r.slip_hz, e.beta_span, e.theta_span, e.delta_span, e.max_sin_theta, r.delta, r.theta, r.beta, e.t_start, e.t_end, e.periods, r.settled
    );
    r
}

/// Slip (Hz) and mean V_z (um/s) of the periodic orbit at `f` (nominal parameters).
fn orbit_slip_and_vz(f: f64) -> (f64, f64) {
    let pp = nanoswim::model::PhysicalParams::paper_nominal();
    let u = pp.units().unwrap();
    let sw = nanoswim::model::Swimmer::new(pp.to_params(f).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let m = nanoswim::analysis::asynchronous_motion(&sw, &Default::default()).unwrap();
    let o = m.orbit.unwrap();
    (o.slip_rate / u.t_m, u.um_per_s(o.mean_vz))
}

#[test]
fn nominal_regimes_at_4_20_40_hz() {
    let fp = ModelVariant::FirstPrinciples;
    let r4 = report(4.0, fp);
    assert_eq!(r4.regime, Regime::Helical);
    assert!(r4.settled && r4.evidence.max_span() < 1e-9);
    // the simulation settles on the closed-form helical equilibrium
    let (omega, vz, theta) = closed_form_helical(4.0, r4.delta, r4.vz);
    assert!((omega - r4.omega).abs() < 1e-7 * r4.omega, "closed-form omega(delta) {omega} vs the field's {}", r4.omega);
    assert!((r4.vz_um_s - vz).abs() < 1e-6 * vz.abs(), "V_z {} vs closed form {vz}", r4.vz_um_s);
    let pi = std::f64::consts::PI;
    assert!((r4.theta - theta).abs() < 1e-6 || (r4.theta - (pi - theta)).abs() < 1e-6, "theta {} vs {theta}", r4.theta);
    let r20 = report(20.0, fp);
    assert_eq!(r20.regime, Regime::Asynchronous);
    assert!(r20.beta.is_none() && r20.evidence.beta_span > 100.0);
    let r40 = report(40.0, fp);
    assert_eq!(r40.regime, Regime::Asynchronous);
    // against the periodic orbit the motion settles on (collocation, checked
    // against a lab-frame integration in tests/swimmer/analysis_asynchronous.rs):
    // simulate averages over whole slips until the two halves of its windows
    // agree to mean_tol = 1e-4. At 20 Hz that converges; at 40 Hz the orbit's
    // slowest multiplier is 0.998 per slip and the default 2000 t_m end the
    // run first (settled = false); either way the orbit lies within the
    // reported uncertainty (three of them: the estimate is a half difference)
    for (r, f) in [(&r20, 20.0), (&r40, 40.0)] {
        let (slip_orbit, vz_orbit) = orbit_slip_and_vz(f);
        assert_eq!(r.settled, f == 20.0, "{f} Hz: settled {}", r.settled);
        assert!((r.slip_hz - slip_orbit).abs() <= 3.0 * r.slip_uncertainty_hz, "{f} Hz: slip {} +- {} vs orbit {slip_orbit}", r.slip_hz, r.slip_uncertainty_hz);
        assert!((r.vz_um_s - vz_orbit).abs() <= 3.0 * r.vz_uncertainty_um_s, "{f} Hz: V_z {} +- {} vs orbit {vz_orbit}", r.vz_um_s, r.vz_uncertainty_um_s);
        if r.settled {
            assert!(r.slip_uncertainty_hz <= 1e-4 * r.slip_hz.abs() && r.vz_uncertainty_um_s <= 1e-4 * r.vz_um_s.abs());
        }
    }
    assert!(r40.vz_um_s.abs() < r20.vz_um_s.abs() && r20.vz_um_s.abs() < r4.vz_um_s.abs());
    // the paper-printed coupling gives the same regimes here
    for (f, want) in [(4.0, Regime::Helical), (20.0, Regime::Asynchronous), (40.0, Regime::Asynchronous)] {
        assert_eq!(report(f, ModelVariant::PaperPrinted).regime, want);
    }
}

#[test]
fn no_coexisting_helical_state_at_20_hz() {
    // Start at 20 Hz from the 12 Hz helical state (the helical branch followed
    // upward): it still ends asynchronous.
    let p = PhysicalParams::paper_nominal();
    let sw12 = Swimmer::new(p.to_params(12.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let run12 = run_swimmer(&sw12, &RunSettings::default()).unwrap();
    assert_eq!(run12.regime, Regime::Helical);
    let mut start = run12.window.last().unwrap().state();
    start.position = nalgebra::Vector3::zeros();
    let settings = RunSettings { start, ..Default::default() };
    let r = simulate(&p, 20.0, ModelVariant::FirstPrinciples, &settings).unwrap();
    println!("20 Hz from the 12 Hz helical state: {} slip {:.4} Hz V_z {:.4} um/s", r.regime, r.slip_hz, r.vz_um_s);
    assert_eq!(r.regime, Regime::Asynchronous);
}

#[test]
fn coarse_sweep_finds_both_transitions() {
    let p = PhysicalParams::paper_nominal();
    let settings = RunSettings { max_time: 600.0, ..Default::default() };
    let f = [0.5, 1.0, 4.0, 10.0, 16.0, 25.0, 40.0];
    let s = sweep(&p, ModelVariant::FirstPrinciples, &f, &settings, 0.25).unwrap();
    for r in &s.points {
        println!("sweep {:5.1} Hz: {:12} V_z = {:8.4} um/s slip = {:8.4} Hz", r.f_hz, r.regime.name(), r.vz_um_s, r.slip_hz);
    }
    for t in &s.transitions {
        println!("transition {} -> {} at {:.3} Hz (bracket {:?})", t.from, t.to, t.f_hz, t.bracket);
    }
    assert_eq!(s.transitions.len(), 2);
    assert_eq!((s.transitions[0].from, s.transitions[0].to), (Regime::Tumbling, Regime::Helical));
    assert_eq!((s.transitions[1].from, s.transitions[1].to), (Regime::Helical, Regime::Asynchronous));
    assert!(s.transitions.iter().all(|t| t.bracket.1 - t.bracket.0 <= 0.25));
    assert!(s.transitions[0].f_hz > 1.0 && s.transitions[0].f_hz < 4.0);
    assert!(s.transitions[1].f_hz > 10.0 && s.transitions[1].f_hz < 25.0);
    assert!(s.points.iter().filter(|r| r.regime == Regime::Tumbling).all(|r| r.vz_um_s.abs() < 1e-9));
}

//! Regimes at the paper's nominal physical parameters (4, 20, 40 Hz), from the
//! paper's start, with their evidence; and a coarse sweep with bisection.

use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};
use nanoswim::simulate::*;

fn report(f: f64, v: ModelVariant) -> SimulationReport {
    let r = simulate(&PhysicalParams::paper_nominal(), f, v, &RunSettings::default()).unwrap();
    let e = r.evidence;
    println!(
        "{v:?} {f} Hz (omega = {:.4}): {} | V_z = {:.4} um/s ({:.5} l1/t_m) | slip = {:.4} Hz | spans beta {:.2e} theta {:.2e} delta {:.2e} | max|sin theta| {:.3} | delta {:.4} theta {:.4} beta {:?} | window [{:.1}, {:.1}] t_m, {:.0} periods, settled {}",
        r.omega, r.regime.name(), r.vz_um_s, r.vz, r.slip_hz, e.beta_span, e.theta_span, e.delta_span, e.max_sin_theta, r.delta, r.theta, r.beta, e.t_start, e.t_end, e.periods, r.settled
    );
    r
}

#[test]
fn nominal_regimes_at_4_20_40_hz() {
    let fp = ModelVariant::FirstPrinciples;
    let r4 = report(4.0, fp);
    assert_eq!(r4.regime, Regime::Helical);
    assert!(r4.settled && r4.evidence.max_span() < 1e-9);
    assert!((r4.vz_um_s - (-4.4806)).abs() < 1e-3, "{}", r4.vz_um_s);
    assert!((r4.delta - 0.98149).abs() < 1e-4 && (r4.theta - 1.88893).abs() < 1e-4);
    let r20 = report(20.0, fp);
    assert_eq!(r20.regime, Regime::Asynchronous);
    assert!(r20.beta.is_none() && r20.evidence.beta_span > 100.0);
    assert!((r20.slip_hz - (-10.84)).abs() < 0.05, "{}", r20.slip_hz);
    let r40 = report(40.0, fp);
    assert_eq!(r40.regime, Regime::Asynchronous);
    assert!((r40.slip_hz - (-31.6)).abs() < 0.3, "{}", r40.slip_hz);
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

//! Convergence to a stable equilibrium, decay rate of a perturbation versus the
//! leading eigenvalue of the regular-chart Jacobian (num-dual), and the mean
//! V_z of a synchronous run versus the model's velocity at the equilibrium.

use nalgebra::{Matrix4, SVector, Vector3, Vector4};
use nanoswim::model::{ExpChart, ModelVariant, PhysicalParams, Swimmer};
use nanoswim::simulate::*;
use num_dual::{jacobian, DualSVec64};

fn field_and_jacobian(sw: &Swimmer, chart: &ExpChart, x: &Vector4<f64>) -> (Vector4<f64>, Matrix4<f64>) {
    let x0 = SVector::<f64, 4>::from_column_slice(x.as_slice());
    let (f, j) = jacobian(|y: SVector<DualSVec64<4>, 4>| sw.regular_field(chart, &Vector4::new(y[0], y[1], y[2], y[3])).unwrap(), &x0);
    (Vector4::from_column_slice(f.as_slice()), Matrix4::from_column_slice(j.as_slice()))
}

struct Eq {
    sw: Swimmer,
    chart: ExpChart,
    x: Vector4<f64>,
    jac: Matrix4<f64>,
}

/// A long run from the paper's start, then Newton on `regular_field` in the
/// chart centred at the final orientation.
fn equilibrium(f_hz: f64) -> Eq {
    let p = PhysicalParams::paper_nominal();
    let sw = Swimmer::new(p.to_params(f_hz).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let run = run_swimmer(&sw, &RunSettings::default()).unwrap();
    let last = run.window.last().unwrap();
    let chart = ExpChart::new(last.relative);
    let mut x = Vector4::new(0.0, 0.0, 0.0, last.delta);
    for _ in 0..20 {
        let (f, j) = field_and_jacobian(&sw, &chart, &x);
        x -= j.lu().solve(&f).unwrap();
    }
    let (f, jac) = field_and_jacobian(&sw, &chart, &x);
    assert!(f.norm() < 1e-13, "Newton residual {}", f.norm());
    Eq { sw, chart, x, jac }
}

fn chart_error(eq: &Eq, s: &Sample) -> f64 {
    let u = eq.chart.coordinates(&s.relative);
    (Vector4::new(u[0], u[1], u[2], s.delta) - eq.x).norm()
}

#[test]
fn converges_and_decays_at_the_leading_eigenvalue() {
    for f_hz in [1.0, 4.0] {
        let eq = equilibrium(f_hz);
        let mut ev: Vec<_> = eq.jac.complex_eigenvalues().iter().copied().collect();
        ev.sort_by(|a, b| b.re.total_cmp(&a.re));
        let (l1, l2) = (ev[0], ev.iter().find(|l| (l.re - ev[0].re).abs() > 1e-9).copied().unwrap());
        assert!(l1.re < 0.0, "{f_hz} Hz equilibrium must be stable: {ev:?}");
        // perturb, integrate in the rotating frame
        let dx = Vector4::new(1e-3, -2e-3, 1.5e-3, 1e-3);
        let q0 = eq.chart.rotation(&Vector3::new(eq.x[0] + dx[0], eq.x[1] + dx[1], eq.x[2] + dx[2]));
        let start = State::from_relative(0.0, eq.sw.params().omega, Vector3::zeros(), q0, eq.x[3] + dx[3]);
        // measure once the second mode has died out by e^-6 relative to the first
        let t1 = 6.0 / (l1.re - l2.re);
        let k = if l1.im.abs() > 1e-9 { (3.0 / (-l1.re) / (std::f64::consts::PI / l1.im.abs())).ceil().max(1.0) } else { 1.0 };
        let dt = if l1.im.abs() > 1e-9 { k * std::f64::consts::PI / l1.im.abs() } else { 3.0 / (-l1.re) };
        let t2 = t1 + dt;
        let s = IntegratorSettings::default().with_tolerances(1e-13, 1e-16);
        let traj = integrate(&eq.sw, Frame::Rotating, &start, t2, dt, &s).unwrap();
        // samples at 0, dt, ...: integrate once more to hit t1 exactly
        let tr1 = integrate(&eq.sw, Frame::Rotating, &start, t1, t1, &s).unwrap();
        let s1 = tr1.last().unwrap();
        let tr2 = integrate(&eq.sw, Frame::Rotating, &s1.state(), t2, dt, &s).unwrap();
        let s2 = tr2.last().unwrap();
        let (e1, e2) = (chart_error(&eq, s1), chart_error(&eq, s2));
        let rate = (e2 / e1).ln() / (s2.t - s1.t);
        let rel = (rate - l1.re).abs() / l1.re.abs();
        println!("{f_hz} Hz: x_eq = {:?}, eigenvalues {:?}\n  e(t1={t1:.2}) = {e1:.3e}, e(t2={t2:.2}) = {e2:.3e}, measured rate {rate:.6}, Re(lambda_1) = {:.6}, rel. diff {rel:.2e}", eq.x.as_slice(), ev, l1.re);
        assert!(rel < 0.01, "decay rate {rate} vs {}", l1.re);
        // convergence: long run to below 1e-6 in state
        let t_long = 20.0 / (-l1.re);
        let long = integrate(&eq.sw, Frame::Rotating, &start, t_long, t_long, &IntegratorSettings::default()).unwrap();
        let err = chart_error(&eq, long.last().unwrap());
        println!("  state error after t = {t_long:.1}: {err:.3e}");
        assert!(err < 1e-6);
        let _ = traj;
    }
}

#[test]
fn helical_mean_vz_equals_equilibrium_velocity() {
    let eq = equilibrium(4.0);
    let v_eq = eq.sw.regular_head_velocity(&eq.chart, &eq.x).unwrap();
    let run = run_swimmer(&eq.sw, &RunSettings::default()).unwrap();
    assert_eq!(run.regime, Regime::Helical);
    let vz = run.evidence.mean_velocity[2];
    println!("4 Hz helical: mean V_z over {:.0} periods = {vz:.12}, model V_z at equilibrium = {:.12}, diff {:.2e}", run.evidence.periods, v_eq[2], (vz - v_eq[2]).abs());
    assert!((vz - v_eq[2]).abs() < 1e-6);
    assert!(v_eq[2].abs() > 1e-2);
}

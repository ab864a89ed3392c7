//! The motion after step-out as periodic orbits of the rotating-frame field
//! (slip chart, collocation), checked against
//!
//! * a direct integration of the **lab-frame** 7-DOF model (no chart, no
//!   reduction to the rotating frame) started on the orbit: after one period
//!   the orientation relative to the field and the joint angle return to
//!   themselves, and the head's displacement over the period gives the mean
//!   `V_z`;
//! * the converged 240 s integrations quoted by the periodic-orbit issue at the
//!   paper's nominal parameters (slip 10.833 Hz and 31.100 Hz, V_z -0.7612 and
//!   -0.17007 um/s at 20 and 40 Hz).

use nanoswim::analysis::orbit::{orbit_start, SwimmerOrbit};
use nanoswim::analysis::{asynchronous_motion, AsynchronousSettings, MotionKind};
use nanoswim::model::{ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::simulate::{integrate, Frame, IntegratorSettings, State};

fn docs() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/periodic.md")).unwrap()
}

fn nominal(f_hz: f64) -> (Swimmer, nanoswim::model::Units) {
    let pp = PhysicalParams::paper_nominal();
    (Swimmer::new(pp.to_params(f_hz).unwrap(), ModelVariant::FirstPrinciples).unwrap(), pp.units().unwrap())
}

/// Integrate `frame` over one period from the orbit's start; returns the
/// largest deviation of the relative orientation (matrix entries) and of
/// `delta` after one period, and the mean `V_z` from the displacement.
fn one_period(sw: &Swimmer, o: &SwimmerOrbit, frame: Frame) -> (f64, f64) {
    let x0 = orbit_start(o);
    let q0 = o.chart.rotation(x0.as_slice());
    let start = State::from_relative(0.0, o.omega, nalgebra::Vector3::zeros(), q0, x0[3]);
    let tight = IntegratorSettings::default().with_tolerances(1e-13, 1e-14);
    let tr = integrate(sw, frame, &start, o.period, o.period, &tight).unwrap();
    let end = tr.last().unwrap();
    assert!((end.t - o.period).abs() <= 1e-12 * o.period);
    let dq = (end.relative - q0).amax();
    let dd = (end.delta - x0[3]).abs();
    (dq.max(dd), end.position[2] / o.period)
}

fn check(sw: &Swimmer, o: &SwimmerOrbit, frame: Frame) {
    assert!(o.trivial_multiplier_error < 1e-8, "trivial multiplier off by {}", o.trivial_multiplier_error);
    let (ret, vz) = one_period(sw, o, frame);
    assert!(ret < 1e-8, "omega {}: returns to within {ret} after one period", o.omega);
    // V_z varies along the orbit on the scale of its range; the mean must agree to 1e-7 of that scale
    let scale = o.mean_vz.abs().max(1e-3);
    assert!((vz - o.mean_vz).abs() < 1e-7 * scale, "omega {}: mean V_z {} (collocation) vs {vz} (lab integration)", o.omega, o.mean_vz);
}

#[test]
fn nominal_20_and_40_hz_are_one_slip_orbits() {
    let (mut quoted, mut vzs) = (Vec::new(), Vec::new());
    for (f, slip_ref, vz_ref, vz_tol) in [(20.0, 10.833, -0.7612, 5e-4), (40.0, 31.100, -0.17007, 1e-4)] {
        let (sw, u) = nominal(f);
        let m = asynchronous_motion(&sw, &AsynchronousSettings::default()).unwrap();
        assert_eq!(m.kind, MotionKind::Periodic, "{f} Hz: {}", m.reason);
        let o = m.orbit.unwrap();
        assert!(o.stable, "{f} Hz: {:?}", o.multipliers);
        assert_eq!(o.slips, 1, "{f} Hz: one slip per period");
        check(&sw, &o, Frame::Lab);
        let slip_hz = o.slip_rate / u.t_m;
        assert!(slip_hz < 0.0, "the head falls behind the field");
        // the reference quotes 5 significant digits
        assert!((slip_hz.abs() - slip_ref).abs() < 1e-4 * slip_ref, "{f} Hz: slip {slip_hz} Hz vs {slip_ref}");
        // its 20 Hz mean includes the start of the integration: 5e-4 relative
        let vz = u.um_per_s(o.mean_vz);
        assert!((vz - vz_ref).abs() < vz_tol * vz_ref.abs(), "{f} Hz: V_z {vz} um/s vs {vz_ref}");
        // one slip per period: the slip frequency is the inverse period
        assert!((slip_hz.abs() * o.period * u.t_m - 1.0).abs() < 1e-12);
        quoted.push(format!("{:.4} Hz", slip_hz.abs()));
        quoted.push(format!("{:.3}", o.multipliers[0].norm()));
        vzs.push(vz);
    }
    quoted.push(format!("{:.5} µm/s and {:.6} µm/s", vzs[0], vzs[1]).replace('-', "−"));
    for q in quoted {
        assert!(docs().contains(&q), "docs/periodic.md quotes {q}");
    }
}

/// The printed model beyond its (subcritical) Hopf step-out at alpha = 0.05:
/// a stable one-slip orbit, checked by integrating the rotating-frame balance
/// (the printed coefficients have no lab-frame form).
#[test]
fn printed_model_alpha_0_05_large_orbit() {
    let sw = Swimmer::new(Params::slender(0.05, 16.6, 1.0, 0.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let m = asynchronous_motion(&sw, &AsynchronousSettings::default()).unwrap();
    assert_eq!(m.kind, MotionKind::Periodic, "{}", m.reason);
    let o = m.orbit.unwrap();
    assert_eq!(o.slips, 1);
    assert!(o.stable);
    check(&sw, &o, Frame::Rotating);
}

/// Below step-out (4 Hz is on the stable helical branch at the nominal
/// parameters) the same search reports that there is no asynchronous motion.
#[test]
fn synchronous_below_step_out() {
    let (sw, _) = nominal(4.0);
    let m = asynchronous_motion(&sw, &AsynchronousSettings::default()).unwrap();
    assert_eq!(m.kind, MotionKind::Synchronous, "{}", m.reason);
    assert_eq!(m.kind.name(), "none");
    assert!(m.orbit.is_none());
}

#[test]
fn settings_are_validated() {
    let (sw, _) = nominal(20.0);
    for s in [
        AsynchronousSettings { transient: -1.0, ..Default::default() },
        AsynchronousSettings { max_window: 0.0, ..Default::default() },
        AsynchronousSettings { max_slips: 0, ..Default::default() },
        AsynchronousSettings { closure_tol: f64::NAN, ..Default::default() },
        AsynchronousSettings { samples_per_period: 2, ..Default::default() },
    ] {
        assert!(asynchronous_motion(&sw, &s).is_err());
    }
}

/// The one-slip family continued down from 15 Hz loses its stability at a
/// located bifurcation of cycles, a Neimark–Sacker point (a complex pair of
/// multipliers on the unit circle), below the stable helical branch's fold:
/// between the two, synchronous and asynchronous motion coexist (the
/// hysteresis window).
#[test]
fn nominal_family_ends_inside_the_hysteresis_window() {
    use nanoswim::analysis::orbit::continue_orbit_family;
    use nanoswim::continuation::periodic::{CycleBifurcationKind, OrbitSettings};
    let (sw, u) = nominal(15.0);
    let start = asynchronous_motion(&sw, &AsynchronousSettings::default()).unwrap().orbit.unwrap();
    let s = OrbitSettings {
        ntst: 120,
        ncol: 4,
        ds: 0.01,
        ds_max: 0.1,
        max_steps: 80,
        adapt_every: 3,
        p_min: u.omega(14.0),
        p_max: u.omega(15.5),
        direction: nanoswim::continuation::Direction::Backward,
        ..Default::default()
    };
    let fam = continue_orbit_family(&sw, &start, s).unwrap();
    let b = fam.bifurcations.first().expect("a bifurcation of cycles below 15 Hz");
    let f_b = u.hz(b.orbit.p);
    eprintln!("first bifurcation {:?} at {f_b} Hz, {} orbits", b.kind, fam.orbits.len());
    assert!(b.located);
    assert_eq!(b.kind, CycleBifurcationKind::NeimarkSacker);
    let m = b.multipliers.as_ref().unwrap();
    assert!(m.trivial_error() < 1e-8);
    let pair = m.nontrivial.iter().filter(|c| c.im.abs() > 1e-6).map(|c| c.norm()).fold(0.0, f64::max);
    assert!((pair - 1.0).abs() < 1e-6, "the pair's modulus at the Neimark-Sacker point: {pair}");
    for o in fam.orbits.iter().filter(|o| o.omega > b.orbit.p) {
        assert!(o.stable, "stable above the bifurcation: {} Hz", u.hz(o.omega));
    }
    // the stable helical branch ends at its fold above f_b
    let d = nanoswim::analysis::bifurcation_diagram(&sw, &nanoswim::analysis::DiagramSettings { omega_max: 20.0, ..Default::default() }).unwrap();
    let nanoswim::analysis::StepOut::Fold { omega, .. } = d.step_out else { panic!("the nominal step-out is a fold: {:?}", d.step_out) };
    let f_fold = u.hz(omega);
    assert!(f_b < f_fold && f_fold - f_b < 1.0, "window [{f_b}, {f_fold}] Hz");
    let q = format!("Neimark–Sacker point at {f_b:.3} Hz, below the stable helical branch's fold\n  at {f_fold:.2} Hz");
    assert!(docs().contains(&q), "docs/periodic.md quotes: {q}");
}

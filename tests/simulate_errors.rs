//! Bad input gives typed errors, never a panic.

use nalgebra::{Matrix3, Vector3};
use nanoswim::model::{ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::simulate::*;

fn sw() -> Swimmer {
    Swimmer::new(Params::paper_simplified(0.5, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap()
}

#[test]
fn nan_start_is_typed() {
    let mut s = State::paper_start();
    s.delta = f64::NAN;
    let e = integrate(&sw(), Frame::Rotating, &s, 1.0, 0.1, &IntegratorSettings::default()).unwrap_err();
    assert!(matches!(e, SimError::NonFiniteStart { name: "delta", .. }), "{e:?}");
    let mut s = State::paper_start();
    s.position[2] = f64::INFINITY;
    let e = integrate(&sw(), Frame::Lab, &s, 1.0, 0.1, &IntegratorSettings::default()).unwrap_err();
    assert!(matches!(e, SimError::NonFiniteStart { name: "z", .. }), "{e:?}");
}

#[test]
fn bad_tolerances_are_typed() {
    for (rtol, atol, name) in [(-1e-8, 1e-10, "rtol"), (1e-8, -1.0, "atol"), (f64::NAN, 1e-10, "rtol"), (1e-20, 1e-10, "rtol"), (1e-8, 0.0, "atol")] {
        let s = IntegratorSettings::default().with_tolerances(rtol, atol);
        let e = integrate(&sw(), Frame::Rotating, &State::paper_start(), 1.0, 0.1, &s).unwrap_err();
        assert!(matches!(e, SimError::InvalidSetting { name: n, .. } if n == name), "{e:?}");
    }
    let s = IntegratorSettings { h_max: Some(-1.0), ..Default::default() };
    assert!(matches!(s.validate(), Err(SimError::InvalidSetting { name: "h_max", .. })));
}

#[test]
fn empty_span_and_output_step_are_typed() {
    let s = IntegratorSettings::default();
    for t_end in [0.0, -1.0, f64::NAN] {
        let e = integrate(&sw(), Frame::Rotating, &State::paper_start(), t_end, 0.1, &s).unwrap_err();
        assert!(matches!(e, SimError::EmptySpan { .. }), "{e:?}");
    }
    let e = integrate(&sw(), Frame::Rotating, &State::paper_start(), 1.0, 0.0, &s).unwrap_err();
    assert!(matches!(e, SimError::InvalidSetting { name: "dt_out", .. }), "{e:?}");
}

#[test]
fn non_rotation_and_variant_are_typed() {
    let s = State { t: 0.0, position: Vector3::zeros(), orientation: Matrix3::identity() * 2.0, delta: 1.0 };
    let e = integrate(&sw(), Frame::Rotating, &s, 1.0, 0.1, &IntegratorSettings::default()).unwrap_err();
    assert!(matches!(e, SimError::NotARotation { .. }), "{e:?}");
    let pp = Swimmer::new(Params::paper_simplified(0.5, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap();
    let e = integrate(&pp, Frame::Lab, &State::paper_start(), 1.0, 0.1, &IntegratorSettings::default()).unwrap_err();
    assert_eq!(e, SimError::LabFrameVariant);
}

#[test]
fn run_settings_and_static_field_are_typed() {
    let p = PhysicalParams::paper_nominal();
    let e = simulate(&p, 0.0, ModelVariant::FirstPrinciples, &RunSettings::default()).unwrap_err();
    assert_eq!(e, SimError::StaticField);
    let e = simulate(&p, f64::NAN, ModelVariant::FirstPrinciples, &RunSettings::default()).unwrap_err();
    assert!(matches!(e, SimError::Model(_)), "{e:?}");
    let bad = RunSettings { samples_per_period: 2, ..Default::default() };
    assert!(matches!(bad.validate(), Err(SimError::InvalidSetting { name: "samples_per_period", .. })));
    let bad = RunSettings { max_time: 50.0, transient: 100.0, ..Default::default() };
    assert!(matches!(bad.validate(), Err(SimError::InvalidSetting { name: "max_time", .. })));
    let bad = RunSettings { classify: ClassifySettings { span_tol: -1.0, planar_tol: 1e-6 }, ..Default::default() };
    assert!(matches!(bad.validate(), Err(SimError::InvalidSetting { name: "span_tol", .. })));
    assert!(matches!(linear_frequencies(5.0, 1.0, 4), Err(SimError::InvalidSetting { name: "f_max", .. })));
    assert!(matches!(sweep(&p, ModelVariant::FirstPrinciples, &[], &RunSettings::default(), 0.1), Err(SimError::InvalidSetting { .. })));
}

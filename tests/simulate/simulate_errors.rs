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

/// Sizes that would exhaust memory or overflow a capacity are typed errors.
#[test]
fn huge_sizes_are_typed() {
    for n in [usize::MAX, 1 << 40] {
        assert!(matches!(linear_frequencies(1.0, 2.0, n), Err(SimError::TooLarge { name: "n", .. })));
    }
    // 1e11 output samples
    let e = integrate(&sw(), Frame::Rotating, &State::paper_start(), 100.0, 1e-9, &IntegratorSettings::default()).unwrap_err();
    assert!(matches!(e, SimError::TooLarge { .. }), "{e:?}");
    let bad = RunSettings { samples_per_period: 100_000_000, ..Default::default() };
    assert!(matches!(bad.validate(), Err(SimError::TooLarge { name: "samples_per_period", .. })));
    let bad = RunSettings { window_periods: usize::MAX, ..Default::default() };
    assert!(matches!(bad.validate(), Err(SimError::TooLarge { name: "window_periods", .. })));
    let sw = sw();
    assert!(nanoswim::branches::tumbling_branch(&sw, nanoswim::branches::TumblingState::A, (0.1, 1.0), usize::MAX).is_err());
    assert!(nanoswim::branches::helical_branches(&sw, (0.1, 1.0), usize::MAX).is_err());
    let r = nanoswim::branches::find_roots_in(|x| x - 0.5, 0.0, 1.0, usize::MAX, nanoswim::branches::RootTolerance::default());
    assert!(matches!(r, Err(nanoswim::branches::BranchError::InvalidInput { name: "n", .. })), "{r:?}");
    // the limit itself still works: the root of x - 0.5 on [0, 1]
    let r = nanoswim::branches::find_roots_in(|x| x - 0.3, 0.0, 1.0, 1000, nanoswim::branches::RootTolerance::default()).unwrap();
    assert_eq!(r.len(), 1);
    assert!((r[0] - 0.3).abs() < 1e-12);
}

/// Absurd spans, tolerances and steps are refused by `validate()` (each was
/// accepted and then hung, or classified noise).
#[test]
fn absurd_settings_are_refused() {
    let bad = RunSettings { transient: 1e300, max_time: 1e301, ..Default::default() };
    assert!(matches!(bad.validate(), Err(SimError::InvalidSetting { name: "max_time", .. })), "{:?}", bad.validate());
    let h = IntegratorSettings { h_max: Some(1e-300), ..Default::default() };
    assert!(matches!(h.validate(), Err(SimError::InvalidSetting { name: "h_max", .. })));
    for (rtol, atol, name) in [(1.0, 1e-12, "rtol"), (1e-10, 1.0, "atol")] {
        let s = IntegratorSettings::default().with_tolerances(rtol, atol);
        assert!(matches!(s.validate(), Err(SimError::InvalidSetting { name: n, .. }) if n == name), "{rtol} {atol}");
    }
    // h_max within the bound, but the span needs more than max_steps steps
    let s = IntegratorSettings { h_max: Some(1e-6), max_steps: 1000, ..Default::default() };
    let e = integrate(&sw(), Frame::Rotating, &State::paper_start(), 1.0, 0.1, &s).unwrap_err();
    assert!(matches!(e, SimError::TooLarge { .. }), "{e:?}");
}

/// The paper's nominal swimmer is helical at 20 Hz and asynchronous at 30 Hz
/// (its step-out is near 14 Hz): a bracket claiming (20, tumbling) is not one.
#[test]
fn bisect_checks_its_ends() {
    let p = PhysicalParams::paper_nominal();
    let s = RunSettings::default();
    let e = bisect(&p, ModelVariant::FirstPrinciples, (20.0, Regime::Tumbling), (30.0, Regime::Helical), &s, 1.0).unwrap_err();
    assert!(matches!(e, SimError::BracketMismatch { f_hz, claimed: Regime::Tumbling, .. } if f_hz == 20.0), "{e:?}");
}

/// Refused before integrating: slow and fast fields, with their cause.
#[test]
fn hopeless_runs_are_refused_up_front() {
    let p = PhysicalParams::paper_nominal();
    let s = RunSettings::default();
    for (f, what) in [(1e-6, "too slow"), (1e4, "too fast")] {
        match simulate(&p, f, ModelVariant::FirstPrinciples, &s) {
            Err(SimError::TooCostly { cause }) => assert!(cause.contains(what), "{cause}"),
            other => panic!("f = {f}: {other:?}"),
        }
    }
    let e = sweep(&p, ModelVariant::FirstPrinciples, &[1e-6, 5e-6, 1e-5], &s, 0.1).unwrap_err();
    assert!(matches!(e, SimError::TooCostly { .. }), "{e:?}");
}

/// Nearly spherical links: delta runs through pi, the model's domain ends.
#[test]
fn links_overlap_in_the_integrator() {
    let p = PhysicalParams { radius1: 3.5999e-6, radius2: 3.5999e-6, ..PhysicalParams::paper_nominal() };
    let e = simulate(&p, 20.0, ModelVariant::FirstPrinciples, &RunSettings::default()).unwrap_err();
    match e {
        SimError::Model(nanoswim::model::ModelError::LinksOverlap { delta }) => assert!(delta.abs() >= std::f64::consts::PI && delta.abs() < 3.3),
        other => panic!("{other:?}"),
    }
}

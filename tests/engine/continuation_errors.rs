//! Bad input gives typed errors, never a panic or a silent NaN.

use nalgebra::{allocator::Allocator, Const, DVector, DefaultAllocator, Dyn, Matrix2, OVector, Vector1, Vector2};
use nanoswim::continuation::*;

use crate::common;
use common::problems::*;


/// x' = x² + 1 + p²: no real equilibria at all.
struct NoBranch;
impl Problem for NoBranch {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(x[0] * x[0] + 1.0 + p * p)
    }
}

/// x' = p - x, but only defined for x < 0.5 (domain check and sqrt blow-up).
struct Domain;
impl Problem for Domain {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(p - x[0])
    }
    fn validate(&self, x: &OVector<f64, Const<1>>, _p: f64) -> std::result::Result<(), String> {
        if x[0] < 0.5 {
            Ok(())
        } else {
            Err(format!("x = {} >= 0.5", x[0]))
        }
    }
}

/// x' = p - sqrt(x): the branch ends at x = 0 where f_x blows up (NaN beyond).
struct SqrtEnd;
impl Problem for SqrtEnd {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(p - x[0].sqrt())
    }
}

struct Linear {
    n: usize,
}
impl Problem for Linear {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(self.n)
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Dyn>, p: D) -> OVector<D, Dyn>
    where
        DefaultAllocator: Allocator<Dyn>,
    {
        x.map(|xi| p - xi)
    }
}

fn is_invalid(r: Result<Continuation<'_, Pitchfork>>, field: &str) -> bool {
    matches!(r, Err(ContinuationError::InvalidSettings { field: f, .. }) if f == field)
}

#[test]
fn invalid_settings() {
    let x = Vector1::new(1.0);
    let d = || ContinuationSettings::within(-10.0, 10.0);
    // the parameter interval is required: the all-default settings are refused
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings::default()), "p_min/p_max"));
    assert!(ContinuationSettings { p_max: 2.0, ..Default::default() }.validate().is_ok());
    assert!(d().validate().is_ok());
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { ds: -0.1, ..d() }), "ds"));
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { ds: f64::NAN, ..d() }), "ds"));
    assert!(is_invalid(
        Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { ds_min: 1.0, ds_max: 0.1, ds: 0.5, ..d() }),
        "ds_min"
    ));
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { p_max: f64::NAN, ..d() }), "p_max"));
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { p_min: f64::NAN, ..d() }), "p_min"));
    assert!(is_invalid(
        Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { p_min: 2.0, p_max: 1.0, ..d() }),
        "p_min"
    ));
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { max_steps: 0, ..d() }), "max_steps"));
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { newton_tol: 0.0, ..d() }), "newton_tol"));
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { theta: -1.0, ..d() }), "theta"));
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { max_angle: 4.0, ..d() }), "max_angle"));
    let det = Detection { stability: false, ..Detection::default() };
    assert!(is_invalid(Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { detect: det, ..d() }), "detect.hopf"));
    // start outside the bounds
    assert!(matches!(
        Continuation::new(&Pitchfork, &x, 1.0, ContinuationSettings { p_min: 2.0, p_max: 3.0, ..d() }),
        Err(ContinuationError::InvalidSettings { .. })
    ));
}

#[test]
fn nan_start() {
    let s = ContinuationSettings::within(-10.0, 10.0);
    assert!(matches!(
        Continuation::new(&Pitchfork, &Vector1::new(f64::NAN), 1.0, s.clone()),
        Err(ContinuationError::NonFinite { .. })
    ));
    assert!(matches!(
        Continuation::new(&Pitchfork, &Vector1::new(1.0), f64::INFINITY, s.clone()),
        Err(ContinuationError::NonFinite { .. })
    ));
    let start = StartPoint::new(Vector1::new(1.0), 1.0, Vector1::new(f64::NAN), 0.0);
    assert!(matches!(Continuation::from_start(&Pitchfork, &start, s), Err(ContinuationError::NonFinite { .. })));
}

#[test]
fn singular_start() {
    // x = 0 at p = 0 is the pitchfork point itself: f_x = 0.
    let r = Continuation::new(&Pitchfork, &Vector1::new(0.0), 0.0, ContinuationSettings::within(-10.0, 10.0));
    assert!(matches!(r, Err(ContinuationError::SingularJacobian { .. })), "{:?}", r.err());
}

#[test]
fn start_off_branch() {
    let r = Continuation::new(&NoBranch, &Vector1::new(0.3), 0.0, ContinuationSettings::within(-10.0, 10.0));
    assert!(matches!(r, Err(ContinuationError::StartOffBranch { .. })), "{:?}", r.err());
    // converges, but too far from the guess
    let s = ContinuationSettings { max_start_correction: 0.1, ..ContinuationSettings::within(-10.0, 10.0) };
    let r = Continuation::new(&Pitchfork, &Vector1::new(1.6), 1.0, s);
    assert!(matches!(r, Err(ContinuationError::StartOffBranch { .. })), "{:?}", r.err());
    // a StartPoint that is not on the branch
    let start = StartPoint::new(Vector1::new(0.5), 1.0, Vector1::new(1.0), 0.0);
    let r = Continuation::from_start(&Pitchfork, &start, ContinuationSettings::within(-10.0, 10.0));
    assert!(matches!(r, Err(ContinuationError::StartOffBranch { .. })), "{:?}", r.err());
}

#[test]
fn dimension_mismatch() {
    let r = Continuation::new(&Linear { n: 3 }, &DVector::zeros(2), 0.0, ContinuationSettings::within(-10.0, 10.0));
    assert!(matches!(r, Err(ContinuationError::DimensionMismatch { expected: 3, got: 2 })));
    let r = Continuation::new(&Linear { n: 0 }, &DVector::zeros(0), 0.0, ContinuationSettings::within(-10.0, 10.0));
    assert!(matches!(r, Err(ContinuationError::DimensionMismatch { .. })));
}

#[test]
fn domain_error_stops_run() {
    let s = ContinuationSettings { p_max: 2.0, ..Default::default() };
    let b = continuation(&Domain, &Vector1::new(0.0), 0.0, s).unwrap();
    assert!(matches!(b.stop_reason, StopReason::Error(ContinuationError::Domain(_))), "{:?}", b.stop_reason);
    assert!(b.points.iter().all(|p| p.x[0] < 0.5));
}

#[test]
fn step_collapse_at_end_of_branch() {
    // decreasing p towards 0 the branch x = p² ends; beyond it sqrt gives NaN.
    let s = ContinuationSettings { direction: Direction::Backward, p_min: -1.0, ds: 0.05, ds_min: 1e-6, ..Default::default() };
    let b = continuation(&SqrtEnd, &Vector1::new(1.0), 1.0, s).unwrap();
    match &b.stop_reason {
        StopReason::Error(ContinuationError::StepCollapsed { p, ds }) => {
            assert!(p.is_finite() && *ds < 1e-6);
        }
        other => panic!("unexpected stop: {other:?}"),
    }
    for pt in &b.points {
        assert!(pt.x[0].is_finite() && pt.p.is_finite());
    }
}

#[test]
fn stability_rejects_nonfinite_matrices() {
    let a = Matrix2::new(1.0, f64::NAN, 0.0, 1.0);
    assert!(matches!(stability(&a, 0.0), Err(ContinuationError::NonFinite { .. })));
    let a = Matrix2::new(1.0, f64::INFINITY, 0.0, 1.0);
    assert!(matches!(stability(&a, 0.0), Err(ContinuationError::NonFinite { .. })));
    let a = nalgebra::DMatrix::from_element(3, 3, f64::NAN);
    assert!(matches!(stability(&a, 0.0), Err(ContinuationError::NonFinite { .. })));
    let ok = stability(&Matrix2::new(0.0, -2.0, 2.0, 0.1), 0.0).unwrap();
    assert_eq!(ok.n_unstable, 2);
    assert_eq!(ok.n_unstable_complex, 2);
    assert!(!ok.stable);
}

#[test]
fn hopf_l1_bad_input() {
    let r = first_lyapunov_coefficient(&Pitchfork, &Vector1::new(1.0), 1.0, -1.0);
    assert!(matches!(r, Err(ContinuationError::InvalidSettings { .. })));
    for omega in [f64::NAN, 0.0, f64::INFINITY] {
        let r = first_lyapunov_coefficient(&Pitchfork, &Vector1::new(1.0), 1.0, omega);
        assert!(matches!(r, Err(ContinuationError::InvalidSettings { .. })), "omega = {omega}: {r:?}");
    }
    let _ = Vector2::new(0.0, 0.0);
}

#[test]
fn switch_branch_requires_branch_point() {
    let s = ContinuationSettings { p_min: 0.5, p_max: 2.0, ..Default::default() };
    let b = continuation(&Pitchfork, &Vector1::new(1.0), 1.0, s.clone()).unwrap();
    assert!(b.bifurcations.is_empty());
    let fake = Bifurcation {
        kind: BifurcationKind::Fold,
        p: 1.0,
        x: Vector1::new(1.0),
        tangent_x: Vector1::new(0.0),
        tangent_p: 1.0,
        arclength: 0.0,
        step: 0,
        eigenvalues: None,
        unstable_before: None,
        unstable_after: None,
        test_value: 0.0,
        located: true,
        location_error: 0.0,
        accuracy: Accuracy { x: 0.0, p: 0.0 },
        hopf: None,
    };
    assert!(matches!(switch_branch(&Pitchfork, &fake, &s, Side::Positive), Err(ContinuationError::BranchSwitchFailed { .. })));
}

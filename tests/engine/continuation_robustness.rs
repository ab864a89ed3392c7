//! Regressions for the robustness of the engine: large steps over a branch
//! point on a curved branch, Newton stalled at round-off, unlocatable
//! bifurcations reported instead of ending the run, and the swimmer's
//! tumbling -> helical diagram.

use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector1, Vector2};
use nanoswim::continuation::*;

use crate::common;
use common::problems::*;

/// A pitchfork on a *curved* trivial branch, in distorted coordinates:
/// `a = x0 - 0.3 x1²`, `b = x1`, `a' = p a - a³ + 0.5 a b`, `b' = p + p² - b`.
/// Trivial branch `a = 0, b = p + p²`; branch point at `p = 0` (and `p = -3`).
struct CurvedPitchfork;
impl Problem for CurvedPitchfork {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, p: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let b = x[1];
        let a = x[0] - b * b * 0.3;
        let ga = p * a - a * a * a + a * b * 0.5;
        let gb = p + p * p - b;
        // mix the equations so that f_x is not triangular
        OVector::<D, Const<2>>::new(ga + gb * 0.2, gb - ga * 0.1)
    }
}


#[test]
fn branch_point_on_curved_branch_with_large_steps() {
    for &(ds, ds_max) in &[(0.01, 0.25), (0.2, 0.5), (0.37, 0.9)] {
        let s = ContinuationSettings { p_min: -1.0, p_max: 1.5, ds, ds_max, ..Default::default() };
        let b = continuation(&CurvedPitchfork, &Vector2::new(0.0, 0.0), -0.5, s.clone()).unwrap();
        assert_eq!(b.stop_reason, StopReason::ParameterBound, "ds = {ds}");
        let bps: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::BranchPoint).collect();
        assert_eq!(bps.len(), 1, "ds = {ds}: {:?}", b.bifurcations);
        let bp = bps[0];
        assert!(bp.located, "ds = {ds}");
        assert!(bp.location_error <= s.location_tol);
        assert!(bp.p.abs() < 1e-8, "ds = {ds}: p = {}", bp.p);
        // the stored tangent is the trivial branch's, not the crossing one
        assert!(bp.tangent_p.abs() > 0.1, "ds = {ds}: tangent_p = {}", bp.tangent_p);
        let mut ends = Vec::new();
        for side in [Side::Positive, Side::Negative] {
            let st = switch_branch(&CurvedPitchfork, bp, &s, side).unwrap();
            let nb = Continuation::from_start(&CurvedPitchfork, &st, s.clone()).unwrap().run();
            assert!(matches!(nb.stop_reason, StopReason::ParameterBound | StopReason::MaxSteps), "{:?}", nb.stop_reason);
            let last = nb.points.last().unwrap();
            // on the bent branch a != 0
            let a = last.x[0] - 0.3 * last.x[1] * last.x[1];
            assert!(a.abs() > 0.1, "ds = {ds}, side {side:?}: a = {a}");
            ends.push(a.signum());
        }
        assert_eq!(ends[0], -ends[1], "ds = {ds}: both sides went the same way");
    }
}

#[test]
fn newton_stalled_at_round_off_is_accepted() {
    // An update tolerance far below round-off: only the residual test and the
    // stall criterion can accept a correction.
    let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, newton_tol: 1e-300, max_steps: 100_000, ..Default::default() };
    let b = continuation(&Cusp, &Vector1::new(-1.5), -1.0, s).unwrap();
    let its: Vec<_> = b.points.iter().map(|p| p.newton_iterations).collect();
    println!("points {}, iterations {:?}", b.points.len(), &its[..its.len().min(40)]);
    assert_eq!(b.stop_reason, StopReason::ParameterBound);
    let folds: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Fold).collect();
    assert_eq!(folds.len(), 2);
    for pt in &b.points {
        assert!((pt.p + pt.x[0] - pt.x[0].powi(3)).abs() <= 1e-10);
    }
}

#[test]
fn bifurcations_report_location_accuracy() {
    let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ..Default::default() };
    let b = continuation(&Cusp, &Vector1::new(-1.5), -1.0, s.clone()).unwrap();
    for f in &b.bifurcations {
        assert!(f.located);
        assert!(f.location_error <= s.location_tol);
    }
    // A location tolerance that cannot be met within the iteration budget of
    // the root finder still reports the fold (best bracket) and goes on.
    let s = ContinuationSettings { location_tol: 1e-300, ..s };
    let b = continuation(&Cusp, &Vector1::new(-1.5), -1.0, s).unwrap();
    assert_eq!(b.stop_reason, StopReason::ParameterBound);
    let folds: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Fold).collect();
    assert_eq!(folds.len(), 2);
    for f in folds {
        assert!((f.p.abs() - 2.0 / (3.0 * 3f64.sqrt())).abs() < 1e-8);
    }
}

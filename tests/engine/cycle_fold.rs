//! Curves of folds of cycles (LPC) in two parameters against the Bautin
//! normal form's closed form, and on a skewed Bautin field against the
//! one-parameter engine's folds of cycles.

use super::codim2_normal_forms::Bautin;
use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector2};
use nanoswim::continuation::codim2::{continue_curve, Codim2Kind, CurveKind, CurveSettings, CurveStart, CurveStop, Freeze, Problem2};
use nanoswim::continuation::periodic::{continue_cycle_fold, cycle_fold_start_near_generalized_hopf, CycleBifurcationKind, CycleFoldCurve, OrbitContinuation, OrbitSettings};
use nanoswim::continuation::{first_lyapunov_coefficient, DualScalar};
use std::f64::consts::PI;

/// Frequency of [`Bautin`]: theta' = 1.
const OMEGA: f64 = 1.0;

fn curve_settings(l_min: f64, l_max: f64) -> CurveSettings {
    let mut s = CurveSettings::default();
    s.continuation.p_min = l_min;
    s.continuation.p_max = l_max;
    s.continuation.ds = 0.02;
    s.continuation.ds_max = 0.1;
    s.continuation.max_steps = 200;
    s
}

/// Every point against the closed form of the LPC curve: mu = -l^2/4,
/// r^2 = l/2 on the whole orbit, period 2 pi / omega. Returns the range of l.
fn check_against_closed_form(curve: &CycleFoldCurve) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for pt in curve.points.iter().chain(&curve.at) {
        let l = pt.p2;
        let mu = pt.orbit.p;
        lo = lo.min(l);
        hi = hi.max(l);
        assert!(l > 0.0, "the LPC curve lies at l > 0: {l}");
        // scale of mu on the curve: l^2/4
        assert!((mu + 0.25 * l * l).abs() <= 1e-8 * (0.25 * l * l), "l {l}: mu {mu} vs {}", -0.25 * l * l);
        let period = 2.0 * PI / OMEGA;
        assert!((pt.orbit.period - period).abs() <= 1e-8 * period, "l {l}: T {} vs {period}", pt.orbit.period);
        for j in 0..=pt.orbit.ntst {
            let x = pt.orbit.eval(pt.orbit.mesh[j]);
            let r2 = x[0] * x[0] + x[1] * x[1];
            assert!((r2 - 0.5 * l).abs() <= 1e-8 * (0.5 * l), "l {l}: r^2 {r2} vs {}", 0.5 * l);
        }
    }
    (lo, hi)
}

#[test]
fn bautin_cycle_fold_curve_from_a_located_fold_of_cycles() {
    let pb = Bautin;
    let l0 = 1.0;
    let frozen = Freeze::first(&pb, l0);
    let l1 = first_lyapunov_coefficient(&frozen, &Vector2::zeros(), 0.0, OMEGA).unwrap();
    let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 80, p_max: 0.5, ds: 0.02, ds_max: 0.1, ..Default::default() };
    let branch = OrbitContinuation::from_hopf(&frozen, &Vector2::zeros(), 0.0, OMEGA, Some(l1), 1e-3, settings).unwrap().run();
    let fold = branch.bifurcations.iter().find(|b| b.kind == CycleBifurcationKind::Fold && b.located).expect("fold of cycles");
    let mut s = curve_settings(0.2, 2.0);
    s.at_p2 = vec![0.5, 1.5];
    let curve = continue_cycle_fold(&pb, &fold.orbit, l0, &s, true).unwrap();
    assert_eq!(curve.stop, CurveStop::P2Bound, "{:?}", curve.stop);
    assert_eq!(curve.stop_backward, Some(CurveStop::P2Bound));
    let (lo, hi) = check_against_closed_form(&curve);
    assert!(lo < 0.2 && hi > 2.0, "l range [{lo}, {hi}]");
    let at: Vec<f64> = curve.at.iter().map(|p| p.p2).collect();
    assert_eq!(at.len(), 2, "{at:?}");
    assert!((at[0] - 0.5).abs() < 1e-10 && (at[1] - 1.5).abs() < 1e-10, "{at:?}");
}

#[test]
fn bautin_cycle_fold_curve_emanates_from_the_generalized_hopf_point() {
    let pb = Bautin;
    // the Hopf curve mu = 0 from l = -1 through the generalised Hopf point
    let mut hs = CurveSettings::default();
    hs.continuation.p_min = -2.0;
    hs.continuation.p_max = 1.0;
    hs.continuation.ds_max = 0.05;
    let start = CurveStart { x: Vector2::new(0.0, 0.0), p1: 0.0, p2: -1.0, omega: OMEGA };
    let hopf = continue_curve(&pb, CurveKind::Hopf, &start, &hs, false).unwrap();
    let gh = hopf.special.iter().find(|c| c.kind == Codim2Kind::GeneralizedHopf).expect("GH point");
    assert!(gh.point.p2.abs() < 1e-10 && gh.point.p1.abs() < 1e-12);
    let orbit_settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 200, p_min: -0.5, p_max: 0.5, ds: 0.005, ds_max: 0.05, ..Default::default() };
    let (orbit, l_start) = cycle_fold_start_near_generalized_hopf(&pb, &gh.point, 0.05, 1e-3, &orbit_settings).unwrap();
    assert!((l_start - 0.05).abs() < 1e-12, "the subcritical side is l > 0: {l_start}");
    let mut s = curve_settings(0.002, 1.0);
    s.continuation.ds = 0.005;
    let curve = continue_cycle_fold(&pb, &orbit, l_start, &s, true).unwrap();
    let (lo, hi) = check_against_closed_form(&curve);
    assert!(lo < 0.002 && hi > 1.0, "l range [{lo}, {hi}] ({:?}, {:?})", curve.stop_backward, curve.stop);
    // towards the GH point (0, 0) the curve leaves mu = 0 tangentially: mu/l -> 0
    let first = &curve.points[0];
    assert!(first.p2 < 0.002 && (first.orbit.p / first.p2).abs() < 1e-3, "{} {}", first.p2, first.orbit.p);
}

/// The Bautin field plus a quadratic term `c x^2` in the first equation:
/// no rotational symmetry, orbits that are not circles, no closed form.
struct SkewBautin {
    c: f64,
}
impl Problem2 for SkewBautin {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<2>>, mu: D, l: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let f = Bautin.residual2(x, mu, l);
        Vector2::new(f[0] + x[0] * x[0] * D::from(self.c), f[1])
    }
}

/// The first located fold of cycles of the family from the Hopf point at the origin (`mu = 0`) at `l`.
fn family_fold(pb: &SkewBautin, l: f64) -> nanoswim::continuation::periodic::Orbit {
    let frozen = Freeze::first(pb, l);
    let l1 = first_lyapunov_coefficient(&frozen, &Vector2::zeros(), 0.0, OMEGA).unwrap();
    let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 120, p_min: -1.0, p_max: 0.5, ds: 0.01, ds_max: 0.05, ..Default::default() };
    let branch = OrbitContinuation::from_hopf(&frozen, &Vector2::zeros(), 0.0, OMEGA, Some(l1), 1e-3, settings).unwrap().run();
    branch.bifurcations.iter().find(|b| b.kind == CycleBifurcationKind::Fold && b.located).expect("fold of cycles").orbit.clone()
}

#[test]
fn skew_bautin_cycle_fold_curve_matches_the_one_parameter_folds() {
    let pb = SkewBautin { c: 0.3 };
    let start = family_fold(&pb, 1.0);
    let mut s = curve_settings(0.5, 1.6);
    s.at_p2 = vec![0.6, 1.5];
    let curve = continue_cycle_fold(&pb, &start, 1.0, &s, true).unwrap();
    assert_eq!(curve.at.len(), 2, "{:?}", curve.at.iter().map(|p| p.p2).collect::<Vec<_>>());
    for pt in &curve.at {
        // an independent computation: the one-parameter family at that l, its own start, steps and mesh
        let fold = family_fold(&pb, pt.p2);
        assert!((pt.orbit.p - fold.p).abs() <= 1e-7 * fold.p.abs(), "l {}: mu {} vs {}", pt.p2, pt.orbit.p, fold.p);
        assert!((pt.orbit.period - fold.period).abs() <= 1e-7 * fold.period, "l {}: T {} vs {}", pt.p2, pt.orbit.period, fold.period);
        // not the symmetric curve: the quadratic term moves it off mu = -l^2/4
        assert!((pt.orbit.p + 0.25 * pt.p2 * pt.p2).abs() > 1e-4 * pt.p2 * pt.p2, "l {}: mu {}", pt.p2, pt.orbit.p);
    }
}

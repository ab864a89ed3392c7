//! Detection and location of bifurcations: the Hopf test function that is
//! blind to eigenvalue pairing, the accounting of every stability change,
//! Hopf location by Newton on the defining system, the first Lyapunov
//! coefficient by value, and branch switching.

use nalgebra::{DefaultAllocator, Vector1, Vector2, Vector3};
use common::Rng;
use nanoswim::continuation::*;

use crate::common;
use common::problems::*;

fn of_kind<N: StateDim>(b: &Branch<N>, kind: BifurcationKind) -> Vec<&Bifurcation<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    b.bifurcations.iter().filter(|f| f.kind == kind).collect()
}

/// Root of a continuous `g` bracketed by `[lo, hi]`, by bisection to round-off.
fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let glo = g(lo);
    assert!(glo * g(hi) < 0.0, "no bracket");
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if m == lo || m == hi {
            break;
        }
        if (g(m) > 0.0) == (glo > 0.0) {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn hopf_before_a_pair_collision_found_at_every_step() {
    // det f_x = p² - p + 0.01 = 0 (exact), the first root
    let p_bp = (1.0 - 0.96f64.sqrt()) / 2.0;
    assert!((p_bp - 0.0101021).abs() < 1e-7);
    for ds in [0.01, 0.02, 0.05, 0.1] {
        let s = ContinuationSettings { p_min: -0.6, p_max: 0.5, ds, ds_max: 0.1, ..Default::default() };
        let b = continuation(&PairCollision, &Vector2::new(0.0, 0.0), -0.5, s).unwrap();
        assert_eq!(b.stop_reason, StopReason::ParameterBound, "ds = {ds}");
        assert!(b.warnings.is_empty(), "ds = {ds}: {:?}", b.warnings);
        let h = of_kind(&b, BifurcationKind::Hopf);
        let bp = of_kind(&b, BifurcationKind::BranchPoint);
        assert_eq!((h.len(), bp.len(), b.bifurcations.len()), (1, 1, 2), "ds = {ds}: {:?}", b.bifurcations);
        let (h, bp) = (h[0], bp[0]);
        assert!(h.located, "ds = {ds}");
        assert!(h.p.abs() < 1e-12, "ds = {ds}: Hopf at p = {:e}", h.p);
        assert!(h.x.amax() < 1e-12);
        let omega = h.hopf.unwrap().omega;
        assert!((omega - 0.1).abs() < 1e-12 * 0.1, "ds = {ds}: omega = {omega}");
        assert_eq!(h.unstable_before, Some(0), "ds = {ds}");
        assert!((bp.p - p_bp).abs() < 1e-8 * p_bp, "ds = {ds}: dp = {:e}", bp.p - p_bp);
        println!("ds = {ds}: Hopf p = {:e} omega - 0.1 = {:e}; BP p - exact = {:e}", h.p, omega - 0.1, bp.p - p_bp);
    }
}

#[test]
fn cstr_hopf_next_to_a_fold() {
    let pr = Cstr { b: 21.3, beta: 3.0 };
    // Exact values from the closed-form steady-state curve (parametrised by x2 = y).
    let fold_y = |sgn: f64| {
        let (a, b) = (1.0 + pr.beta, pr.b);
        (b + sgn * (b * b - 4.0 * a * b).sqrt()) / (2.0 * a)
    };
    let (yf1, yf2) = (fold_y(-1.0), fold_y(1.0));
    let yh1 = bisect(|y| pr.along(y).2, 1.0, yf1);
    let yh2 = bisect(|y| pr.along(y).2, 4.5, 5.2);
    for (y, det_positive) in [(yh1, true), (yh2, true)] {
        assert_eq!(pr.along(y).3 > 0.0, det_positive);
    }
    let exact = [(BifurcationKind::Hopf, yh1), (BifurcationKind::Fold, yf1), (BifurcationKind::Fold, yf2), (BifurcationKind::Hopf, yh2)];
    let gap = yf1 - yh1;
    assert!(gap > 0.0 && gap < 1e-3, "Hopf-fold gap in x2 = {gap}");
    let y0 = 0.1;
    let (x10, da0, _, _) = pr.along(y0);
    for (ds, ds_max) in [(0.01, 0.1), (0.05, 0.1), (0.1, 0.1), (0.03, 0.3)] {
        let s = ContinuationSettings { p_min: 0.0, p_max: 0.12, ds, ds_max, max_steps: 5000, ..Default::default() };
        let b = continuation(&pr, &Vector2::new(x10, y0), da0, s).unwrap();
        assert_eq!(b.stop_reason, StopReason::ParameterBound, "ds = {ds}");
        assert!(b.warnings.is_empty(), "ds = {ds}: {:?}", b.warnings);
        let kinds: Vec<_> = b.bifurcations.iter().map(|f| f.kind).collect();
        assert_eq!(kinds, exact.iter().map(|e| e.0).collect::<Vec<_>>(), "ds = {ds}: {:?}", b.bifurcations);
        for (f, &(_, y)) in b.bifurcations.iter().zip(exact.iter()) {
            let (x1, da, _, det) = pr.along(y);
            assert!((f.p - da).abs() < 1e-8 * da, "ds = {ds}: {:?} Da error {:e}", f.kind, f.p - da);
            assert!((f.x[1] - y).abs() < 1e-8 * y && (f.x[0] - x1).abs() < 1e-8, "ds = {ds}: {:?} x2 error {:e}", f.kind, f.x[1] - y);
            if f.kind == BifurcationKind::Hopf {
                assert!(f.located);
                let w = f.hopf.unwrap().omega;
                assert!((w - det.sqrt()).abs() < 1e-9 * det.sqrt(), "omega {w} vs {}", det.sqrt());
            }
        }
        println!("cstr ds = {ds}: {} points, Hopf-fold gap in x2 {gap:e}", b.points.len());
    }
}

#[test]
fn hopf_newton_converges_to_machine_precision() {
    // Brusselator: Hopf at B = 1 + A², state (A, B/A), omega = A.
    for a in [0.5, 1.0, 2.0, 3.0] {
        let pr = Brusselator { a };
        let bh = 1.0 + a * a;
        // start 2 % off in every unknown
        let h = locate_hopf(&pr, &Vector2::new(1.02 * a, 0.98 * bh / a), 1.02 * bh, 0.98 * a, &HopfSettings::default()).unwrap();
        assert!((h.p - bh).abs() <= 1e-12 * bh, "A = {a}: dB = {:e}", h.p - bh);
        assert!((h.x[0] - a).abs() <= 1e-12 * a && (h.x[1] - bh / a).abs() <= 1e-12 * bh / a);
        assert!((h.omega - a).abs() <= 1e-12 * a, "A = {a}: domega = {:e}", h.omega - a);
        assert!(h.iterations <= 8, "{}", h.iterations);
    }
    // no Hopf point near: typed error, no number
    let e = locate_hopf(&Cusp, &Vector1::new(0.0), 0.0, 1.0, &HopfSettings::default()).unwrap_err();
    assert!(matches!(e, ContinuationError::HopfLocationFailed { .. }), "{e:?}");
    let e = locate_hopf(&Brusselator { a: 1.0 }, &Vector2::new(1.0, 2.0), 2.0, -1.0, &HopfSettings::default()).unwrap_err();
    assert!(matches!(e, ContinuationError::InvalidSettings { .. }));
}

#[test]
fn first_lyapunov_coefficient_by_value() {
    // Brusselator at B = 1 + A²: l1 = -1/2 (A = 1), -1/6 (A = 2), normalisation <q,q> = 1, <p,q> = 1.
    for (a, l1_exact) in [(1.0, -0.5), (2.0, -1.0 / 6.0)] {
        let pr = Brusselator { a };
        let bh = 1.0 + a * a;
        let l1 = first_lyapunov_coefficient(&pr, &Vector2::new(a, bh / a), bh, a).unwrap();
        assert!((l1 - l1_exact).abs() < 1e-12, "A = {a}: l1 = {l1}");
    }
    // Quadratic terms only: with linear part [[0, -w], [w, 0]] the
    // Guckenheimer-Holmes coefficient (eq. 3.4.11) is
    // a = [f_xy (f_xx + f_yy) - g_xy (g_xx + g_yy) - f_xx g_xx + f_yy g_yy] / (16 w)
    // and Kuznetsov's l1 (<q,q> = 1) is 2a/w (normal form check: x r² terms give a = s, l1 = 2s/w).
    // a1 = 1, a2 = -1, a3 = 2, b1 = 0.5, b2 = 1, b3 = -1, w = 1:
    // f_xx = 2, f_xy = -1, f_yy = 4, g_xx = 1, g_xy = 1, g_yy = -2,
    // a = [-1 (6) - 1 (-1) - 2 + 4 (-2)] / 16 = -15/16, l1 = -15/8.
    let pr = QuadraticHopf { omega: 1.0, a: [1.0, -1.0, 2.0], b: [0.5, 1.0, -1.0] };
    let l1 = first_lyapunov_coefficient(&pr, &Vector2::new(0.0, 0.0), 0.0, 1.0).unwrap();
    assert!((l1 + 15.0 / 8.0).abs() < 1e-12, "l1 = {l1}");
    // with w = 2 the same terms give a = -15/32, l1 = 2a/w = -15/32
    let pr2 = QuadraticHopf { omega: 2.0, ..pr };
    let l1 = first_lyapunov_coefficient(&pr2, &Vector2::new(0.0, 0.0), 0.0, 2.0).unwrap();
    assert!((l1 + 15.0 / 32.0).abs() < 1e-12, "l1 = {l1}");
    // and the continuation reports it at the located Hopf point
    let s = ContinuationSettings { p_min: -0.5, p_max: 0.5, ds: 0.3, ds_max: 0.5, ..Default::default() };
    let b = continuation(&pr, &Vector2::new(0.0, 0.0), -0.4, s).unwrap();
    let h = of_kind(&b, BifurcationKind::Hopf);
    assert_eq!(h.len(), 1);
    assert!((h[0].hopf.unwrap().l1.unwrap() + 15.0 / 8.0).abs() < 1e-10);
    assert_eq!(h[0].hopf.unwrap().criticality, Some(Criticality::Supercritical));
}

#[test]
fn first_lyapunov_coefficient_eigen_tolerance_scale() {
    // Normal form at mu = 0: f_x = [[0, -w], [w, 0]], so sigma_min(f_x - i w' I) = |w' - w|
    // and ||f_x||_F = sqrt(2) w. The documented refusal test
    // sigma_min > HOPF_EIGEN_TOL (||f_x||_F + w') at w' = w (1 + e) reads
    // e / (1 + sqrt(2) + e) > HOPF_EIGEN_TOL: the edge is e* = HOPF_EIGEN_TOL (1 + sqrt 2) (to O(tol²)).
    let edge = HOPF_EIGEN_TOL * (1.0 + 2f64.sqrt());
    for omega in [1.0, 50.0] {
        let pr = HopfNormal { omega, sigma: -1.0 };
        let zero = Vector2::new(0.0, 0.0);
        let l1 = first_lyapunov_coefficient(&pr, &zero, 0.0, omega * (1.0 + 0.8 * edge)).unwrap();
        assert!((l1 * omega / -2.0 - 1.0).abs() < 1e-4, "omega = {omega}: l1 = {l1}");
        let e = 1.25 * edge;
        match first_lyapunov_coefficient(&pr, &zero, 0.0, omega * (1.0 + e)) {
            Err(ContinuationError::NotAHopfPoint { residual, .. }) => {
                let exact = e / (1.0 + 2f64.sqrt() + e);
                assert!((residual / exact - 1.0).abs() < 1e-6, "omega = {omega}: residual {residual} vs {exact}");
            }
            other => panic!("omega = {omega}: {other:?}"),
        }
    }
}

#[test]
fn first_lyapunov_coefficient_refuses_non_hopf_points() {
    let pr = Brusselator { a: 1.0 };
    // at the Hopf point but the wrong frequency
    let e = first_lyapunov_coefficient(&pr, &Vector2::new(1.0, 2.0), 2.0, 1.3).unwrap_err();
    assert!(matches!(e, ContinuationError::NotAHopfPoint { .. }), "{e:?}");
    // the right frequency but off the Hopf point (B = 2.1: eigenvalues 0.05 ± i 0.9987)
    let e = first_lyapunov_coefficient(&pr, &Vector2::new(1.0, 2.1), 2.1, 1.0).unwrap_err();
    assert!(matches!(e, ContinuationError::NotAHopfPoint { .. }), "{e:?}");
    // a frequency off by 1e-9 (relative) still passes: the check is relative to the scale of f_x
    let l1 = first_lyapunov_coefficient(&pr, &Vector2::new(1.0, 2.0), 2.0, 1.0 + 1e-9).unwrap();
    assert!((l1 + 0.5).abs() < 1e-6);
    // no eigenvalue pair at all (1-D problem)
    let e = first_lyapunov_coefficient(&Cusp, &Vector1::new(0.0), 0.0, 1.0).unwrap_err();
    assert!(matches!(e, ContinuationError::NotAHopfPoint { .. }), "{e:?}");
}

#[test]
fn switching_at_a_transcritical_point_leaves_the_old_branch() {
    // trivial branch a = x0 - 0.3 x1² = 0, b = x1 = p + p²; crossing branch a = p + 0.5 b
    let a_of = |x: &Vector2<f64>| x[0] - 0.3 * x[1] * x[1];
    for ds in [0.45, 0.4, 0.2] {
        let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds, ds_max: ds, ..Default::default() };
        let b = continuation(&CurvedTranscritical, &Vector2::new(0.0, -0.25 + 0.0625), -0.25, s.clone()).unwrap();
        let bps = of_kind(&b, BifurcationKind::BranchPoint);
        assert_eq!(bps.len(), 1, "ds = {ds}: {:?}", b.bifurcations);
        let bp = bps[0];
        assert!(bp.p.abs() < 1e-10, "ds = {ds}: {}", bp.p);
        let mut ends = Vec::new();
        for side in [Side::Positive, Side::Negative] {
            let st = switch_branch(&CurvedTranscritical, bp, &s, side).unwrap();
            // on the crossing branch, not the old one
            let (a, bb) = (a_of(&st.x), st.x[1]);
            assert!((a - (st.p + 0.5 * bb)).abs() < 1e-9, "ds = {ds} {side:?}: a = {a}, p = {}", st.p);
            assert!(a.abs() > 1e-3, "ds = {ds} {side:?}: start on the old branch (a = {a})");
            let nb = Continuation::from_start(&CurvedTranscritical, &st, s.clone()).unwrap().run();
            for pt in &nb.points {
                let a = a_of(&pt.x);
                assert!((a - (pt.p + 0.5 * pt.x[1])).abs() < 1e-8, "ds = {ds} {side:?}: left the crossing branch at p = {}", pt.p);
            }
            ends.push(st.p.signum());
        }
        assert_eq!(ends[0], -ends[1], "ds = {ds}: both sides the same way");
    }
    // a criterion picks the side: the one going to p > 0
    let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds: 0.45, ds_max: 0.45, ..Default::default() };
    let b = continuation(&CurvedTranscritical, &Vector2::new(0.0, -0.1875), -0.25, s.clone()).unwrap();
    let bp = of_kind(&b, BifurcationKind::BranchPoint)[0];
    let (_, st) = switch_branch_where(&CurvedTranscritical, bp, &s, |st| st.p > 0.0).unwrap();
    assert!(st.p > 0.0);
    let e = switch_branch_where(&CurvedTranscritical, bp, &s, |_| true).unwrap_err();
    assert!(matches!(e, ContinuationError::BranchSwitchFailed { .. }));
}

#[test]
fn hopf_just_past_a_branch_point_is_found_on_the_switched_branch() {
    let c = 5e-4;
    let pr = TranscriticalThenHopf { c };
    for ds in [0.3, 0.45, 0.05] {
        let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds, ds_max: ds, ..Default::default() };
        let b = continuation(&pr, &Vector3::zeros(), -0.5, s.clone()).unwrap();
        assert!(b.warnings.is_empty());
        let bps = of_kind(&b, BifurcationKind::BranchPoint);
        assert_eq!((bps.len(), b.bifurcations.len()), (1, 1), "ds = {ds}: {:?}", b.bifurcations);
        let (side, st) = switch_branch_where(&pr, bps[0], &s, |st| st.p > 0.0).unwrap();
        let nb = Continuation::from_start(&pr, &st, s.clone()).unwrap().run();
        assert!(nb.warnings.is_empty(), "ds = {ds}: {:?}", nb.warnings);
        let h = of_kind(&nb, BifurcationKind::Hopf);
        assert_eq!(h.len(), 1, "ds = {ds} ({side:?}): {:?}", nb.bifurcations);
        assert!(h[0].located);
        assert!((h[0].p - c).abs() < 1e-12, "ds = {ds}: dp = {:e}", h[0].p - c);
        assert!((h[0].x[0] - c).abs() < 1e-12 && h[0].x[1].abs() < 1e-12);
        assert!((h[0].hopf.unwrap().omega - 1.0).abs() < 1e-12);
        assert_eq!((h[0].unstable_before, h[0].unstable_after), (Some(0), Some(2)));
    }
}

/// An expected special point: kind, parameter, state.
type Expected = (BifurcationKind, f64, Vec<f64>);

/// Run `pr` from `(x0, p0)` forward to `[p_min, p_max]` with random step
/// settings; every run must either report exactly the expected points,
/// located to 1e-8 of the problem's scale, or say (typed error, warning,
/// `located = false`) what it could not verify. Returns the number of such
/// flagged runs.
fn stress<P: Problem>(name: &str, pr: &P, x0: &nalgebra::OVector<f64, P::N>, p0: f64, range: (f64, f64), expected: &[Expected], rng: &mut Rng, runs: usize) -> usize
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let mut flagged = 0;
    let scale = 1.0 + range.0.abs().max(range.1.abs());
    for run in 0..runs {
        let (a, b) = (rng.uniform(-3.0, 0.0), rng.uniform(-3.0, 0.0));
        let (ds, ds_max) = (10f64.powf(a.min(b)), 10f64.powf(a.max(b)));
        let max_angle = rng.uniform(0.05, 1.0);
        let s = ContinuationSettings { p_min: range.0, p_max: range.1, ds, ds_max, max_angle, max_steps: 100_000, ..Default::default() };
        let what = format!("{name} run {run}: ds = {ds:.4e}, ds_max = {ds_max:.4e}, max_angle = {max_angle:.3}");
        let br = match continuation(pr, x0, p0, s) {
            Ok(br) => br,
            Err(_) => {
                flagged += 1;
                continue;
            }
        };
        let ended_early = !matches!(br.stop_reason, StopReason::ParameterBound);
        let unverified = ended_early || !br.warnings.is_empty() || br.bifurcations.iter().any(|f| !f.located);
        // never an invented point: each reported one is an expected one
        let mut matched = vec![false; expected.len()];
        for f in &br.bifurcations {
            let k = expected.iter().position(|e| {
                e.0 == f.kind && (f.p - e.1).abs() <= 1e-6 * scale && e.2.iter().zip(f.x.iter()).all(|(xe, xf)| (xe - xf).abs() <= 1e-6 * scale)
            });
            let Some(k) = k else { panic!("{what}: invented {:?} at p = {}, x = {:?}", f.kind, f.p, f.x.as_slice()) };
            assert!(!matched[k], "{what}: {:?} at p = {} reported twice", f.kind, f.p);
            matched[k] = true;
            if f.located {
                let dx = expected[k].2.iter().zip(f.x.iter()).map(|(xe, xf)| (xe - xf).abs()).fold(0.0, f64::max);
                let dp = (f.p - expected[k].1).abs();
                assert!(dp <= 1e-8 * scale && dx <= 1e-8 * scale, "{what}: {:?} located but off by dp = {dp:e}, dx = {dx:e}", f.kind);
            }
        }
        if unverified {
            flagged += 1;
        } else {
            // never a silent miss (points outside the range are genuine but optional)
            let inside = |e: &Expected| e.1 >= range.0 && e.1 <= range.1;
            assert!(expected.iter().zip(&matched).all(|(e, &m)| m || !inside(e)), "{what}: missed {:?}", expected.iter().zip(&matched).filter(|(_, m)| !**m).map(|(e, _)| (e.0, e.1)).collect::<Vec<_>>());
        }
    }
    println!("{name}: {runs} random settings, {flagged} flagged (typed error / warning / unlocated)");
    flagged
}

#[test]
fn randomised_settings_never_miss_or_invent() {
    let mut rng = Rng::new(0x5eed_9);
    let runs = 200;
    let mut flagged = 0;
    let (pf, xf) = (2.0 / (3.0 * 3f64.sqrt()), 1.0 / 3f64.sqrt());
    flagged += stress("cusp", &Cusp, &Vector1::new(-1.5), -1.0, (-1.0, 1.0), &[(BifurcationKind::Fold, pf, vec![-xf]), (BifurcationKind::Fold, -pf, vec![xf])], &mut rng, runs);
    flagged += stress("pitchfork", &Pitchfork, &Vector1::new(0.0), -1.0, (-1.0, 1.0), &[(BifurcationKind::BranchPoint, 0.0, vec![0.0])], &mut rng, runs);
    flagged += stress("transcritical", &Transcritical, &Vector1::new(0.0), -1.0, (-1.0, 1.0), &[(BifurcationKind::BranchPoint, 0.0, vec![0.0])], &mut rng, runs);
    flagged += stress("hopf normal form", &HopfNormal { omega: 1.0, sigma: -1.0 }, &Vector2::zeros(), -1.0, (-1.0, 1.0), &[(BifurcationKind::Hopf, 0.0, vec![0.0, 0.0])], &mut rng, runs);
    let p_bp = (1.0 - 0.96f64.sqrt()) / 2.0;
    flagged += stress("pair collision", &PairCollision, &Vector2::zeros(), -0.5, (-0.6, 0.5), &[(BifurcationKind::Hopf, 0.0, vec![0.0, 0.0]), (BifurcationKind::BranchPoint, p_bp, vec![0.0, 0.0]), (BifurcationKind::BranchPoint, 1.0 - p_bp, vec![0.0, 0.0])], &mut rng, runs);
    flagged += stress("brusselator", &Brusselator { a: 1.0 }, &Vector2::new(1.0, 1.0), 1.0, (0.5, 3.5), &[(BifurcationKind::Hopf, 2.0, vec![1.0, 2.0])], &mut rng, runs);
    // what cannot be verified is the exception
    assert!(flagged <= 6 * runs / 20, "{flagged} of {} runs flagged", 6 * runs);
}

#[test]
fn hopf_test_sign_is_the_sign_of_the_pair_sum_product() {
    use nalgebra::{Complex, DVector};
    use nanoswim::continuation::bialternate::hopf_test_sign;
    // independent: Π_{i<j} (λᵢ + λⱼ) multiplied out in complex arithmetic over
    // all pairs (O(n²)); the function counts negative real factors in O(n log n)
    let direct = |ev: &[Complex<f64>]| -> f64 {
        let mut p = Complex::new(1.0, 0.0);
        for i in 0..ev.len() {
            for j in (i + 1)..ev.len() {
                p *= ev[i] + ev[j];
            }
        }
        p.re
    };
    let mut rng = Rng::new(14);
    let mut seen = [0usize; 2];
    for _ in 0..2000 {
        let mut ev = Vec::new();
        for _ in 0..rng.next_u64() % 7 {
            ev.push(Complex::new(rng.uniform(-3.0, 3.0), 0.0));
        }
        for _ in 0..rng.next_u64() % 3 {
            let (re, im) = (rng.uniform(-3.0, 3.0), rng.uniform(0.1, 3.0));
            ev.push(Complex::new(re, im));
            ev.push(Complex::new(re, -im));
        }
        for i in (1..ev.len()).rev() {
            ev.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
        }
        let exact = direct(&ev);
        assert!(exact != 0.0, "{ev:?}");
        let got = hopf_test_sign(&DVector::from_vec(ev.clone()));
        assert_eq!(got, exact.signum(), "{ev:?}: product {exact:e}");
        seen[(exact > 0.0) as usize] += 1;
    }
    // both signs, each often (odd and even numbers of negative factors)
    assert!(seen[0] > 300 && seen[1] > 300, "{seen:?}");
    // a factor that is exactly zero counts as positive (the documented
    // convention): λ + λ̄ = 0 for λ = ±2i, μ₁ + μ₂ = 0 for ∓1.5
    let c = |re: f64, im: f64| Complex::new(re, im);
    for (ev, negative) in [
        (vec![c(0.0, 2.0), c(0.0, -2.0)], 0),
        (vec![c(0.0, 2.0), c(-1.0, 0.0), c(0.0, -2.0)], 0),
        (vec![c(-1.5, 0.0), c(1.5, 0.0)], 0),
        // factors 0, −3.5, −0.5
        (vec![c(1.5, 0.0), c(-2.0, 0.0), c(-1.5, 0.0)], 2),
        // real factors 0, −4, −1 and 2 Re λ = −1
        (vec![c(-1.5, 0.0), c(1.5, 0.0), c(-2.5, 0.0), c(-0.5, 1.0), c(-0.5, -1.0)], 3),
    ] {
        let want = if negative % 2 == 1 { -1.0 } else { 1.0 };
        assert_eq!(hopf_test_sign(&DVector::from_vec(ev.clone())), want, "{ev:?}");
    }
}

#[test]
fn hopf_test_is_the_product_of_pair_sums() {
    use nalgebra::{Complex, DMatrix, DVector};
    use nanoswim::continuation::bialternate::{bialternate_2a, hopf_test, BIALTERNATE_MAX_N};
    // independent: A = T D T⁻¹ with chosen eigenvalues (D block diagonal,
    // a ± ib as [[a, −b], [b, a]]), against Π_{i<j} (λᵢ + λⱼ) multiplied out
    // in complex arithmetic; both paths of `hopf_test` (the LU of the
    // bialternate matrix for n ≤ 12, the eigenvalues above)
    let mut rng = Rng::new(1406);
    for n in [2, 3, 4, 5, 7, BIALTERNATE_MAX_N, BIALTERNATE_MAX_N + 1, 15] {
        for _ in 0..3 {
            let (d, ev) = loop {
                let mut d = DMatrix::<f64>::zeros(n, n);
                let mut ev = Vec::new();
                while ev.len() < n {
                    let k = ev.len();
                    if k + 1 < n && rng.uniform(0.0, 1.0) < 0.5 {
                        let (a, b) = (rng.uniform(-2.0, 2.0), rng.uniform(0.3, 2.0));
                        d[(k, k)] = a;
                        d[(k, k + 1)] = -b;
                        d[(k + 1, k)] = b;
                        d[(k + 1, k + 1)] = a;
                        ev.extend([Complex::new(a, b), Complex::new(a, -b)]);
                    } else {
                        d[(k, k)] = rng.uniform(-2.0, 2.0);
                        ev.push(Complex::new(d[(k, k)], 0.0));
                    }
                }
                // keep every factor away from 0 so that its relative rounding stays small
                let far = (0..n).all(|i| ((i + 1)..n).all(|j| (ev[i] + ev[j]).norm() > 0.1));
                if far {
                    break (d, ev);
                }
            };
            let mut p = Complex::new(1.0, 0.0);
            for i in 0..n {
                for j in (i + 1)..n {
                    p *= ev[i] + ev[j];
                }
            }
            assert!(p.im.abs() <= 1e-12 * p.norm());
            let t = DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 } else { 0.3 * rng.uniform(-1.0, 1.0) / n as f64 });
            let a = &t * &d * t.clone().try_inverse().unwrap();
            let (s, l) = hopf_test(&a, &DVector::from_vec(ev.clone()));
            assert_eq!(s, p.re.signum(), "n = {n}");
            // ln|φ_H| to 1e-9 relative in φ_H
            assert!((l - p.re.abs().ln()).abs() < 1e-9, "n = {n}: {l} vs {}", p.re.abs().ln());
            if n > BIALTERNATE_MAX_N {
                // the bialternate matrix beyond the LU path, by nalgebra's determinant
                let det = bialternate_2a(&a).determinant();
                assert!((det - p.re).abs() < 1e-9 * p.re.abs(), "n = {n}: {det} vs {}", p.re);
            }
        }
    }
}

/// `x' = T B(p) T⁻¹ x` with `B = diag([[a(p), −1], [1, a(p)]], [[−1, −W], [W, −1]])`
/// and a fixed mixing matrix `T`: eigenvalues `a(p) ± i` and `−1 ± iW`
/// exactly, on the trivial branch `x = 0`. With `W` large the rounding of
/// `f_x` (about `ε W`) hides a weak pair's real part.
struct MixedPairs {
    w: f64,
    /// `a(p) = a0 + a1 p + a2 sin(5p)`.
    a: (f64, f64, f64),
    t: nalgebra::Matrix4<f64>,
    ti: nalgebra::Matrix4<f64>,
}

impl MixedPairs {
    fn new(w: f64, a: (f64, f64, f64)) -> Self {
        let t = nalgebra::Matrix4::new(1.0, 0.3, -0.2, 0.5, 0.1, 1.0, 0.4, -0.3, -0.6, 0.2, 1.0, 0.1, 0.2, -0.5, 0.3, 1.0);
        MixedPairs { w, a, t, ti: t.try_inverse().unwrap() }
    }
}

impl Problem for MixedPairs {
    type N = nalgebra::Const<4>;
    fn dim(&self) -> nalgebra::Const<4> {
        nalgebra::Const::<4>
    }
    fn residual<D: DualScalar>(&self, x: &nalgebra::OVector<D, nalgebra::Const<4>>, p: D) -> nalgebra::OVector<D, nalgebra::Const<4>>
    where
        DefaultAllocator: nalgebra::allocator::Allocator<nalgebra::Const<4>>,
    {
        let mix = |m: &nalgebra::Matrix4<f64>, v: &[D; 4]| -> [D; 4] {
            std::array::from_fn(|i| (0..4).fold(D::from(0.0), |s, j| s + v[j] * m[(i, j)]))
        };
        let y = mix(&self.ti, &[x[0], x[1], x[2], x[3]]);
        let a = p * self.a.1 + (p * 5.0).sin() * self.a.2 + self.a.0;
        let z = [y[0] * a - y[1], y[0] + y[1] * a, -y[2] - y[3] * self.w, y[2] * self.w - y[3]];
        let f = mix(&self.t, &z);
        nalgebra::OVector::<D, nalgebra::Const<4>>::from_fn(|i, _| f[i])
    }
}

#[test]
fn hopf_test_at_the_rounding_level_is_a_precision_warning_not_a_point() {
    let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds: 0.01, ds_max: 0.05, ..Default::default() };
    // Re of the weak pair: -5e-6 + 4e-6 sin 5p < 0 everywhere (exact): no
    // Hopf point exists; the rounding of f_x (eps W ~ 2e-6) flips the sign
    // of its computed real part
    let pr = MixedPairs::new(1e10, (-5e-6, 0.0, 4e-6));
    let b = continuation(&pr, &nalgebra::Vector4::zeros(), -1.0, s.clone()).unwrap();
    assert_eq!(b.stop_reason, StopReason::ParameterBound);
    let flips = b.points.windows(2).filter(|w| {
        let sign = |pt: &Point<nalgebra::Const<4>>| nanoswim::continuation::bialternate::hopf_test_sign(pt.stability.as_ref().unwrap().eigenvalues().unwrap());
        sign(&w[0]) != sign(&w[1])
    });
    let flips = flips.count();
    println!("W = 1e10: {} points, {flips} sign flips of the Hopf test, {} warnings", b.points.len(), b.warnings.len());
    assert!(flips > 0, "the computed sign never flipped: the problem does not test the rounding level");
    assert!(b.bifurcations.iter().all(|f| f.kind != BifurcationKind::Hopf), "invented Hopf: {:?}", b.bifurcations.iter().map(|f| f.p).collect::<Vec<_>>());
    // every flip is said: a precision warning on the step
    let precision = b.warnings.iter().filter(|w| matches!(w, BranchWarning::Precision { kind: BifurcationKind::Hopf, .. })).count();
    assert!(precision >= 1 && b.warnings.iter().all(|w| matches!(w, BranchWarning::Precision { .. })), "{:?}", b.warnings);
    assert!(b.points.iter().all(|pt| pt.stability.as_ref().unwrap().n_unstable == 0));
    // a resolvable pair, Re = 1e-2 p: the Hopf at p = 0 with frequency 1 is
    // located by its defining system
    let pr = MixedPairs::new(1e3, (0.0, 1e-2, 0.0));
    let b = continuation(&pr, &nalgebra::Vector4::zeros(), -1.0, s).unwrap();
    let hopf: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Hopf).collect();
    assert_eq!(hopf.len(), 1, "{:?} {:?}", b.bifurcations, b.warnings);
    assert!(hopf[0].located && hopf[0].p.abs() <= 1e-6, "{:?}", hopf[0].p);
    assert!((hopf[0].hopf.unwrap().omega - 1.0).abs() <= 1e-6);
    assert!(b.warnings.is_empty(), "{:?}", b.warnings);
}

#[test]
fn hopf_newton_converges_beside_a_fast_pair() {
    // W = 1e6: the rounding of f_x q is eps W, so the updates of omega and p
    // stall at eps W over the pair's sensitivities (about 1e-10 and 1e-8),
    // far above the update tolerance 1e-12: Newton on the defining system
    // did not converge and the engine reported the Hopf point unlocated.
    // The exact Hopf point: p = 0, x = 0, omega = 1; the limit set by the
    // rounding of f_x is eps W / (dRe/dp) in p and eps W in omega, times the
    // mixing's condition number
    for (w, a1) in [(1e6, 1e-2), (1e6, 1.0), (1e8, 1.0)] {
        let pr = MixedPairs::new(w, (0.0, a1, 0.0));
        // the rounding floor: eps W in omega, eps W / a1 in p (measured: up
        // to 5 and 7 times that)
        let (floor_w, floor_p) = (16.0 * f64::EPSILON * w, 16.0 * f64::EPSILON * w / a1);
        let h = locate_hopf(&pr, &nalgebra::Vector4::new(1e-3, -1e-3, 0.0, 0.0), 0.01, 0.99, &HopfSettings::default()).unwrap();
        println!("W {w:e}, a1 {a1}: p {:e}, omega - 1 = {:e}, {} iterations, accuracy {:e}", h.p, h.omega - 1.0, h.iterations, h.accuracy);
        assert!((h.omega - 1.0).abs() <= floor_w, "W {w:e}: {}", h.omega);
        // the accuracy it states bounds the error and is of the floor's size
        assert!(h.p.abs() <= h.accuracy && h.accuracy <= 8.0 * floor_p, "W {w:e}: {h:?}");
        assert!(h.x.amax() <= floor_w, "W {w:e}: {h:?}");
        // and the engine's Hopf point is located, with an accuracy that bounds its error
        let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds: 0.01, ds_max: 0.05, ..Default::default() };
        let b = continuation(&pr, &nalgebra::Vector4::zeros(), -1.0, s).unwrap();
        let hopf: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Hopf).collect();
        assert_eq!(hopf.len(), 1, "W {w:e}: {:?} {:?}", b.bifurcations, b.warnings);
        let f = hopf[0];
        println!("  engine: p {:e}, omega - 1 = {:e}, accuracy {:?}", f.p, f.hopf.unwrap().omega - 1.0, f.accuracy);
        assert!(f.located, "W {w:e}: {f:?}");
        assert!(f.p.abs() <= f.accuracy.p && f.accuracy.p <= 8.0 * floor_p, "W {w:e}: {f:?}");
        assert!((f.hopf.unwrap().omega - 1.0).abs() <= floor_w, "W {w:e}: {f:?}");
        assert_eq!((f.unstable_before, f.unstable_after), (Some(0), Some(2)));
    }
}


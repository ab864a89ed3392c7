//! The engine's convergence, location accuracy, jump guard, step control,
//! parameter bounds and requested values, each against an independent value.

use nalgebra::{allocator::Allocator, Const, DVector, DefaultAllocator, OVector, Vector1};
use nanoswim::continuation::*;

use crate::common;
use common::problems::Bratu;


/// `s · (p + x − x³)`: the cusp normal form scaled by `s`, with state
/// weight `w` (norm `‖(x, p)‖² = w x² + θ² p²`).
struct ScaledCusp(f64, f64);
impl Problem for ScaledCusp {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new((p + x[0] - x[0] * x[0] * x[0]) * self.0)
    }
    fn state_weights(&self) -> Option<OVector<f64, Const<1>>> {
        Some(Vector1::new(self.1))
    }
}

#[test]
fn scaled_problem_gives_the_same_points() {
    let run = |s: f64| {
        let set = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds: 0.01, ds_max: 0.05, ..Default::default() };
        continuation(&ScaledCusp(s, 1.0), &Vector1::new(-1.5), -1.0, set).unwrap()
    };
    let reference = run(1.0);
    assert_eq!(reference.stop_reason, StopReason::ParameterBound);
    let pf = 2.0 / (3.0 * 3f64.sqrt());
    for s in [1e-12, 1e-6, 1.0, 1e6, 1e12] {
        let b = run(s);
        assert_eq!(b.stop_reason, StopReason::ParameterBound, "s = {s:e}");
        assert_eq!(b.points.len(), reference.points.len(), "s = {s:e}");
        for (a, r) in b.points.iter().zip(&reference.points) {
            // on the curve p = x³ − x (to round-off of its terms)
            assert!((a.p + a.x[0] - a.x[0].powi(3)).abs() <= 1e-12 * (1.0 + a.x[0].abs().powi(3)), "s = {s:e}: {a:?}");
            assert!((a.x[0] - r.x[0]).abs() <= 1e-10 * (1.0 + r.x[0].abs()), "s = {s:e}");
            assert!((a.p - r.p).abs() <= 1e-10 * (1.0 + r.p.abs()), "s = {s:e}");
            // f_x = s (1 − 3x²): unstable exactly for |x| < 1/√3
            let unstable = usize::from(a.x[0].abs() < 1.0 / 3f64.sqrt());
            assert_eq!(a.stability.as_ref().unwrap().n_unstable, unstable, "s = {s:e}: {a:?}");
        }
        assert!(b.warnings.is_empty(), "s = {s:e}: {:?}", b.warnings);
        let folds: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Fold).collect();
        assert_eq!(folds.len(), 2, "s = {s:e}");
        assert!((folds[0].p - pf).abs() < 1e-10 && (folds[1].p + pf).abs() < 1e-10, "s = {s:e}");
        // stable lower sheet -> unstable middle -> stable upper sheet
        let counts: Vec<_> = folds.iter().map(|f| (f.unstable_before, f.unstable_after)).collect();
        assert_eq!(counts, [(Some(0), Some(1)), (Some(1), Some(0))], "s = {s:e}");
    }
}

/// The fold of the discrete Bratu problem by shooting, independent of the
/// engine: with `u₀ = 0`, `u₁ = a` the recurrence
/// `u_{i+1} = 2uᵢ − u_{i−1} − h² λ e^{uᵢ}` gives `u_{n+1}(a, λ)`, decreasing in
/// `λ`; `λ(a)` solves `u_{n+1} = 0` (bisection) and the fold is `max_a λ(a)`
/// (golden section).
fn bratu_fold_by_shooting(n: usize) -> f64 {
    let h2 = 1.0 / ((n + 1) as f64).powi(2);
    let end = |a: f64, lam: f64| {
        let (mut um, mut u) = (0.0f64, a);
        for _ in 1..=n {
            let un = 2.0 * u - um - h2 * lam * u.exp();
            um = u;
            u = un;
        }
        u
    };
    let lambda_of = |a: f64| {
        let (mut lo, mut hi) = (0.0, 10.0);
        assert!(end(a, lo) > 0.0 && end(a, hi) < 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if end(a, mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    let h = 1.0 / (n + 1) as f64;
    let (mut lo, mut hi) = (1.0 * h, 10.0 * h);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..120 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if lambda_of(c) > lambda_of(d) {
            hi = d;
        } else {
            lo = c;
        }
    }
    lambda_of(0.5 * (lo + hi))
}

#[test]
fn bratu_400_reaches_its_fold() {
    let n = 400;
    let exact = bratu_fold_by_shooting(n);
    // the continuum fold 3.513830719... is approached at second order in
    // h = 1/(n+1): the error is about 1.8 h² (1.1e-5 here)
    let h = 1.0 / (n + 1) as f64;
    assert!(((3.513830719125162 - exact) / (h * h) - 1.8).abs() < 0.1, "{exact}");
    let s = ContinuationSettings {
        p_min: -0.1,
        p_max: 4.0,
        ds: 0.1,
        ds_max: 0.4,
        max_steps: 200,
        detect: Detection { stability: false, fold: true, branch_point: false, hopf: false },
        ..Default::default()
    };
    let pr = Bratu { n };
    let cont = Continuation::new(&pr, &DVector::zeros(n), 0.0, s).unwrap();
    let mut fold = None;
    for pt in cont {
        let pt = pt.unwrap();
        if let Some(f) = pt.bifurcations.iter().find(|b| b.kind == BifurcationKind::Fold) {
            fold = Some(f.clone());
            break;
        }
    }
    let fold = fold.expect("the continuation reaches the fold");
    println!("bratu n = {n}: fold {} (shooting {exact}), diff {:e}", fold.p, fold.p - exact);
    assert!(fold.located);
    assert!((fold.p - exact).abs() < 1e-9 * exact, "{} vs {exact}", fold.p);
}

#[test]
fn swimmer_helical_branch_reaches_omega_1000() {
    use nanoswim::analysis::{bifurcation_diagram, DiagramSettings};
    use nanoswim::model::{ModelVariant, Params, Swimmer};
    // |f_x| grows like omega²/25 on the helical branch: an absolute residual
    // test stopped this run at omega = 405.6 (step collapse)
    let sw = Swimmer::new(Params::paper_simplified(1.0, 0.1).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let s = DiagramSettings { omega_max: 1000.0, ..Default::default() };
    let d = bifurcation_diagram(&sw, &s).unwrap();
    let stable = d.stable_helical().expect("a stable helical branch");
    assert_eq!(stable.branch.stop, StopReason::ParameterBound);
    assert!(d.search_limit > 999.0, "{}", d.search_limit);
}

/// `x' = −x³ − p x`: the branch `x² = −p` has a fold at `(0, 0)` that is also
/// the branch point with `x = 0` (a degenerate fold).
struct PitchforkFold;
impl Problem for PitchforkFold {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(-(x[0] * x[0] * x[0]) - p * x[0])
    }
}

#[test]
fn degenerate_fold_is_located_or_says_how_well() {
    for ds in [0.5, 0.6, 0.8, 1.0] {
        let s = ContinuationSettings { p_min: -1.5, p_max: 1.0, ds, ds_max: ds.max(0.5), ..Default::default() };
        let b = continuation(&PitchforkFold, &Vector1::new(1.0), -1.0, s).unwrap();
        let folds: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Fold).collect();
        assert_eq!(folds.len(), 1, "ds = {ds}: {:?}", b.bifurcations);
        let f = folds[0];
        // exact fold at (0, 0)
        let (ex, ep) = (f.x[0].abs(), f.p.abs());
        println!("ds = {ds}: fold off by dx = {:e}, dp = {:e}, located {}, accuracy {:?}", f.x[0], f.p, f.located, f.accuracy);
        if f.located {
            assert!(ex <= 1e-8 && ep <= 1e-8, "ds = {ds}: {f:?}");
        } else {
            // not located: the accuracy it reports bounds the actual error
            assert!(ex <= f.accuracy.x && ep <= f.accuracy.p.max(1e-15), "ds = {ds}: {f:?}");
        }
    }
}

#[test]
fn fold_newton_locates_from_a_coarse_bracket() {
    // the cusp with state weight 4: folds at x = ∓1/√3, p = ±2/(3√3), where
    // the unit tangent in the norm 4 x² + θ² p² is (1/2, 0) along increasing
    // x. A coarse bracket (location_tol 1e-3 in arclength): the fold is located
    // by Newton on the fold system, not by the bracket
    let (xf, pf) = (1.0 / 3f64.sqrt(), 2.0 / (3.0 * 3f64.sqrt()));
    for ds in [0.05, 0.1, 0.2] {
        let s = ContinuationSettings { p_min: -2.0, p_max: 1.0, ds, ds_max: ds, location_tol: 1e-3, ..Default::default() };
        let b = continuation(&ScaledCusp(1.0, 4.0), &Vector1::new(-1.5), -1.875, s).unwrap();
        let folds: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Fold).collect();
        assert_eq!(folds.len(), 2, "ds = {ds}: {:?}", b.bifurcations);
        for (f, (x, p)) in folds.iter().zip([(-xf, pf), (xf, -pf)]) {
            println!("ds = {ds}: fold off by dx = {:e}, dp = {:e}, located {}, accuracy {:?}, location_error {:e}", f.x[0] - x, f.p - p, f.located, f.accuracy, f.location_error);
            assert!(f.located, "ds = {ds}: {f:?}");
            assert!((f.p - p).abs() <= 1e-13 * pf && (f.x[0] - x).abs() <= 1e-10 * xf, "ds = {ds}: {f:?}");
            // the error bound it reports holds (to the rounding of x and p)
            let ulp = 4.0 * f64::EPSILON;
            assert!((f.x[0] - x).abs() <= f.accuracy.x + ulp * x.abs() && (f.p - p).abs() <= f.accuracy.p + ulp * p.abs(), "ds = {ds}: {f:?}");
            // the tangent there: the null vector of f_x, unit in the weighted
            // norm, along the direction of travel (x increasing)
            assert!((f.tangent_x[0] - 0.5).abs() <= 1e-12 && f.tangent_p == 0.0, "ds = {ds}: {f:?}");
        }
    }
}

#[test]
fn nothing_is_reported_outside_the_parameter_bounds() {
    // the cusp's fold at p = 2/(3√3) = 0.3849 lies past p_max = 0.38: the
    // last step crosses both, and the fold must not be reported
    let pf = 2.0 / (3.0 * 3f64.sqrt());
    for ds in [0.05, 0.1, 0.2] {
        let s = ContinuationSettings { p_min: -1.0, p_max: 0.38, ds, ds_max: ds, ..Default::default() };
        let b = continuation(&ScaledCusp(1.0, 1.0), &Vector1::new(-1.5), -1.0, s).unwrap();
        assert!(b.bifurcations.iter().all(|f| f.p >= -1.0 && f.p <= 0.38), "ds = {ds}: {:?}", b.bifurcations);
        // with the bound just past it, the same fold is found and located
        let s = ContinuationSettings { p_min: -1.0, p_max: 0.39, ds, ds_max: ds, ..Default::default() };
        let b = continuation(&ScaledCusp(1.0, 1.0), &Vector1::new(-1.5), -1.0, s).unwrap();
        let f = b.bifurcations.iter().find(|f| f.kind == BifurcationKind::Fold).expect("fold");
        assert!(f.located && (f.p - pf).abs() < 1e-12, "ds = {ds}: {f:?}");
        assert!(f.accuracy.p <= 1e-10 && f.accuracy.x <= 1e-10, "{:?}", f.accuracy);
    }
}

/// Two parallel branches `x = sin p` and `x = sin p + g` (`g` the field):
/// `f = (x − sin p)(x − sin p − g)`, regular on both (`f_x = ∓g`), with
/// the same tangent at every `p`, so the tangent-angle test cannot tell them apart.
struct ParallelBranches(f64);
impl Problem for ParallelBranches {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        let d = x[0] - p.sin();
        OVector::<D, Const<1>>::new(d * (d - self.0))
    }
}

#[test]
fn large_steps_do_not_jump_to_a_nearby_branch() {
    for ds in [0.3, 0.6, 1.0, 1.5] {
        let s = ContinuationSettings { p_min: -10.0, p_max: 10.0, ds, ds_max: ds, max_steps: 400, detect: Detection { stability: false, fold: true, branch_point: true, hopf: false }, ..Default::default() };
        let b = continuation(&ParallelBranches(0.3), &Vector1::new(0.0), 0.0, s).unwrap();
        assert_eq!(b.stop_reason, StopReason::ParameterBound, "ds = {ds}");
        for pt in &b.points {
            assert!((pt.x[0] - pt.p.sin()).abs() < 1e-9, "ds = {ds}: jumped to x - sin p = {}", pt.x[0] - pt.p.sin());
        }
        assert!(b.bifurcations.is_empty(), "ds = {ds}: {:?}", b.bifurcations);
    }
}

#[test]
fn jump_onto_a_nearly_parallel_neighbour_is_rejected() {
    // branches x = sin p and x = sin p + 0.01 (gap/step 0.03 at ds = 0.3):
    // the predictor's distance from the branch (kappa ds²/2) reaches half the
    // gap, and a corrector from there lands on the neighbour; the secant still
    // lies between the tangents (the angle guard passes it), but the
    // branch-point test jumps instead of crossing zero
    for ds in [0.3, 0.2, 0.1] {
        let set = ContinuationSettings { p_min: -0.1, p_max: 6.4, ds, ds_max: ds, max_steps: 400, ..Default::default() };
        let b = continuation(&ParallelBranches(0.01), &Vector1::new(0.0), 0.0, set).unwrap();
        println!("ds {ds}: {} points", b.points.len());
        assert_eq!(b.stop_reason, StopReason::ParameterBound, "ds = {ds}");
        for pt in &b.points {
            // on x = sin p (closed form), to the corrector's tolerance
            assert!((pt.x[0] - pt.p.sin()).abs() <= 1e-9, "ds = {ds}: at p = {} x - sin p = {:e}", pt.p, pt.x[0] - pt.p.sin());
        }
        assert!(b.bifurcations.is_empty() && b.warnings.is_empty(), "ds = {ds}: {:?} {:?}", b.bifurcations, b.warnings);
    }
}

/// `s · f` for any problem `f`: the same equilibria, eigenvalues `s λ`.
struct Scaled<P>(f64, P);
impl<P: Problem<N = Const<2>>> Problem for Scaled<P> {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, p: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        self.1.residual(x, p).map(|v| v * self.0)
    }
}

#[test]
fn hopf_points_of_a_scaled_problem_are_found_at_every_scale() {
    use common::problems::{Brusselator, HopfNormal};
    // the non-real test is relative to the spectrum's own scale: with an
    // absolute 1e-9 the pair s (±i) of s = 1e-12 counted as real, and no
    // Hopf point was reported
    for k in -12..=12 {
        let s = 10f64.powi(k);
        // Brusselator A = 1: equilibrium (1, B), Hopf at B = 2 with frequency s
        let set = ContinuationSettings { p_min: 1.5, p_max: 2.5, ds: 0.01, ds_max: 0.05, ..Default::default() };
        let b = continuation(&Scaled(s, Brusselator { a: 1.0 }), &nalgebra::Vector2::new(1.0, 1.5), 1.5, set).unwrap();
        let hopf: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Hopf).collect();
        assert_eq!(hopf.len(), 1, "s = {s:e}: {:?} {:?}", b.bifurcations, b.warnings);
        let h = hopf[0];
        assert!(h.located && (h.p - 2.0).abs() <= 1e-10 * 2.0 && (h.x[0] - 1.0).abs() <= 1e-10 && (h.x[1] - 2.0).abs() <= 1e-10 * 2.0, "s = {s:e}: {h:?}");
        assert!((h.hopf.unwrap().omega / s - 1.0).abs() <= 1e-10, "s = {s:e}: {:?}", h.hopf);
        assert_eq!((h.unstable_before, h.unstable_after), (Some(0), Some(2)), "s = {s:e}");
        assert!(b.warnings.is_empty(), "s = {s:e}: {:?}", b.warnings);
        // normal form with frequency 2 and sigma = -0.5: l1 = 2 sigma / w = -0.5
        // for every s (Kuznetsov's l1 is invariant under a rescaling of time)
        let set = ContinuationSettings { p_min: -0.5, p_max: 0.5, ds: 0.01, ds_max: 0.05, ..Default::default() };
        let b = continuation(&Scaled(s, HopfNormal { omega: 2.0, sigma: -0.5 }), &nalgebra::Vector2::zeros(), -0.5, set).unwrap();
        let hopf: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Hopf).collect();
        assert_eq!(hopf.len(), 1, "s = {s:e}: {:?} {:?}", b.bifurcations, b.warnings);
        let h = hopf[0];
        let info = h.hopf.unwrap();
        assert!(h.located && h.p.abs() <= 1e-10, "s = {s:e}: {h:?}");
        assert!((info.omega / (2.0 * s) - 1.0).abs() <= 1e-10, "s = {s:e}: {info:?}");
        assert!((info.l1.unwrap() + 0.5).abs() <= 1e-9, "s = {s:e}: {info:?}");
        assert!(b.warnings.is_empty(), "s = {s:e}: {:?}", b.warnings);
    }
}

#[test]
fn degenerate_fold_accuracy_bounds_its_error() {
    // x' = −x³ − p x: the fold of x² = −p at (0, 0) is also a branch point,
    // so Newton on the fold system converges only linearly and overshoots
    // now and then; a single small update once reported x = −6.0e-11 with
    // accuracy 5.0e-13. The exact point is (0, 0): the reported accuracy
    // must bound the actual error (to the rounding of x and p) at every ds.
    for ds in [0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0] {
        let s = ContinuationSettings { p_min: -1.5, p_max: 1.0, ds, ds_max: ds.max(0.5), ..Default::default() };
        let b = continuation(&PitchforkFold, &Vector1::new(1.0), -1.0, s).unwrap();
        let folds: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Fold).collect();
        assert_eq!(folds.len(), 1, "ds = {ds}: {:?}", b.bifurcations);
        let f = folds[0];
        println!("ds = {ds}: fold at x = {:e}, p = {:e}, located {}, accuracy {:?}", f.x[0], f.p, f.located, f.accuracy);
        let ulp = 4.0 * f64::MIN_POSITIVE;
        assert!(f.x[0].abs() <= f.accuracy.x + ulp && f.p.abs() <= f.accuracy.p + ulp, "ds = {ds}: {f:?}");
        // and the point is close: the error bound is not vacuous
        assert!(f.accuracy.x <= 1e-8 && f.accuracy.p <= 1e-12, "ds = {ds}: {f:?}");
    }
}

//! Two-parameter continuation on textbook normal forms with exact curves:
//! the cusp, the Brusselator's Hopf curve, Bogdanov–Takens and Bautin.

use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector1, Vector2};
use nanoswim::continuation::codim2::*;
use nanoswim::continuation::{continuation, BifurcationKind, ContinuationSettings, Direction, DualScalar};

/// x' = mu + lambda x - x^3, p1 = mu, p2 = lambda.
struct Cusp;
impl Problem2 for Cusp {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<1>>, mu: D, lambda: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(mu + lambda * x[0] - x[0] * x[0] * x[0])
    }
}

/// Brusselator x' = A - (B + 1) x + x^2 y, y' = B x - x^2 y; p1 = B, p2 = A.
struct Brusselator;
impl Problem2 for Brusselator {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<2>>, b: D, a: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let (u, v) = (x[0], x[1]);
        Vector2::new(a - (b + 1.0) * u + u * u * v, b * u - u * u * v)
    }
}

/// Bogdanov–Takens normal form x' = y, y' = b1 + b2 x + x^2 + s x y; p1 = b1, p2 = b2.
struct Bt {
    s: f64,
}
impl Problem2 for Bt {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<2>>, b1: D, b2: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let (u, v) = (x[0], x[1]);
        Vector2::new(v, b1 + b2 * u + u * u + u * v * self.s)
    }
}

/// Bautin normal form z' = (mu + i) z + l z |z|^2 - z |z|^4 in real coordinates; p1 = mu, p2 = l
/// (in polar form r' = mu r + l r^3 - r^5, theta' = 1).
pub(crate) struct Bautin;
impl Problem2 for Bautin {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<2>>, mu: D, l: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let (u, v) = (x[0], x[1]);
        let r2 = u * u + v * v;
        let g = mu + l * r2 - r2 * r2;
        Vector2::new(g * u - v, u + g * v)
    }
}

fn settings(p_min: f64, p_max: f64, dir: Direction) -> CurveSettings {
    let mut s = CurveSettings::default();
    s.continuation.p_min = p_min;
    s.continuation.p_max = p_max;
    s.continuation.direction = dir;
    s.continuation.ds_max = 0.05;
    s
}

#[test]
fn cusp_fold_curve_and_cusp_point() {
    // fold at lambda = 3 (x = 1, mu = -2), continued down through the cusp and back up
    let start = CurveStart { x: Vector1::new(1.0), p1: -2.0, p2: 3.0, omega: 0.0 };
    let curve = continue_curve(&Cusp, CurveKind::Fold, &start, &settings(-1.0, 3.5, Direction::Backward), false).unwrap();
    assert_eq!(curve.stop, CurveStop::P2Bound);
    assert!(curve.points.len() > 20);
    for p in &curve.points {
        let (x, mu, lambda) = (p.x[0], p.p1, p.p2);
        // fold curve: lambda = 3 x^2, mu = -2 x^3, i.e. mu = -+2 (lambda/3)^{3/2}
        assert!((lambda - 3.0 * x * x).abs() <= 1e-9 * (1.0 + lambda.abs()), "{x} {lambda}");
        let exact = -x.signum() * 2.0 * (lambda.max(0.0) / 3.0).powf(1.5);
        assert!((mu - exact).abs() <= 1e-9 * (1.0 + mu.abs()), "mu {mu} vs {exact}");
    }
    // both branches are visited: x > 0 first, x < 0 after the cusp
    assert!(curve.points.first().unwrap().x[0] > 0.9 && curve.points.last().unwrap().x[0] < -0.9);
    let cusps: Vec<_> = curve.special.iter().filter(|c| c.kind == Codim2Kind::Cusp).collect();
    assert_eq!(cusps.len(), 1);
    let c = &cusps[0];
    assert!(c.located);
    assert!(c.point.p1.abs() < 1e-10 && c.point.p2.abs() < 1e-10 && c.point.x[0].abs() < 1e-8, "{:?}", c.point);
    // no Bogdanov-Takens point on a scalar fold curve
    assert!(curve.special.iter().all(|c| c.kind == Codim2Kind::Cusp));
}

#[test]
fn cusp_requested_values() {
    let start = CurveStart { x: Vector1::new(1.0), p1: -2.0, p2: 3.0, omega: 0.0 };
    let mut s = settings(0.1, 3.5, Direction::Backward);
    s.at_p2 = vec![2.0, 0.75];
    let curve = continue_curve(&Cusp, CurveKind::Fold, &start, &s, false).unwrap();
    assert_eq!(curve.at.len(), 2);
    for (p, lam) in curve.at.iter().zip([2.0, 0.75]) {
        assert!((p.p2 - lam).abs() <= 1e-12 * lam, "{} vs {lam}", p.p2);
        let mu = -2.0 * (lam / 3.0f64).powf(1.5);
        assert!((p.p1 - mu).abs() <= 1e-9, "{} vs {mu}", p.p1);
    }
}

#[test]
fn brusselator_hopf_curve() {
    // one-parameter run in B at A = 1 finds the Hopf point B = 2 with omega = 1
    let frozen = Freeze::first(&Brusselator, 1.0);
    let cs = ContinuationSettings { p_min: 1.0, p_max: 3.0, ..Default::default() };
    let branch = continuation(&frozen, &Vector2::new(1.0, 1.0), 1.0, cs).unwrap();
    let hopf = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::Hopf).expect("Hopf at B = 2");
    assert!((hopf.p - 2.0).abs() < 1e-8);
    let start = CurveStart::from_bifurcation(hopf, 1.0);
    let mut s = settings(0.3, 3.0, Direction::Forward);
    s.at_p2 = vec![2.5];
    let curve = continue_curve(&Brusselator, CurveKind::Hopf, &start, &s, true).unwrap();
    assert!(curve.points.len() > 20);
    let (amin, amax) = curve.points.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), p| (lo.min(p.p2), hi.max(p.p2)));
    assert!(amin < 0.31 && amax > 2.99, "{amin} {amax}");
    for p in curve.points.iter().chain(curve.at.iter()) {
        let (a, b, w) = (p.p2, p.p1, p.omega.unwrap());
        // B = 1 + A^2, omega = A, equilibrium (A, B/A)
        assert!((b - (1.0 + a * a)).abs() <= 1e-9 * b, "A {a} B {b}");
        assert!((w - a).abs() <= 1e-9 * a, "omega {w} vs A {a}");
        assert!((p.x[0] - a).abs() <= 1e-9 * a && (p.x[1] - b / a).abs() <= 1e-9 * b / a);
    }
    assert_eq!(curve.at.len(), 1);
    assert!((curve.at[0].p2 - 2.5).abs() < 1e-12 && (curve.at[0].p1 - 7.25).abs() < 1e-9);
    // the Brusselator's Hopf points are all supercritical: no generalised Hopf point
    assert!(curve.special.is_empty(), "{:?}", curve.special.iter().map(|c| c.kind).collect::<Vec<_>>());
    assert!(curve.points.iter().all(|p| p.l1.unwrap() < 0.0));
}

#[test]
fn bogdanov_takens_fold_and_hopf_curves() {
    for s in [1.0, -1.0] {
        let bt = Bt { s };
        // fold at b2 = 1: x = -1/2, b1 = 1/4
        let start = CurveStart { x: Vector2::new(-0.5, 0.0), p1: 0.25, p2: 1.0, omega: 0.0 };
        let fold = continue_curve(&bt, CurveKind::Fold, &start, &settings(-1.0, 1.5, Direction::Backward), false).unwrap();
        for p in &fold.points {
            assert!((p.p1 - p.p2 * p.p2 / 4.0).abs() <= 1e-10 * (1.0 + p.p1.abs()), "b1 {} b2 {}", p.p1, p.p2);
        }
        let bts: Vec<_> = fold.special.iter().filter(|c| c.kind == Codim2Kind::BogdanovTakens).collect();
        assert_eq!(bts.len(), 1, "s = {s}");
        let b = &bts[0];
        assert!(b.located);
        assert!(b.point.p1.abs() < 1e-8 && b.point.p2.abs() < 1e-8, "BT at ({}, {})", b.point.p1, b.point.p2);
        // the Hopf curve born there: b1 = 0, b2 < 0, omega = sqrt(-b2)
        let (hs, dir) = hopf_start_near_bogdanov_takens(&bt, &b.point, 1e-2, 0.1).unwrap();
        assert!(hs.p2 < 0.0);
        let mut st = settings(-2.0, 0.5, dir);
        st.continuation.p_min = -2.0;
        let hopf = continue_curve(&bt, CurveKind::Hopf, &hs, &st, false).unwrap();
        assert_eq!(hopf.stop, CurveStop::P2Bound, "s = {s}");
        assert!(hopf.points.last().unwrap().p2 < -1.99);
        for p in &hopf.points {
            assert!(p.p1.abs() < 1e-10 && p.p2 < 0.0);
            assert!((p.omega.unwrap() - (-p.p2).sqrt()).abs() <= 1e-9 * (-p.p2).sqrt());
        }
        // and back: the Hopf curve ends at the BT point
        let back = continue_curve(&bt, CurveKind::Hopf, &hs, &settings(-2.0, 0.5, if dir == Direction::Forward { Direction::Backward } else { Direction::Forward }), false).unwrap();
        assert_eq!(back.stop, CurveStop::BogdanovTakens);
        let end = back.points.last().unwrap();
        assert!(end.p1.abs() < 1e-8 && end.p2.abs() < 1e-8 && end.omega.unwrap().abs() < 1e-6, "{end:?}");
    }
}

#[test]
fn bautin_generalized_hopf() {
    // Hopf at mu = 0 for every l; start at l = -1
    let start = CurveStart { x: Vector2::new(0.0, 0.0), p1: 0.0, p2: -1.0, omega: 1.0 };
    let curve = continue_curve(&Bautin, CurveKind::Hopf, &start, &settings(-2.0, 1.0, Direction::Forward), false).unwrap();
    assert_eq!(curve.stop, CurveStop::P2Bound);
    for p in &curve.points {
        assert!(p.p1.abs() < 1e-12 && (p.omega.unwrap() - 1.0).abs() < 1e-12);
    }
    let gh: Vec<_> = curve.special.iter().filter(|c| c.kind == Codim2Kind::GeneralizedHopf).collect();
    assert_eq!(gh.len(), 1);
    assert!(gh[0].located && gh[0].point.p2.abs() < 1e-10, "GH at l = {}", gh[0].point.p2);
    // l1 has the sign of l: supercritical before, subcritical after
    assert!(curve.points.iter().filter(|p| p.p2 < -1e-3).all(|p| p.l1.unwrap() < 0.0));
    assert!(curve.points.iter().filter(|p| p.p2 > 1e-3).all(|p| p.l1.unwrap() > 0.0));
}

#[test]
fn bad_curve_settings_are_typed_errors() {
    let start = CurveStart { x: Vector1::new(1.0), p1: -2.0, p2: 3.0, omega: 0.0 };
    let mut s = CurveSettings::default();
    s.p1_min = 1.0;
    s.p1_max = 0.0;
    assert!(continue_curve(&Cusp, CurveKind::Fold, &start, &s, false).is_err());
    let hs = CurveStart { x: Vector2::new(0.0, 0.0), p1: 0.0, p2: -1.0, omega: 0.0 };
    assert!(continue_curve(&Bautin, CurveKind::Hopf, &hs, &CurveSettings::default(), false).is_err());
    assert!(CurveSystem::symmetric(&Bautin, vec![0], vec![0]).is_err());
}

/// A symmetric problem (a -> -a): s' = p2 - s + a^2, a' = a (p1 - s) - a^3;
/// the invariant subspace a = 0, the tilt block d(a')/da = p1 - s - 3 a^2.
struct Pitch;
impl Problem2 for Pitch {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<2>>, p1: D, p2: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let (s, a) = (x[0], x[1]);
        Vector2::new(p2 - s + a * a + (s * p1).sin() * 0.3, a * (p1 - s) - a * a * a)
    }
}

/// `G`, `G_z`, `G_{p2}` of the closed-form linearisation (`σ_z = −wᴴ A_z v`)
/// against the nested dual-number sweeps through the residual (a different
/// algorithm: `f_x` by `Dual<Dual64>` and the bordered solve in the dual
/// scalar), at points off the curve with borders from a nearby point.
fn closed_form_matches_nested<S: nanoswim::continuation::Problem<N = nalgebra::Dyn>>(sys: &S, z: &[f64], p2: f64) {
    use nanoswim::continuation::derivatives::linearize_sweeps;
    let z = nalgebra::DVector::from_column_slice(z);
    let exact = sys.linearize(&z, p2);
    let nested = linearize_sweeps(sys, &z, p2);
    let scale = nested.fx.amax().max(nested.fp.amax()).max(nested.f.amax());
    assert!(scale > 0.1, "degenerate test point");
    let err = (&exact.f - &nested.f).amax().max((&exact.fx - &nested.fx).amax()).max((&exact.fp - &nested.fp).amax());
    assert!(err <= 1e-12 * scale, "closed form differs by {err:e} (scale {scale})\n{}\n{}", exact.fx, nested.fx);
}

#[test]
fn closed_form_jacobian_of_the_augmented_systems_matches_nested_duals() {
    let cusp = CurveSystem::new(&Cusp, CurveKind::Fold).unwrap();
    assert!(cusp.init_borders(&[0.8, -0.2], 1.9 + 0.01));
    closed_form_matches_nested(&cusp, &[0.7, -0.3], 1.9);
    let bt = Bt { s: -1.0 };
    let fold = CurveSystem::new(&bt, CurveKind::Fold).unwrap();
    assert!(fold.init_borders(&[0.25, 0.1, 0.0], 0.4 + 0.01));
    closed_form_matches_nested(&fold, &[0.3, 0.2, -0.1], 0.4);
    let hopf = CurveSystem::new(&Brusselator, CurveKind::Hopf).unwrap();
    // z = (x, y, omega, B) at A = 1.3, borders from another point
    assert!(hopf.init_borders(&[1.3, 2.0, 1.3, 2.7], 1.3 + 0.01));
    closed_form_matches_nested(&hopf, &[1.2, 2.1, 1.1, 2.6], 1.3);
    let bautin = CurveSystem::new(&Bautin, CurveKind::Hopf).unwrap();
    assert!(bautin.init_borders(&[0.1, -0.3, 1.0, 0.0], 0.3 + 0.01));
    closed_form_matches_nested(&bautin, &[0.2, -0.4, 0.9, 0.05], 0.3);
    let bp = CurveSystem::symmetric(&Pitch, vec![0], vec![1]).unwrap();
    // z = (s, p1): the state off the invariant subspace is a = 0
    assert!(bp.init_borders(&[0.5, 0.5], 0.5 + 0.01));
    closed_form_matches_nested(&bp, &[0.4, 0.8], 0.5);
}

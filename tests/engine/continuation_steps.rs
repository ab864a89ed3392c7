//! Step control (iteration count / contraction and curvature), continuation
//! in `ln p`, and requested parameter values, against closed forms.

use crate::common::problems::{Brusselator, Cusp, Cstr};
use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector1, Vector2};
use nanoswim::continuation::*;

/// `x' = p - x²` on its upper branch `x = sqrt(p)`.
struct Sqrt;
impl Problem for Sqrt {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(p - x[0] * x[0])
    }
}

/// `x' = p / (1 + p) - x`: the saturating branch `x = p / (1 + p)`.
struct Saturation;
impl Problem for Saturation {
    type N = Const<1>;
    fn dim(&self) -> Const<1> {
        Const::<1>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
    where
        DefaultAllocator: Allocator<Const<1>>,
    {
        OVector::<D, Const<1>>::new(p / (p + 1.0) - x[0])
    }
}

const CONTROLS: [StepControl; 2] = [StepControl::Iterations, StepControl::Contraction];
const MAPS: [ParameterMap; 2] = [ParameterMap::Linear, ParameterMap::Log];

#[test]
fn requested_values_are_hit_exactly() {
    let values = vec![0.3, 1.0, 2.0, 3.3, 3.999];
    for map in MAPS {
        for step_control in CONTROLS {
            for direction in [Direction::Forward, Direction::Backward] {
                let (p0, x0) = if direction == Direction::Forward { (0.25, 0.5) } else { (4.0, 2.0) };
                let s = ContinuationSettings {
                    ds: 0.05,
                    ds_max: 0.5,
                    parameter_map: map,
                    step_control,
                    direction,
                    user_values: values.clone(),
                    ..ContinuationSettings::within(0.2, 4.0)
                };
                let br = continuation(&Sqrt, &Vector1::new(x0), p0, s).unwrap();
                assert_eq!(br.stop_reason, StopReason::ParameterBound, "{map:?} {step_control:?} {direction:?}: {:?}", br.points.iter().map(|p| p.p).collect::<Vec<_>>());
                for &v in &values {
                    let at: Vec<_> = br.points.iter().filter(|pt| pt.p == v).collect();
                    assert_eq!(at.len(), 1, "{map:?} {step_control:?} {direction:?}: p = {v} hit {} times", at.len());
                    let x = at[0].x[0];
                    assert!((x - v.sqrt()).abs() <= 1e-12 * v.sqrt(), "{map:?} {step_control:?}: x({v}) = {x} vs {}", v.sqrt());
                    // the tangent there is the branch's: (dx/dp, 1) / norm, dx/dp = 1 / (2 sqrt p)
                    let slope = at[0].tangent_x[0] / at[0].tangent_p;
                    assert!((slope - 0.5 / v.sqrt()).abs() <= 1e-9 * slope.abs(), "{map:?}: slope {slope}");
                }
                // the points stay in continuation order
                let ps: Vec<f64> = br.points.iter().map(|pt| pt.p).collect();
                let sign = direction.sign();
                assert!(ps.windows(2).all(|w| sign * (w[1] - w[0]) > 0.0), "{map:?} {step_control:?}: {ps:?}");
            }
        }
    }
    // a requested value outside the run is not invented, a non-finite one is refused
    let s = ContinuationSettings { user_values: vec![10.0], ..ContinuationSettings::within(0.2, 4.0) };
    let br = continuation(&Sqrt, &Vector1::new(0.5), 0.25, s).unwrap();
    assert!(br.points.iter().all(|pt| pt.p != 10.0));
    let s = ContinuationSettings { user_values: vec![f64::NAN], ..ContinuationSettings::within(0.2, 4.0) };
    assert!(matches!(continuation(&Sqrt, &Vector1::new(0.5), 0.25, s), Err(ContinuationError::InvalidSettings { field: "user_values", .. })));
}

#[test]
fn log_parameter_spans_twelve_decades_in_few_steps() {
    // x = p / (1 + p) from p = 1e-6 to 1e6: 27.6 units of ln p, 2e6 units of p
    let s = |map| ContinuationSettings { ds: 0.1, ds_max: 0.5, parameter_map: map, user_values: vec![1e-3, 1.0, 1e3], ..ContinuationSettings::within(1e-6, 1e6) };
    let br = continuation(&Saturation, &Vector1::new(1e-6 / (1.0 + 1e-6)), 1e-6, s(ParameterMap::Log)).unwrap();
    assert_eq!(br.stop_reason, StopReason::ParameterBound, "{:?}", br.points.iter().map(|p| p.p).collect::<Vec<_>>());
    assert!(br.points.len() < 100, "{} points", br.points.len());
    assert!(br.points.last().unwrap().p > 1e6);
    for pt in &br.points {
        let exact = pt.p / (1.0 + pt.p);
        assert!((pt.x[0] - exact).abs() <= 1e-12 * exact, "p = {}: {} vs {exact}", pt.p, pt.x[0]);
        // the reported tangent is the unit tangent in (x, p): dx/dp = 1/(1+p)²
        let slope = pt.tangent_x[0] / pt.tangent_p;
        assert!((slope * (1.0 + pt.p).powi(2) - 1.0).abs() <= 1e-9, "p = {}: slope {slope}", pt.p);
        assert!((pt.tangent_x[0].powi(2) + pt.tangent_p.powi(2) - 1.0).abs() <= 1e-12);
    }
    // in p itself the same budget ends far short
    let br = continuation(&Saturation, &Vector1::new(1e-6 / (1.0 + 1e-6)), 1e-6, s(ParameterMap::Linear)).unwrap();
    assert_eq!(br.stop_reason, StopReason::MaxSteps);
    assert!(br.points.last().unwrap().p < 1e3);
    // ln p needs p > 0
    let bad = ContinuationSettings { parameter_map: ParameterMap::Log, ..ContinuationSettings::within(-1.0, 1.0) };
    assert!(matches!(continuation(&Saturation, &Vector1::new(0.0), 0.5, bad), Err(ContinuationError::InvalidSettings { field: "p_min", .. })));
    let bad = ContinuationSettings { parameter_map: ParameterMap::Log, ..ContinuationSettings::within(0.0, 1.0) };
    assert!(matches!(continuation(&Saturation, &Vector1::new(0.0), 0.0, bad), Err(ContinuationError::InvalidSettings { field: "parameter_map", .. })));
}

#[test]
fn contraction_control_keeps_located_points_with_fewer_steps() {
    // cusp: folds at p = -+2/(3 sqrt 3); with a large ds_max the
    // contraction/curvature control takes fewer steps than the count rule
    // at a small ds_max, and locates the folds as accurately
    let pf = 2.0 / (3.0 * 3f64.sqrt());
    let run = |step_control, ds_max| {
        let s = ContinuationSettings { ds: 0.01, ds_max, step_control, ..ContinuationSettings::within(-10.0, 10.0) };
        continuation(&Cusp, &Vector1::new(-2.5), -10.0, s).unwrap()
    };
    let fine = run(StepControl::Iterations, 0.1);
    let coarse = run(StepControl::Contraction, 2.0);
    for br in [&fine, &coarse] {
        assert_eq!(br.stop_reason, StopReason::ParameterBound);
        let folds: Vec<_> = br.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).collect();
        assert_eq!(folds.len(), 2);
        assert!((folds[0].p - pf).abs() <= 1e-10 * pf && (folds[1].p + pf).abs() <= 1e-10 * pf, "{} {}", folds[0].p, folds[1].p);
        assert!(folds.iter().all(|f| f.located));
    }
    assert!(4 * coarse.points.len() < fine.points.len(), "{} vs {}", coarse.points.len(), fine.points.len());
    // the curvature part: no accepted step turns by more than max_angle
    let s = ContinuationSettings::default();
    for w in coarse.points.windows(2) {
        let c = w[0].tangent_x[0] * w[1].tangent_x[0] + w[0].tangent_p * w[1].tangent_p;
        assert!(c >= s.max_angle.cos() - 1e-12, "turn {}", c.acos());
    }
    // Brusselator (A = 2): the Hopf at B = 1 + A² = 5 and its frequency A, with steps up to 2
    let s = ContinuationSettings { ds: 0.05, ds_max: 2.0, step_control: StepControl::Contraction, ..ContinuationSettings::within(0.0, 20.0) };
    let br = continuation(&Brusselator { a: 2.0 }, &Vector2::new(2.0, 0.5), 1.0, s).unwrap();
    let h: Vec<_> = br.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Hopf).collect();
    assert_eq!(h.len(), 1);
    assert!((h[0].p - 5.0).abs() <= 1e-10 * 5.0 && (h[0].hopf.unwrap().omega - 2.0).abs() <= 1e-10, "{} {:?}", h[0].p, h[0].hopf);
    // CSTR (a Hopf 8.6e-4 from a fold in x2): Hopf, fold, fold, Hopf at
    // ds_max = 0.3, each against the closed-form steady-state curve x2 = y
    let pr = Cstr { b: 21.3, beta: 3.0 };
    let (a, bb) = (1.0 + pr.beta, pr.b);
    let fold_y = |sgn: f64| (bb + sgn * (bb * bb - 4.0 * a * bb).sqrt()) / (2.0 * a);
    let bisect = |mut lo: f64, mut hi: f64| {
        let g = |y: f64| pr.along(y).2;
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if g(m) * g(lo) > 0.0 {
                lo = m
            } else {
                hi = m
            }
        }
        0.5 * (lo + hi)
    };
    let exact = [bisect(1.0, fold_y(-1.0)), fold_y(-1.0), fold_y(1.0), bisect(4.5, 5.2)];
    let (x10, da0, _, _) = pr.along(0.1);
    let s = ContinuationSettings { ds: 0.03, ds_max: 0.3, max_steps: 5000, step_control: StepControl::Contraction, ..ContinuationSettings::within(0.0, 0.12) };
    let br = continuation(&pr, &Vector2::new(x10, 0.1), da0, s).unwrap();
    assert_eq!(br.stop_reason, StopReason::ParameterBound);
    assert!(br.warnings.is_empty(), "{:?}", br.warnings);
    let kinds: Vec<_> = br.bifurcations.iter().map(|f| f.kind).collect();
    assert_eq!(kinds, [BifurcationKind::Hopf, BifurcationKind::Fold, BifurcationKind::Fold, BifurcationKind::Hopf]);
    for (f, &y) in br.bifurcations.iter().zip(exact.iter()) {
        let (_, da, _, _) = pr.along(y);
        assert!((f.p - da).abs() < 1e-8 * da && (f.x[1] - y).abs() < 1e-8 * y, "{:?}: Da error {:e}, x2 error {:e}", f.kind, f.p - da, f.x[1] - y);
    }
}


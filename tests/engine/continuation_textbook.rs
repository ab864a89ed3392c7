//! Textbook continuation problems with exact answers.

use nalgebra::{allocator::Allocator, Const, DVector, DefaultAllocator, OVector, Vector1, Vector2, Vector3};
use nanoswim::continuation::*;

use crate::common;
use common::problems::*;



struct Lorenz {
    sigma: f64,
    b: f64,
}
impl Problem for Lorenz {
    type N = Const<3>;
    fn dim(&self) -> Const<3> {
        Const::<3>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<3>>, r: D) -> OVector<D, Const<3>>
    where
        DefaultAllocator: Allocator<Const<3>>,
    {
        OVector::<D, Const<3>>::new(
            (x[1] - x[0]) * self.sigma,
            r * x[0] - x[1] - x[0] * x[2],
            x[0] * x[1] - x[2] * self.b,
        )
    }
}


fn folds<N: StateDim>(b: &Branch<N>) -> Vec<&Bifurcation<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Fold).collect()
}

#[test]
fn cusp_folds() {
    let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds: 0.01, ds_max: 0.05, ..Default::default() };
    let b = continuation(&Cusp, &Vector1::new(-1.5), -1.0, s).unwrap();
    assert_eq!(b.stop_reason, StopReason::ParameterBound);
    let f = folds(&b);
    assert_eq!(f.len(), 2, "{:?}", b.bifurcations);
    let pf = 2.0 / (3.0 * 3f64.sqrt());
    let xf = 1.0 / 3f64.sqrt();
    // first fold: lower branch x<0 ends at p = +2/(3√3), x = -1/√3
    assert!((f[0].p - pf).abs() < 1e-8, "{}", f[0].p - pf);
    assert!((f[0].x[0] + xf).abs() < 1e-8, "{}", f[0].x[0] + xf);
    assert!((f[1].p + pf).abs() < 1e-8, "{}", f[1].p + pf);
    assert!((f[1].x[0] - xf).abs() < 1e-8, "{}", f[1].x[0] - xf);
    // stability: eigenvalue 1 - 3x² changes sign at the fold
    assert_eq!(f[0].unstable_before, Some(0));
    assert_eq!(f[0].unstable_after, Some(1));
    assert_eq!(f[1].unstable_before, Some(1));
    assert_eq!(f[1].unstable_after, Some(0));
    // no spurious branch points / Hopf
    assert_eq!(b.bifurcations.len(), 2);
    for pt in &b.points {
        assert!((pt.p + pt.x[0] - pt.x[0].powi(3)).abs() < 1e-10);
    }
    println!("cusp folds: dp = {:e}, {:e}; dx = {:e}, {:e}; points = {}", f[0].p - pf, f[1].p + pf, f[0].x[0] + xf, f[1].x[0] - xf, b.points.len());
}

#[test]
fn pitchfork_branch_point_and_switching() {
    let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds: 0.03, ds_max: 0.05, ..Default::default() };
    let b = continuation(&Pitchfork, &Vector1::new(0.0), -1.0, s.clone()).unwrap();
    assert_eq!(b.stop_reason, StopReason::ParameterBound);
    let bps: Vec<_> = b.bifurcations.iter().filter(|f| f.kind == BifurcationKind::BranchPoint).collect();
    assert_eq!(bps.len(), 1, "{:?}", b.bifurcations);
    let bp = bps[0];
    assert!(bp.p.abs() < 1e-8, "{}", bp.p);
    assert!(bp.x[0].abs() < 1e-12);
    assert_eq!((bp.unstable_before, bp.unstable_after), (Some(0), Some(1)));
    println!("pitchfork BP at p = {:e}", bp.p);
    let mut signs = Vec::new();
    for side in [Side::Positive, Side::Negative] {
        let start = switch_branch(&Pitchfork, bp, &s, side).unwrap();
        let nb = Continuation::from_start(&Pitchfork, &start, s.clone()).unwrap().run();
        assert_eq!(nb.stop_reason, StopReason::ParameterBound);
        assert!(nb.points.len() > 10);
        let mut worst = 0.0f64;
        for pt in &nb.points {
            worst = worst.max((pt.x[0] * pt.x[0] - pt.p).abs());
            assert!(pt.p > 0.0);
            assert!(pt.x[0].abs() > 0.0);
            assert_eq!(pt.stability.as_ref().unwrap().n_unstable, 0); // bent branch is stable
        }
        assert!(worst < 1e-10, "x^2 - p = {worst:e}");
        let last = nb.points.last().unwrap();
        assert!(last.p > 0.9);
        signs.push(last.x[0].signum());
        println!("pitchfork switched branch ({side:?}): {} points, max |x²-p| = {worst:e}", nb.points.len());
    }
    assert_eq!(signs, vec![1.0, -1.0]);
}

#[test]
fn brusselator_supercritical_hopf() {
    for a in [1.0, 2.0] {
        let pr = Brusselator { a };
        let s = ContinuationSettings { p_min: 0.5, p_max: 1.0 + a * a + 1.5, ds: 0.05, ds_max: 0.2, ..Default::default() };
        let b0 = 1.0;
        let b = continuation(&pr, &Vector2::new(a + 0.1, b0 / a - 0.1), b0, s).unwrap();
        for pt in &b.points {
            assert!((pt.x[0] - a).abs() < 1e-10 && (pt.x[1] - pt.p / a).abs() < 1e-10);
        }
        assert_eq!(b.bifurcations.len(), 1, "{:?}", b.bifurcations);
        let h = &b.bifurcations[0];
        assert_eq!(h.kind, BifurcationKind::Hopf);
        let bh = 1.0 + a * a;
        assert!((h.p - bh).abs() < 1e-8, "{}", h.p - bh);
        assert!((h.x[0] - a).abs() < 1e-10 && (h.x[1] - bh / a).abs() < 1e-8);
        let info = h.hopf.unwrap();
        assert!((info.omega - a).abs() < 1e-8, "{}", info.omega - a);
        let l1 = info.l1.unwrap();
        assert!(l1 < 0.0);
        assert_eq!(info.criticality, Some(Criticality::Supercritical));
        assert_eq!((h.unstable_before, h.unstable_after), (Some(0), Some(2)));
        println!("brusselator A={a}: Hopf dB = {:e}, domega = {:e}, l1 = {l1}", h.p - bh, info.omega - a);
    }
}

#[test]
fn hopf_normal_form_l1_exact() {
    for (omega, sigma) in [(1.0, -1.0), (2.0, 0.5), (0.7, -3.0)] {
        let pr = HopfNormal { omega, sigma };
        let l1 = first_lyapunov_coefficient(&pr, &Vector2::new(0.0, 0.0), 0.0, omega).unwrap();
        assert!((l1 - 2.0 * sigma / omega).abs() < 1e-12, "{l1}");
        let s = ContinuationSettings { p_min: -1.0, p_max: 1.0, ds: 0.07, ds_max: 0.1, ..Default::default() };
        let b = continuation(&pr, &Vector2::new(0.0, 0.0), -1.0, s).unwrap();
        assert_eq!(b.bifurcations.len(), 1);
        let h = &b.bifurcations[0];
        assert!(h.p.abs() < 1e-9);
        let info = h.hopf.unwrap();
        assert!((info.omega - omega).abs() < 1e-9);
        assert!((info.l1.unwrap() - 2.0 * sigma / omega).abs() < 1e-8);
    }
}

#[test]
fn lorenz_pitchfork_then_subcritical_hopf() {
    let (sigma, bb) = (10.0, 8.0 / 3.0);
    let pr = Lorenz { sigma, b: bb };
    let s = ContinuationSettings { p_min: 0.0, p_max: 30.0, ds: 0.05, ds_max: 0.5, ..Default::default() };
    let triv = continuation(&pr, &Vector3::new(0.0, 0.0, 0.0), 0.5, s.clone()).unwrap();
    assert_eq!(triv.stop_reason, StopReason::ParameterBound);
    let bps: Vec<_> = triv.bifurcations.iter().filter(|f| f.kind == BifurcationKind::BranchPoint).collect();
    assert_eq!(bps.len(), 1, "{:?}", triv.bifurcations);
    let bp = bps[0];
    assert!((bp.p - 1.0).abs() < 1e-8, "{}", bp.p - 1.0);
    assert!(bp.x.norm() < 1e-12);
    assert_eq!((bp.unstable_before, bp.unstable_after), (Some(0), Some(1)));
    let rh = sigma * (sigma + bb + 3.0) / (sigma - bb - 1.0);
    assert!((rh - 470.0 / 19.0).abs() < 1e-12);
    // ω² = b (r_H + σ) = 2 b σ (σ + 1) / (σ − b − 1)
    let omega2 = 2.0 * bb * sigma * (sigma + 1.0) / (sigma - bb - 1.0);
    assert!((omega2 - bb * (rh + sigma)).abs() < 1e-10);
    let mut branch_signs = Vec::new();
    for side in [Side::Positive, Side::Negative] {
        let start = switch_branch(&pr, bp, &s, side).unwrap();
        let nb = Continuation::from_start(&pr, &start, s.clone()).unwrap().run();
        assert_eq!(nb.stop_reason, StopReason::ParameterBound);
        for pt in &nb.points {
            let xe = (bb * (pt.p - 1.0)).sqrt();
            assert!((pt.x[0].abs() - xe).abs() < 1e-9 && (pt.x[1] - pt.x[0]).abs() < 1e-9);
            assert!((pt.x[2] - (pt.p - 1.0)).abs() < 1e-9);
        }
        branch_signs.push(nb.points.last().unwrap().x[0].signum());
        let hopfs: Vec<_> = nb.bifurcations.iter().filter(|f| f.kind == BifurcationKind::Hopf).collect();
        assert_eq!(hopfs.len(), 1, "{:?}", nb.bifurcations);
        let h = hopfs[0];
        assert!((h.p - rh).abs() < 1e-8, "{}", h.p - rh);
        let info = h.hopf.unwrap();
        assert!((info.omega * info.omega - omega2).abs() < 1e-7, "{}", info.omega.powi(2) - omega2);
        let l1 = info.l1.unwrap();
        assert!(l1 > 0.0);
        assert_eq!(info.criticality, Some(Criticality::Subcritical));
        assert_eq!((h.unstable_before, h.unstable_after), (Some(0), Some(2)));
        println!("lorenz ({side:?}): Hopf dr = {:e}, domega² = {:e}, l1 = {l1}", h.p - rh, info.omega.powi(2) - omega2);
    }
    branch_signs.sort_by(f64::total_cmp);
    assert_eq!(branch_signs, vec![-1.0, 1.0]);
}

fn bratu_fold(n: usize) -> f64 {
    let pr = Bratu { n };
    let s = ContinuationSettings {
        p_min: -0.1,
        p_max: 4.0,
        ds: 0.1,
        ds_max: 0.4,
        max_steps: 200,
        detect: Detection { stability: false, fold: true, branch_point: false, hopf: false },
        ..Default::default()
    };
    let mut cont = Continuation::new(&pr, &DVector::zeros(n), 0.0, s).unwrap();
    // stop at the first fold
    for pt in &mut cont {
        let pt = pt.unwrap();
        if let Some(f) = pt.bifurcations.iter().find(|b| b.kind == BifurcationKind::Fold) {
            return f.p;
        }
    }
    panic!("no fold found");
}

#[test]
fn bratu_fold_second_order() {
    let exact = 3.513830719125162;
    let ns = [24, 49, 99, 199];
    let t0 = std::time::Instant::now();
    let errs: Vec<f64> = ns.iter().map(|&n| (bratu_fold(n) - exact).abs()).collect();
    println!("bratu fold errors {errs:?} ({:?})", t0.elapsed());
    for k in 0..errs.len() - 1 {
        let ratio = errs[k] / errs[k + 1];
        println!("ratio h={} -> h/2: {ratio}", 1.0 / (ns[k] + 1) as f64);
        assert!((3.5..4.5).contains(&ratio), "ratio {ratio}");
    }
    assert!(*errs.last().unwrap() < 1e-4);
}

//! Periodic-orbit continuation on textbook systems with closed-form or
//! independently computed answers.

use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector2, Vector3};
use nanoswim::continuation::periodic::{
    switch_period_doubling, CycleBifurcationKind, OrbitContinuation, OrbitSettings, OrbitStopReason,
};
use nanoswim::continuation::{
    continuation, first_lyapunov_coefficient, BifurcationKind, ContinuationSettings, Direction, DualScalar, Problem,
};
use std::f64::consts::PI;

use crate::common;
use common::problems::{Brusselator, HopfNormal};

/// Classical RK4 with `steps` steps (an integrator independent of the collocation code).
fn rk4<P: Problem<N = Const<3>>>(pb: &P, x0: &[f64], p: f64, t: f64, steps: usize) -> Vec<f64> {
    let h = t / steps as f64;
    let f = |x: &Vector3<f64>| -> Vector3<f64> { pb.residual(x, p) };
    let mut x = Vector3::new(x0[0], x0[1], x0[2]);
    for _ in 0..steps {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (h / 2.0)));
        let k3 = f(&(x + k2 * (h / 2.0)));
        let k4 = f(&(x + k3 * h));
        x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    vec![x[0], x[1], x[2]]
}

#[test]
fn hopf_normal_form_radius_period_and_multiplier_along_the_family() {
    let pb = HopfNormal { omega: 2.0, sigma: -1.5 };
    let l1 = first_lyapunov_coefficient(&pb, &Vector2::zeros(), 0.0, 2.0).unwrap();
    assert!((l1 - 2.0 * -1.5 / 2.0).abs() < 1e-12);
    let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 40, p_max: 1.0, ds: 0.02, ..Default::default() };
    let cont = OrbitContinuation::from_hopf(&pb, &Vector2::zeros(), 0.0, 2.0, Some(l1), 1e-3, settings).unwrap();
    let mut n = 0;
    let mut mu_max: f64 = 0.0;
    for pt in cont {
        let pt = pt.unwrap();
        let o = &pt.orbit;
        let mu = o.p;
        assert!(mu > 0.0, "supercritical family lies at mu > 0, got {mu}");
        let r_exact = (-mu / pb.sigma).sqrt();
        // At the mesh points (where collocation superconverges, O(h^{2 NCOL})).
        for k in 0..o.ntst {
            let x = o.eval(o.mesh[k]);
            let r = (x[0] * x[0] + x[1] * x[1]).sqrt();
            // Scale: the largest radius of the family (~0.8); 1e-9 of it.
            assert!((r - r_exact).abs() <= 1e-9 * r_exact.max(1e-2), "mu {mu}: r {r} vs {r_exact}");
        }
        assert!((o.period - PI).abs() <= 1e-9 * PI, "period {}", o.period);
        let m = pt.multipliers.as_ref().unwrap();
        assert!(m.trivial_error() < 1e-8, "trivial multiplier off by {}", m.trivial_error());
        let expected = (-2.0 * mu * 2.0 * PI / pb.omega).exp();
        assert_eq!(m.nontrivial.len(), 1);
        // Multipliers live on the scale of the unit circle.
        assert!((m.nontrivial[0] - expected).norm() <= 1e-9, "{} vs {expected}", m.nontrivial[0]);
        assert_eq!(pt.stable, Some(true));
        mu_max = mu_max.max(mu);
        n += 1;
    }
    assert!(n > 5 && mu_max > 0.3, "{n} points up to mu {mu_max}");
}

/// Bautin normal form r' = μr + r³ − r⁵, θ' = ω in Cartesian coordinates.
struct Bautin {
    omega: f64,
}
impl Problem for Bautin {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, mu: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        let r2 = x[0] * x[0] + x[1] * x[1];
        let g = mu + r2 - r2 * r2;
        OVector::<D, Const<2>>::new(x[0] * g - x[1] * self.omega, x[1] * g + x[0] * self.omega)
    }
}

#[test]
fn bautin_fold_of_cycles_and_multipliers_on_both_families() {
    let pb = Bautin { omega: 1.5 };
    let l1 = first_lyapunov_coefficient(&pb, &Vector2::zeros(), 0.0, 1.5).unwrap();
    assert!(l1 > 0.0, "subcritical Hopf: l1 = {l1}");
    let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 80, p_max: 0.5, ds: 0.02, ds_max: 0.1, ..Default::default() };
    let branch = OrbitContinuation::from_hopf(&pb, &Vector2::zeros(), 0.0, 1.5, Some(l1), 1e-3, settings).unwrap().run();
    assert_eq!(branch.stop_reason, OrbitStopReason::ParameterBound, "{:?}", branch.stop_reason);
    let folds: Vec<_> = branch.bifurcations.iter().filter(|b| b.kind == CycleBifurcationKind::Fold).collect();
    assert_eq!(folds.len(), 1, "{:?}", branch.bifurcations.iter().map(|b| (b.kind, b.orbit.p)).collect::<Vec<_>>());
    let f = folds[0];
    assert!(f.located);
    assert!((f.orbit.p + 0.25).abs() < 1e-8, "fold at mu = {}", f.orbit.p);
    let r2 = f.orbit.mean(|x| x[0] * x[0] + x[1] * x[1]);
    assert!((r2 - 0.5).abs() < 1e-8, "r^2 at the fold = {r2}");
    let period = 2.0 * PI / pb.omega;
    let (mut small, mut large) = (0, 0);
    for pt in &branch.points {
        let mu = pt.orbit.p;
        let r2 = pt.orbit.mean(|x| x[0] * x[0] + x[1] * x[1]);
        // r² is a root of μ + r² − r⁴ = 0.
        let disc = (1.0 + 4.0 * mu).max(0.0).sqrt();
        let is_large = r2 > 0.5;
        let r2_exact = if is_large { 0.5 * (1.0 + disc) } else { 0.5 * (1.0 - disc) };
        assert!((r2 - r2_exact).abs() < 1e-7 * r2_exact.max(1e-3) + 1e-9, "mu {mu}: r2 {r2} vs {r2_exact}");
        let m = pt.multipliers.as_ref().unwrap();
        assert!(m.trivial_error() < 1e-8);
        let expected = (period * (mu + 3.0 * r2_exact - 5.0 * r2_exact * r2_exact)).exp();
        assert!((m.nontrivial[0] - expected).norm() < 1e-8, "mu {mu}: {} vs {expected}", m.nontrivial[0]);
        assert_eq!(pt.stable, Some(expected < 1.0));
        if (r2 - 0.5).abs() > 0.05 {
            if is_large {
                large += 1
            } else {
                small += 1
            }
        }
    }
    assert!(small > 3 && large > 3, "{small} small, {large} large");
}

#[test]
fn brusselator_period_tends_to_two_pi_and_amplitude_follows_l1() {
    let pb = Brusselator { a: 1.0 };
    let eq = continuation(
        &pb,
        &Vector2::new(1.0, 1.5),
        1.5,
        ContinuationSettings { p_max: 3.0, ds: 0.05, ..Default::default() },
    )
    .unwrap();
    let hopf = eq.bifurcations.iter().find(|b| b.kind == BifurcationKind::Hopf).expect("Hopf point");
    assert!((hopf.p - 2.0).abs() < 1e-9);
    let info = hopf.hopf.unwrap();
    let l1 = info.l1.unwrap();
    assert!(l1 < 0.0);
    let settings = OrbitSettings { ntst: 20, ncol: 4, max_steps: 12, ds: 2e-3, ds_max: 2e-3, ..Default::default() };
    let branch = OrbitContinuation::from_hopf_bifurcation(&pb, hopf, 1e-3, settings).unwrap().run();
    // The normal form: RMS distance ε from the equilibrium with ε² = −2 Re λ'(B) (B − 2) / (ω l1),
    // Re λ = (B − 2)/2 at A = 1 (trace of the Jacobian over 2).
    let predicted = -2.0 * 0.5 / (info.omega * l1);
    let mut ratios = Vec::new();
    for pt in &branch.points {
        let o = &pt.orbit;
        let db = o.p - 2.0;
        assert!(db > 0.0);
        let eps2 = o.mean(|x| (x[0] - 1.0).powi(2) + (x[1] - o.p).powi(2));
        ratios.push((db, eps2 / db));
        assert!((o.period - 2.0 * PI).abs() < 50.0 * db * 2.0 * PI, "period {} at B - 2 = {db}", o.period);
    }
    // The ratio tends to the prediction linearly in B − 2: extrapolate from the two smallest.
    let (d0, r0) = ratios[0];
    let (d1, r1) = ratios[1];
    let r_at_0 = r0 - d0 * (r1 - r0) / (d1 - d0);
    assert!((r_at_0 - predicted).abs() < 1e-3 * predicted.abs(), "eps^2/(B-2) -> {r_at_0}, l1 predicts {predicted}");
    let t0 = branch.points[0].orbit.period;
    assert!((t0 - 2.0 * PI).abs() < 1e-4, "period at the first orbit {t0}");
}

/// Lorenz system, parameter ρ.
struct Lorenz;
impl Problem for Lorenz {
    type N = Const<3>;
    fn dim(&self) -> Const<3> {
        Const::<3>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<3>>, rho: D) -> OVector<D, Const<3>>
    where
        DefaultAllocator: Allocator<Const<3>>,
    {
        let (s, b) = (10.0, 8.0 / 3.0);
        OVector::<D, Const<3>>::new((x[1] - x[0]) * s, x[0] * (rho - x[2]) - x[1], x[0] * x[1] - x[2] * b)
    }
}

#[test]
fn lorenz_unstable_family_from_the_subcritical_hopf_period_grows_toward_the_homoclinic_orbit() {
    let rho_h: f64 = 470.0 / 19.0;
    let b: f64 = 8.0 / 3.0;
    let c = (b * (rho_h - 1.0)).sqrt();
    let x0 = Vector3::new(c, c, rho_h - 1.0);
    let omega = (1760.0f64 / 19.0).sqrt();
    let l1 = first_lyapunov_coefficient(&Lorenz, &x0, rho_h, omega).unwrap();
    assert!(l1 > 0.0);
    let settings = OrbitSettings {
        ntst: 60,
        ncol: 4,
        max_steps: 400,
        ds: 0.05,
        ds_max: 2.0,
        period_max: 8.0,
        adapt_every: 3,
        theta: 1.0,
        detect: nanoswim::continuation::periodic::CycleDetection { floquet: false, ..Default::default() },
        ..Default::default()
    };
    let branch = OrbitContinuation::from_hopf(&Lorenz, &x0, rho_h, omega, Some(l1), 1e-4, settings).unwrap().run();
    let first = &branch.points[0].orbit;
    assert!((first.period - 2.0 * PI / omega).abs() < 1e-6, "first period {}", first.period);
    assert!((2.0 * PI / omega - 0.652830).abs() < 1e-6);
    assert!(first.p < rho_h, "subcritical: the family starts below rho_H");
    let last = branch.points.last().unwrap();
    assert_eq!(branch.stop_reason, OrbitStopReason::PeriodBound, "{:?} at rho {}", branch.stop_reason, last.orbit.p);
    // Period grows monotonically while ρ decreases to ≈ 13.926 (homoclinic).
    for w in branch.points.windows(2) {
        assert!(w[1].orbit.period > w[0].orbit.period - 1e-9);
        assert!(w[1].orbit.p < w[0].orbit.p + 1e-9);
    }
    assert!(last.orbit.p > 13.90 && last.orbit.p < 13.95, "rho at T = {}: {}", last.orbit.period, last.orbit.p);
    // A computed orbit is a true orbit: RK4 from it returns after one period.
    let pt = branch.points.iter().find(|p| p.orbit.period > 1.0).unwrap();
    let x = pt.orbit.eval(0.0);
    let y = rk4(&Lorenz, &x, pt.orbit.p, pt.orbit.period, 100_000);
    let scale = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let d: f64 = x.iter().zip(&y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(d < 1e-6 * scale, "closure {d} at rho {}", pt.orbit.p);
}

/// Rössler system x' = −y − z, y' = x + a y, z' = b + z (x − c), parameter c.
struct Rossler;
impl Problem for Rossler {
    type N = Const<3>;
    fn dim(&self) -> Const<3> {
        Const::<3>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<3>>, c: D) -> OVector<D, Const<3>>
    where
        DefaultAllocator: Allocator<Const<3>>,
    {
        let (a, b) = (0.2, 0.2);
        OVector::<D, Const<3>>::new(-x[1] - x[2], x[0] + x[1] * a, x[2] * (x[0] - c) + b)
    }
}

#[test]
fn rossler_period_doubling_located_and_the_doubled_orbit_confirmed_by_integration() {
    // One period of the stable orbit at c = 2.5 from a long RK4 run: the
    // time-series start. Period from successive upward crossings of x = 0 with y < 0... (section y = 0, x < 0).
    let c0 = 2.5;
    let h = 1e-3;
    let f = |x: &Vector3<f64>| Rossler.residual(x, c0);
    let mut x = Vector3::new(1.0, 1.0, 0.0);
    let step = |x: &mut Vector3<f64>| {
        let k1 = f(x);
        let k2 = f(&(*x + k1 * (h / 2.0)));
        let k3 = f(&(*x + k2 * (h / 2.0)));
        let k4 = f(&(*x + k3 * h));
        *x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    };
    for _ in 0..400_000 {
        step(&mut x);
    }
    // Advance to a crossing of y = 0 from above with x < 0.
    loop {
        let y0 = x[1];
        step(&mut x);
        if y0 > 0.0 && x[1] <= 0.0 && x[0] < 0.0 {
            break;
        }
    }
    let mut ts = vec![0.0];
    let mut xs = vec![vec![x[0], x[1], x[2]]];
    let mut t = 0.0;
    loop {
        let y0 = x[1];
        step(&mut x);
        t += h;
        ts.push(t);
        xs.push(vec![x[0], x[1], x[2]]);
        if y0 > 0.0 && x[1] <= 0.0 && x[0] < 0.0 {
            break;
        }
    }
    let settings = OrbitSettings { ntst: 40, ncol: 4, max_steps: 100, ds: 0.05, ds_max: 0.2, p_max: 3.2, ..Default::default() };
    let branch = OrbitContinuation::from_time_series(&Rossler, &ts, &xs, c0, settings.clone()).unwrap().run();
    let pd = branch
        .bifurcations
        .iter()
        .find(|b| b.kind == CycleBifurcationKind::PeriodDoubling)
        .unwrap_or_else(|| panic!("no period doubling: {:?}", branch.bifurcations.iter().map(|b| (b.kind, b.orbit.p)).collect::<Vec<_>>()));
    assert!(pd.located);
    let c_pd = pd.orbit.p;
    assert!(c_pd > 2.7 && c_pd < 2.9, "period doubling at c = {c_pd}");
    let mu = pd.multipliers.as_ref().unwrap();
    assert!(mu.nontrivial.iter().any(|m| (m + 1.0).norm() < 1e-6), "{:?}", mu.nontrivial);
    // Switch onto the doubled orbit and continue past the flip.
    let ds = OrbitSettings { max_steps: 30, ds: 0.01, ds_max: 0.05, p_max: c_pd + 0.2, p_min: c_pd - 0.2, direction: Direction::Forward, ..settings };
    let doubled = switch_period_doubling(&Rossler, pd, 1e-2, ds).unwrap().run();
    let past: Vec<_> = doubled.points.iter().filter(|p| (p.orbit.p - c_pd).abs() > 0.02).collect();
    assert!(!past.is_empty());
    let o = &past[0].orbit;
    assert!(o.p > c_pd, "the doubled orbit exists past the flip (supercritical): c = {}", o.p);
    // Direct integration: back after its period 2T, not after T.
    let x = o.eval(0.0);
    let scale = x.iter().fold(1.0f64, |m, v| m.max(v.abs()));
    let y = rk4(&Rossler, &x, o.p, o.period, 400_000);
    let d2 = x.iter().zip(&y).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(d2 < 1e-6 * scale, "closure after T2: {d2}");
    let y1 = rk4(&Rossler, &x, o.p, 0.5 * o.period, 200_000);
    let d1 = x.iter().zip(&y1).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(d1 > 1e-3 * scale, "the doubled orbit is not the single one: {d1}");
    // Its period is twice the period of the single orbit at the flip, to first order.
    let t_pd = pd.orbit.period;
    assert!((o.period / (2.0 * t_pd) - 1.0).abs() < 1e-2, "T2 {} vs 2T {}", o.period, 2.0 * t_pd);
}

/// θ' = ν − sin θ, y' = −y + sin θ: for ν > 1 a rotation (θ advances by 2π per
/// period) with `T = 2π/√(ν² − 1)`, `⟨sin θ⟩ = ν − √(ν² − 1)`, and the
/// nontrivial multiplier `e^{−T}`.
struct Adler;
impl Problem for Adler {
    type N = Const<2>;
    fn dim(&self) -> Const<2> {
        Const::<2>
    }
    fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, nu: D) -> OVector<D, Const<2>>
    where
        DefaultAllocator: Allocator<Const<2>>,
    {
        OVector::<D, Const<2>>::new(nu - x[0].sin(), -x[1] + x[0].sin())
    }
}

#[test]
fn rotation_of_the_adler_equation_from_a_time_series_period_mean_and_multiplier() {
    // One turn of θ by RK4 from θ = 0 at ν = 2 (y started on its limit by a first turn).
    let nu = 2.0;
    let f = |x: &Vector2<f64>| Adler.residual(x, nu);
    let t_exact = 2.0 * PI / (nu * nu - 1.0f64).sqrt();
    let steps = 400;
    let h = t_exact / steps as f64;
    let mut x = Vector2::new(0.0, 0.0);
    let mut ts = Vec::new();
    let mut xs = Vec::new();
    for turn in 0..3 {
        for k in 0..=steps {
            if turn == 2 {
                ts.push(k as f64 * h);
                xs.push(vec![x[0] - 4.0 * PI, x[1]]);
            }
            if k == steps {
                break;
            }
            let k1 = f(&x);
            let k2 = f(&(x + k1 * (h / 2.0)));
            let k3 = f(&(x + k2 * (h / 2.0)));
            let k4 = f(&(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
    }
    let settings = OrbitSettings {
        ntst: 40,
        rotation: vec![2.0 * PI, 0.0],
        direction: Direction::Backward,
        p_min: 1.02,
        max_steps: 200,
        adapt_every: 1,
        ds: 0.05,
        ..Default::default()
    };
    let branch = OrbitContinuation::from_time_series(&Adler, &ts, &xs, nu, settings).unwrap().run();
    assert_eq!(branch.stop_reason, OrbitStopReason::ParameterBound, "{:?}", branch.stop_reason);
    assert!(branch.points.len() > 5);
    for pt in &branch.points {
        let o = &pt.orbit;
        let nu = o.p;
        if nu < 1.02 {
            continue;
        }
        let root = (nu * nu - 1.0).sqrt();
        let t = 2.0 * PI / root;
        assert!((o.period - t).abs() < 1e-9 * t, "nu {nu}: T {} vs {t}", o.period);
        let s = o.mean(|x| x[0].sin());
        assert!((s - (nu - root)).abs() < 1e-9, "nu {nu}: <sin> {s}");
        let m = pt.multipliers.as_ref().unwrap();
        assert!(m.trivial_error() < 1e-8, "nu {nu}: trivial multiplier off by {}", m.trivial_error());
        assert!((m.nontrivial[0] - (-t).exp()).norm() < 1e-9, "nu {nu}: {:?} vs {}", m.nontrivial, (-t).exp());
    }
}

/// A planar limit cycle with a strongly attracting third direction:
/// `x' = x − y − x r²`, `y' = x + y − y r²` (the unit circle, period `2π`,
/// transverse multiplier `exp(−2·2π)`), `z' = −k z` (multiplier `exp(−2πk)`),
/// written in the coordinates `u = S (x, y, z)` with a fixed non-orthogonal
/// `S`, so that the directions are coupled in the Jacobian (the multipliers
/// do not depend on the coordinates).
struct CircleAndSink {
    k: f64,
    s: nalgebra::Matrix3<f64>,
    s_inv: nalgebra::Matrix3<f64>,
}

impl CircleAndSink {
    fn new(k: f64) -> Self {
        let s = nalgebra::Matrix3::new(1.0, 0.3, 0.5, -0.2, 1.0, 0.4, 0.6, -0.7, 1.0);
        CircleAndSink { k, s, s_inv: s.try_inverse().unwrap() }
    }
}

impl Problem for CircleAndSink {
    type N = Const<3>;
    fn dim(&self) -> Const<3> {
        Const::<3>
    }
    fn residual<D: DualScalar>(&self, u: &OVector<D, Const<3>>, p: D) -> OVector<D, Const<3>>
    where
        DefaultAllocator: Allocator<Const<3>>,
    {
        let lin = |m: &nalgebra::Matrix3<f64>, v: [D; 3], i: usize| v[0] * m[(i, 0)] + v[1] * m[(i, 1)] + v[2] * m[(i, 2)];
        let uv = [u[0], u[1], u[2]];
        let x = [lin(&self.s_inv, uv, 0), lin(&self.s_inv, uv, 1), lin(&self.s_inv, uv, 2)];
        let r2 = x[0] * x[0] + x[1] * x[1];
        let f = [x[0] * p - x[1] - x[0] * r2, x[0] + x[1] * p - x[1] * r2, x[2] * (-self.k)];
        OVector::<D, Const<3>>::new(lin(&self.s, f, 0), lin(&self.s, f, 1), lin(&self.s, f, 2))
    }
}

/// Multipliers spanning 22 decades (`1`, `exp(−4π) = 3.5e-6`,
/// `exp(−16π) = 1.5e-22`): the periodic QR iteration gives each to 1e-6
/// relative against the closed forms (the collocation's own error at NTST
/// 100, NCOL 4 is below 1e-8 for the linear sink: the (4, 4) Padé
/// approximant of `exp` per interval), and the trivial one to 1e-8; the
/// eigenvalues of the formed monodromy product do not resolve the smallest
/// (it is below `ε ‖M‖`).
#[test]
fn periodic_qr_multipliers_spanning_many_decades_match_the_closed_forms() {
    use nanoswim::continuation::periodic::{floquet_multipliers, floquet_multipliers_periodic_qr};
    let pb = CircleAndSink::new(8.0);
    let n = 400;
    let ts: Vec<f64> = (0..=n).map(|i| 2.0 * PI * i as f64 / n as f64).collect();
    let xs: Vec<Vec<f64>> = ts.iter().map(|t| (pb.s * Vector3::new(t.cos(), t.sin(), 0.0)).iter().copied().collect()).collect();
    let settings = OrbitSettings { ntst: 100, ncol: 4, max_steps: 1, ..Default::default() };
    let mut cont = OrbitContinuation::from_time_series(&pb, &ts, &xs, 1.0, settings).unwrap();
    let orbit = cont.next().unwrap().unwrap().orbit;
    assert!((orbit.period - 2.0 * PI).abs() < 1e-9 * 2.0 * PI, "period {}", orbit.period);
    let m = floquet_multipliers_periodic_qr(&pb, &orbit, 50).unwrap();
    assert!(m.trivial_error() < 1e-8, "trivial {}", m.trivial);
    let exact = [(-4.0 * PI).exp(), (-16.0 * PI).exp()];
    assert_eq!(m.nontrivial.len(), 2);
    for (mu, e) in m.nontrivial.iter().zip(exact) {
        assert!(mu.im.abs() <= 1e-6 * e && (mu.re - e).abs() <= 1e-6 * e, "{mu} vs {e:e} (all {:?})", m.nontrivial);
    }
    // the formed product resolves the larger one only
    let direct = floquet_multipliers(&pb, &orbit).unwrap();
    assert!((direct.nontrivial[0].re - exact[0]).abs() <= 1e-6 * exact[0], "{}", direct.nontrivial[0]);
    assert!((direct.nontrivial[1] - exact[1]).norm() > 1e3 * exact[1], "{} resolved", direct.nontrivial[1]);
    // docs/periodic.md quotes the computed multipliers
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/periodic.md")).unwrap().replace('\n', " ");
    for (mu, what) in m.nontrivial.iter().zip(["exp(−4π)", "exp(−16π)"]) {
        let q = format!("`{what} = {:.1e}`", mu.re);
        assert!(doc.contains(&q), "docs/periodic.md quotes {q}");
    }
}

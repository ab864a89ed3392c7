//! The sparse continuation path on discretised PDEs: 2-D Bratu folds,
//! Brusselator Hopf and Turing thresholds (closed forms of the discrete
//! system), agreement with the dense engine, and no `n × n` allocation.

use nalgebra::{DVector, Dyn};
use nanoswim::continuation::sparse::*;
use nanoswim::continuation::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

// ---- largest single allocation of the current thread --------------------

struct Tracking;
thread_local! {
    static TRACK: Cell<bool> = const { Cell::new(false) };
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}
unsafe impl GlobalAlloc for Tracking {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let _ = TRACK.try_with(|t| {
            if t.get() {
                let _ = LARGEST.try_with(|m| m.set(m.get().max(l.size())));
            }
        });
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        let _ = TRACK.try_with(|t| {
            if t.get() {
                let _ = LARGEST.try_with(|m| m.set(m.get().max(new)));
            }
        });
        unsafe { System.realloc(p, l, new) }
    }
}
#[global_allocator]
static GLOBAL: Tracking = Tracking;

// ---- problems ------------------------------------------------------------

mod sparse_common;
use sparse_common::{Bratu2, Bruss, Pitchfork1};

fn fold_of(branch: &Branch<Dyn>) -> &Bifurcation<Dyn> {
    branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::Fold).expect("a fold")
}

fn bratu_settings() -> ContinuationSettings {
    ContinuationSettings { ds: 0.1, ds_max: 0.5, p_min: -1.0, p_max: 8.0, max_steps: 200, ..Default::default() }
}

fn bratu_fold(m: usize) -> (Branch<Dyn>, usize) {
    let mut s = bratu_settings();
    s.max_steps = 60;
    bratu_fold_with(m, s)
}

/// Continue 2-D Bratu on the `N × N` grid from `λ = 0` with `s`, stopping at
/// the first point past the fold (`τ_p < 0`); the branch and the number of colours.
fn bratu_fold_with(m: usize, s: ContinuationSettings) -> (Branch<Dyn>, usize) {
    let pr = Bratu2 { m };
    let run = SparseContinuation::new(&pr, &DVector::zeros(m * m), 0.0, s, SparseSettings::default()).unwrap();
    let colours = run.n_colours();
    // stop at the step that holds the fold
    let mut points = Vec::new();
    let mut bifs = Vec::new();
    for r in run {
        let pt = r.unwrap();
        let past = pt.tangent_p < 0.0;
        bifs.extend(pt.bifurcations.iter().cloned());
        points.push(pt);
        if past {
            break;
        }
    }
    (Branch { points, bifurcations: bifs, warnings: Vec::new(), stop_reason: StopReason::MaxSteps }, colours)
}

// ---- 2-D Bratu -------------------------------------------------------------

#[test]
fn bratu2d_discrete_folds_n20_n40() {
    for (m, reference) in [(20, 6.804690882680), (40, 6.807229187631)] {
        let (branch, colours) = bratu_fold(m);
        assert!(colours <= 7, "5-point stencil colours: {colours}");
        let f = fold_of(&branch);
        assert!(f.located);
        assert!((f.p - reference).abs() <= 1e-10 * reference, "N = {m}: fold {} vs {reference}", f.p);
        // a simple real eigenvalue crosses zero at the fold
        assert_eq!((f.unstable_before, f.unstable_after), (Some(0), Some(1)));
        let rightmost = f.eigenvalues.as_ref().unwrap()[0];
        assert!(rightmost.norm() <= 1e-6 * 8.0 * ((m + 1) as f64).powi(2), "{rightmost}");
        // the lower branch is stable: the first point is the trivial state at λ = 0,
        // whose rightmost eigenvalue is -2π² h-corrected: -(8/h²) sin²(πh/2)
        let h = 1.0 / (m + 1) as f64;
        let l0 = -8.0 / (h * h) * (std::f64::consts::PI * h / 2.0).sin().powi(2);
        let st = branch.points[0].stability.as_ref().unwrap();
        assert!((st.eigenvalues().unwrap()[0].re - l0).abs() <= 1e-9 * l0.abs(), "{} vs {l0}", st.eigenvalues().unwrap()[0]);
        assert!(st.stable);
    }
}

/// The fold alone at `N = 80` and `100` (6,400 and 10,000 unknowns): no
/// eigenvalues (the fold is detected by the sign change of `τ_p` and solved
/// by Newton on the minimally augmented fold system, which needs none), and
/// long steps (`ds_max = 2`), so that the test runs in CI.
#[test]
fn bratu2d_folds_n80_n100_converge_at_second_order() {
    let continuum = 6.80812442259;
    let mut grids = vec![(40usize, 6.807229187631)];
    for m in [80usize, 100] {
        let mut s = bratu_settings();
        s.ds_max = 2.0;
        s.max_steps = 40;
        s.detect = Detection { stability: false, hopf: false, branch_point: false, ..s.detect };
        let (branch, _) = bratu_fold_with(m, s);
        let f = fold_of(&branch);
        // Newton on the fold system converged: the point solves f = 0 to
        // round-off relative to ‖f_x‖ ≈ 8/h²
        assert!(f.located && f.test_value == 0.0, "N = {m}");
        let h2 = ((m + 1) as f64).powi(2);
        let res = Bratu2 { m }.residual(&f.x, f.p).amax();
        assert!(res <= 1e-10 * 8.0 * h2 * (1.0 + f.x.amax()), "N = {m}: residual {res}");
        grids.push((m, f.p));
    }
    for w in grids.windows(2) {
        let ((m0, f0), (m1, f1)) = (w[0], w[1]);
        let (h0, h1) = (1.0 / (m0 + 1) as f64, 1.0 / (m1 + 1) as f64);
        // monotone approach from below at second order: the error ratio is (h0/h1)²
        let ratio = (continuum - f0) / (continuum - f1);
        assert!((ratio - (h0 / h1).powi(2)).abs() <= 0.05 * ratio, "N = {m0}, {m1}: ratio {ratio}");
        // Richardson extrapolation of the two grids recovers the continuum fold
        let rich = (f1 * h0 * h0 - f0 * h1 * h1) / (h0 * h0 - h1 * h1);
        assert!((rich - continuum).abs() <= 1e-6 * continuum, "{rich}");
    }
}

// ---- Brusselator ------------------------------------------------------------

fn bruss_run(pr: &Bruss, b0: f64, b1: f64, nev: usize) -> Branch<Dyn> {
    let s = ContinuationSettings { ds: 0.05, ds_max: 0.2, p_min: 0.0, p_max: b1, max_steps: 400, ..Default::default() };
    let sp = SparseSettings { nev, ..Default::default() };
    SparseContinuation::new(pr, &pr.state(b0), b0, s, sp).unwrap().run()
}

#[test]
fn brusselator_hopf_first_n1000() {
    // Turing needs B >= (1 + A sqrt(D_u/D_v))² = 14.7: the Hopf points of the
    // modes k = 0, 1 (trace_k = B − 1 − A² − (D_u + D_v) μ_k = 0) come first
    let pr = Bruss { n: 1000, a: 2.0, len: 10.0, du: 1.0, dv: 0.5 };
    let a2 = pr.a * pr.a;
    let b_h = |k: usize| 1.0 + a2 + (pr.du + pr.dv) * pr.mu(k);
    // ω² = det of the mode's 2x2 block at its Hopf point
    let omega = |k: usize| {
        let (m, b) = (pr.mu(k), b_h(k));
        ((1.0 - b + pr.du * m) * (a2 + pr.dv * m) + b * a2).sqrt()
    };
    let branch = bruss_run(&pr, 4.0, b_h(1) + 0.1, 8);
    let bifs = &branch.bifurcations;
    assert!(bifs.len() >= 2, "{:?}", bifs.iter().map(|b| (b.kind, b.p)).collect::<Vec<_>>());
    for (k, b) in bifs.iter().take(2).enumerate() {
        assert_eq!(b.kind, BifurcationKind::Hopf);
        // located by Newton on the Hopf defining system (test value 0)
        assert!(b.located && b.test_value == 0.0);
        assert!((b.p - b_h(k)).abs() <= 1e-10 * b_h(k), "mode {k}: {} vs {}", b.p, b_h(k));
        assert!((b.hopf.unwrap().omega - omega(k)).abs() <= 1e-10 * omega(k));
        assert_eq!((b.unstable_before, b.unstable_after), (Some(2 * k), Some(2 * k + 2)));
    }
    assert!((omega(0) - pr.a).abs() <= 1e-12 * pr.a);
    // the homogeneous mode is the ODE Brusselator in every cell: with
    // ⟨q, q⟩ = 1 spread over n cells, l1 = l1_ODE / n, and l1_ODE = −1/6 at
    // A = 2 (Kuznetsov's normalisation, as the dense engine's tests check)
    let l1 = bifs[0].hopf.unwrap().l1.expect("l1 on the sparse path");
    let want = -1.0 / 6.0 / pr.n as f64;
    assert!((l1 - want).abs() <= 1e-9 * want.abs(), "l1 {l1} vs {want}");
    assert_eq!(bifs[0].hopf.unwrap().criticality, Some(Criticality::Supercritical));
    assert_eq!(branch.points.last().unwrap().stability.as_ref().unwrap().n_unstable, 4);
}

#[test]
fn brusselator_turing_first_n1000() {
    let pr = Bruss { n: 1000, a: 2.0, len: 10.0, du: 1.0, dv: 8.0 };
    let a2 = pr.a * pr.a;
    let mut bk: Vec<(f64, usize)> = (1..pr.n)
        .map(|k| {
            let m = pr.mu(k);
            ((1.0 + pr.du * m) * (a2 + pr.dv * m) / (pr.dv * m), k)
        })
        .collect();
    bk.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (b1, b2) = (bk[0].0, bk[1].0);
    assert!(b2 < 1.0 + a2 && b2 - b1 > 1e-3, "{bk:?}");
    let branch = bruss_run(&pr, 2.0, 0.5 * (b2 + (bk[2].0.min(1.0 + a2))), 8);
    let bifs = &branch.bifurcations;
    assert!(bifs.len() >= 2, "{:?}", bifs.iter().map(|b| (b.kind, b.p)).collect::<Vec<_>>());
    for (b, (bref, after)) in bifs.iter().zip([(b1, 1), (b2, 2)]) {
        assert_eq!(b.kind, BifurcationKind::BranchPoint);
        // located by Newton on the minimally augmented branch point system
        assert!(b.located && b.test_value == 0.0);
        assert!((b.p - bref).abs() <= 1e-10 * bref, "{} vs {bref}", b.p);
        assert_eq!(b.unstable_after, Some(after));
        // on the homogeneous branch, with a zero eigenvalue among the tracked ones
        let want = pr.state(b.p);
        assert!((&b.x - &want).amax() <= 1e-10 * want.amax());
        let ev = b.eigenvalues.as_ref().unwrap();
        let scale = 4.0 * pr.dv * (pr.n as f64 / pr.len).powi(2);
        assert!(ev.iter().map(|l| l.norm()).fold(f64::INFINITY, f64::min) <= 1e-9 * scale, "{ev:?}");
    }
    assert_eq!(branch.points.last().unwrap().stability.as_ref().unwrap().n_unstable, 2);
    // the trivial state stays on the branch: u = A, v = B/A
    for pt in &branch.points {
        let want = pr.state(pt.p);
        assert!((&pt.x - &want).amax() <= 1e-9 * want.amax());
    }
}

/// The symmetric pitchforks of `u'' + λu − u³ = 0` (Dirichlet, `n = 400`)
/// on the trivial branch, at the discrete Laplacian's eigenvalues
/// `λ = μ_k = (4/h²) sin²(kπh/2)`, `k = 1, 2`: located by the branch point
/// system, with 0 → 1 → 2 unstable eigenvalues.
#[test]
fn pitchfork_branch_points_solve_their_defining_system() {
    let pr = Pitchfork1 { n: 400 };
    let s = ContinuationSettings { ds: 1.0, ds_max: 4.0, p_min: -1.0, p_max: 0.5 * (pr.mu(2) + pr.mu(3)), max_steps: 200, ..Default::default() };
    let branch = SparseContinuation::new(&pr, &DVector::zeros(pr.n), 0.0, s, SparseSettings::default()).unwrap().run();
    let bifs = &branch.bifurcations;
    assert_eq!(bifs.len(), 2, "{:?}", bifs.iter().map(|b| (b.kind, b.p)).collect::<Vec<_>>());
    for (k, b) in (1..).zip(bifs) {
        assert_eq!(b.kind, BifurcationKind::BranchPoint);
        assert!(b.located && b.test_value == 0.0);
        assert!((b.p - pr.mu(k)).abs() <= 1e-10 * pr.mu(k), "k = {k}: {} vs {}", b.p, pr.mu(k));
        assert_eq!((b.unstable_before, b.unstable_after), (Some(k - 1), Some(k)));
        // on the trivial branch: |u| at the round-off of the u³ scale (u ~ 1)
        assert!(b.x.amax() <= 1e-10, "{}", b.x.amax());
    }
}

// ---- branch switching --------------------------------------------------------

/// The first branch point of [`Pitchfork1`] on the trivial branch (sparse path).
fn first_pitchfork(pr: &Pitchfork1) -> Bifurcation<Dyn> {
    let s = ContinuationSettings { ds: 1.0, ds_max: 4.0, p_min: -1.0, p_max: 0.5 * (pr.mu(1) + pr.mu(2)), max_steps: 200, ..Default::default() };
    let branch = SparseContinuation::new(pr, &DVector::zeros(pr.n), 0.0, s, SparseSettings::default()).unwrap().run();
    let bp = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::BranchPoint).expect("a branch point").clone();
    assert!(bp.located && (bp.p - pr.mu(1)).abs() <= 1e-10 * pr.mu(1));
    bp
}

/// The discrete first eigenvector `φ_i = sin(π i h)` of the Dirichlet second
/// difference.
fn phi1(n: usize) -> DVector<f64> {
    let h = 1.0 / (n + 1) as f64;
    DVector::from_fn(n, |i, _| (std::f64::consts::PI * (i + 1) as f64 * h).sin())
}

/// Switching at the first pitchfork `λ = μ₁` of `u'' + λu − u³ = 0`
/// (n = 400) gives the nontrivial branch `u = aφ + w`, `w ⊥ φ`, whose
/// amplitude follows the bifurcation law derived by Lyapunov–Schmidt on the
/// discrete system: projecting `(L + λ)u = u³` on `φ` gives
/// `(λ − μ₁) a |φ|² = a³ Σφ⁴ + 3a² Σφ³w + …`, and the complement gives
/// `w = a³ (L + μ₁)⁻¹ Qφ³ + O(a⁵)`. On the grid `sin³ = (3 sin − sin 3·)/4`
/// pointwise, so `Qφ³ = −φ₃/4` (`φ₃` the third discrete eigenvector, `|φ₃| = |φ|`) and
///
/// ```text
/// λ − μ₁ = c a² + d a⁴ + O(a⁶),  c = Σφ⁴/Σφ² = 3/4,  d = −3 / (16 (μ₃ − μ₁)).
/// ```
#[test]
fn sparse_switch_at_the_first_pitchfork_follows_the_bifurcation_law() {
    let pr = Pitchfork1 { n: 400 };
    let bp = first_pitchfork(&pr);
    let phi = phi1(pr.n);
    // c from the discrete eigenvector, against the closed-form discrete sums
    let c = phi.iter().map(|v| v.powi(4)).sum::<f64>() / phi.norm_squared();
    assert!((c - 0.75).abs() <= 1e-14, "c = {c}");
    let d = -3.0 / (16.0 * (pr.mu(3) - pr.mu(1)));
    // the crossing tangent is the discrete eigenvector (the trivial branch's is (0, 1))
    let (tx, tp) = crossing_tangent_sparse(&pr, &bp).unwrap();
    assert!((tx.dot(&phi).abs() / (tx.norm() * phi.norm()) - 1.0).abs() <= 1e-12);
    assert!(tp.abs() <= 1e-10, "tau_p = {tp}");
    let s = ContinuationSettings { ds: 0.02, ds_max: 0.05, p_min: -1.0, p_max: pr.mu(1) + 0.2, max_steps: 40, ..Default::default() };
    let sp = SparseSettings::default();
    TRACK.with(|t| t.set(true));
    let plus = switch_branch_sparse(&pr, &bp, &s, &sp, Side::Positive).unwrap();
    TRACK.with(|t| t.set(false));
    // no n × n dense matrix in the switch (n² f64 = 1.28 MB here; the
    // largest blocks are the Krylov basis of the monitored step and LU factors)
    let largest = LARGEST.with(|m| m.replace(0));
    assert!(largest < pr.n * pr.n * 8 / 4, "largest allocation {largest} bytes");
    let minus = switch_branch_sparse(&pr, &bp, &s, &sp, Side::Negative).unwrap();
    // the u -> -u symmetry maps one side onto the other
    assert!((&plus.x + &minus.x).amax() <= 1e-10 * plus.x.amax());
    assert!((plus.p - minus.p).abs() <= 1e-12 * plus.p);
    // nothing between the branch point and the start (the new branch is
    // stable next to a supercritical pitchfork)
    assert!(plus.bifurcations.is_empty() && plus.warnings.is_empty(), "{:?}", plus.bifurcations);
    let amp = |u: &DVector<f64>| u.dot(&phi) / phi.norm_squared();
    assert!(amp(&plus.x) > 0.0 && plus.p > bp.p);
    let run = SparseContinuation::from_start(&pr, &plus, s, sp).unwrap();
    let (mut checked, mut worst) = (0, 0.0f64);
    for pt in run {
        let pt = pt.unwrap();
        let a = amp(&pt.x);
        let r = (pt.p - pr.mu(1)) / (a * a);
        let law = c + d * a * a;
        // the next order (a⁴ in r) below 1 % of the a² term for a ≤ 0.6; rounding of λ − μ₁
        assert!(a <= 0.6, "a = {a}");
        let tol = 0.01 * d.abs() * a * a + 1e-13 * pr.mu(1) / (a * a);
        assert!((r - law).abs() <= tol, "a = {a}: (λ − μ₁)/a² = {r}, law {law}, off by {:.3e} (tol {tol:.1e})", r - law);
        worst = worst.max((r - law).abs() / (d.abs() * a * a));
        assert_eq!(pt.stability.as_ref().unwrap().n_unstable, 0, "a = {a}");
        assert!(pt.bifurcations.is_empty());
        checked += 1;
    }
    assert!(checked >= 10, "{checked} points");
    eprintln!("pitchfork law: {checked} points, largest |r − (c + d a²)| = {worst:.2e} |d| a²; largest allocation of the switch {largest} bytes");
}

/// The sparse switch (null vectors from bordered sparse LUs) against the
/// dense one (SVDs) on the pitchfork problem at n = 30: the same branch
/// point into both, and each path from its own located branch point.
#[test]
fn sparse_and_dense_branch_switches_agree() {
    let pr = Pitchfork1 { n: 30 };
    let s = ContinuationSettings { ds: 0.05, ds_max: 0.1, p_min: -1.0, p_max: 0.5 * (pr.mu(1) + pr.mu(2)), max_steps: 200, ..Default::default() };
    let bp_sparse = first_pitchfork(&pr);
    let dense = Continuation::new(&pr, &DVector::zeros(pr.n), 0.0, ContinuationSettings { ds: 1.0, ds_max: 4.0, ..s.clone() }).unwrap().run();
    let bp_dense = dense.bifurcations.iter().find(|b| b.kind == BifurcationKind::BranchPoint).expect("a dense branch point").clone();
    let sp = SparseSettings::default();
    // the crossing tangents: SVD kernel against the bordered-LU null vectors
    let (dx, dp) = crossing_tangent(&pr, &bp_sparse).unwrap();
    let (sx, spp) = crossing_tangent_sparse(&pr, &bp_sparse).unwrap();
    assert!((&dx - &sx).amax() <= 1e-10 && (dp - spp).abs() <= 1e-10, "{} {}", (&dx - &sx).amax(), dp - spp);
    let close = |a: &StartPoint<Dyn>, b: &StartPoint<Dyn>, tol: f64| {
        let sc = a.x.amax();
        assert!((&a.x - &b.x).amax() <= tol * sc, "x off by {:.3e} (scale {sc})", (&a.x - &b.x).amax());
        assert!((a.p - b.p).abs() <= tol * a.p.abs(), "p {} vs {}", a.p, b.p);
        assert!((&a.tangent_x - &b.tangent_x).amax() <= 1e3 * tol && (a.tangent_p - b.tangent_p).abs() <= 1e3 * tol);
        assert_eq!(a.bifurcations.len(), b.bifurcations.len());
    };
    for side in [Side::Positive, Side::Negative] {
        let d = switch_branch(&pr, &bp_sparse, &s, side).unwrap();
        let sw = switch_branch_sparse(&pr, &bp_sparse, &s, &sp, side).unwrap();
        close(&d, &sw, 1e-10);
        eprintln!("{side:?}: same branch point, dense vs sparse start: x {:.2e}, p {:.2e}", (&d.x - &sw.x).amax(), (d.p - sw.p).abs());
        // each path from its own branch point: apart by the dense bracket's
        // error (the start depends smoothly on the branch point)
        let d = switch_branch(&pr, &bp_dense, &s, side).unwrap();
        let gap = (bp_dense.p - bp_sparse.p).abs() / bp_sparse.p + (&bp_dense.x - &bp_sparse.x).amax();
        close(&d, &sw, 1e-10 + 100.0 * gap);
        eprintln!("{side:?}: own branch points (gap {gap:.2e}): x {:.2e}, p {:.2e}", (&d.x - &sw.x).amax(), (d.p - sw.p).abs());
    }
    // not a branch point: a typed error
    let mut fold = bp_sparse.clone();
    fold.kind = BifurcationKind::Fold;
    assert!(matches!(switch_branch_sparse(&pr, &fold, &s, &sp, Side::Positive), Err(ContinuationError::BranchSwitchFailed { .. })));
}

// ---- agreement with the dense engine ---------------------------------------

fn fixed_steps(p_max: f64, ds: f64) -> ContinuationSettings {
    ContinuationSettings { ds, ds_min: ds, ds_max: ds, step_growth: 1.0, max_angle: 3.0, p_min: -1.0, p_max, max_steps: 90, ..Default::default() }
}

fn agree(dense: &Branch<Dyn>, sparse: &Branch<Dyn>, nev: usize) {
    assert_eq!(dense.points.len(), sparse.points.len());
    for (d, s) in dense.points.iter().zip(&sparse.points) {
        let sc = 1.0 + d.x.amax();
        assert!((d.p - s.p).abs() <= 1e-9 * (1.0 + d.p.abs()), "p {} vs {}", d.p, s.p);
        assert!((&d.x - &s.x).amax() <= 1e-9 * sc);
        assert!((d.tangent_p - s.tangent_p).abs() <= 1e-7);
        assert!((&d.tangent_x - &s.tangent_x).amax() <= 1e-7 * (1.0 + d.tangent_x.amax()));
        let (ds, ss) = (d.stability.as_ref().unwrap(), s.stability.as_ref().unwrap());
        assert_eq!(ds.n_unstable, ss.n_unstable);
        assert_eq!(ds.n_unstable_complex, ss.n_unstable_complex);
        // the tracked eigenvalues are the nev dense ones nearest 0
        let mut all: Vec<_> = ds.eigenvalues().unwrap().iter().copied().collect();
        all.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
        let scale = all.last().unwrap().norm();
        for l in &all[..nev.min(ss.eigenvalues().unwrap().len()) - 1] {
            assert!(ss.eigenvalues().unwrap().iter().any(|m| (m - l).norm() <= 1e-8 * scale), "{l} not in {:?}", ss.eigenvalues());
        }
    }
    let kinds = |b: &Branch<Dyn>| b.bifurcations.iter().map(|x| x.kind).collect::<Vec<_>>();
    assert_eq!(kinds(dense), kinds(sparse));
    for (a, b) in dense.bifurcations.iter().zip(&sparse.bifurcations) {
        assert!((a.p - b.p).abs() <= 1e-9 * (1.0 + a.p.abs()), "{:?} {} vs {}", a.kind, a.p, b.p);
        assert_eq!((a.unstable_before, a.unstable_after), (b.unstable_before, b.unstable_after));
        // l1: dense SVD eigenvectors and dense LUs against inverse iteration
        // and sparse LUs
        if let (Some(ha), Some(hb)) = (a.hopf, b.hopf) {
            let (la, lb) = (ha.l1.unwrap(), hb.l1.unwrap());
            assert!((la - lb).abs() <= 1e-10 * la.abs(), "l1 dense {la} vs sparse {lb}");
        }
    }
}

#[test]
fn sparse_and_dense_agree_point_by_point() {
    let nev = 8;
    let sp = SparseSettings { nev, ..Default::default() };
    // Bratu N = 8 (64 unknowns) through its fold
    let pr = Bratu2 { m: 8 };
    let x0 = DVector::zeros(64);
    let dense = Continuation::new(&pr, &x0, 0.0, fixed_steps(8.0, 0.1)).unwrap().run();
    let sparse = SparseContinuation::new(&pr, &x0, 0.0, fixed_steps(8.0, 0.1), sp.clone()).unwrap().run();
    assert!(dense.bifurcations.iter().any(|b| b.kind == BifurcationKind::Fold), "{:?} {:?}", dense.stop_reason, dense.points.iter().map(|p| p.p).collect::<Vec<_>>());
    agree(&dense, &sparse, nev);
    // Brusselator n = 10 (20 unknowns) through two Hopf points
    let br = Bruss { n: 10, a: 2.0, len: 10.0, du: 1.0, dv: 0.5 };
    let x0 = br.state(4.5);
    let dense = Continuation::new(&br, &x0, 4.5, fixed_steps(5.6, 0.02)).unwrap().run();
    let sparse = SparseContinuation::new(&br, &x0, 4.5, fixed_steps(5.6, 0.02), sp.clone()).unwrap().run();
    assert!(dense.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Hopf).count() >= 2);
    agree(&dense, &sparse, nev);
    // the automatic switch: dense below `dense_below` (all 20 eigenvalues), sparse above
    let auto_dense = continuation_auto(&br, &x0, 4.5, fixed_steps(5.6, 0.02), SparseSettings { dense_below: 21, ..sp.clone() }).unwrap();
    let auto_sparse = continuation_auto(&br, &x0, 4.5, fixed_steps(5.6, 0.02), SparseSettings { dense_below: 20, ..sp }).unwrap();
    assert_eq!(auto_dense.points[0].stability.as_ref().unwrap().eigenvalues().unwrap().len(), 20);
    assert_eq!(auto_sparse.points[0].stability.as_ref().unwrap().eigenvalues().unwrap().len(), nev);
}

// ---- memory, colouring, errors ---------------------------------------------

#[test]
fn no_dense_n_by_n_allocation_on_the_sparse_path() {
    // 2-D Bratu N = 40 (n = 1600) from λ = 0 through its fold: coloured
    // Jacobians, bordered LUs, Arnoldi, the fold location and fold system
    let n = 1600;
    TRACK.with(|t| t.set(true));
    let (branch, _) = bratu_fold(40);
    TRACK.with(|t| t.set(false));
    let largest = LARGEST.with(|m| m.replace(0));
    assert!(branch.bifurcations.iter().any(|b| b.kind == BifurcationKind::Fold && b.located));
    // an n × n f64 matrix is 20.5 MB; the largest block here is the Krylov
    // basis (n × 65) or the LU factors
    assert!(largest < n * n * 8 / 4, "largest allocation {largest} bytes");
    // Brusselator n = 1000 (2000 unknowns) through its first Hopf point: the
    // complex 2n form of f_x − iωI, the 3n + 2 Hopf defining system, l1
    let pr = Bruss { n: 1000, a: 2.0, len: 10.0, du: 1.0, dv: 0.5 };
    let n = 2 * pr.n;
    TRACK.with(|t| t.set(true));
    let branch = bruss_run(&pr, 4.0, 5.0 + 0.05, 8);
    TRACK.with(|t| t.set(false));
    let largest = LARGEST.with(|m| m.replace(0));
    let hopf = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::Hopf).expect("a Hopf point");
    assert!(hopf.located && hopf.hopf.unwrap().l1.is_some());
    assert!(largest < n * n * 8 / 4, "largest allocation {largest} bytes");
}

#[test]
fn detected_pattern_and_coloured_jacobian_match_the_dense_one() {
    let pr = Bruss { n: 30, a: 2.0, len: 5.0, du: 1.0, dv: 3.0 };
    let x = DVector::from_fn(60, |i, _| 1.0 + 0.1 * (i as f64).sin());
    let pat = SparsityPattern::detect(&pr, &x, 3.0).unwrap();
    // per cell: u row touches u_{i±1}, u_i, v_i; v row v_{i±1}, u_i, v_i
    assert_eq!(pat.nnz(), 60 * 4 - 4);
    let col = pat.colouring();
    let lin = linearize_coloured(&pr, &pat, &col, &x, 3.0);
    let dense = linearize(&pr, &x, 3.0);
    for j in 0..60 {
        for i in 0..60 {
            let v = pat.position(i, j).map(|k| lin.fx[k]).unwrap_or(0.0);
            assert!((v - dense.fx[(i, j)]).abs() <= 1e-12 * dense.fx.amax(), "({i}, {j})");
        }
    }
    assert!((&lin.fp - &dense.fp).amax() <= 1e-14);
    let v = DVector::from_fn(60, |i, _| (i as f64).cos());
    let (f, jv) = jacobian_vector_product(&pr, &x, 3.0, &v, 0.5);
    assert!((&f - &dense.f).amax() <= 1e-14);
    let want = &dense.fx * &v + &dense.fp * 0.5;
    assert!((jv - &want).amax() <= 1e-12 * want.amax());
}

#[test]
fn bad_input_gives_typed_errors() {
    let pr = Bratu2 { m: 5 };
    let x0 = DVector::zeros(25);
    let s = bratu_settings();
    let bad = |sp: SparseSettings| SparseContinuation::new(&pr, &x0, 0.0, s.clone(), sp).err();
    assert!(matches!(bad(SparseSettings { nev: 0, ..Default::default() }), Some(ContinuationError::InvalidSettings { field: "nev", .. })));
    assert!(matches!(bad(SparseSettings { shift: f64::NAN, ..Default::default() }), Some(ContinuationError::InvalidSettings { field: "shift", .. })));
    assert!(matches!(bad(SparseSettings { eig_tol: 0.0, ..Default::default() }), Some(ContinuationError::InvalidSettings { field: "eig_tol", .. })));
    let wrong = SparseContinuation::new(&pr, &DVector::zeros(24), 0.0, s.clone(), SparseSettings::default()).err();
    assert!(matches!(wrong, Some(ContinuationError::DimensionMismatch { expected: 25, got: 24 })));
    let mut nan = x0.clone();
    nan[3] = f64::NAN;
    let e = SparseContinuation::new(&pr, &nan, 0.0, s, SparseSettings::default()).err();
    assert!(matches!(e, Some(ContinuationError::NonFinite { .. })));
}

// ---- the engine's corrector and fold solver on the sparse path -------------

/// `s · f` of a problem: the same solution set, the same branch.
struct Scaled<P> {
    inner: P,
    s: f64,
}
impl<P: Problem<N = Dyn>> Problem for Scaled<P> {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        self.inner.dim()
    }
    fn residual<D: DualScalar>(&self, u: &nalgebra::OVector<D, Dyn>, lam: D) -> nalgebra::OVector<D, Dyn>
    where
        nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<Dyn>,
    {
        self.inner.residual(u, lam).map(|v| v * self.s)
    }
}
impl<P: SparseProblem> SparseProblem for Scaled<P> {
    fn jacobian_pattern(&self) -> Option<SparsityPattern> {
        self.inner.jacobian_pattern()
    }
}

#[test]
fn sparse_fold_solves_the_minimally_augmented_system() {
    let (branch, _) = bratu_fold(20);
    let f = fold_of(&branch);
    let reference = 6.804690882680;
    // converged Newton on the fold system, not a bracket
    assert!(f.located);
    assert_eq!(f.test_value, 0.0);
    assert_eq!(f.tangent_p, 0.0);
    assert!(f.accuracy.p <= 1e-10 * reference, "{:?}", f.accuracy);
    assert!((f.p - reference).abs() <= 1e-10 * reference, "{} vs {reference}", f.p);
    // the point solves f = 0 and f_x has a zero eigenvalue there: the
    // tracked eigenvalue nearest 0 is zero relative to ‖f_x‖ ≈ 8/h²
    let pr = Bratu2 { m: 20 };
    let h2 = 21.0f64 * 21.0;
    let res = pr.residual(&f.x, f.p).amax();
    assert!(res <= 1e-10 * 8.0 * h2 * (1.0 + f.x.amax()), "{res}");
    let ev = f.eigenvalues.as_ref().unwrap();
    let nearest = ev.iter().map(|l| l.norm()).fold(f64::INFINITY, f64::min);
    assert!(nearest <= 1e-9 * 8.0 * h2, "{nearest}");
}

#[test]
fn scaling_f_gives_the_same_branch_on_the_sparse_path() {
    let n = 120;
    let run = |s: f64| {
        let pr = Scaled { inner: sparse_common::Bratu1 { n }, s };
        let mut st = ContinuationSettings { ds: 0.1, ds_max: 0.5, p_min: -1.0, p_max: 3.6, max_steps: 40, ..Default::default() };
        st.detect = Detection { stability: false, hopf: false, branch_point: false, ..st.detect };
        SparseContinuation::new(&pr, &DVector::zeros(n), 0.0, st, SparseSettings::default()).unwrap().run()
    };
    let base = run(1.0);
    let fold = fold_of(&base).p;
    // continuum fold 3.513830719 (second-order discretisation error at n = 120)
    assert!((fold - 3.513830719).abs() <= 1e-3 * 3.513830719, "{fold}");
    for s in [1e-8, 1e-4, 1e4, 1e8] {
        let b = run(s);
        assert_eq!(b.points.len(), base.points.len(), "s = {s}");
        for (a, c) in base.points.iter().zip(&b.points) {
            assert!((a.p - c.p).abs() <= 1e-9 * (1.0 + a.p.abs()), "s = {s}: p {} vs {}", a.p, c.p);
            assert!((&a.x - &c.x).amax() <= 1e-9 * (1.0 + a.x.amax()), "s = {s}");
        }
        let fs = fold_of(&b);
        assert!(fs.located, "s = {s}");
        assert!((fs.p - fold).abs() <= 1e-10 * fold, "s = {s}: fold {} vs {fold}", fs.p);
    }
}

// ---- matrix-free mode --------------------------------------------------------

fn no_stability(mut s: ContinuationSettings) -> ContinuationSettings {
    s.detect = Detection { stability: false, hopf: false, branch_point: false, ..s.detect };
    s
}

/// Run `run` until the first point past the fold (`τ_p < 0`, `p` below `p_past`).
fn until_past_fold<I: Iterator<Item = Result<Point<Dyn>>>>(run: I, p_past: f64) -> Vec<Bifurcation<Dyn>> {
    let mut bifs = Vec::new();
    for r in run {
        let pt = r.unwrap();
        bifs.extend(pt.bifurcations.iter().cloned());
        if pt.tangent_p < 0.0 && pt.p < p_past {
            break;
        }
    }
    bifs
}

#[test]
fn matrix_free_with_lu_preconditioner_reaches_the_discrete_fold_bratu2d_n20() {
    let m = 20;
    let pr = Bratu2 { m };
    let mut s = no_stability(bratu_settings());
    s.max_steps = 60;
    let run = SparseContinuation::matrix_free(&pr, &DVector::zeros(m * m), 0.0, s, GmresSettings::default(), Box::new(SparseLuPreconditioner::new())).unwrap();
    assert!(run.pattern().is_none());
    assert_eq!(run.n_colours(), 0);
    let bifs = until_past_fold(run, 6.0);
    let f = bifs.iter().find(|b| b.kind == BifurcationKind::Fold).expect("a fold");
    // the discrete fold, also reached to 1e-10 by the sparse LU path above
    let reference = 6.804690882680;
    assert!(f.located);
    assert!((f.p - reference).abs() <= 1e-8 * reference, "matrix-free fold {} vs {reference}", f.p);
    // the point solves f = 0 (scale ‖f_x‖_∞ ≈ 8/h²)
    let res = pr.residual(&f.x, f.p).amax();
    assert!(res <= 1e-9 * 8.0 * ((m + 1) as f64).powi(2) * (1.0 + f.x.amax()), "{res}");
}

#[test]
fn identity_preconditioned_gmres_solves_a_bordered_system_to_its_tolerance() {
    // [[f_x, f_p], [cᵀ, d]] z = r for 2-D Bratu N = 8 at a non-trivial state;
    // the residual is checked with the coloured sparse Jacobian (another
    // computation than the dual-sweep products GMRES used)
    let m = 8;
    let n = m * m;
    let pr = Bratu2 { m };
    let x = DVector::from_fn(n, |k, _| 0.3 * ((k % m + 1) as f64 * (k / m + 1) as f64 / 81.0).sqrt());
    let lam = 3.0;
    let pattern = pr.jacobian_pattern().unwrap();
    let lin = linearize_coloured(&pr, &pattern, &pattern.colouring(), &x, lam);
    let c = DVector::from_fn(n, |k, _| ((k * 7 % 11) as f64 - 5.0) / 11.0);
    let d = 0.5;
    let r: Vec<f64> = (0..=n).map(|k| ((k * 13 % 17) as f64 - 8.0) / 17.0).collect();
    let apply_a = |v: &[f64], out: &mut [f64]| {
        let vx = DVector::from_column_slice(&v[..n]);
        let (_, jv) = jacobian_vector_product(&pr, &x, lam, &vx, v[n]);
        out[..n].copy_from_slice(jv.as_slice());
        out[n] = c.dot(&vx) + d * v[n];
        Ok(())
    };
    let identity = |v: &[f64], out: &mut [f64]| {
        out.copy_from_slice(v);
        Ok(())
    };
    let st = GmresSettings { restart: 30, tol: 1e-10, max_iter: 2000, ..Default::default() };
    let out = gmres(apply_a, identity, &r, &st).unwrap();
    assert!(out.converged, "{} after {} products", out.relative_residual, out.iterations);
    assert!(out.iterations > 1);
    let zx = DVector::from_column_slice(&out.z[..n]);
    let zp = out.z[n];
    let mut res = lin.fx_mul(&pattern, &zx) + &lin.fp * zp;
    for k in 0..n {
        res[k] -= r[k];
    }
    let last = c.dot(&zx) + d * zp - r[n];
    let rel = (res.norm_squared() + last * last).sqrt() / r.iter().map(|v| v * v).sum::<f64>().sqrt();
    // the recomputed residual meets the tolerance (up to the round-off of ‖M‖ ‖z‖)
    assert!(rel <= 1.5e-10, "relative residual {rel}");
    assert!((rel - out.relative_residual).abs() <= 1e-12, "{rel} vs {}", out.relative_residual);
}

#[test]
fn dyn_problem_without_pattern_works_matrix_free() {
    // 1-D Bratu declares no pattern; matrix-free with plain GMRES (restart
    // above n + 1: exact in exact arithmetic) against the dense engine
    let n = 30;
    let pr = sparse_common::Bratu1 { n };
    let s = no_stability(ContinuationSettings { ds: 0.1, ds_max: 0.5, p_min: -1.0, p_max: 4.0, max_steps: 80, ..Default::default() });
    let gm = GmresSettings { restart: 40, ..Default::default() };
    let bad = SparseContinuation::matrix_free(&pr, &DVector::zeros(n), 0.0, ContinuationSettings::default(), gm.clone(), Box::new(IdentityPreconditioner));
    assert!(matches!(bad, Err(ContinuationError::InvalidSettings { field: "detect.stability", .. })));
    let bad = SparseContinuation::matrix_free(&pr, &DVector::zeros(n), 0.0, s.clone(), GmresSettings { restart: 0, ..gm.clone() }, Box::new(IdentityPreconditioner));
    assert!(matches!(bad, Err(ContinuationError::InvalidSettings { .. })));
    let run = SparseContinuation::matrix_free(&pr, &DVector::zeros(n), 0.0, s.clone(), gm, Box::new(IdentityPreconditioner)).unwrap();
    let bifs = until_past_fold(run, 3.4);
    let f = bifs.iter().find(|b| b.kind == BifurcationKind::Fold).expect("a fold");
    let dense = Continuation::new(&pr, &DVector::zeros(n), 0.0, s).unwrap();
    let db = until_past_fold(dense, 3.4);
    let fd = db.iter().find(|b| b.kind == BifurcationKind::Fold).expect("a dense fold");
    assert!(f.located && fd.located);
    assert!((f.p - fd.p).abs() <= 1e-8 * fd.p, "matrix-free {} vs dense {}", f.p, fd.p);
    // continuum fold 3.513830719, second-order error at n = 30
    assert!((f.p - 3.513830719).abs() <= 2e-2 * 3.513830719, "{}", f.p);
}

// ---- degenerate eigenvalues --------------------------------------------------

/// `Δu + λu − u³ = 0` on the unit square, zero Dirichlet data, 5-point
/// differences on an `N × N` grid: the trivial branch `u = 0` has
/// `f_x = Δ_h + λ I`, whose eigenvalues `λ − μ_ij`,
/// `μ_ij = (4/h²)(sin²(iπh/2) + sin²(jπh/2))`, are double for `i ≠ j`
/// (the square's symmetry).
struct SquareAc {
    m: usize,
}
impl Problem for SquareAc {
    type N = Dyn;
    fn dim(&self) -> Dyn {
        Dyn(self.m * self.m)
    }
    fn residual<D: DualScalar>(&self, u: &nalgebra::OVector<D, Dyn>, lam: D) -> nalgebra::OVector<D, Dyn>
    where
        nalgebra::DefaultAllocator: nalgebra::allocator::Allocator<Dyn>,
    {
        let m = self.m;
        let h2 = ((m + 1) as f64).powi(2);
        let zero = D::from(0.0);
        nalgebra::OVector::<D, Dyn>::from_fn(m * m, |k, _| {
            let (i, j) = (k % m, k / m);
            let w = if i > 0 { u[k - 1] } else { zero };
            let e = if i + 1 < m { u[k + 1] } else { zero };
            let s = if j > 0 { u[k - m] } else { zero };
            let n = if j + 1 < m { u[k + m] } else { zero };
            (w + e + s + n - u[k] * 4.0) * h2 + lam * u[k] - u[k] * u[k] * u[k]
        })
    }
}
impl SparseProblem for SquareAc {
    fn jacobian_pattern(&self) -> Option<SparsityPattern> {
        Bratu2 { m: self.m }.jacobian_pattern()
    }
}

#[test]
fn a_double_eigenvalue_crossing_is_counted_twice() {
    let m = 20;
    let pr = SquareAc { m };
    let h = 1.0 / (m + 1) as f64;
    let mu = |i: usize, j: usize| 4.0 / (h * h) * ((i as f64 * std::f64::consts::PI * h / 2.0).sin().powi(2) + (j as f64 * std::f64::consts::PI * h / 2.0).sin().powi(2));
    // exact count of eigenvalues λ − μ_ij > 0
    let count = |lam: f64| (1..=m).flat_map(|i| (1..=m).map(move |j| (i, j))).filter(|&(i, j)| lam - mu(i, j) > 0.0).count();
    let (m11, m12, m22) = (mu(1, 1), mu(1, 2), mu(2, 2));
    assert!((mu(2, 1) - m12).abs() <= 1e-12 * m12);
    let s = ContinuationSettings { ds: 1.0, ds_max: 3.0, p_min: -1.0, p_max: 0.5 * (m22 + mu(1, 3)), max_steps: 200, ..Default::default() };
    let run = SparseContinuation::new(&pr, &DVector::zeros(m * m), 0.0, s, SparseSettings::default()).unwrap();
    let branch = run.run();
    let mut seen = Vec::new();
    for pt in &branch.points {
        let st = pt.stability.as_ref().unwrap();
        // far from a crossing (a relative 1e-9 of μ), the tracked count is exact
        let near = [m11, m12, m22].iter().any(|&c| (pt.p - c).abs() <= 1e-9 * c);
        if !near {
            assert_eq!(st.n_unstable, count(pt.p), "λ = {}", pt.p);
        }
        // between the double and the next crossing, λ − μ_12 is tracked twice
        if pt.p > m12 * (1.0 + 1e-6) && pt.p < m22 {
            let want = pt.p - m12;
            let copies = st.eigenvalues().unwrap().iter().filter(|l| (*l - want).norm() <= 1e-9 * m12).count();
            assert_eq!(copies, 2, "λ = {}: {:?}", pt.p, st.eigenvalues());
        }
        if seen.last() != Some(&st.n_unstable) {
            seen.push(st.n_unstable);
        }
    }
    // 0, then the simple (1,1), the double (1,2)/(2,1), the simple (2,2)
    assert_eq!(seen, vec![0, 1, 3, 4]);
}

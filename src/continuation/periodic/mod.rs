//! Periodic orbits of `x' = f(x, p)` by orthogonal collocation, continued
//! in `p` by pseudo-arclength, with Floquet multipliers and the
//! bifurcations of cycles.
//!
//! ## The boundary-value problem
//!
//! In the time `τ = t / T ∈ [0, 1]` an orbit of period `T` solves
//!
//! ```text
//! u'(τ) = T f(u(τ), p),     u(1) = u(0) + ρ,     ∫₀¹ ⟨u − u_old, u_old'⟩ dτ = 0,
//! ```
//!
//! with `ρ = 0` for an ordinary periodic orbit and `ρ = 2π k eᵢ` for a
//! *rotation* (an angular component advancing by `2π k` per period, AUTO's
//! rotations; `f` must be `2π`-periodic in that component). The integral phase
//! condition against the previous orbit `u_old` fixes the time shift.
//!
//! ## Discretisation ([`Orbit`])
//!
//! `NTST` mesh intervals; on each, `u` is the polynomial of degree `NCOL`
//! through `NCOL + 1` equidistant nodes, and the equation holds at the `NCOL`
//! Gauss–Legendre points of the interval (error `O(h^{2 NCOL})` at the mesh
//! points). Unknowns: the node values, `T` and `p`; equations: collocation,
//! phase, and the pseudo-arclength condition `⟨X − X_pred, X₀'⟩_W = 0` in the
//! norm of [`OrbitSettings`]. Every derivative is exact: the Jacobian blocks
//! `f_x`, `f_p` come from [`Problem::linearize`] (dual-number sweeps), no
//! finite differences. The Newton systems are solved with their block
//! structure (AUTO's condensation of parameters: the interior unknowns of
//! each mesh interval eliminated locally, then the mesh-point unknowns by a
//! pivoted block elimination), so one Newton step costs `O(NTST)`; the
//! corrector is a chord iteration with the previous point's factorised
//! Jacobian, refactorised at the iterate when it converges slowly.
//!
//! ## Floquet multipliers and bifurcations
//!
//! The condensed collocation blocks at the orbit give the discrete
//! variational equation `v_{j+1} = −C_j⁻¹ A_j v_j` from mesh point to mesh
//! point; the product over the intervals is the monodromy matrix, whose
//! eigenvalues are the
//! Floquet multipliers ([`Multipliers`]). The multiplier closest to `1` is
//! the trivial one; `|μ_triv − 1|` is reported at every point
//! ([`OrbitPoint::trivial_multiplier_error`]) as the accuracy check. Test
//! functions: fold of cycles `dp/ds`; period doubling `Π (μᵢ + 1)`;
//! Neimark–Sacker `Π_{i<j} (μᵢ μⱼ − 1)` (nontrivial multipliers); sign
//! changes are located by the Illinois method in arclength.
//!
//! ## Starts
//!
//! [`OrbitContinuation::from_hopf`] (a small orbit from the Hopf eigenvector
//! `q` and the first Lyapunov coefficient `l1`), [`OrbitContinuation::from_orbit`],
//! [`OrbitContinuation::from_time_series`] (e.g. one period of a simulation),
//! [`switch_period_doubling`] (onto the doubled orbit).
//!
//! ```
//! use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector2};
//! use nanoswim::continuation::{DualScalar, Problem};
//! use nanoswim::continuation::periodic::{OrbitContinuation, OrbitSettings};
//! /// Hopf normal form with σ = −1, ω = 1.
//! struct Hopf;
//! impl Problem for Hopf {
//!     type N = Const<2>;
//!     fn dim(&self) -> Const<2> { Const::<2> }
//!     fn residual<D: DualScalar>(&self, x: &OVector<D, Const<2>>, mu: D) -> OVector<D, Const<2>>
//!     where DefaultAllocator: Allocator<Const<2>> {
//!         let r2 = x[0] * x[0] + x[1] * x[1];
//!         OVector::<D, Const<2>>::new(mu * x[0] - x[1] - x[0] * r2, x[0] + mu * x[1] - x[1] * r2)
//!     }
//! }
//! let settings = OrbitSettings { ntst: 20, max_steps: 20, p_max: 0.5, ..Default::default() };
//! let cont = OrbitContinuation::from_hopf(&Hopf, &Vector2::zeros(), 0.0, 1.0, None, 0.01, settings).unwrap();
//! for pt in cont {
//!     let pt = pt.unwrap();
//!     // radius √μ at a mesh point (collocation superconverges there)
//!     let r = pt.orbit.eval(pt.orbit.mesh[3]).iter().map(|v| v * v).sum::<f64>().sqrt();
//!     assert!((r - pt.orbit.p.sqrt()).abs() < 1e-8);
//! }
//! ```

mod collocation;
mod condensed;
mod floquet;
mod fold_curve;
mod settings;

pub use collocation::Orbit;
pub use floquet::Multipliers;
pub use fold_curve::{continue_cycle_fold, cycle_fold_start_near_generalized_hopf, CollocationSystem, CycleFoldCurve, CycleFoldPoint};
pub use settings::{CycleDetection, OrbitSettings};

use super::derivatives::{linearize, second_derivative};
use super::error::{ContinuationError, Result};
use super::hopf::null_vector;
use super::linalg::Lu;
use super::point::{Bifurcation, BifurcationKind};
use super::problem::{DimAllocator, Problem};
use collocation::{pack, tfx_at, unpack, uniform_mesh, LastRow, PhaseRef, Scheme};
use condensed::{border_rows, Condensed, Solver};
use std::sync::Arc;
use nalgebra::{Complex, DMatrix, DVector, DefaultAllocator, Dim, OVector, U1};

/// Kind of a bifurcation of cycles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CycleBifurcationKind {
    /// Fold (limit point) of cycles: `dp/ds = 0`, a multiplier through `+1`.
    Fold,
    /// Period doubling (flip): a real multiplier through `−1`.
    PeriodDoubling,
    /// Neimark–Sacker (torus): a complex pair `e^{±iφ}` through the unit circle.
    NeimarkSacker,
}

/// A located bifurcation of cycles.
#[derive(Clone, Debug)]
pub struct CycleBifurcation {
    /// What was detected.
    pub kind: CycleBifurcationKind,
    /// The orbit at the located point.
    pub orbit: Orbit,
    /// Its multipliers (if computed).
    pub multipliers: Option<Multipliers>,
    /// `true` if the zero of the test function was bracketed to `location_tol`.
    pub located: bool,
    /// Width (arclength) of the final bracket.
    pub location_error: f64,
    /// Index of the point after which it lies.
    pub step: usize,
    /// Arclength along the family.
    pub arclength: f64,
}

/// One corrected orbit of a family.
#[derive(Clone, Debug)]
pub struct OrbitPoint {
    /// The orbit (its period, parameter, mesh and node values).
    pub orbit: Orbit,
    /// Unit tangent `dX/ds`, `X = (u nodes, T, p)`, in the weighted norm.
    pub tangent: Vec<f64>,
    /// Arclength from the start.
    pub arclength: f64,
    /// Index: `0` is the start.
    pub step: usize,
    /// Step that produced it (`0` for the start).
    pub ds: f64,
    /// Iterations (linear solves, chord or Newton) of its correction.
    pub newton_iterations: usize,
    /// Floquet multipliers (if `detect.floquet`).
    pub multipliers: Option<Multipliers>,
    /// All nontrivial multipliers inside the unit circle (see [`Multipliers::unstable`]).
    pub stable: Option<bool>,
    /// Bifurcations located between the previous point and this one.
    pub bifurcations: Vec<CycleBifurcation>,
}

impl OrbitPoint {
    /// `dp/ds` (the fold test function).
    pub fn tangent_p(&self) -> f64 {
        self.tangent[self.tangent.len() - 1]
    }
    /// `dT/ds`.
    pub fn tangent_period(&self) -> f64 {
        self.tangent[self.tangent.len() - 2]
    }
    /// `|μ_trivial − 1|` (`None` without multipliers).
    pub fn trivial_multiplier_error(&self) -> Option<f64> {
        self.multipliers.as_ref().map(|m| m.trivial_error())
    }
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum OrbitStopReason {
    /// `max_steps` points were computed.
    MaxSteps,
    /// The last point left `[p_min, p_max]`.
    ParameterBound,
    /// The last orbit's period exceeded `period_max`.
    PeriodBound,
    /// An error stopped the run (the points before it are kept).
    Error(ContinuationError),
}

/// A computed family of orbits.
#[derive(Clone, Debug)]
pub struct OrbitBranch {
    /// All points, start first.
    pub points: Vec<OrbitPoint>,
    /// All located bifurcations in order.
    pub bifurcations: Vec<CycleBifurcation>,
    /// Why the run ended.
    pub stop_reason: OrbitStopReason,
}

/// Diagonal weights of the norm: node spacing for the states, `w_T`, `θ²`.
fn norm_weights(o: &Orbit, s: &OrbitSettings) -> Vec<f64> {
    let mut w = Vec::with_capacity(o.u.len() + 2);
    for j in 0..o.ntst {
        let h = (o.mesh[j + 1] - o.mesh[j]) / o.ncol as f64;
        for _ in 0..o.ncol * o.n {
            w.push(h);
        }
    }
    w.push(s.period_weight);
    w.push(s.theta * s.theta);
    w
}

fn wdot(w: &[f64], a: &[f64], b: &[f64]) -> f64 {
    w.iter().zip(a).zip(b).map(|((w, a), b)| w * a * b).sum()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// The Newton matrix as a factorised base matrix `A` (a [`Solver`]) whose
/// border rows (phase, last) are replaced by the current correction's:
/// `A + Σ e_r vᵣᵀ` (`vᵣ` the difference of row `r`), solved by the Woodbury
/// identity `(A + U Vᵀ)⁻¹ b = y − Z (I + Vᵀ Z)⁻¹ Vᵀ y`, `y = A⁻¹ b`,
/// `Z = A⁻¹ U`. The previous point's matrix thus serves the next correction
/// (whose last row holds the new tangent) without a new reduction.
struct Chord {
    solver: Arc<Solver>,
    /// `(vᵣ, A⁻¹ e_r)` for each border row that differs.
    rows: Vec<(Vec<f64>, Vec<f64>)>,
}

impl Chord {
    fn new(solver: Arc<Solver>, border: &[Vec<f64>; 2]) -> Result<Self> {
        let dim = border[0].len();
        let mut rows = Vec::new();
        for (b, row) in border.iter().enumerate() {
            let v: Vec<f64> = row.iter().zip(&solver.rows[b]).map(|(a, c)| a - c).collect();
            if v.iter().any(|x| *x != 0.0) {
                let mut e = vec![0.0; dim];
                e[dim - 2 + b] = 1.0;
                let z = solver.solve(&e)?;
                rows.push((v, z));
            }
        }
        Ok(Chord { solver, rows })
    }

    fn solve(&self, rhs: &[f64]) -> Result<Vec<f64>> {
        let mut y = self.solver.solve(rhs)?;
        let k = self.rows.len();
        if k == 0 {
            return Ok(y);
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
        let cap = DMatrix::<f64>::from_fn(k, k, |i, j| f64::from(u8::from(i == j)) + dot(&self.rows[i].0, &self.rows[j].1));
        let g = DVector::<f64>::from_fn(k, |i, _| dot(&self.rows[i].0, &y));
        let a = cap.lu().solve(&g).ok_or(ContinuationError::SingularJacobian { context: "border rows of the collocation Jacobian" })?;
        for (j, (_, z)) in self.rows.iter().enumerate() {
            for (yi, zi) in y.iter_mut().zip(z) {
                *yi -= a[j] * zi;
            }
        }
        if y.iter().any(|v| !v.is_finite()) {
            return Err(ContinuationError::SingularJacobian { context: "collocation Jacobian" });
        }
        Ok(y)
    }
}

/// Newton on the collocation system from `x0` (chord iterations).
///
/// The matrix is the factorised Jacobian `jac` (the previous point's, when
/// the caller has it, with its border rows brought up to date by [`Chord`])
/// or the Jacobian at `x0`; it is recomputed at the current
/// iterate whenever an update contracts by less than a factor `CHORD_RATE`
/// (or the residual grows), so the iteration turns into Newton's where the
/// chord is slow. Converged when the residual is below `residual_tol` and
/// either the last update is below `newton_tol` or the error estimate of
/// the iterate, `θ/(1 − θ)` times the last update (`θ < 1/2` the observed
/// contraction with the same matrix), is below `newton_tol / 100` (the
/// accuracy the update criterion reaches one iteration later). At an
/// iterate that meets the update criterion the residual is taken from the
/// linearisation there ([`Condensed::with_residual`]), and that condensed
/// Jacobian at the converged orbit is returned with it (for the tangent and
/// the multipliers). Returns `(X, iterations, refactorised, Jacobian)`.
#[allow(clippy::too_many_arguments)]
fn newton<P: Problem>(
    problem: &P,
    s: &Scheme,
    set: &OrbitSettings,
    template: &Orbit,
    x0: &[f64],
    phase: &PhaseRef,
    last: &LastRow<'_>,
    w: &[f64],
    jac: Option<&Arc<Solver>>,
) -> Result<(Vec<f64>, usize, bool, Option<Condensed>)>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    const CHORD_RATE: f64 = 0.25;
    let border = border_rows(template, s, phase, last);
    let mut x = x0.to_vec();
    let mut o = unpack(template, &x);
    let factor = |o: &Orbit| -> Result<Chord> { Chord::new(Arc::new(Solver::new(Arc::new(Condensed::at(problem, o, s)?), &border)?), &border) };
    // Without a usable matrix the first one is the Jacobian at `x0`, and the
    // residual there comes with its linearisation.
    let (mut chord, mut fresh, mut f) = match jac.filter(|c| c.cond.fits(template)) {
        Some(c) => (Chord::new(c.clone(), &border)?, false, condensed::residual(problem, &o, s, phase, last)?),
        None => {
            let (c, f) = Condensed::with_residual(problem, &o, s, phase, last)?;
            (Chord::new(Arc::new(Solver::new(Arc::new(c), &border)?), &border)?, true, f)
        }
    };
    let f0 = if fresh { Vec::new() } else { f.clone() };
    let res0 = max_abs(&f);
    // The predictor step `‖x0 − X(template)‖_W`.
    let ds_w = {
        let d: Vec<f64> = x0.iter().zip(pack(template)).map(|(a, b)| a - b).collect();
        wdot(w, &d, &d).sqrt()
    };
    let mut res = res0;
    let mut prev_step = f64::INFINITY;
    let mut refreshed = false;
    for it in 1..=set.newton_max_iter {
        let rhs: Vec<f64> = f.iter().map(|v| -v).collect();
        let dx = match chord.solve(&rhs) {
            Ok(dx) => dx,
            Err(_) if !fresh => {
                chord = factor(&o)?;
                refreshed = true;
                fresh = true;
                prev_step = f64::INFINITY;
                chord.solve(&rhs)?
            }
            Err(e) => return Err(e),
        };
        for (xi, d) in x.iter_mut().zip(&dx) {
            *xi += d;
        }
        o = unpack(template, &x);
        let res_prev = res;
        let step = wdot(w, &dx, &dx).sqrt();
        let scale = 1.0 + wdot(w, &x, &x).sqrt();
        let theta = step / prev_step;
        let err = if prev_step.is_finite() && theta < 0.5 { theta / (1.0 - theta) * step } else { f64::INFINITY };
        let small = step <= set.newton_tol * scale || err <= 0.01 * set.newton_tol * scale;
        // Where the update says converged (only the residual is left to
        // check), the residual comes with the linearisation at the iterate:
        // the tangent and the multipliers at the orbit need that Jacobian.
        let mut cond_at = None;
        let new_f = if !(o.is_finite() && o.period > 0.0) {
            None
        } else if let Some((c, f)) = small.then(|| Condensed::with_residual(problem, &o, s, phase, last).ok()).flatten() {
            cond_at = Some(c);
            Some(f)
        } else {
            condensed::residual(problem, &o, s, phase, last).ok()
        };
        res = new_f.as_ref().map_or(f64::INFINITY, |f| max_abs(f));
        if it == 1 && !fresh && !(res <= CHORD_RATE * res0 && step <= CHORD_RATE * ds_w) {
            // The previous point's matrix is poor here: the update is not
            // small against the predictor step. Discard it and factorise at
            // the predictor.
            x.copy_from_slice(x0);
            o = unpack(template, &x);
            chord = factor(&o)?;
            f = f0.clone();
            res = res0;
            fresh = true;
            refreshed = true;
            continue;
        }
        let Some(nf) = new_f else { break };
        f = nf;
        if small && res <= set.residual_tol * (1.0 + o.period) {
            return Ok((x, it, refreshed, cond_at));
        }
        if !res.is_finite() || step > 1e6 * scale {
            break;
        }
        if let Some(c) = cond_at {
            // The update is converged but the residual is not yet below its
            // tolerance (a chord contracting it slowly): polish with the
            // exact Jacobian just computed at this iterate.
            chord = Chord::new(Arc::new(Solver::new(Arc::new(c), &border)?), &border)?;
            fresh = true;
            prev_step = f64::INFINITY;
            continue;
        }
        let slow = step > CHORD_RATE * prev_step && step > 10.0 * set.newton_tol * scale;
        if slow || (res > res_prev && res > set.residual_tol * (1.0 + o.period)) {
            match factor(&o) {
                Ok(c) => {
                    chord = c;
                    fresh = true;
                    refreshed = true;
                    prev_step = f64::INFINITY;
                    continue;
                }
                Err(_) => break,
            }
        }
        fresh = false;
        prev_step = step;
    }
    Err(ContinuationError::NewtonFailed { iterations: set.newton_max_iter, residual: res })
}

/// Unit tangent at a corrected orbit (the null direction of the collocation
/// rows and the phase row, fixed by `⟨t, t_prev⟩_W = 1` before
/// normalisation), and the condensed Jacobian at the orbit (`cond` if the
/// corrector already has it, see [`newton`]).
fn tangent_at<P: Problem>(
    problem: &P,
    s: &Scheme,
    o: &Orbit,
    phase: &PhaseRef,
    last: &LastRow<'_>,
    w: &[f64],
    cond: Option<Condensed>,
) -> Result<(Vec<f64>, Arc<Solver>)>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let cond = Arc::new(match cond {
        Some(c) => c,
        None => Condensed::at(problem, o, s)?,
    });
    let solver = Solver::new(cond, &border_rows(o, s, phase, last))?;
    let dim = o.u.len() + 2;
    let mut rhs = vec![0.0; dim];
    rhs[dim - 1] = 1.0;
    let mut t = solver.solve(&rhs)?;
    let nrm = wdot(w, &t, &t).sqrt();
    if !(nrm > 0.0) || !nrm.is_finite() {
        return Err(ContinuationError::SingularJacobian { context: "orbit tangent" });
    }
    t.iter_mut().for_each(|v| *v /= nrm);
    Ok((t, Arc::new(solver)))
}

/// Multipliers from the condensed Jacobian at the orbit.
fn multipliers_condensed(cond: &Condensed) -> Result<Multipliers> {
    let mono = cond.monodromy()?;
    let ev = floquet::eigenvalues(&mono)?;
    if ev.iter().any(|c| !c.re.is_finite() || !c.im.is_finite()) {
        return Err(ContinuationError::EigenFailed { reason: "non-finite Floquet multiplier".into() });
    }
    Ok(floquet::split_multipliers(ev))
}

fn multipliers_of(o: &Orbit, s: &Scheme, tfx: &[f64]) -> Result<(Multipliers, DMatrix<f64>, Vec<DMatrix<f64>>)> {
    let blocks = floquet::transfer_blocks(o, s, tfx)?;
    let mono = floquet::monodromy(o.n, s.m, &blocks);
    let ev = floquet::eigenvalues(&mono)?;
    if ev.iter().any(|c| !c.re.is_finite() || !c.im.is_finite()) {
        return Err(ContinuationError::EigenFailed { reason: "non-finite Floquet multiplier".into() });
    }
    Ok((floquet::split_multipliers(ev), mono, blocks))
}

/// Floquet multipliers of a corrected orbit (computed from the collocation
/// system at the orbit; `T f_x` is re-evaluated).
pub fn floquet_multipliers<P: Problem>(problem: &P, orbit: &Orbit) -> Result<Multipliers>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    check_orbit(problem, orbit)?;
    let s = Scheme::new(orbit.ncol);
    multipliers_condensed(&Condensed::at(problem, orbit, &s)?)
}

/// Floquet multipliers of a corrected orbit by the periodic QR iteration on
/// the transfer matrices `Y_j` of the collocation system (see
/// [`floquet_multipliers`]) instead of the eigenvalues of their product:
/// each multiplier with small relative error even where they span many
/// decades (very unstable or strongly attracting orbits), at the cost of
/// `NTST` QR factorisations of `n × n` matrices per sweep, up to
/// `max_sweeps` sweeps (one per power of the monodromy matrix; the
/// iteration separates multipliers by the ratio of their moduli per sweep).
///
/// Errors: as [`floquet_multipliers`], and [`ContinuationError::EigenFailed`]
/// if the iteration has not converged in `max_sweeps` sweeps.
pub fn floquet_multipliers_periodic_qr<P: Problem>(problem: &P, orbit: &Orbit, max_sweeps: usize) -> Result<Multipliers>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    check_orbit(problem, orbit)?;
    let s = Scheme::new(orbit.ncol);
    let ys = Condensed::at(problem, orbit, &s)?.transfer_matrices()?;
    let ev = floquet::periodic_qr_eigenvalues(orbit.n, &ys, max_sweeps)?;
    if ev.iter().any(|c| !c.re.is_finite() || !c.im.is_finite()) {
        return Err(ContinuationError::EigenFailed { reason: "non-finite Floquet multiplier".into() });
    }
    Ok(floquet::split_multipliers(ev))
}

#[derive(Clone, Copy, Debug)]
struct Tests {
    fold: f64,
    pd: f64,
    ns: f64,
}

fn tests_of(tangent: &[f64], m: Option<&Multipliers>) -> Tests {
    let fold = tangent[tangent.len() - 1];
    let (pd, ns) = match m {
        None => (f64::NAN, f64::NAN),
        Some(m) => {
            let mut pd = Complex::new(1.0, 0.0);
            let mut ns = Complex::new(1.0, 0.0);
            let v = &m.nontrivial;
            for (i, a) in v.iter().enumerate() {
                pd *= a + 1.0;
                for b in v.iter().skip(i + 1) {
                    ns *= a * b - 1.0;
                }
            }
            (pd.re, ns.re)
        }
    };
    Tests { fold, pd, ns }
}

/// Internal state carried with each point.
#[derive(Clone, Debug)]
struct State {
    point: OrbitPoint,
    phase: PhaseRef,
    weights: Vec<f64>,
    tests: Tests,
    /// The factorised Jacobian at `point.orbit` (the chord matrix of the next
    /// correction; `None` after a change of mesh).
    jac: Option<Arc<Solver>>,
    /// Use `jac` as the next chord matrix (the last chord converged without
    /// refactorisation, or a periodic retry); else factorise at the predictor.
    chord: bool,
    /// `(t₀ − t₋₁)/Δs₋₁`: the change of the unit tangent over the last step
    /// (`None` at a start or after a change of mesh), the curvature term of
    /// the predictor.
    curvature: Option<Vec<f64>>,
}

/// Pseudo-arclength continuation of periodic orbits, one [`OrbitPoint`] per
/// [`Iterator::next`] (the first is the corrected start).
///
/// Each step: predictor `X_pred = X₀ + Δs X₀'`; chord/Newton corrector on
/// the condensed collocation system with the pseudo-arclength row (module
/// docs); new tangent from the Jacobian at the corrected orbit with
/// right-hand side `(0, …, 0, 1)`, normalised; step halved on a
/// Newton failure or a turn above `max_angle` (`StepCollapsed` below
/// `ds_min`), grown by `step_growth` after an easy correction (≤ 3
/// iterations, a chord that never refactorised in ≤ 5, or an orbit within
/// `0.1 Δs` of the predictor); multipliers and
/// test functions at the new point, sign changes located. The run stops at
/// `max_steps`, outside `[p_min, p_max]`, above `period_max`, or on an error.
pub struct OrbitContinuation<'a, P: Problem>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    problem: &'a P,
    settings: OrbitSettings,
    scheme: Scheme,
    last: Option<State>,
    pending: Option<OrbitPoint>,
    ds: f64,
    steps: usize,
    stop: Option<OrbitStopReason>,
    done: bool,
}

fn check_orbit<P: Problem>(problem: &P, o: &Orbit) -> Result<()>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let n = problem.dim().value();
    if o.n != n {
        return Err(ContinuationError::DimensionMismatch { expected: n, got: o.n });
    }
    if o.u.len() != n * o.ntst * o.ncol || o.mesh.len() != o.ntst + 1 || o.rotation.len() != n {
        return Err(ContinuationError::DimensionMismatch { expected: n * o.ntst * o.ncol, got: o.u.len() });
    }
    if o.ntst < 2 || o.ncol == 0 || o.ncol > 7 {
        return Err(ContinuationError::InvalidSettings { field: "ntst/ncol", reason: "orbit needs ntst >= 2 and ncol in 1..=7".into() });
    }
    if !o.is_finite() || o.period <= 0.0 {
        return Err(ContinuationError::NonFinite { context: "start orbit (period must be > 0)" });
    }
    Ok(())
}

fn rotation_of(settings: &OrbitSettings, n: usize) -> Result<Vec<f64>> {
    if settings.rotation.is_empty() {
        Ok(vec![0.0; n])
    } else if settings.rotation.len() != n {
        Err(ContinuationError::DimensionMismatch { expected: n, got: settings.rotation.len() })
    } else {
        Ok(settings.rotation.clone())
    }
}

impl<'a, P: Problem> OrbitContinuation<'a, P>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    fn build(problem: &'a P, settings: OrbitSettings, orbit: Orbit, tangent: Vec<f64>, iters: usize, jac: Arc<Solver>) -> Result<Self> {
        let scheme = Scheme::new(orbit.ncol);
        let phase = PhaseRef::new(&orbit, &scheme);
        let weights = norm_weights(&orbit, &settings);
        let multipliers = if settings.detect.floquet { Some(multipliers_condensed(&jac.cond)?) } else { None };
        let stable = multipliers.as_ref().map(|m| m.unstable(settings.stability_tol) == 0);
        let tests = tests_of(&tangent, multipliers.as_ref());
        let point = OrbitPoint {
            orbit,
            tangent,
            arclength: 0.0,
            step: 0,
            ds: 0.0,
            newton_iterations: iters,
            multipliers,
            stable,
            bifurcations: Vec::new(),
        };
        let ds = settings.ds;
        Ok(OrbitContinuation {
            problem,
            scheme,
            last: Some(State { point: point.clone(), phase, weights, tests, jac: Some(jac), chord: false, curvature: None }),
            pending: Some(point),
            ds,
            steps: 0,
            stop: None,
            done: false,
            settings,
        })
    }

    /// Start from an orbit guess (e.g. a point of an earlier family): it is
    /// resampled onto the settings' uniform mesh (`ntst`, `ncol`) if its
    /// discretisation differs, corrected by Newton at fixed `p`, and the
    /// continuation goes in `settings.direction` (initial tangent `dX/dp`).
    /// The settings' `rotation`, if given, replaces the orbit's.
    pub fn from_orbit(problem: &'a P, orbit: &Orbit, settings: OrbitSettings) -> Result<Self> {
        settings.validate()?;
        check_orbit(problem, orbit)?;
        let mut o = orbit.clone();
        if !settings.rotation.is_empty() {
            o.rotation = rotation_of(&settings, o.n)?;
        }
        if o.ntst != settings.ntst || o.ncol != settings.ncol {
            let mesh = uniform_mesh(settings.ntst);
            let src = o.clone();
            let mut u = Vec::with_capacity(o.n * settings.ntst * settings.ncol);
            for j in 0..settings.ntst {
                for i in 0..settings.ncol {
                    u.extend(src.eval(mesh[j] + (mesh[j + 1] - mesh[j]) * i as f64 / settings.ncol as f64));
                }
            }
            o = Orbit { ntst: settings.ntst, ncol: settings.ncol, mesh, u, ..src };
        }
        if o.p < settings.p_min || o.p > settings.p_max {
            return Err(ContinuationError::InvalidSettings {
                field: "p_min/p_max",
                reason: format!("start parameter {} lies outside [p_min, p_max]", o.p),
            });
        }
        let scheme = Scheme::new(o.ncol);
        let phase = PhaseRef::new(&o, &scheme);
        let w = norm_weights(&o, &settings);
        let (x, iters, _, cond) = newton(problem, &scheme, &settings, &o, &pack(&o), &phase, &LastRow::FixedP(o.p), &w, None).map_err(|e| match e {
            ContinuationError::NewtonFailed { residual, .. } => ContinuationError::StartOffBranch { p: o.p, residual },
            e => e,
        })?;
        let o = unpack(&o, &x);
        let phase = PhaseRef::new(&o, &scheme);
        let (mut t, jac) = tangent_at(problem, &scheme, &o, &phase, &LastRow::FixedP(o.p), &w, cond)?;
        let sign = settings.direction.sign();
        t.iter_mut().for_each(|v| *v *= sign);
        Self::build(problem, settings, o, t, iters, jac)
    }

    /// Start from one period of a time series `(tᵢ, xᵢ)`, `t` increasing,
    /// `t_last − t_0` taken as the period guess (linear interpolation onto the
    /// mesh nodes), then as [`OrbitContinuation::from_orbit`]. For a rotation
    /// set `settings.rotation` (the samples are not reduced modulo `2π`).
    pub fn from_time_series(problem: &'a P, t: &[f64], x: &[Vec<f64>], p: f64, settings: OrbitSettings) -> Result<Self> {
        settings.validate()?;
        let n = problem.dim().value();
        if t.len() < 3 || t.len() != x.len() {
            return Err(ContinuationError::DimensionMismatch { expected: t.len().max(3), got: x.len() });
        }
        if x.iter().any(|v| v.len() != n) {
            return Err(ContinuationError::DimensionMismatch { expected: n, got: x[0].len() });
        }
        if t.iter().any(|v| !v.is_finite()) || x.iter().flatten().any(|v| !v.is_finite()) || !p.is_finite() {
            return Err(ContinuationError::NonFinite { context: "time series" });
        }
        if t.windows(2).any(|w| w[1] <= w[0]) {
            return Err(ContinuationError::InvalidSettings { field: "t", reason: "times must increase".into() });
        }
        let period = t[t.len() - 1] - t[0];
        let rotation = rotation_of(&settings, n)?;
        let mesh = uniform_mesh(settings.ntst);
        let mut u = Vec::with_capacity(n * settings.ntst * settings.ncol);
        let mut k = 0;
        for j in 0..settings.ntst {
            for i in 0..settings.ncol {
                let tau = mesh[j] + (mesh[j + 1] - mesh[j]) * i as f64 / settings.ncol as f64;
                let tt = t[0] + tau * period;
                while k + 2 < t.len() && t[k + 1] < tt {
                    k += 1;
                }
                let a = ((tt - t[k]) / (t[k + 1] - t[k])).clamp(0.0, 1.0);
                u.extend((0..n).map(|c| x[k][c] * (1.0 - a) + x[k + 1][c] * a));
            }
        }
        let o = Orbit { n, ntst: settings.ntst, ncol: settings.ncol, mesh, u, period, p, rotation };
        Self::from_orbit(problem, &o, settings)
    }

    /// Start at a Hopf point `(x0, p0)` with critical eigenvalues `±iω`: the
    /// first orbit is `u(τ) ≈ x_eq(p) + ε φ(τ)`, `φ = √2 Re(q e^{2πiτ})`,
    /// `f_x q = iω q`, `|q| = 1` (so `(∫|φ|²)^{1/2} = 1` and `ε` is the
    /// orbit's RMS distance from the equilibrium), `T = 2π/ω`, with
    /// `p − p0 = −ω l1 ε² / (2 Re λ'(p0))` from the normal form
    /// (`l1` in Kuznetsov's normalisation, [`crate::continuation::first_lyapunov_coefficient`];
    /// with `l1 = None` the guess is `p = p0`). It is corrected at fixed
    /// projection `⟨u − u_guess, φ⟩ = 0` (period and `p` free), and the family
    /// is continued outward in amplitude.
    pub fn from_hopf(
        problem: &'a P,
        x0: &OVector<f64, P::N>,
        p0: f64,
        omega: f64,
        l1: Option<f64>,
        amplitude: f64,
        settings: OrbitSettings,
    ) -> Result<Self> {
        settings.validate()?;
        let n = problem.dim().value();
        if x0.nrows() != n {
            return Err(ContinuationError::DimensionMismatch { expected: n, got: x0.nrows() });
        }
        if !omega.is_finite() || omega <= 0.0 || !amplitude.is_finite() || amplitude <= 0.0 {
            return Err(ContinuationError::InvalidSettings {
                field: "omega/amplitude",
                reason: "must be finite and > 0".into(),
            });
        }
        if !p0.is_finite() || x0.iter().any(|v| !v.is_finite()) {
            return Err(ContinuationError::NonFinite { context: "Hopf point" });
        }
        let lin = linearize(problem, x0, p0);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "Jacobian at the Hopf point" });
        }
        let a = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
            Complex::from(lin.fx[(i, j)]) - if i == j { Complex::new(0.0, omega) } else { Complex::from(0.0) }
        });
        let mut q = null_vector(a)?.0;
        let qn = q.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        q /= Complex::from(qn);
        // Parameter guess from the normal form.
        let nd = problem.dim();
        let lu = Lu::new(lin.fx.clone(), "f_x at the Hopf point")?;
        let xp = -lu.solve(&lin.fp);
        let mut dp = 0.0;
        if let Some(l1) = l1.filter(|v| v.is_finite()) {
            let at = DMatrix::<Complex<f64>>::from_fn(n, n, |i, j| {
                Complex::from(lin.fx[(j, i)]) + if i == j { Complex::new(0.0, omega) } else { Complex::from(0.0) }
            });
            let pv = null_vector(at)?.0;
            let qr = OVector::<f64, P::N>::from_iterator_generic(nd, U1, q.iter().map(|c| c.re));
            let qi = OVector::<f64, P::N>::from_iterator_generic(nd, U1, q.iter().map(|c| c.im));
            let br = second_derivative(problem, x0, p0, (&qr, 0.0), (&xp, 1.0));
            let bi = second_derivative(problem, x0, p0, (&qi, 0.0), (&xp, 1.0));
            let apq = DVector::from_iterator(n, (0..n).map(|i| Complex::new(br[i], bi[i])));
            let num: Complex<f64> = pv.iter().zip(apq.iter()).map(|(a, b)| a.conj() * b).sum();
            let den: Complex<f64> = pv.iter().zip(q.iter()).map(|(a, b)| a.conj() * b).sum();
            let lam_p = num / den;
            if lam_p.re.is_finite() && lam_p.re.abs() > 1e-14 {
                dp = -omega * l1 * amplitude * amplitude / (2.0 * lam_p.re);
            }
        }
        let rotation = vec![0.0; n];
        let mesh = uniform_mesh(settings.ntst);
        let mut base = Vec::with_capacity(n * settings.ntst * settings.ncol);
        let mut mode = Vec::with_capacity(base.capacity());
        let two_pi = 2.0 * std::f64::consts::PI;
        for j in 0..settings.ntst {
            for i in 0..settings.ncol {
                let tau = mesh[j] + (mesh[j + 1] - mesh[j]) * i as f64 / settings.ncol as f64;
                let e = Complex::new(0.0, two_pi * tau).exp();
                for c in 0..n {
                    base.push(x0[c] + xp[c] * dp);
                    mode.push(std::f64::consts::SQRT_2 * (q[c] * e).re);
                }
            }
        }
        let o = Orbit { n, ntst: settings.ntst, ncol: settings.ncol, mesh, u: base, period: two_pi / omega, p: p0 + dp, rotation };
        Self::along_mode(problem, settings, o, mode, amplitude)
    }

    /// Start at the Hopf point of an equilibrium branch
    /// ([`crate::continuation::Bifurcation`] of kind `Hopf`), see
    /// [`OrbitContinuation::from_hopf`].
    pub fn from_hopf_bifurcation(problem: &'a P, hopf: &Bifurcation<P::N>, amplitude: f64, settings: OrbitSettings) -> Result<Self> {
        let info = match (hopf.kind, hopf.hopf) {
            (BifurcationKind::Hopf, Some(info)) => info,
            _ => {
                return Err(ContinuationError::InvalidSettings { field: "hopf", reason: "not a Hopf bifurcation".into() });
            }
        };
        Self::from_hopf(problem, &hopf.x, hopf.p, info.omega, info.l1, amplitude, settings)
    }

    /// Correct `base + ε ψ` (ψ the mode normalised in the weighted norm) at
    /// fixed projection on ψ, then continue outward along ψ.
    fn along_mode(problem: &'a P, settings: OrbitSettings, base: Orbit, mode: Vec<f64>, eps: f64) -> Result<Self> {
        let scheme = Scheme::new(base.ncol);
        let w = norm_weights(&base, &settings);
        let nu = base.u.len();
        let mut tm = mode;
        tm.push(0.0);
        tm.push(0.0);
        let nrm = wdot(&w, &tm, &tm).sqrt();
        if !(nrm > 0.0) {
            return Err(ContinuationError::SingularJacobian { context: "zero start mode" });
        }
        tm.iter_mut().for_each(|v| *v /= nrm);
        let mut pred = pack(&base);
        for i in 0..nu {
            pred[i] += eps * tm[i];
        }
        let guess = unpack(&base, &pred);
        let phase = PhaseRef::new(&guess, &scheme);
        let last = LastRow::Arclength { pred: &pred, tangent: &tm, weights: &w };
        let (x, iters, _, cond) = newton(problem, &scheme, &settings, &base, &pred, &phase, &last, &w, None).map_err(|e| match e {
            ContinuationError::NewtonFailed { residual, .. } => ContinuationError::StartOffBranch { p: base.p, residual },
            e => e,
        })?;
        let o = unpack(&base, &x);
        let xo = pack(&o);
        let phase = PhaseRef::new(&o, &scheme);
        let (t, jac) = tangent_at(problem, &scheme, &o, &phase, &LastRow::Arclength { pred: &xo, tangent: &tm, weights: &w }, &w, cond)?;
        Self::build(problem, settings, o, t, iters, jac)
    }

    /// The settings in use.
    pub fn settings(&self) -> &OrbitSettings {
        &self.settings
    }

    /// Why the run stopped (once it has).
    pub fn stop_reason(&self) -> Option<&OrbitStopReason> {
        self.stop.as_ref()
    }

    /// Correct at arclength `s` from the state `st`.
    /// Also returns whether the next correction should start with this
    /// point's matrix (the chord here converged without refactorisation, or
    /// every fourth step a retry).
    fn correct_at(&self, st: &State, s: f64) -> Result<(OrbitPoint, PhaseRef, Tests, Arc<Solver>, bool, bool)> {
        let o0 = &st.point.orbit;
        let x0 = pack(o0);
        // Predictor X₀ + s t₀ + (s²/2) κ, κ the tangent's change per unit
        // arclength over the last step (dropped where the quadratic term
        // would exceed the step).
        let mut pred: Vec<f64> = x0.iter().zip(&st.point.tangent).map(|(x, t)| x + s * t).collect();
        if let Some(k) = st.curvature.as_ref().filter(|k| k.len() == pred.len() && wdot(&st.weights, k, k).sqrt() * s.abs() < 1.0) {
            pred.iter_mut().zip(k).for_each(|(p, k)| *p += 0.5 * s * s * k);
        }
        let last = LastRow::Arclength { pred: &pred, tangent: &st.point.tangent, weights: &st.weights };
        let jac0 = st.jac.as_ref().filter(|_| st.chord);
        let (x, iters, refreshed, cond) = newton(self.problem, &self.scheme, &self.settings, o0, &pred, &st.phase, &last, &st.weights, jac0)?;
        let chord_next = if jac0.is_some() { !refreshed } else { (st.point.step + 1) % 4 == 0 };
        // An easy correction (the step may grow): ≤ 3 iterations, or a
        // chord that kept the previous point's matrix and converged at a
        // rate ≤ CHORD_RATE throughout, or an orbit within 0.1 Δs of the
        // predictor (the predictor was good; the iterations only polish).
        let corr: Vec<f64> = x.iter().zip(&pred).map(|(a, b)| a - b).collect();
        let near = wdot(&st.weights, &corr, &corr).sqrt() <= 0.1 * s.abs();
        let easy = iters <= 3 || near || (jac0.is_some() && !refreshed && iters <= 5);
        let o = unpack(o0, &x);
        // The tangent's phase row is the next correction's (against this
        // orbit): the predictor then carries no spurious time shift.
        let phase = PhaseRef::new(&o, &self.scheme);
        let last = LastRow::Arclength { pred: &x, tangent: &st.point.tangent, weights: &st.weights };
        let (t, jac) = tangent_at(self.problem, &self.scheme, &o, &phase, &last, &st.weights, cond)?;
        let multipliers = if self.settings.detect.floquet { Some(multipliers_condensed(&jac.cond)?) } else { None };
        let stable = multipliers.as_ref().map(|m| m.unstable(self.settings.stability_tol) == 0);
        let tests = tests_of(&t, multipliers.as_ref());
        let point = OrbitPoint {
            orbit: o,
            tangent: t,
            arclength: st.point.arclength + s,
            step: st.point.step + 1,
            ds: s,
            newton_iterations: iters,
            multipliers,
            stable,
            bifurcations: Vec::new(),
        };
        Ok((point, phase, tests, jac, easy, chord_next))
    }

    /// Locate a zero of test `which` between `st` (s = 0) and `s1`.
    fn locate(&self, st: &State, s1: f64, g1: f64, which: fn(&Tests) -> f64, kind: CycleBifurcationKind) -> CycleBifurcation {
        let (mut a, mut ga) = (0.0, which(&st.tests));
        let (mut b, mut gb) = (s1, g1);
        let mut best: Option<OrbitPoint> = None;
        let mut side = 0i32;
        let mut located = false;
        for _ in 0..60 {
            if (b - a).abs() <= self.settings.location_tol {
                located = true;
                break;
            }
            let mut s = (a * gb - b * ga) / (gb - ga);
            if !s.is_finite() || s <= a.min(b) || s >= a.max(b) {
                s = 0.5 * (a + b);
            }
            let (pt, _, tests, _, _, _) = match self.correct_at(st, s) {
                Ok(v) => v,
                Err(_) => break,
            };
            let g = which(&tests);
            best = Some(pt);
            if g == 0.0 {
                located = true;
                a = s;
                b = s;
                break;
            }
            if g.signum() == ga.signum() {
                a = s;
                ga = g;
                if side == -1 {
                    gb *= 0.5;
                }
                side = -1;
            } else {
                b = s;
                gb = g;
                if side == 1 {
                    ga *= 0.5;
                }
                side = 1;
            }
        }
        let pt = match best {
            Some(p) => p,
            None => st.point.clone(),
        };
        CycleBifurcation {
            kind,
            orbit: pt.orbit.clone(),
            multipliers: pt.multipliers.clone(),
            located,
            location_error: (b - a).abs(),
            step: st.point.step,
            arclength: pt.arclength,
        }
    }

    fn step(&mut self) -> Result<OrbitPoint> {
        let st = self.last.clone().ok_or(ContinuationError::NonFinite { context: "no current point" })?;
        loop {
            if self.ds < self.settings.ds_min {
                return Err(ContinuationError::StepCollapsed { p: st.point.orbit.p, ds: self.ds });
            }
            let ds = self.ds;
            let (mut pt, phase, tests, jac, easy, chord) = match self.correct_at(&st, ds) {
                Ok(v) => v,
                Err(_) => {
                    self.ds *= 0.5;
                    continue;
                }
            };
            let cos = wdot(&st.weights, &pt.tangent, &st.point.tangent).clamp(-1.0, 1.0);
            if cos.acos() > self.settings.max_angle {
                self.ds *= 0.5;
                continue;
            }
            let det = self.settings.detect;
            let g0 = st.tests;
            let checks: [(bool, fn(&Tests) -> f64, CycleBifurcationKind); 3] = [
                (det.fold, |t| t.fold, CycleBifurcationKind::Fold),
                (det.floquet && det.period_doubling, |t| t.pd, CycleBifurcationKind::PeriodDoubling),
                (det.floquet && det.neimark_sacker, |t| t.ns, CycleBifurcationKind::NeimarkSacker),
            ];
            for (on, which, kind) in checks {
                let (a, b) = (which(&g0), which(&tests));
                if on && a.is_finite() && b.is_finite() && a * b < 0.0 {
                    let bif = self.locate(&st, ds, b, which, kind);
                    if confirm(&bif) {
                        pt.bifurcations.push(bif);
                    }
                }
            }
            pt.bifurcations.sort_by(|x, y| x.arclength.total_cmp(&y.arclength));
            if easy {
                self.ds = (self.ds * self.settings.step_growth).min(self.settings.ds_max);
            } else if pt.newton_iterations * 10 >= self.settings.newton_max_iter * 7 {
                self.ds *= 0.5;
            }
            // The returned point is the corrected orbit; a redistributed mesh
            // (the orbit interpolated onto it) is only the base of the next step.
            let mut base = pt.clone();
            let mut weights = st.weights.clone();
            let mut phase = phase;
            let mut jac = Some(jac);
            let mut curvature = Some(pt.tangent.iter().zip(&st.point.tangent).map(|(a, b)| (a - b) / ds).collect::<Vec<f64>>());
            if self.settings.adapt_every > 0 && (pt.step % self.settings.adapt_every) == 0 {
                if let Ok((o, t)) = adapt_mesh(&pt.orbit, &pt.tangent) {
                    base.orbit = o;
                    base.tangent = t;
                    weights = norm_weights(&base.orbit, &self.settings);
                    let nrm = wdot(&weights, &base.tangent, &base.tangent).sqrt();
                    base.tangent.iter_mut().for_each(|v| *v /= nrm);
                    phase = PhaseRef::new(&base.orbit, &self.scheme);
                    jac = None;
                    curvature = None;
                }
            }
            self.last = Some(State { point: base, phase, weights, tests, jac, chord, curvature });
            return Ok(pt);
        }
    }

    /// The next point, or `None` once the run has stopped.
    pub fn next_point(&mut self) -> Option<Result<OrbitPoint>> {
        if let Some(p) = self.pending.take() {
            return Some(Ok(p));
        }
        if self.done {
            return None;
        }
        if self.steps >= self.settings.max_steps {
            self.done = true;
            self.stop = Some(OrbitStopReason::MaxSteps);
            return None;
        }
        self.steps += 1;
        match self.step() {
            Ok(pt) => {
                if pt.orbit.p < self.settings.p_min || pt.orbit.p > self.settings.p_max {
                    self.done = true;
                    self.stop = Some(OrbitStopReason::ParameterBound);
                } else if pt.orbit.period > self.settings.period_max {
                    self.done = true;
                    self.stop = Some(OrbitStopReason::PeriodBound);
                }
                Some(Ok(pt))
            }
            Err(e) => {
                self.done = true;
                self.stop = Some(OrbitStopReason::Error(e.clone()));
                Some(Err(e))
            }
        }
    }

    /// Run to the end and collect the family.
    pub fn run(mut self) -> OrbitBranch {
        let mut points = Vec::new();
        let mut bifurcations = Vec::new();
        while let Some(r) = self.next_point() {
            match r {
                Ok(p) => {
                    bifurcations.extend(p.bifurcations.iter().cloned());
                    points.push(p);
                }
                Err(_) => break,
            }
        }
        let stop_reason = self.stop.clone().unwrap_or(OrbitStopReason::MaxSteps);
        OrbitBranch { points, bifurcations, stop_reason }
    }
}

/// A located candidate is kept if its multipliers show the event:
/// period doubling a real multiplier near `−1`, Neimark–Sacker a complex
/// pair near the unit circle (a neutral saddle, `μ₁ μ₂ = 1` with real
/// multipliers, is dropped).
fn confirm(b: &CycleBifurcation) -> bool {
    let Some(m) = &b.multipliers else { return b.kind == CycleBifurcationKind::Fold };
    let tol = if b.located { 1e-3 } else { 5e-2 };
    match b.kind {
        CycleBifurcationKind::Fold => true,
        CycleBifurcationKind::PeriodDoubling => m.nontrivial.iter().any(|z| (z + 1.0).norm() < tol),
        CycleBifurcationKind::NeimarkSacker => m
            .nontrivial
            .iter()
            .any(|z| z.im.abs() > 1e-6 && (z.norm() - 1.0).abs() < tol),
    }
}

impl<P: Problem> Iterator for OrbitContinuation<'_, P>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    type Item = Result<OrbitPoint>;
    fn next(&mut self) -> Option<Self::Item> {
        self.next_point()
    }
}

/// `o` on a mesh of the same size redistributed by AUTO's rule (see
/// [`OrbitSettings::adapt_every`]): each interval carries an equal share of
/// `∫ |u^{(NCOL)}|^{1/NCOL} dτ`. The orbit is interpolated, not corrected.
pub fn adapted_mesh_orbit(o: &Orbit) -> Result<Orbit> {
    let zeros = vec![0.0; o.u.len() + 2];
    Ok(adapt_mesh(o, &zeros)?.0)
}

/// Redistribute the mesh so that each interval carries an equal share of
/// `∫ |u^{(NCOL)}|^{1/NCOL} dτ` (AUTO's rule: the `NCOL`-th derivative,
/// constant on each interval, estimated from the node values, its
/// piecewise-constant density integrated and inverted); the orbit and the
/// tangent are interpolated onto the new mesh.
fn adapt_mesh(o: &Orbit, tangent: &[f64]) -> Result<(Orbit, Vec<f64>)> {
    let m = o.ncol;
    let n = o.n;
    // The NCOL-th derivative of the interpolant on each interval: the NCOL-th
    // finite difference of the equidistant nodes over (h/NCOL)^NCOL.
    let mut binom = vec![1.0; m + 1];
    for i in 1..=m {
        binom[i] = binom[i - 1] * (m - i + 1) as f64 / i as f64;
    }
    let mut dens = vec![0.0; o.ntst];
    for j in 0..o.ntst {
        let h = o.mesh[j + 1] - o.mesh[j];
        let hi = h / m as f64;
        let mut d = 0.0f64;
        for a in 0..n {
            let mut v = 0.0;
            for i in 0..=m {
                let sgn = if (m - i) % 2 == 0 { 1.0 } else { -1.0 };
                v += sgn * binom[i] * o.node(j, i)[a];
            }
            d = d.max((v / hi.powi(m as i32)).abs());
        }
        dens[j] = d.powf(1.0 / m as f64).max(1e-12);
    }
    // Smooth the density (neighbour average, periodic) for a stable mesh.
    let nn = o.ntst;
    let sm: Vec<f64> = (0..nn).map(|j| 0.25 * dens[(j + nn - 1) % nn] + 0.5 * dens[j] + 0.25 * dens[(j + 1) % nn]).collect();
    let mut cum = vec![0.0; nn + 1];
    for j in 0..nn {
        cum[j + 1] = cum[j] + sm[j] * (o.mesh[j + 1] - o.mesh[j]);
    }
    let total = cum[nn];
    if !(total > 0.0) || !total.is_finite() {
        return Err(ContinuationError::NonFinite { context: "mesh density" });
    }
    let mut mesh = vec![0.0; nn + 1];
    mesh[nn] = 1.0;
    let mut j = 0;
    for k in 1..nn {
        let target = total * k as f64 / nn as f64;
        while cum[j + 1] < target {
            j += 1;
        }
        mesh[k] = o.mesh[j] + (target - cum[j]) / sm[j];
    }
    if mesh.windows(2).any(|w| !(w[1] > w[0])) {
        return Err(ContinuationError::NonFinite { context: "adapted mesh" });
    }
    let new = o.remesh(&mesh);
    let nu = o.u.len();
    let t_orbit = Orbit { u: tangent[..nu].to_vec(), rotation: vec![0.0; n], ..o.clone() };
    let mut t = t_orbit.remesh(&mesh).u;
    t.push(tangent[nu]);
    t.push(tangent[nu + 1]);
    Ok((new, t))
}

/// Start the family of doubled orbits at a located period doubling: the
/// doubled orbit (period `2T`, `2 NTST` intervals) plus `ε` times the
/// critical eigenfunction (the variational solution over two periods from
/// the eigenvector of `μ ≈ −1`), corrected at fixed projection on it.
/// `settings.ntst` is replaced by `2 NTST` of the orbit.
pub fn switch_period_doubling<'a, P: Problem>(
    problem: &'a P,
    pd: &CycleBifurcation,
    amplitude: f64,
    settings: OrbitSettings,
) -> Result<OrbitContinuation<'a, P>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    if pd.kind != CycleBifurcationKind::PeriodDoubling {
        return Err(ContinuationError::BranchSwitchFailed { reason: "not a period doubling".into() });
    }
    let o = &pd.orbit;
    check_orbit(problem, o)?;
    let s = Scheme::new(o.ncol);
    let (m, mono, blocks) = multipliers_of(o, &s, &tfx_at(problem, o, &s)?)?;
    let mu = m
        .nontrivial
        .iter()
        .min_by(|a, b| (*a + 1.0).norm().total_cmp(&(*b + 1.0).norm()))
        .copied()
        .ok_or_else(|| ContinuationError::BranchSwitchFailed { reason: "no multiplier".into() })?;
    if (mu + 1.0).norm() > 0.05 || mu.im.abs() > 1e-6 {
        return Err(ContinuationError::BranchSwitchFailed { reason: format!("no multiplier near -1 (closest {mu})") });
    }
    let v = floquet::real_eigenvector(&mono, mu.re)?;
    let (w1, _) = floquet::propagate(o.n, s.m, &blocks, &v);
    let mut mode = w1.clone();
    mode.extend(w1.iter().map(|x| x * mu.re));
    let mut mesh: Vec<f64> = o.mesh.iter().map(|t| 0.5 * t).collect();
    mesh.extend(o.mesh[1..].iter().map(|t| 0.5 + 0.5 * t));
    let mut u = o.u.clone();
    for k in 0..o.nodes() {
        for a in 0..o.n {
            u.push(o.u[k * o.n + a] + o.rotation[a]);
        }
    }
    let doubled = Orbit {
        n: o.n,
        ntst: 2 * o.ntst,
        ncol: o.ncol,
        mesh,
        u,
        period: 2.0 * o.period,
        p: o.p,
        rotation: o.rotation.iter().map(|r| 2.0 * r).collect(),
    };
    let settings = OrbitSettings { ntst: 2 * o.ntst, ncol: o.ncol, ..settings };
    settings.validate()?;
    OrbitContinuation::along_mode(problem, settings, doubled, mode, amplitude)
}

//! Newton correctors: at fixed parameter (start point) and on the bordered
//! pseudo-arclength system, plus the tangent computation.
//!
//! ## Convergence test (scale-aware)
//!
//! An iterate `z = (x, p)` reached by the update `Δz = (Δx, Δp)` is accepted
//! when both tests hold:
//!
//! * **update** (AUTO's `EPSU` / `EPSL`, relative to the state's own size):
//!   `‖Δx‖_w ≤ newton_tol · (1 + ‖x‖_w)` and `|Δp| ≤ newton_tol · (1 + |p|)`,
//!   with `‖x‖²_w = (1/n) Σ wᵢ xᵢ²`;
//! * **residual** (a backward error, relative to the size of `f`'s linear terms):
//!   `‖f‖_∞ ≤ residual_tol · ‖f‖_ref`, with
//!   `‖f‖_ref = ‖f_x‖_∞ (‖x‖_∞ + 1) + ‖f_p‖_∞ (|p| + 1)` ([`residual_scale`]).
//!
//! Both are invariant under a rescaling `f → s f` of the vector field, so a
//! problem and `s f` give the same points for any `s > 0`. The update test is
//! never skipped: a predictor is accepted only after one update has shown it
//! is already converged. Next to a singular bordered matrix the update stalls
//! at round-off (`‖Δz‖ ≈ cond · ε`); an update that did not shrink by half
//! after two iterations is then accepted when the residual test holds, and the
//! correction is flagged as not converged ([`Corrected::converged`]), with its
//! last update as the error estimate.

use super::derivatives::Linearization;
use super::error::{ContinuationError, Result};
use super::linalg::Weights;
use super::problem::{DimAllocator, Problem, StateDim};
use super::settings::ContinuationSettings;
use super::solver::{BorderedSolver, DenseSolver};
use nalgebra::{DefaultAllocator, OVector, U1};

/// A point corrected onto the branch, with the linearisation `L` at that
/// point (dense [`Linearization`] by default).
#[derive(Clone)]
pub(crate) struct Corrected<N: StateDim, L = Linearization<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub x: OVector<f64, N>,
    pub p: f64,
    pub lin: L,
    pub iterations: usize,
    /// The update test held at acceptance (not a stall or the iteration budget).
    pub converged: bool,
    /// Error estimate in `x` (`‖·‖_∞` of the last update; 0 for an exact point).
    pub err_x: f64,
    /// Error estimate in `p` (`|Δp|` of the last update).
    pub err_p: f64,
    /// Contraction rate of the corrector: the relative size of its second
    /// update over its first (`0` when the first update already met the
    /// update test or was at round-off). For the chord iteration started at
    /// the predictor this is `∝ ‖z − z_pred‖ ∝ Δs²` (the step control's input).
    pub contraction: f64,
}

/// Updates smaller than this (relative) are round-off: no contraction is read from them.
const CONTRACTION_FLOOR: f64 = 1e-13;

/// The contraction `r₂ / r₁` from the first two relative updates.
fn contraction_of(r1: f64, r2: f64) -> f64 {
    if r1.is_finite() && r2.is_finite() && r1 > CONTRACTION_FLOOR {
        r2 / r1
    } else {
        0.0
    }
}

impl<N: StateDim, L> Corrected<N, L>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// A point taken as it is (no correction), e.g. an accepted branch point.
    pub(crate) fn at(x: OVector<f64, N>, p: f64, lin: L) -> Self {
        Corrected { x, p, lin, iterations: 0, converged: true, err_x: 0.0, err_p: 0.0, contraction: 0.0 }
    }
}

pub(crate) fn max_abs<N: StateDim>(v: &OVector<f64, N>) -> f64
where
    DefaultAllocator: DimAllocator<N>,
{
    v.iter().fold(0.0f64, |m, a| if a.is_nan() { f64::NAN } else { m.max(a.abs()) })
}

/// Reference size of `f` at `(x, p)` for the residual test:
/// `‖f_x‖_∞ (‖x‖_∞ + 1) + ‖f_p‖_∞ (|p| + 1)` (`‖f_x‖_∞` the maximum row sum),
/// the magnitude of `f`'s linear terms; the round-off floor of `f` at a
/// solution is about `ε` times this. Scales like `f`.
pub(crate) fn residual_scale_with<N: StateDim, B: BorderedSolver<N>>(solver: &B, lin: &B::Lin, x: &OVector<f64, N>, p: f64) -> f64
where
    DefaultAllocator: DimAllocator<N>,
{
    solver.fx_norm_inf(lin) * (max_abs(x) + 1.0) + max_abs(B::fp(lin)) * (p.abs() + 1.0)
}

/// `‖f‖_∞ ≤ residual_tol · residual_scale` (see the module documentation).
pub(crate) fn residual_ok_with<N: StateDim, B: BorderedSolver<N>>(solver: &B, lin: &B::Lin, x: &OVector<f64, N>, p: f64, s: &ContinuationSettings) -> bool
where
    DefaultAllocator: DimAllocator<N>,
{
    max_abs(B::f(lin)) <= s.residual_tol * residual_scale_with(solver, lin, x, p)
}

/// [`residual_ok_with`] for a dense linearisation.
pub(crate) fn residual_ok<N: StateDim>(lin: &Linearization<N>, x: &OVector<f64, N>, p: f64, s: &ContinuationSettings) -> bool
where
    DefaultAllocator: DimAllocator<N>,
{
    residual_ok_with(&DenseSolver::new(), lin, x, p, s)
}

/// Relative size of an update `(Δx, Δp)` landing at `(x, p)`:
/// `max(‖Δx‖_w / (1 + ‖x‖_w), |Δp| / (1 + |p|))`; the update test is
/// `relative_update ≤ newton_tol`.
pub(crate) fn relative_update<N: StateDim>(w: &Weights<N>, dx: &OVector<f64, N>, dp: f64, x: &OVector<f64, N>, p: f64) -> f64
where
    DefaultAllocator: DimAllocator<N>,
{
    let rx = w.norm(dx, 0.0) / (1.0 + w.norm(x, 0.0));
    let rp = dp.abs() / (1.0 + p.abs());
    if rx.is_nan() || rp.is_nan() {
        f64::NAN
    } else {
        rx.max(rp)
    }
}

/// Newton at fixed `p` on `f(x, p) = 0` with the dense Jacobian ([`correct_fixed_p_with`]).
pub(crate) fn correct_fixed_p<P: Problem>(
    problem: &P,
    x0: &OVector<f64, P::N>,
    p: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<Corrected<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    correct_fixed_p_with(&mut DenseSolver::new(), problem, x0, p, s, w)
}

/// Newton at fixed `p` on `f(x, p) = 0`: each update solves
/// `[[f_x, f_p], [0, 1]] (Δx, Δp) = (−f, 0)`, i.e. `f_x Δx = −f`, `Δp = 0`.
pub(crate) fn correct_fixed_p_with<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    x0: &OVector<f64, P::N>,
    p: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<Corrected<P::N, B::Lin>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let (nd, _) = x0.shape_generic();
    let zero = OVector::<f64, P::N>::zeros_generic(nd, U1);
    let mut x = x0.clone();
    let mut rel = f64::INFINITY;
    let mut prev_rel = f64::INFINITY;
    let mut res = f64::INFINITY;
    let mut err_x = f64::INFINITY;
    for k in 0..=s.newton_max_iter {
        let lin = solver.linearize(problem, &x, p);
        if !B::is_finite(&lin) {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian during the correction at fixed p" });
        }
        res = max_abs(B::f(&lin));
        let stalled = k >= 2 && rel > 0.5 * prev_rel;
        if k >= 1 && residual_ok_with(&*solver, &lin, &x, p, s) && (rel <= s.newton_tol || stalled || k == s.newton_max_iter) {
            let converged = rel <= s.newton_tol;
            return Ok(Corrected { x, p, lin, iterations: k, converged, err_x, err_p: 0.0, contraction: 0.0 });
        }
        if k == s.newton_max_iter {
            break;
        }
        solver.factor(&lin, B::fp(&lin), &zero, 1.0, (&zero, 1.0), "f_x at fixed p")?;
        let (dx, _) = solver.solve(&(-B::f(&lin)), 0.0)?;
        x += &dx;
        prev_rel = rel;
        rel = relative_update(w, &dx, 0.0, &x, p);
        err_x = max_abs(&dx);
        if !rel.is_finite() {
            break;
        }
    }
    Err(ContinuationError::NewtonFailed { iterations: s.newton_max_iter, residual: res })
}

/// Factor the pseudo-arclength matrix `[[f_x, f_p], [(w/n)∘t_x, θ² t_p]]`.
fn factor_arclength<N: StateDim, B: BorderedSolver<N>>(
    solver: &mut B,
    lin: &B::Lin,
    tx: &OVector<f64, N>,
    tp: f64,
    w: &Weights<N>,
    context: &'static str,
) -> Result<()>
where
    DefaultAllocator: DimAllocator<N>,
{
    let cx = tx.component_mul(&w.wx);
    solver.factor(lin, B::fp(lin), &cx, w.wp * tp, (tx, tp), context)
}

/// Corrector on the bordered pseudo-arclength system
///
/// ```text
/// f(x, p) = 0,
/// ⟨(t_x, t_p), (x − x_pred, p − p_pred)⟩_w = 0,
/// ```
///
/// whose Jacobian is `[[f_x, f_p], [(w/n)∘t_x, θ² t_p]]`, started at the
/// predictor: first the chord iteration ([`correct_chord`]: the Jacobian
/// of the predictor reused, `f64` residuals only, a fresh Jacobian at the
/// accepted point); if that does not converge cleanly, full Newton from the
/// predictor ([`correct_arclength_from`], which also has the stall test).
pub(crate) fn correct_arclength<P: Problem>(
    problem: &P,
    x_pred: &OVector<f64, P::N>,
    p_pred: f64,
    tx: &OVector<f64, P::N>,
    tp: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<Corrected<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    correct_arclength_with(&mut DenseSolver::new(), problem, None, x_pred, p_pred, tx, tp, s, w)
}

/// [`correct_arclength`] with any [`BorderedSolver`]; the chord iteration starts, when `factored`
/// is `Some(lin)`, from the solver's current factorisation (the previous
/// point's `f_x`, `f_p`, linearised as `lin`) with its last row replaced
/// by the new tangent ([`BorderedSolver::reborder`]) instead of a new
/// linearisation and factorisation at the predictor; the chord's refresh
/// rule replaces that Jacobian when the contraction is slow.
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct_arclength_with<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    factored: Option<&B::Lin>,
    x_pred: &OVector<f64, P::N>,
    p_pred: f64,
    tx: &OVector<f64, P::N>,
    tp: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<Corrected<P::N, B::Lin>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    if let Some(c) = correct_chord(solver, problem, factored, x_pred, p_pred, tx, tp, s, w) {
        return Ok(c);
    }
    correct_arclength_from_with(solver, problem, x_pred, p_pred, x_pred, p_pred, tx, tp, s, w)
}

/// Largest accepted contraction `‖Δz_k‖ / ‖Δz_{k−1}‖` of the chord iteration
/// before the Jacobian is refreshed at the current iterate.
const CHORD_MAX_RATE: f64 = 0.25;
/// Cap on the chord updates (in all) before giving up to full Newton.
const CHORD_MAX_UPDATES: usize = 30;

/// Chord (simplified Newton) corrector on the bordered system, started at
/// the predictor, with the Jacobian of the predictor (or, with `factored`,
/// the solver's current factorisation with the new last row); the Jacobian is
/// refreshed at the current iterate when an update does not shrink by
/// [`CHORD_MAX_RATE`] (Shamanskii), at most `newton_max_iter` Jacobians.
///
/// Accepted with the update and residual tests of the module documentation
/// (at least one update is always computed, so the predictor itself is never
/// accepted untested): an iterate whose update passes the update test is
/// linearised (the tangent, the stability and the test functions need that
/// Jacobian anyway), and the residual test, with the scale of the chord's
/// Jacobian and again with the new one's, reads `f` from that
/// linearisation (no separate `f64` residual for the accepted iterate). `None` on any
/// difficulty (non-finite values, a singular bordered matrix, no
/// convergence): the caller falls back to full Newton. The reported
/// `iterations` is the Newton-equivalent count `j + ⌈log₂ m⌉` (`j` new
/// Jacobians, `m` updates: with rate `θ` chord needs `m` updates where
/// Newton needs about `1 + log₂ m`), so that the step control reacts as it
/// does to Newton.
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct_chord<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    factored: Option<&B::Lin>,
    x_pred: &OVector<f64, P::N>,
    p_pred: f64,
    tx: &OVector<f64, P::N>,
    tp: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Option<Corrected<P::N, B::Lin>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    const CONTEXT: &str = "bordered Jacobian in the chord corrector";
    let reused = factored.filter(|_| solver.reborder(&tx.component_mul(&w.wx), w.wp * tp).unwrap_or(false));
    let (mut scale, mut f) = match reused {
        Some(lin) => {
            let f = problem.residual(x_pred, p_pred);
            if f.iter().any(|v| !v.is_finite()) {
                return None;
            }
            (residual_scale_with(&*solver, lin, x_pred, p_pred), f)
        }
        None => {
            let lin0 = solver.linearize(problem, x_pred, p_pred);
            if !B::is_finite(&lin0) {
                return None;
            }
            factor_arclength(solver, &lin0, tx, tp, w, CONTEXT).ok()?;
            (residual_scale_with(&*solver, &lin0, x_pred, p_pred), B::f(&lin0).clone())
        }
    };
    // a reused factorisation is not counted as a Jacobian of this step
    let mut jacobians = if reused.is_some() { 0 } else { 1usize };
    let mut x = x_pred.clone();
    let mut p = p_pred;
    let mut g = 0.0;
    let mut prev_rel = f64::INFINITY;
    let mut updates = 0usize;
    // the first two relative updates (the contraction at the predictor)
    let (mut r1, mut r2) = (f64::NAN, f64::NAN);
    while updates < CHORD_MAX_UPDATES {
        f.neg_mut();
        let (dx, dp) = solver.solve(&f, -g).ok()?;
        f.neg_mut();
        let xn = &x + &dx;
        let pn = p + dp;
        let rel = relative_update(w, &dx, dp, &xn, pn);
        if !rel.is_finite() {
            return None;
        }
        if r1.is_nan() {
            r1 = rel;
        } else if r2.is_nan() {
            r2 = rel;
        }
        if rel > s.newton_tol && rel > CHORD_MAX_RATE * prev_rel {
            // slow contraction: refresh the Jacobian here (the update is discarded)
            if jacobians >= s.newton_max_iter {
                return None;
            }
            let lin = solver.linearize(problem, &x, p);
            if !B::is_finite(&lin) {
                return None;
            }
            scale = residual_scale_with(&*solver, &lin, &x, p);
            factor_arclength(solver, &lin, tx, tp, w, CONTEXT).ok()?;
            jacobians += 1;
            prev_rel = f64::INFINITY;
            continue;
        }
        updates += 1;
        x = xn;
        p = pn;
        prev_rel = rel;
        if rel <= s.newton_tol {
            // converged in z: the linearisation there (needed for the
            // tangent anyway) supplies f (the residual's value; the same bits
            // for the swimmer's hook, up to rounding for dual-number sweeps)
            let lin = solver.linearize(problem, &x, p);
            if !B::is_finite(&lin) {
                return None;
            }
            if max_abs(B::f(&lin)) <= s.residual_tol * scale {
                if !residual_ok_with(&*solver, &lin, &x, p, s) {
                    return None;
                }
                let iterations = (jacobians + (usize::BITS - (updates - 1).leading_zeros()) as usize).max(1);
                let (err_x, err_p) = (max_abs(&dx), dp.abs());
                let contraction = if r2.is_nan() { 0.0 } else { contraction_of(r1, r2) };
                return Some(Corrected { x, p, lin, iterations, converged: true, err_x, err_p, contraction });
            }
            // converged in z but not in f (round-off next to a singular
            // bordered matrix): leave it to Newton's stall test
            return None;
        }
        f = problem.residual(&x, p);
        if f.iter().any(|v| !v.is_finite()) {
            return None;
        }
        g = w.dot(tx, tp, &(&x - x_pred), p - p_pred);
    }
    None
}

/// Newton on the bordered system with the hyperplane through
/// `(x_pred, p_pred)` orthogonal to `(t_x, t_p)`, started at `(x_start, p_start)`
/// (which need not lie on the hyperplane).
///
/// Accepted after at least one update when the residual test holds and
/// either the update test holds, or the update has stalled at round-off (it
/// did not shrink by half from the previous one, which happens next to a
/// singular bordered Jacobian where `‖Δz‖ ≈ cond · ε`), or the iteration
/// budget is exhausted; in the last two cases the iterate of smallest
/// residual passing the residual test (the start included) is accepted,
/// flagged `converged = false`. Otherwise [`ContinuationError::NewtonFailed`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct_arclength_from<P: Problem>(
    problem: &P,
    x_start: &OVector<f64, P::N>,
    p_start: f64,
    x_pred: &OVector<f64, P::N>,
    p_pred: f64,
    tx: &OVector<f64, P::N>,
    tp: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<Corrected<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    correct_arclength_from_with(&mut DenseSolver::new(), problem, x_start, p_start, x_pred, p_pred, tx, tp, s, w)
}

/// [`correct_arclength_from`] with any [`BorderedSolver`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct_arclength_from_with<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    x_start: &OVector<f64, P::N>,
    p_start: f64,
    x_pred: &OVector<f64, P::N>,
    p_pred: f64,
    tx: &OVector<f64, P::N>,
    tp: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<Corrected<P::N, B::Lin>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let mut x = x_start.clone();
    let mut p = p_start;
    let mut rel = f64::INFINITY;
    let mut prev_rel = f64::INFINITY;
    let (mut err_x, mut err_p) = (f64::INFINITY, f64::INFINITY);
    let mut res = f64::INFINITY;
    let mut best: Option<Corrected<P::N, B::Lin>> = None;
    let mut best_res = f64::INFINITY;
    let (mut r1, mut r2) = (f64::NAN, f64::NAN);
    for k in 0..=s.newton_max_iter {
        let lin = solver.linearize(problem, &x, p);
        if !B::is_finite(&lin) {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian during correction" });
        }
        res = max_abs(B::f(&lin));
        let f_ok = residual_ok_with(&*solver, &lin, &x, p, s);
        let stalled = k >= 2 && rel > 0.5 * prev_rel;
        let contraction = if r2.is_nan() { 0.0 } else { contraction_of(r1, r2) };
        if k >= 1 && f_ok && (rel <= s.newton_tol || stalled || k == s.newton_max_iter) {
            let converged = rel <= s.newton_tol;
            // a stall next to a singular bordered matrix: the iterate of
            // smallest residual (the solution set is ill-determined there)
            if !converged && best_res < res {
                if let Some(b) = best {
                    return Ok(b);
                }
            }
            return Ok(Corrected { x, p, lin, iterations: k, converged, err_x, err_p, contraction });
        }
        if k == s.newton_max_iter {
            break;
        }
        let g = w.dot(tx, tp, &(&x - x_pred), p - p_pred);
        if let Err(e) = factor_arclength(solver, &lin, tx, tp, w, "bordered Jacobian in the corrector") {
            // Numerically singular at an iterate that passes the residual
            // test on the hyperplane: a branch point to working precision
            // (no update can be computed; its error is that of the residual).
            if f_ok && g.abs() <= s.newton_tol * (1.0 + w.norm(&x, p)) {
                let (err_x, err_p) = if k == 0 { (0.0, 0.0) } else { (err_x, err_p) };
                return Ok(Corrected { x, p, lin, iterations: k, converged: true, err_x, err_p, contraction });
            }
            return Err(e);
        }
        let (dx, dp) = solver.solve(&(-B::f(&lin)), -g)?;
        if f_ok && res < best_res {
            // the start's error estimate is its first update
            let (ex, ep) = if k == 0 { (max_abs(&dx), dp.abs()) } else { (err_x, err_p) };
            best_res = res;
            best = Some(Corrected { x: x.clone(), p, lin, iterations: k, converged: false, err_x: ex, err_p: ep, contraction });
        }
        x += &dx;
        p += dp;
        prev_rel = rel;
        rel = relative_update(w, &dx, dp, &x, p);
        if r1.is_nan() {
            r1 = rel;
        } else if r2.is_nan() {
            r2 = rel;
        }
        err_x = max_abs(&dx);
        err_p = dp.abs();
        if !rel.is_finite() {
            break;
        }
    }
    match best {
        Some(b) => Ok(b),
        None => Err(ContinuationError::NewtonFailed { iterations: s.newton_max_iter, residual: res }),
    }
}

/// Unit tangent `τ` from `[[f_x, f_p], [cᵀ]] τ = (0, 1)` with `c` the weighted
/// previous tangent, normalised to `‖τ‖_w = 1` (orientation `⟨t_prev, τ⟩_w > 0`),
/// with any [`BorderedSolver`]; the factorisation stays in `solver`.
pub(crate) fn unit_tangent_with<N: StateDim, B: BorderedSolver<N>>(
    solver: &mut B,
    lin: &B::Lin,
    tx_prev: &OVector<f64, N>,
    tp_prev: f64,
    w: &Weights<N>,
) -> Result<(OVector<f64, N>, f64)>
where
    DefaultAllocator: DimAllocator<N>,
{
    factor_arclength(solver, lin, tx_prev, tp_prev, w, "bordered Jacobian for the tangent")?;
    let (nd, _) = tx_prev.shape_generic();
    let (tx, tp) = solver.solve(&OVector::<f64, N>::zeros_generic(nd, U1), 1.0)?;
    let nrm = w.norm(&tx, tp);
    if !nrm.is_finite() || nrm == 0.0 {
        return Err(ContinuationError::NonFinite { context: "tangent" });
    }
    Ok((tx / nrm, tp / nrm))
}

/// Unit tangent at a corrected point.
#[derive(Clone)]
pub(crate) struct TangentInfo<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub tx: OVector<f64, N>,
    pub tp: f64,
    /// `sign det [[f_x, f_p], [(w/n)∘t_prevᵀ, θ² t_p,prev]]` — same sign as
    /// `det [[f_x, f_p], [τᵀ]]` because `⟨t_prev, τ⟩_w > 0`.
    pub det_sign: f64,
    pub log_abs_det: f64,
}

/// Tangent `τ` from `[[f_x, f_p], [c ᵀ]] τ = (0, 1)` with `c` the weighted previous
/// tangent, normalised to `‖τ‖_w = 1`; orientation `⟨t_prev, τ⟩_w > 0`
/// ([`unit_tangent_with`], dense, with the determinant's sign).
pub(crate) fn tangent<N: StateDim>(
    lin: &Linearization<N>,
    tx_prev: &OVector<f64, N>,
    tp_prev: f64,
    w: &Weights<N>,
) -> Result<TangentInfo<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let mut solver = DenseSolver::new();
    let (tx, tp) = unit_tangent_with(&mut solver, lin, tx_prev, tp_prev, w)?;
    let lu = solver.lu.as_ref().ok_or(ContinuationError::SingularJacobian { context: "bordered Jacobian for the tangent" })?;
    Ok(TangentInfo { tx, tp, det_sign: lu.det_sign(), log_abs_det: lu.log_abs_det() })
}

//! Newton correctors: at fixed parameter (start point) and on the bordered
//! pseudo-arclength system, plus the tangent computation.

use super::derivatives::{linearize, Linearization};
use super::error::{ContinuationError, Result};
use super::linalg::{bordered, extend, split_ext, Lu, Weights};
use super::problem::{DimAllocator, Problem, StateDim};
use nalgebra::Dim;
use super::settings::ContinuationSettings;
use nalgebra::{DefaultAllocator, OVector};

/// A point corrected onto the branch, with the linearisation at that point.
#[derive(Clone)]
pub(crate) struct Corrected<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub x: OVector<f64, N>,
    pub p: f64,
    pub lin: Linearization<N>,
    pub iterations: usize,
}

fn max_abs<N: StateDim>(v: &OVector<f64, N>) -> f64
where
    DefaultAllocator: DimAllocator<N>,
{
    v.iter().fold(0.0f64, |m, a| if a.is_nan() { f64::NAN } else { m.max(a.abs()) })
}

/// Newton at fixed `p` on `f(x, p) = 0` with the `n × n` Jacobian `f_x`.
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
    let mut x = x0.clone();
    let mut last_step = f64::INFINITY;
    let mut prev_step = f64::INFINITY;
    let mut res = f64::INFINITY;
    for k in 0..=s.newton_max_iter {
        let lin = linearize(problem, &x, p);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian at the start" });
        }
        res = max_abs(&lin.f);
        let stalled = k >= 2 && last_step > 0.5 * prev_step;
        if res <= s.residual_tol && (last_step <= s.newton_tol || res == 0.0 || stalled || k == s.newton_max_iter) {
            return Ok(Corrected { x, p, lin, iterations: k });
        }
        if k == s.newton_max_iter {
            break;
        }
        let lu = Lu::new(lin.fx.clone(), "f_x at the start point")?;
        let dx = lu.solve(&(-&lin.f));
        prev_step = last_step;
        last_step = w.norm(&dx, 0.0);
        if !last_step.is_finite() {
            break;
        }
        x += dx;
    }
    Err(ContinuationError::NewtonFailed { iterations: s.newton_max_iter, residual: res })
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
/// predictor ([`correct_arclength_from`], which also has the convergence test).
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
    if let Some(c) = correct_chord(problem, x_pred, p_pred, tx, tp, s, w) {
        return Ok(c);
    }
    correct_arclength_from(problem, x_pred, p_pred, x_pred, p_pred, tx, tp, s, w)
}

/// Largest accepted contraction `‖Δz_k‖ / ‖Δz_{k−1}‖` of the chord iteration
/// before the Jacobian is refreshed at the current iterate.
const CHORD_MAX_RATE: f64 = 0.25;
/// Cap on the chord updates (in all) before giving up to full Newton.
const CHORD_MAX_UPDATES: usize = 30;

/// Chord (simplified Newton) corrector on the bordered system, started at
/// the predictor, with the Jacobian of the predictor; the Jacobian is
/// refreshed at the current iterate when an update does not shrink by
/// [`CHORD_MAX_RATE`] (Shamanskii), at most `newton_max_iter` Jacobians.
///
/// Accepted with exactly Newton's criterion (`‖f‖_∞ ≤ residual_tol` and the
/// last update `‖Δz‖_w ≤ newton_tol`), then linearised afresh at the
/// accepted point (the tangent, the stability and the test functions need
/// that Jacobian anyway). `None` on any difficulty (non-finite values, a
/// singular bordered matrix, no convergence): the caller falls back to full
/// Newton. The reported `iterations` is the Newton-equivalent count
/// `j + ⌈log₂ m⌉` (`j` Jacobians, `m` updates: with rate `θ` chord needs
/// `m` updates where Newton needs about `1 + log₂ m`), so that the step
/// control reacts as it does to Newton.
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct_chord<P: Problem>(
    problem: &P,
    x_pred: &OVector<f64, P::N>,
    p_pred: f64,
    tx: &OVector<f64, P::N>,
    tp: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Option<Corrected<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let nd = problem.dim();
    let cx = tx.component_mul(&w.wx);
    let cp = w.wp * tp;
    let lin0 = linearize(problem, x_pred, p_pred);
    if !lin0.is_finite() {
        return None;
    }
    if max_abs(&lin0.f) <= s.residual_tol {
        // on the hyperplane with f = 0: as Newton at k = 0
        return Some(Corrected { x: x_pred.clone(), p: p_pred, lin: lin0, iterations: 0 });
    }
    let mut lu = Lu::new(bordered(&lin0, &cx, cp), "bordered Jacobian in the chord corrector").ok()?;
    let mut jacobians = 1usize;
    let mut x = x_pred.clone();
    let mut p = p_pred;
    let mut f = lin0.f;
    let mut g = 0.0;
    let mut prev_step = f64::INFINITY;
    let mut updates = 0usize;
    while updates < CHORD_MAX_UPDATES {
        let mut rhs = extend(&f, g);
        rhs.neg_mut();
        let dz = lu.solve(&rhs);
        let (dx, dp) = split_ext(&dz, nd);
        let step = w.norm(&dx, dp);
        if !step.is_finite() {
            return None;
        }
        if step > s.newton_tol && step > CHORD_MAX_RATE * prev_step {
            // slow contraction: refresh the Jacobian here (the update is discarded)
            if jacobians >= s.newton_max_iter {
                return None;
            }
            let lin = linearize(problem, &x, p);
            if !lin.is_finite() {
                return None;
            }
            lu = Lu::new(bordered(&lin, &cx, cp), "bordered Jacobian in the chord corrector").ok()?;
            jacobians += 1;
            prev_step = f64::INFINITY;
            continue;
        }
        updates += 1;
        x += dx;
        p += dp;
        prev_step = step;
        f = problem.residual(&x, p);
        if f.iter().any(|v| !v.is_finite()) {
            return None;
        }
        if step <= s.newton_tol {
            if max_abs(&f) <= s.residual_tol {
                let lin = linearize(problem, &x, p);
                if !lin.is_finite() || max_abs(&lin.f) > s.residual_tol {
                    return None;
                }
                let iterations = jacobians + (usize::BITS - (updates - 1).leading_zeros()) as usize;
                return Some(Corrected { x, p, lin, iterations });
            }
            // converged in z but not in f (round-off next to a singular
            // bordered matrix): leave it to Newton's stall test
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
/// Converged when `‖f‖_∞ ≤ residual_tol` and either `‖Δz‖_w ≤ newton_tol`, or
/// the update has stalled at round-off (it did not shrink by half from the
/// previous one, which happens next to a singular bordered Jacobian where
/// `‖Δz‖ ≈ cond · ε`), or the iteration budget is exhausted (the best
/// iterate with `‖f‖_∞ ≤ residual_tol` is accepted). Otherwise
/// [`ContinuationError::NewtonFailed`].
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
    let nd = problem.dim();
    let n = nd.value();
    let cx = tx.component_mul(&w.wx);
    let cp = w.wp * tp;
    let mut x = x_start.clone();
    let mut p = p_start;
    let g0 = w.dot(tx, tp, &(&x - x_pred), p - p_pred);
    // On the hyperplane (the predictor) the constraint holds exactly.
    let mut last_step = if g0 == 0.0 { 0.0 } else { f64::INFINITY };
    let mut prev_step = f64::INFINITY;
    let mut res = f64::INFINITY;
    let mut best: Option<Corrected<P::N>> = None;
    let mut best_res = f64::INFINITY;
    for k in 0..=s.newton_max_iter {
        let lin = linearize(problem, &x, p);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian during correction" });
        }
        res = max_abs(&lin.f);
        let stalled = k >= 2 && last_step > 0.5 * prev_step;
        if res <= s.residual_tol && (last_step <= s.newton_tol || stalled) {
            return Ok(Corrected { x, p, lin, iterations: k });
        }
        if k == s.newton_max_iter {
            if res <= s.residual_tol {
                return Ok(Corrected { x, p, lin, iterations: k });
            }
            break;
        }
        let g = w.dot(tx, tp, &(&x - x_pred), p - p_pred);
        let m = bordered(&lin, &cx, cp);
        let lu = match Lu::new(m, "bordered Jacobian in the corrector") {
            Ok(lu) => lu,
            // Exactly singular at an iterate that already satisfies f = 0 to tolerance.
            Err(e) => {
                if res <= s.residual_tol && g.abs() <= s.newton_tol {
                    return Ok(Corrected { x, p, lin, iterations: k });
                }
                return Err(e);
            }
        };
        let mut rhs = extend(&lin.f, g);
        rhs.neg_mut();
        let dz = lu.solve(&rhs);
        let (dx, dp) = split_ext(&dz, nd);
        prev_step = last_step;
        last_step = w.norm(&dx, dp);
        if res <= s.residual_tol && res < best_res {
            best_res = res;
            best = Some(Corrected { x: x.clone(), p, lin, iterations: k });
        }
        if !last_step.is_finite() {
            break;
        }
        x += dx;
        p += dz[n];
    }
    match best {
        Some(b) => Ok(b),
        None => Err(ContinuationError::NewtonFailed { iterations: s.newton_max_iter, residual: res }),
    }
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
/// tangent, normalised to `‖τ‖_w = 1`; orientation `⟨t_prev, τ⟩_w > 0`.
pub(crate) fn tangent<N: StateDim>(
    lin: &Linearization<N>,
    tx_prev: &OVector<f64, N>,
    tp_prev: f64,
    w: &Weights<N>,
) -> Result<TangentInfo<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let (nd, _) = lin.fx.shape_generic();
    let cx = tx_prev.component_mul(&w.wx);
    let m = bordered(lin, &cx, w.wp * tp_prev);
    let lu = Lu::new(m, "bordered Jacobian for the tangent")?;
    let mut rhs = OVector::<f64, N::Ext>::zeros_generic(nd.extended(), nalgebra::U1);
    rhs[nd.value()] = 1.0;
    let t = lu.solve(&rhs);
    let (tx, tp) = split_ext(&t, nd);
    let nrm = w.norm(&tx, tp);
    if !nrm.is_finite() || nrm == 0.0 {
        return Err(ContinuationError::NonFinite { context: "tangent" });
    }
    Ok(TangentInfo { tx: tx / nrm, tp: tp / nrm, det_sign: lu.det_sign(), log_abs_det: lu.log_abs_det() })
}

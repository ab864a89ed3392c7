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

/// Newton on the bordered pseudo-arclength system
///
/// ```text
/// f(x, p) = 0,
/// ⟨(t_x, t_p), (x − x_pred, p − p_pred)⟩_w = 0,
/// ```
///
/// whose Jacobian is `[[f_x, f_p], [(w/n)∘t_x, θ² t_p]]`, started at the
/// predictor. See [`correct_arclength_from`] for the convergence test.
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
    correct_arclength_from(problem, x_pred, p_pred, x_pred, p_pred, tx, tp, s, w)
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

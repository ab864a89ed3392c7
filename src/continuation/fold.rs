//! Fold (limit point) location by Newton on the minimally augmented system
//! (Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*,
//! 2000; as MatCont and BifurcationKit.jl do):
//!
//! ```text
//! F(x, p) = (f(x, p), g(x, p)) = 0,     [ f_x  b ] [v]   [0]
//!                                       [ cᵀ   0 ] [g] = [1],
//! ```
//!
//! with borders `b`, `c` (approximate left and right null vectors of `f_x`,
//! refreshed every iteration). `g = 0` exactly where `f_x` is singular, and
//! `g_z = −wᵀ (f_x)_z v` with `[[f_xᵀ, c], [bᵀ, 0]] (w, h) = (0, 1)`; the second
//! derivatives `(f_x)_z v` are exact (hyper-dual numbers). At a simple fold
//! (`f_p ∉ range f_x`, non-zero quadratic coefficient) the Jacobian
//! `[[f_x, f_p], [g_x, g_p]]` is regular and Newton converges quadratically;
//! at a degenerate one (a fold that is also a branch point) it does not, and
//! the caller reports the point as not located.

use super::derivatives::Linearization;
use super::error::{ContinuationError, Result};
use super::linalg::Weights;
use super::newton::{max_abs, relative_update, residual_ok_with};
use super::point::{Accuracy, Bifurcation};
use super::problem::{DimAllocator, Problem, StateDim};
use super::settings::ContinuationSettings;
use super::solver::BorderedSolver;
use nalgebra::{DefaultAllocator, OVector, U1};

/// Outcome of [`locate_fold_with`].
pub(crate) struct FoldPoint<N: StateDim, L = Linearization<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub x: OVector<f64, N>,
    pub p: f64,
    /// Linearisation at `(x, p)`.
    pub lin: L,
    /// Null vector of `f_x` (unit Euclidean norm).
    pub v: OVector<f64, N>,
    /// `true` if the update and residual tests held (quadratic convergence).
    pub converged: bool,
    /// `‖Δx‖_∞` of the last update (an upper estimate of the error in `x`).
    pub err_x: f64,
    /// `|Δp|` of the last update.
    pub err_p: f64,
}

/// Newton on the minimally augmented fold system from `(x0, p0)` with the
/// approximate null vector `v0` (for example the `x`-part of the branch
/// tangent there), at most `5 · newton_max_iter` iterations (a degenerate
/// fold converges linearly). Returns the last iterate with its convergence flag and
/// error estimate (infinite if the iteration diverged); errors only on
/// non-finite values or singular matrices.
///
/// Any [`BorderedSolver`] does the linear algebra: every matrix of the
/// iteration is bordered (`[[f_x, b], [cᵀ, 0]]` and its transpose for `v`, `g`
/// and `w`, then `[[f_x, f_p], [g_xᵀ, g_p]]` for the update).
pub(crate) fn locate_fold_with<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    x0: &OVector<f64, P::N>,
    p0: f64,
    v0: &OVector<f64, P::N>,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<FoldPoint<P::N, B::Lin>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let (nd, _) = x0.shape_generic();
    let unit = |v: &OVector<f64, P::N>| {
        let nr = v.norm();
        if nr.is_finite() && nr > 0.0 {
            Ok(v / nr)
        } else {
            Err(ContinuationError::NonFinite { context: "null vector at a fold" })
        }
    };
    let zero = OVector::<f64, P::N>::zeros_generic(nd, U1);
    let mut b = unit(v0)?;
    let mut c = b.clone();
    let mut x = x0.clone();
    let mut p = p0;
    let mut record = NewtonRecord::new();
    // a degenerate fold converges only linearly: a larger budget
    let max_iter = 5 * s.newton_max_iter;
    for k in 0..=max_iter {
        let lin = solver.linearize(problem, &x, p);
        if !B::is_finite(&lin) {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian at a fold" });
        }
        solver.factor(&lin, &b, &c, 0.0, (&c, 0.0), "bordered f_x at a fold")?;
        let (v, g) = solver.solve(&zero, 1.0)?;
        let (wl, _) = solver.solve_transpose(&zero, 1.0)?;
        let (converged, err_x, err_p) = record.converged(k, s.newton_tol);
        let converged = converged && residual_ok_with(&*solver, &lin, &x, p, s);
        if converged || k == max_iter {
            let v = unit(&v)?;
            return Ok(FoldPoint { x, p, lin, v, converged, err_x, err_p });
        }
        // g_z = −wᵀ B((v, 0), e_j), j = 0..n (e_n the p-direction)
        let (gx, gp) = solver.contracted_hessian(problem, &x, p, &wl, (&v, 0.0));
        let (gx, gp) = (-gx, -gp);
        solver.factor(&lin, B::fp(&lin), &gx, gp, (&v, 0.0), "Jacobian of the fold system")?;
        let (dx, dp) = solver.solve(&(-B::f(&lin)), -g)?;
        x += &dx;
        p += dp;
        record.update(w, &dx, dp, &x, p, "Newton update at a fold")?;
        b = unit(&wl)?;
        c = unit(&v)?;
    }
    Err(ContinuationError::NewtonFailed { iterations: max_iter, residual: f64::NAN })
}

/// The convergence record of Newton on a defining system (fold, branch
/// point): the last three relative updates (`relative_update`, weighted
/// norm) and the sizes of the last two updates in `x` (max norm) and `p`.
pub(crate) struct NewtonRecord {
    rel: f64,
    prev_rel: f64,
    prev2_rel: f64,
    err_x: f64,
    err_p: f64,
    prev_err_x: f64,
    prev_err_p: f64,
}

impl NewtonRecord {
    pub(crate) fn new() -> Self {
        let inf = f64::INFINITY;
        NewtonRecord { rel: inf, prev_rel: inf, prev2_rel: inf, err_x: inf, err_p: inf, prev_err_x: inf, prev_err_p: inf }
    }

    /// After `k` iterations: whether the update test holds for the
    /// estimated remaining error (`error · rel <= tol`, never at `k = 0`),
    /// and the error estimates in `x` and `p` (see [`remaining_error`]).
    pub(crate) fn converged(&self, k: usize, tol: f64) -> (bool, f64, f64) {
        let e = remaining_error(k, [self.rel, self.prev_rel, self.prev2_rel], tol);
        let (ex, ep) = if e.linear {
            (e.factor * self.err_x.max(self.prev_err_x), e.factor * self.err_p.max(self.prev_err_p))
        } else {
            (e.factor * self.err_x, e.factor * self.err_p)
        };
        (k >= 1 && e.rel <= tol, ex, ep)
    }

    /// Record the update `(dx, dp)` that moved the iterate to `(x, p)`;
    /// `NonFinite { context }` if its relative size is not finite.
    pub(crate) fn update<N: StateDim>(&mut self, w: &Weights<N>, dx: &OVector<f64, N>, dp: f64, x: &OVector<f64, N>, p: f64, context: &'static str) -> Result<()>
    where
        DefaultAllocator: DimAllocator<N>,
    {
        self.prev2_rel = self.prev_rel;
        self.prev_rel = self.rel;
        self.rel = relative_update(w, dx, dp, x, p);
        self.prev_err_x = self.err_x;
        self.prev_err_p = self.err_p;
        self.err_x = max_abs(dx);
        self.err_p = dp.abs();
        if self.rel.is_finite() {
            Ok(())
        } else {
            Err(ContinuationError::NonFinite { context })
        }
    }
}

/// Contraction rate from which an iteration counts as linearly convergent
/// (Newton at a regular root contracts far faster near convergence).
const LINEAR_RATE: f64 = 0.1;
/// Largest contraction rate assumed for a linearly convergent iteration
/// (the error bound is then `3x` the larger of the last two updates).
const LINEAR_RATE_CAP: f64 = 0.75;

/// The remaining error of a Newton iteration, in units of its updates.
struct RemainingError {
    /// Multiplier of the update size (the last one, or for a linear
    /// iteration the larger of the last two).
    factor: f64,
    /// The iteration converges linearly (see [`remaining_error`]).
    linear: bool,
    /// The estimated remaining error, relative (the convergence test's value).
    rel: f64,
}

/// The remaining error of a Newton iteration on a defining system after `k`
/// iterations, from its last three relative updates `[rel, prev_rel,
/// prev2_rel]` (contraction rates `ρ = rel / prev_rel`, `ρ' = prev_rel /
/// prev2_rel`):
///
/// * quadratic convergence (`ρ, ρ' < 0.1`): about `ρ/(1 − ρ)` times the last
///   update, at least the update itself;
/// * linear convergence (at a degenerate point, e.g. a fold that is also a
///   branch point: `ρ` or `ρ' ≥ 0.1`): the iterates approach the root along
///   a curve and now and then overshoot it, so that a single update can be
///   much smaller than the error (an update of `1.4e-10` at a distance of
///   `5.6e-9`); the error is bounded by `ρ̂/(1 − ρ̂)` times the larger of the
///   last two updates, `ρ̂ = max(ρ, ρ')` clamped to `[1/2, 3/4]`
///   (`1` to `3` times the update);
/// * updates that no longer shrink but pass the update test `tol` are at the
///   round-off floor of the system (the error is about the update);
///   otherwise infinite.
fn remaining_error(k: usize, [rel, prev_rel, prev2_rel]: [f64; 3], tol: f64) -> RemainingError {
    let rate = if k >= 2 { rel / prev_rel } else { 0.0 };
    let rate1 = if k >= 3 { prev_rel / prev2_rel } else { 0.0 };
    let linear = rate >= LINEAR_RATE || rate1 >= LINEAR_RATE;
    if linear && k >= 2 {
        let rho = rate.max(rate1).clamp(0.5, LINEAR_RATE_CAP);
        let factor = rho / (1.0 - rho);
        return RemainingError { factor, linear: true, rel: factor * rel.max(prev_rel) };
    }
    let factor = if rate < 1.0 {
        (rate / (1.0 - rate)).max(1.0)
    } else if rel <= tol {
        1.0
    } else {
        f64::INFINITY
    };
    RemainingError { factor, linear: false, rel: factor * rel }
}

/// Replace a fold located by bracketing with the solution of the
/// minimally augmented fold system ([`locate_fold_with`]) when Newton on it
/// converges within one step `ds` of the bracket estimate (then
/// `located`). Otherwise (a degenerate fold) the better of the two
/// estimates (by their error estimates) is kept, `located` only if the
/// two agree to the update tolerance, and the accuracy covers their
/// distance. Returns the linearisation at the new point when `b` was moved
/// there (the caller recomputes the eigenvalues from it).
pub(crate) fn refine_fold_with<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    b: &mut Bifurcation<P::N>,
    ds: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Option<B::Lin>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let Ok(fp) = locate_fold_with(solver, problem, &b.x, b.p, &b.tangent_x, s, w) else {
        b.located = false;
        return None;
    };
    if !(fp.x.iter().all(|v| v.is_finite()) && fp.p.is_finite()) || w.norm(&(&fp.x - &b.x), fp.p - b.p) > ds {
        b.located = false;
        return None;
    }
    let (dx, dp) = ((&fp.x - &b.x).amax(), (fp.p - b.p).abs());
    // the bracket estimate's own accuracy is inconsistent with the
    // distance to the fold system's iterate: take the iterate
    let inconsistent = fp.err_x.is_finite() && fp.err_p.is_finite() && (fp.err_x < dx || fp.err_p < dp);
    if fp.converged || inconsistent {
        let nrm = w.norm(&fp.v, 0.0);
        let sign = if fp.v.dot(&b.tangent_x) < 0.0 { -1.0 } else { 1.0 };
        b.tangent_x = fp.v * (sign / nrm);
        b.tangent_p = 0.0;
        b.x = fp.x;
        b.p = fp.p;
        b.test_value = 0.0;
        b.located = fp.converged;
        b.accuracy = Accuracy { x: fp.err_x, p: fp.err_p };
        Some(fp.lin)
    } else {
        // a degenerate fold: the bracket estimate stays, located only if
        // both estimates agree to the update tolerance
        let tol_x = s.newton_tol * (1.0 + b.x.amax());
        let tol_p = s.newton_tol * (1.0 + b.p.abs());
        b.located = dx <= tol_x && dp <= tol_p;
        let (ex, ep) = if fp.err_x.is_finite() && fp.err_p.is_finite() { (fp.err_x, fp.err_p) } else { (0.0, 0.0) };
        b.accuracy = Accuracy { x: b.accuracy.x.max(dx + ex), p: b.accuracy.p.max(dp + ep) };
        None
    }
}

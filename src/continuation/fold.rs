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

use super::derivatives::{linearize, second_derivative, Linearization};
use super::error::{ContinuationError, Result};
use super::linalg::{extend, split_ext, Lu, Weights};
use super::newton::{max_abs, relative_update, residual_ok};
use super::problem::{DimAllocator, Problem, StateDim};
use super::settings::ContinuationSettings;
use nalgebra::{DefaultAllocator, Dim, OMatrix, OVector, U1};


/// Outcome of [`locate_fold`].
pub(crate) struct FoldPoint<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub x: OVector<f64, N>,
    pub p: f64,
    /// Linearisation at `(x, p)`.
    pub lin: Linearization<N>,
    /// Null vector of `f_x` (unit Euclidean norm).
    pub v: OVector<f64, N>,
    /// `true` if the update and residual tests held (quadratic convergence).
    pub converged: bool,
    /// `‖Δx‖_∞` of the last update (an upper estimate of the error in `x`).
    pub err_x: f64,
    /// `|Δp|` of the last update.
    pub err_p: f64,
}

/// `[[a, b], [cᵀ, d]]` of size `n + 1`.
fn border<N: StateDim>(a: &OMatrix<f64, N, N>, b: &OVector<f64, N>, c: &OVector<f64, N>, d: f64) -> OMatrix<f64, N::Ext, N::Ext>
where
    DefaultAllocator: DimAllocator<N>,
{
    let (nd, _) = a.shape_generic();
    let n = nd.value();
    let ext = nd.extended();
    OMatrix::<f64, N::Ext, N::Ext>::from_fn_generic(ext, ext, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => b[i],
        (false, true) => c[j],
        (false, false) => d,
    })
}

/// Newton on the minimally augmented fold system from `(x0, p0)` with the
/// approximate null vector `v0` (for example the `x`-part of the branch
/// tangent there), at most `5 · newton_max_iter` iterations (a degenerate
/// fold converges linearly). Returns the last iterate with its convergence flag and
/// error estimate (infinite if the iteration diverged); errors only on
/// non-finite values or singular matrices.
pub(crate) fn locate_fold<P: Problem>(
    problem: &P,
    x0: &OVector<f64, P::N>,
    p0: f64,
    v0: &OVector<f64, P::N>,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<FoldPoint<P::N>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let nd = problem.dim();
    let n = nd.value();
    let unit = |v: &OVector<f64, P::N>| {
        let nr = v.norm();
        if nr.is_finite() && nr > 0.0 {
            Ok(v / nr)
        } else {
            Err(ContinuationError::NonFinite { context: "null vector at a fold" })
        }
    };
    let mut b = unit(v0)?;
    let mut c = b.clone();
    let mut x = x0.clone();
    let mut p = p0;
    let mut e_last = OVector::<f64, <P::N as StateDim>::Ext>::zeros_generic(nd.extended(), U1);
    e_last[n] = 1.0;
    let (mut rel, mut prev_rel) = (f64::INFINITY, f64::INFINITY);
    let (mut err_x, mut err_p) = (f64::INFINITY, f64::INFINITY);
    // a degenerate fold converges only linearly: a larger budget
    let max_iter = 5 * s.newton_max_iter;
    for k in 0..=max_iter {
        let lin = linearize(problem, &x, p);
        if !lin.is_finite() {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian at a fold" });
        }
        let m = Lu::new(border(&lin.fx, &b, &c, 0.0), "bordered f_x at a fold")?;
        let (v, g) = split_ext(&m.solve(&e_last), nd);
        let mt = Lu::new(border(&lin.fx.transpose(), &c, &b, 0.0), "bordered f_xᵀ at a fold")?;
        let (wl, _) = split_ext(&mt.solve(&e_last), nd);
        // With contraction rate ρ = rel / prev_rel the remaining error is about
        // ρ/(1 − ρ) times the last update: negligible once Newton converges
        // quadratically, about the update itself at a degenerate fold (linear
        // convergence, ρ ≈ 1/2).
        let rate = if k >= 2 { rel / prev_rel } else { 0.0 };
        // updates that no longer shrink but pass the update test are at the
        // round-off floor of the system: the error is about the update
        let factor = if rate < 1.0 {
            (rate / (1.0 - rate)).max(1.0)
        } else if rel <= s.newton_tol {
            1.0
        } else {
            f64::INFINITY
        };
        let converged = k >= 1 && rel * factor <= s.newton_tol && residual_ok(&lin, &x, p, s);
        if converged || k == max_iter {
            let v = unit(&v)?;
            let (err_x, err_p) = (err_x * factor, err_p * factor);
            return Ok(FoldPoint { x, p, lin, v, converged, err_x, err_p });
        }
        // g_z = −wᵀ B((v, 0), e_j), j = 0..n (e_n the p-direction)
        let zero = OVector::<f64, P::N>::zeros_generic(nd, U1);
        let mut ej = zero.clone();
        let mut gz = OVector::<f64, <P::N as StateDim>::Ext>::zeros_generic(nd.extended(), U1);
        for j in 0..=n {
            let bv = if j < n {
                ej[j] = 1.0;
                let r = second_derivative(problem, &x, p, (&v, 0.0), (&ej, 0.0));
                ej[j] = 0.0;
                r
            } else {
                second_derivative(problem, &x, p, (&v, 0.0), (&zero, 1.0))
            };
            gz[j] = -wl.dot(&bv);
        }
        let (gx, gp) = split_ext(&gz, nd);
        let jac = Lu::new(border(&lin.fx, &lin.fp, &gx, gp), "Jacobian of the fold system")?;
        let dz = jac.solve(&(-extend(&lin.f, g)));
        let (dx, dp) = split_ext(&dz, nd);
        x += &dx;
        p += dp;
        prev_rel = rel;
        rel = relative_update(w, &dx, dp, &x, p);
        err_x = max_abs(&dx);
        err_p = dp.abs();
        if !rel.is_finite() {
            return Err(ContinuationError::NonFinite { context: "Newton update at a fold" });
        }
        b = unit(&wl)?;
        c = unit(&v)?;
    }
    Err(ContinuationError::NewtonFailed { iterations: max_iter, residual: f64::NAN })
}

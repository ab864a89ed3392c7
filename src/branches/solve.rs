//! Bracketed scalar root finding with a relative tolerance.
//!
//! A thin wrapper around [`roots::find_root_brent`]. The crate's plain `eps`
//! convergency is absolute in both `x` and `f(x)`: on a badly scaled function
//! it declares convergence at a bracket endpoint whose residual is not small.
//! Here the `x` test is relative (`|x_1 - x_2| <= rtol max(|x_1|, |x_2|) + atol`),
//! the `f` test is relative to the function's scale at the bracket ends, and the
//! returned root is *verified*: if `|f(root)|` is not small, the bracket is
//! refined by bisection and, failing that, [`BranchError::RootNotFound`] is returned.

use super::error::BranchError;
use roots::Convergency;

/// Tolerances of [`find_root`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RootTolerance {
    /// Relative tolerance on `x`.
    pub x_rel: f64,
    /// Absolute floor on `x` (for roots at 0).
    pub x_abs: f64,
    /// Accept `|f(x)| <= f_rel * max(|f(a)|, |f(b)|)`.
    pub f_rel: f64,
    /// Iteration limit of the Brent stage.
    pub max_iter: usize,
}

impl Default for RootTolerance {
    fn default() -> Self {
        RootTolerance { x_rel: 4.0 * f64::EPSILON, x_abs: 1e-300, f_rel: 1e-13, max_iter: 200 }
    }
}

struct RelConv {
    tol: RootTolerance,
}

impl Convergency<f64> for RelConv {
    fn is_root_found(&mut self, y: f64) -> bool {
        // only an exact zero stops early: a small |f| says nothing about x on
        // a badly scaled function; the x test and the verification decide
        y == 0.0
    }
    fn is_converged(&mut self, x1: f64, x2: f64) -> bool {
        (x1 - x2).abs() <= self.tol.x_rel * x1.abs().max(x2.abs()) + self.tol.x_abs
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= self.tol.max_iter
    }
}

/// A root of `f` in `[a, b]` (requires a sign change), with the relative
/// tolerances of [`RootTolerance`] and a verified residual
/// `|f(root)| <= max(f_rel, 64 eps max(|a|,|b|)/|b - a|) max(|f(a)|, |f(b)|)`
/// (the second term is the rounding floor of a continuous function).
pub fn find_root<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64, tol: RootTolerance) -> Result<f64, BranchError> {
    find_root_scaled(|x| (f(x), 0.0), a, b, tol)
}

/// [`find_root`] for a function that also reports the scale of its terms:
/// `f(x) = (value, scale)` with `scale >= sum |term|` over the terms (and
/// rounded intermediate results) that `value` is the sum of. Rounding alone
/// leaves `|value| ~ eps scale` at the exact root, so a residual
/// `|f(root)| <= 64 eps scale(root)` is accepted as well, whatever the size
/// of `|f|` at the bracket ends. A jump or a pole still leaves a residual far
/// above both floors and is rejected.
pub fn find_root_scaled<F: FnMut(f64) -> (f64, f64)>(mut f: F, a: f64, b: f64, tol: RootTolerance) -> Result<f64, BranchError> {
    let ((fa, _), (fb, _)) = (f(a), f(b));
    if !(fa.is_finite() && fb.is_finite()) {
        return Err(BranchError::RootNotFound { a, b, residual: f64::NAN, reason: "function not finite at the bracket ends" });
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(BranchError::RootNotFound { a, b, residual: fa.abs().min(fb.abs()), reason: "no sign change" });
    }
    let f_scale = fa.abs().max(fb.abs());
    // The best residual a continuous function can reach at a bracket converged
    // to rounding is about |f'| ulp(x) ~ f_scale ulp(x) / |b - a|: accept that
    // floor too (a jump or a pole leaves |f| ~ f_scale and is still rejected).
    let floor = 64.0 * f64::EPSILON * a.abs().max(b.abs()) / (b - a).abs();
    let accept = tol.f_rel.max(floor) * f_scale;
    let small = |(v, scale): (f64, f64)| v.is_finite() && (v.abs() <= accept || v.abs() <= 64.0 * f64::EPSILON * scale);
    let mut conv = RelConv { tol };
    let brent = roots::find_root_brent(a, b, |x| f(x).0, &mut conv);
    if let Ok(x) = brent {
        if small(f(x)) && x >= a.min(b) && x <= a.max(b) {
            return Ok(x);
        }
    }
    // Verification failed (or Brent gave up): bisection, which keeps a valid bracket.
    let (mut lo, mut hi, mut flo) = (a, b, fa);
    let mut best = (f64::INFINITY, lo, false);
    for _ in 0..400 {
        let mid = 0.5 * (lo + hi);
        let fm = f(mid);
        if !fm.0.is_finite() {
            break;
        }
        if fm.0.abs() < best.0 {
            best = (fm.0.abs(), mid, small(fm));
        }
        if fm.0 == 0.0 || (hi - lo).abs() <= tol.x_rel * mid.abs() + tol.x_abs {
            break;
        }
        if fm.0.signum() == flo.signum() {
            lo = mid;
            flo = fm.0;
        } else {
            hi = mid;
        }
    }
    if best.2 {
        Ok(best.1)
    } else {
        Err(BranchError::RootNotFound { a, b, residual: best.0, reason: "residual not small at the converged bracket (discontinuity?)" })
    }
}

/// Most grid intervals of [`find_roots_in`] and most samples of a sampled
/// branch ([`super::tumbling_branch`], [`super::helical_branches`], ...).
pub const MAX_GRID: usize = 1_000_000;

/// All sign changes of `f` on a uniform grid of `n` intervals over `[a, b]`,
/// each refined by [`find_root`]; sorted ascending. Sign changes through a
/// non-finite value or a jump (residual not small) are skipped.
///
/// Errors: [`BranchError::InvalidInput`] for a non-finite `a` or `b`, or
/// `n > MAX_GRID` (`n = 0` is taken as 1).
pub fn find_roots_in<F: FnMut(f64) -> f64>(mut f: F, a: f64, b: f64, n: usize, tol: RootTolerance) -> Result<Vec<f64>, BranchError> {
    find_roots_in_scaled(|x| (f(x), 0.0), a, b, n, tol)
}

/// [`find_roots_in`] for a function reporting the scale of its terms
/// (see [`find_root_scaled`]); the same errors.
pub fn find_roots_in_scaled<F: FnMut(f64) -> (f64, f64)>(mut f: F, a: f64, b: f64, n: usize, tol: RootTolerance) -> Result<Vec<f64>, BranchError> {
    for (name, v) in [("a", a), ("b", b)] {
        if !v.is_finite() {
            return Err(BranchError::InvalidInput { name, value: v, reason: "must be finite" });
        }
    }
    if n > MAX_GRID {
        return Err(BranchError::InvalidInput { name: "n", value: n as f64, reason: "at most MAX_GRID = 1e6 grid intervals" });
    }
    let n = n.max(1);
    let xs: Vec<f64> = (0..=n).map(|i| a + (b - a) * i as f64 / n as f64).collect();
    let ys: Vec<f64> = xs.iter().map(|&x| f(x).0).collect();
    let mut out = Vec::new();
    for i in 0..n {
        let (y0, y1) = (ys[i], ys[i + 1]);
        if !(y0.is_finite() && y1.is_finite()) {
            continue;
        }
        if y0 == 0.0 {
            out.push(xs[i]);
            continue;
        }
        if y0.signum() != y1.signum() && y1 != 0.0 {
            if let Ok(r) = find_root_scaled(&mut f, xs[i], xs[i + 1], tol) {
                out.push(r);
            }
        }
    }
    if ys[n] == 0.0 {
        out.push(xs[n]);
    }
    Ok(out)
}

//! Branch point location by Newton on the minimally augmented system
//! (Govaerts, *Numerical Methods for Bifurcations of Dynamical Equilibria*,
//! 2000, the system MatCont locates branch points with):
//!
//! ```text
//! G(x, p, β) = (f(x, p) + β b, g₁(x, p), g₂(x, p)) = 0,
//!
//! M = [ f_x  f_p  b ]        M [v_i; g_i] = [0; e_i],   i = 1, 2,
//!     [ c₁ᵀ       0 ]
//!     [ c₂ᵀ       0 ]
//! ```
//!
//! with borders `b ∈ ℝⁿ` (an approximate left null vector of
//! `F_z = [f_x, f_p]`) and `c₁, c₂ ∈ ℝⁿ⁺¹` (an approximate basis of its
//! kernel), refreshed every iteration. `g₁ = g₂ = 0` exactly where `F_z` has
//! rank `n − 1`, i.e. at a branch point of `f = 0`; the extra unknown `β`
//! makes the system square (it is 0 at the solution). The gradients are
//! `∇g_i = −wᵀ F_zz[v_i, ·]` with `Mᵀ [w; h] = [0; 0; 1]` (exact second
//! derivatives from hyper-dual numbers). At a simple branch point the
//! Jacobian of `G` is regular and Newton converges quadratically, unlike the
//! fold system `(f, g)`, which is singular there.
//!
//! Every matrix of the iteration (`M`, `Mᵀ` and the Jacobian of `G`) is `f_x`
//! with two bordering columns and rows. They are solved through one
//! factorisation of the once-bordered `K = [[f_x, b], [kᵀ, 0]]` (`k` the
//! approximate null vector of `f_x`; regular at a simple branch point, where
//! `f_x` has a one-dimensional kernel) of the [`BorderedSolver`] by block
//! elimination: a `3 × 3` system per right-hand side, the `K`-solves of the
//! bordering columns shared. So the dense and the sparse solvers run the
//! same iteration.

use super::error::{ContinuationError, Result};
use super::linalg::{uniform_vector, Weights};
use super::newton::residual_ok_with;
use super::point::{Accuracy, Bifurcation};
use super::problem::{DimAllocator, Problem, StateDim};
use super::settings::ContinuationSettings;
use super::solver::BorderedSolver;
use nalgebra::{DefaultAllocator, Matrix3, OVector, Vector3, U1};

/// Outcome of [`locate_branch_point_with`].
pub(crate) struct BranchPointSolution<N: StateDim, L>
where
    DefaultAllocator: DimAllocator<N>,
{
    pub x: OVector<f64, N>,
    pub p: f64,
    /// Linearisation at `(x, p)`.
    pub lin: L,
    /// `true` if the update and residual tests held.
    pub converged: bool,
    /// `‖Δx‖_∞` of the last update (an upper estimate of the error in `x`).
    pub err_x: f64,
    /// `|Δp|` of the last update.
    pub err_p: f64,
}

/// `K⁻¹` (or `K⁻ᵀ`) applied to the two bordering columns `(B_j, 0)` and to
/// `(0, 1)`, for solves with `[[f_x, B], [Cᵀ, D]]` (or its transpose, with
/// `C` as the columns) through the factored `K`.
struct Elimination<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    y: [OVector<f64, N>; 3],
    mu: [f64; 3],
    transpose: bool,
}

impl<N: StateDim> Elimination<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    fn new<B: BorderedSolver<N>>(solver: &B, transpose: bool, cols: [&OVector<f64, N>; 2]) -> Result<Self> {
        let (nd, _) = cols[0].shape_generic();
        let zero = OVector::<f64, N>::zeros_generic(nd, U1);
        let solve = |r: &OVector<f64, N>, rp: f64| if transpose { solver.solve_transpose(r, rp) } else { solver.solve(r, rp) };
        let (y0, m0) = solve(cols[0], 0.0)?;
        let (y1, m1) = solve(cols[1], 0.0)?;
        let (y2, m2) = solve(&zero, 1.0)?;
        Ok(Elimination { y: [y0, y1, y2], mu: [m0, m1, m2], transpose })
    }

    /// `(y, t)` with `f_x y + B t = r_y`, `Cᵀ y + D t = r_t` (the
    /// transposed operators if `transpose`), `rows = C`, `d = D`, `r_y =
    /// None` for zero.
    fn solve<B: BorderedSolver<N>>(&self, solver: &B, rows: [&OVector<f64, N>; 2], d: [[f64; 2]; 2], ry: Option<&OVector<f64, N>>, rt: [f64; 2]) -> Result<(OVector<f64, N>, [f64; 2])> {
        let (nd, _) = self.y[0].shape_generic();
        // K (y, 0) = (r_y − B t, α) with α = k ᵀ y a third unknown: the
        // K-component of the bordering column must vanish
        let (y0, m0) = match ry {
            Some(r) => if self.transpose { solver.solve_transpose(r, 0.0)? } else { solver.solve(r, 0.0)? },
            None => (OVector::<f64, N>::zeros_generic(nd, U1), 0.0),
        };
        let mut s = Matrix3::<f64>::zeros();
        let mut r = Vector3::<f64>::zeros();
        s[(0, 0)] = -self.mu[0];
        s[(0, 1)] = -self.mu[1];
        s[(0, 2)] = self.mu[2];
        r[0] = -m0;
        for i in 0..2 {
            s[(i + 1, 0)] = d[i][0] - rows[i].dot(&self.y[0]);
            s[(i + 1, 1)] = d[i][1] - rows[i].dot(&self.y[1]);
            s[(i + 1, 2)] = rows[i].dot(&self.y[2]);
            r[i + 1] = rt[i] - rows[i].dot(&y0);
        }
        let t = s.lu().solve(&r).filter(|t| t.iter().all(|v| v.is_finite())).ok_or(ContinuationError::SingularJacobian { context: "doubly bordered f_x at a branch point" })?;
        let y = y0 - &self.y[0] * t[0] - &self.y[1] * t[1] + &self.y[2] * t[2];
        Ok((y, [t[0], t[1]]))
    }
}

fn unit<N: StateDim>(v: &OVector<f64, N>) -> Result<OVector<f64, N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let nr = v.norm();
    if nr.is_finite() && nr > 0.0 {
        Ok(v / nr)
    } else {
        Err(ContinuationError::NonFinite { context: "null vector at a branch point" })
    }
}

/// An orthonormal basis (Euclidean in `(x, p)`) of the span of `a` and `b`.
fn orthonormal<N: StateDim>(a: (&OVector<f64, N>, f64), b: (&OVector<f64, N>, f64)) -> Result<[(OVector<f64, N>, f64); 2]>
where
    DefaultAllocator: DimAllocator<N>,
{
    let norm = |v: &OVector<f64, N>, vp: f64| (v.norm_squared() + vp * vp).sqrt();
    let na = norm(a.0, a.1);
    if !(na.is_finite() && na > 0.0) {
        return Err(ContinuationError::NonFinite { context: "kernel at a branch point" });
    }
    let (ax, ap) = (a.0 / na, a.1 / na);
    let proj = ax.dot(b.0) + ap * b.1;
    let (bx, bp) = (b.0 - &ax * proj, b.1 - ap * proj);
    let nb = norm(&bx, bp);
    if !(nb.is_finite() && nb > 1e-12 * norm(b.0, b.1)) {
        return Err(ContinuationError::SingularJacobian { context: "kernel at a branch point (dependent directions)" });
    }
    Ok([(ax, ap), (bx / nb, bp / nb)])
}

/// Inverse iterations for the start null vectors (from a pseudo-random
/// vector, so that no symmetry of the problem hides the null direction).
const START_ITERATIONS: usize = 2;

/// Unit right and left null vectors `(k, ψ)` of a (nearly) singular `f_x`
/// with a one-dimensional kernel: [`START_ITERATIONS`] bordered inverse
/// iterations `[[f_x, ψ], [kᵀ, 0]] (k', ·) = (0, 1)` (and the transpose for
/// `ψ'`) from a fixed pseudo-random vector. The solver keeps the last
/// factorisation, with the borders before the last update.
pub(crate) fn null_vectors_with<N: StateDim, B: BorderedSolver<N>>(solver: &mut B, lin: &B::Lin, nd: N) -> Result<(OVector<f64, N>, OVector<f64, N>)>
where
    DefaultAllocator: DimAllocator<N>,
{
    let zero = OVector::<f64, N>::zeros_generic(nd, U1);
    let mut k = unit(&uniform_vector(nd, 0x9E37_79B9_7F4A_7C15))?;
    let mut b = k.clone();
    for _ in 0..START_ITERATIONS {
        solver.factor(lin, &b, &k, 0.0, (&k, 0.0), "bordered f_x at a branch point")?;
        let (v, _) = solver.solve(&zero, 1.0)?;
        let (wl, _) = solver.solve_transpose(&zero, 1.0)?;
        k = unit(&v)?;
        b = unit(&wl)?;
    }
    Ok((k, b))
}

/// Newton on the minimally augmented branch point system from `(x0, p0)`,
/// with `t0 = (t_x, t_p)` a tangent of the continued branch there (it lies
/// in the kernel of `[f_x, f_p]` at the branch point). The null vectors of
/// `f_x` start from [`START_ITERATIONS`] bordered inverse iterations on a
/// fixed pseudo-random vector. At most `5 · newton_max_iter` iterations;
/// returns the last iterate with its convergence flag and error estimate
/// (infinite if the iteration diverged); errors only on non-finite values or
/// singular matrices.
pub(crate) fn locate_branch_point_with<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    x0: &OVector<f64, P::N>,
    p0: f64,
    t0: (&OVector<f64, P::N>, f64),
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Result<BranchPointSolution<P::N, B::Lin>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let (nd, _) = x0.shape_generic();
    let mut x = x0.clone();
    let mut p = p0;
    let mut beta = 0.0;
    // start borders: the null vectors of f_x by bordered inverse iteration
    let lin0 = solver.linearize(problem, &x, p);
    if !B::is_finite(&lin0) {
        return Err(ContinuationError::NonFinite { context: "residual or Jacobian at a branch point" });
    }
    let (mut k, mut b) = null_vectors_with(solver, &lin0, nd)?;
    let mut c = orthonormal((&k, 0.0), t0)?;
    let mut record = super::fold::NewtonRecord::new();
    let max_iter = 5 * s.newton_max_iter;
    for it in 0..=max_iter {
        let lin = if it == 0 { lin0.clone() } else { solver.linearize(problem, &x, p) };
        if !B::is_finite(&lin) {
            return Err(ContinuationError::NonFinite { context: "residual or Jacobian at a branch point" });
        }
        solver.factor(&lin, &b, &k, 0.0, (&k, 0.0), "bordered f_x at a branch point")?;
        let fp = B::fp(&lin);
        let cols = Elimination::new(&*solver, false, [fp, &b])?;
        let d = [[c[0].1, 0.0], [c[1].1, 0.0]];
        let rows = [&c[0].0, &c[1].0];
        let (v1x, [v1p, g1]) = cols.solve(&*solver, rows, d, None, [1.0, 0.0])?;
        let (v2x, [v2p, g2]) = cols.solve(&*solver, rows, d, None, [0.0, 1.0])?;
        let left = Elimination::new(&*solver, true, rows)?;
        let (wl, _) = left.solve(&*solver, [fp, &b], [[d[0][0], d[1][0]], [d[0][1], d[1][1]]], None, [0.0, 1.0])?;
        let (converged, err_x, err_p) = record.converged(it, s.newton_tol);
        let converged = converged && residual_ok_with(&*solver, &lin, &x, p, s);
        if converged || it == max_iter {
            return Ok(BranchPointSolution { x, p, lin, converged, err_x, err_p });
        }
        // ∇g_i = −wᵀ F_zz[(v_i, v_ip), ·]
        let (g1x, g1p) = solver.contracted_hessian(problem, &x, p, &wl, (&v1x, v1p));
        let (g2x, g2p) = solver.contracted_hessian(problem, &x, p, &wl, (&v2x, v2p));
        let (g1x, g2x) = (-g1x, -g2x);
        let r = -(B::f(&lin) + &b * beta);
        let (dx, [dp, db]) = cols.solve(&*solver, [&g1x, &g2x], [[-g1p, 0.0], [-g2p, 0.0]], Some(&r), [-g1, -g2])?;
        x += &dx;
        p += dp;
        beta += db;
        record.update(w, &dx, dp, &x, p, "Newton update at a branch point")?;
        // new borders: ψ, the kernel, and its direction with no p-part
        // (the null vector of f_x)
        b = unit(&wl)?;
        c = orthonormal((&v1x, v1p), (&v2x, v2p))?;
        let kx = &c[0].0 * c[1].1 - &c[1].0 * c[0].1;
        k = unit(&kx).unwrap_or(k);
    }
    Err(ContinuationError::NewtonFailed { iterations: max_iter, residual: f64::NAN })
}

/// Replace a branch point located by bracketing with the solution of the
/// minimally augmented system ([`locate_branch_point_with`], from the
/// bracketed point and the continued branch's tangent there) when Newton on
/// it converges within one step `ds` of the bracket estimate: then
/// `located`, `test_value = 0` and the accuracy is the last update. Otherwise
/// the bracket estimate stays, `located` only if the two estimates agree to
/// the update tolerance. Returns the solution when `b` was moved there.
pub(crate) fn refine_branch_point_with<P: Problem, B: BorderedSolver<P::N>>(
    solver: &mut B,
    problem: &P,
    b: &mut Bifurcation<P::N>,
    ds: f64,
    s: &ContinuationSettings,
    w: &Weights<P::N>,
) -> Option<BranchPointSolution<P::N, B::Lin>>
where
    DefaultAllocator: DimAllocator<P::N>,
{
    let Ok(bp) = locate_branch_point_with(solver, problem, &b.x, b.p, (&b.tangent_x, b.tangent_p), s, w) else {
        b.located = false;
        return None;
    };
    let finite = bp.x.iter().all(|v| v.is_finite()) && bp.p.is_finite();
    if finite && bp.converged && w.norm(&(&bp.x - &b.x), bp.p - b.p) <= ds.abs() {
        b.x = bp.x.clone();
        b.p = bp.p;
        b.test_value = 0.0;
        b.located = true;
        b.accuracy = Accuracy { x: bp.err_x, p: bp.err_p };
        return Some(bp);
    }
    let agree = finite && (&bp.x - &b.x).amax() <= s.newton_tol * (1.0 + b.x.amax()) && (bp.p - b.p).abs() <= s.newton_tol * (1.0 + b.p.abs());
    b.located = b.located && agree;
    None
}

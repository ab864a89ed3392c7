//! Hopf points on the sparse path: Newton on the defining system with a
//! sparse Jacobian, and the first Lyapunov coefficient (Kuznetsov's formula,
//! the dense engine's, shared) with the eigenvectors from inverse iteration
//! and every solve by a sparse LU.

use super::lu::{ComplexShiftedLu, ShiftedLu, SparseFactor};
use super::pattern::{directional_hessian, uniform, linearize_coloured, Colouring, SparseLinearization, SparsityPattern};
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::hopf::{check_omega, lyapunov_from_eigenvectors, HopfSettings, HopfStep, HOPF_EIGEN_TOL};
use crate::continuation::problem::Problem;
use nalgebra::{Complex, DVector, Dyn};

/// Inverse iterations for each eigenvector (the shift is an eigenvalue to
/// the location tolerance, so each one gains many digits).
const INVERSE_ITERATIONS: usize = 3;

/// Factor `f_x − sI` for `s` (nearly) an eigenvalue: exactly singular only by
/// accident, then the shift moves off the eigenvalue by a relative `1e-12`.
fn factor_at_eigenvalue(cplx: &mut ComplexShiftedLu, fx: &[f64], s: Complex<f64>) -> Result<()> {
    match cplx.factor(fx, s) {
        Err(ContinuationError::SingularJacobian { .. }) => cplx.factor(fx, s * (1.0 + 1e-12)),
        r => r,
    }
}

/// A unit eigenvector of `f_x` for the factored shift `s` (`transpose`:
/// of `f_xᵀ` for `s̄`) by inverse iteration from a fixed pseudo-random start.
fn inverse_iteration(cplx: &ComplexShiftedLu, n: usize, transpose: bool) -> Result<Vec<Complex<f64>>> {
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    let mut rnd = move || uniform(&mut seed) - 0.5;
    let mut v: Vec<Complex<f64>> = (0..n).map(|_| Complex::new(rnd(), rnd())).collect();
    for _ in 0..INVERSE_ITERATIONS {
        v = cplx.solve(&v, transpose)?;
        let nv = v.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt();
        if !(nv.is_finite() && nv > 0.0) {
            return Err(ContinuationError::NonFinite { context: "Hopf eigenvector" });
        }
        v.iter_mut().for_each(|c| *c /= nv);
    }
    Ok(v)
}

/// `l1` at the Hopf point `(x, p)` (linearisation `lin`) with critical
/// eigenvalues `±iω`, in the normalisation of
/// [`crate::continuation::first_lyapunov_coefficient`].
///
/// `q` (`f_x q = iω q`) and `p` (`f_xᵀ p = −iω p`) come from inverse
/// iteration with one sparse LU of the real `2n` form of `f_x − iωI`
/// (its transpose gives `p`); `f_x⁻¹` is the sparse LU of `f_x` and
/// `(2iωI − f_x)⁻¹` a second factorisation of the `2n` form. No dense
/// `n × n` matrix is formed.
///
/// Errors: [`ContinuationError::NotAHopfPoint`] if `‖f_x q − iω q‖ >
/// HOPF_EIGEN_TOL (‖f_x‖₁ + ω) ‖q‖`; [`ContinuationError::SingularJacobian`]
/// if `f_x` or `f_x − 2iωI` is singular; non-finite values.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sparse_first_lyapunov<P: Problem<N = Dyn>>(
    problem: &P,
    pattern: &SparsityPattern,
    lin: &SparseLinearization,
    x: &DVector<f64>,
    p: f64,
    omega: f64,
    real: &mut ShiftedLu,
    cplx: &mut ComplexShiftedLu,
) -> Result<f64> {
    check_omega(omega)?;
    let n = pattern.n();
    let norm1 = (0..n).map(|j| lin.fx[pattern.col_ptr()[j]..pattern.col_ptr()[j + 1]].iter().map(|v| v.abs()).sum::<f64>()).fold(0.0f64, f64::max);
    let iw = Complex::new(0.0, omega);
    factor_at_eigenvalue(cplx, &lin.fx, iw)?;
    let q = inverse_iteration(cplx, n, false)?;
    let pv = inverse_iteration(cplx, n, true)?;
    // the eigenpair check: ‖f_x q − iω q‖ (‖q‖ = 1)
    let mut res: Vec<Complex<f64>> = q.iter().map(|c| -iw * c).collect();
    for j in 0..n {
        for k in pattern.col_ptr()[j]..pattern.col_ptr()[j + 1] {
            res[pattern.row_idx()[k]] += q[j] * lin.fx[k];
        }
    }
    let residual = res.iter().map(|c| c.norm_sqr()).sum::<f64>().sqrt() / (norm1 + omega);
    if !(residual <= HOPF_EIGEN_TOL) {
        return Err(ContinuationError::NotAHopfPoint { omega, residual });
    }
    real.factor(&lin.fx, 0.0)?;
    cplx.factor(&lin.fx, Complex::new(0.0, 2.0 * omega))?;
    let (real, cplx) = (&*real, &*cplx);
    lyapunov_from_eigenvectors(
        problem,
        x,
        p,
        omega,
        DVector::from_vec(q),
        DVector::from_vec(pv),
        |r| {
            let mut z = r.as_slice().to_vec();
            real.solve_in_place(&mut z)?;
            Ok(DVector::from_vec(z))
        },
        // (2iωI − f_x)⁻¹ r = −(f_x − 2iωI)⁻¹ r
        |r| Ok(-DVector::from_vec(cplx.solve(r.as_slice(), false)?)),
    )
}

/// A Hopf point located by [`sparse_locate_hopf`].
pub(crate) struct SparseHopf {
    pub x: DVector<f64>,
    pub p: f64,
    pub omega: f64,
    pub iterations: usize,
    /// `‖Δ(x, p)‖_∞` of the last Newton update.
    pub accuracy: f64,
}

/// Newton on the Hopf defining system of [`crate::continuation::locate_hopf`]
/// in the unknowns `z = (x, p, ω, u, v)`, `q = u + iv`,
///
/// ```text
/// f(x, p) = 0,   f_x u + ω v = 0,   f_x v − ω u = 0,   u_k = 1,   v_k = 0,
/// ```
///
/// on sparse matrices: the Jacobian (`3n + 2` unknowns; blocks `f_x`,
/// `∂(f_x u)/∂x` and `∂(f_x v)/∂x` on the pattern of `f_x`, `±ω I`, the
/// columns `f_p`, `∂(f_x u)/∂p`, `∂(f_x v)/∂p`, `(v, −u)`) is factored by
/// faer's sparse LU, its symbolic factorisation done once. The
/// normalisation `q_k = 1` at the index `k` of the largest component of the
/// start eigenvector (inverse iteration at `iω₀`) keeps the last two rows
/// sparse. Convergence as the dense engine's (the same test).
///
/// Errors: [`ContinuationError::HopfLocationFailed`] if Newton does not
/// converge in `max_iter` iterations, the system is singular or `ω` leaves
/// `(0, ∞)`; non-finite values.
#[allow(clippy::too_many_arguments)]
pub(crate) fn sparse_locate_hopf<P: Problem<N = Dyn>>(
    problem: &P,
    pattern: &SparsityPattern,
    colouring: &Colouring,
    x0: &DVector<f64>,
    p0: f64,
    omega0: f64,
    settings: &HopfSettings,
    cplx: &mut ComplexShiftedLu,
) -> Result<SparseHopf> {
    settings.validate()?;
    let fail = |reason: &str| ContinuationError::HopfLocationFailed { reason: reason.to_string() };
    check_omega(omega0)?;
    let n = pattern.n();
    let lin0 = linearize_coloured(problem, pattern, colouring, x0, p0);
    if !lin0.is_finite() {
        return Err(ContinuationError::NonFinite { context: "residual or Jacobian at the Hopf start" });
    }
    factor_at_eigenvalue(cplx, &lin0.fx, Complex::new(0.0, omega0))?;
    let q0 = inverse_iteration(cplx, n, false)?;
    let k = (0..n).max_by(|&a, &b| q0[a].norm().total_cmp(&q0[b].norm())).ok_or_else(|| fail("empty system"))?;
    let (mut u, mut v): (DVector<f64>, DVector<f64>) = (DVector::from_fn(n, |i, _| (q0[i] / q0[k]).re), DVector::from_fn(n, |i, _| (q0[i] / q0[k]).im));
    let (mut x, mut p, mut omega) = (x0.clone(), p0, omega0);
    let m = 3 * n + 2;
    let mut factor: Option<SparseFactor> = None;
    let mut prev_update = f64::INFINITY;
    for it in 1..=settings.max_iter {
        let lin = linearize_coloured(problem, pattern, colouring, &x, p);
        let (hu, fxp_u) = directional_hessian(problem, pattern, colouring, &x, p, (&u, 0.0));
        let (hv, fxp_v) = directional_hessian(problem, pattern, colouring, &x, p, (&v, 0.0));
        let (au, av) = (lin.fx_mul(pattern, &u), lin.fx_mul(pattern, &v));
        let mut g = vec![0.0; m];
        for i in 0..n {
            g[i] = lin.f[i];
            g[n + i] = au[i] + omega * v[i];
            g[2 * n + i] = av[i] - omega * u[i];
        }
        g[3 * n] = u[k] - 1.0;
        g[3 * n + 1] = v[k];
        // the Jacobian column by column, rows sorted within each column
        let mut col_ptr = Vec::with_capacity(m + 1);
        let mut rows = Vec::new();
        let mut vals = Vec::new();
        col_ptr.push(0);
        macro_rules! push {
            ($r:expr, $v:expr) => {{
                rows.push($r);
                vals.push($v);
            }};
        }
        let cp = pattern.col_ptr();
        for j in 0..n {
            for (block, values) in [(0, &lin.fx), (n, &hu), (2 * n, &hv)] {
                for kk in cp[j]..cp[j + 1] {
                    push!(block + pattern.row_idx()[kk], values[kk]);
                }
            }
            col_ptr.push(rows.len());
        }
        for i in 0..n {
            push!(i, lin.fp[i]);
        }
        for i in 0..n {
            push!(n + i, fxp_u[i]);
        }
        for i in 0..n {
            push!(2 * n + i, fxp_v[i]);
        }
        col_ptr.push(rows.len());
        for i in 0..n {
            push!(n + i, v[i]);
        }
        for i in 0..n {
            push!(2 * n + i, -u[i]);
        }
        col_ptr.push(rows.len());
        for j in 0..n {
            for kk in cp[j]..cp[j + 1] {
                push!(n + pattern.row_idx()[kk], lin.fx[kk]);
            }
            push!(2 * n + j, -omega);
            if j == k {
                push!(3 * n, 1.0);
            }
            col_ptr.push(rows.len());
        }
        for j in 0..n {
            push!(n + j, omega);
            for kk in cp[j]..cp[j + 1] {
                push!(2 * n + pattern.row_idx()[kk], lin.fx[kk]);
            }
            if j == k {
                push!(3 * n + 1, 1.0);
            }
            col_ptr.push(rows.len());
        }
        if g.iter().chain(vals.iter()).any(|t| !t.is_finite()) {
            return Err(ContinuationError::NonFinite { context: "Hopf defining system" });
        }
        let f = match &mut factor {
            Some(f) => f,
            None => factor.insert(SparseFactor::new(m, col_ptr, rows, "Hopf defining system").map_err(|_| fail("singular Jacobian of the defining system"))?),
        };
        f.factor(&vals).map_err(|_| fail("singular Jacobian of the defining system"))?;
        g.iter_mut().for_each(|t| *t = -*t);
        f.solve_in_place(&mut g).map_err(|_| fail("non-finite Newton update"))?;
        let step = HopfStep { x: x.as_mut_slice(), p: &mut p, omega: &mut omega, u: u.as_mut_slice(), v: v.as_mut_slice() };
        if let Some(dxp) = step.apply(settings, it, &g, &mut prev_update)? {
            return Ok(SparseHopf { x, p, omega, iterations: it, accuracy: dxp });
        }
    }
    Err(fail("Newton on the defining system did not converge"))
}

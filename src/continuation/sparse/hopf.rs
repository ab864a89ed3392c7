//! The first Lyapunov coefficient at a Hopf point on the sparse path:
//! Kuznetsov's formula (the dense engine's, shared) with the eigenvectors
//! from inverse iteration and every solve by a sparse LU.

use super::lu::{ComplexShiftedLu, ShiftedLu};
use super::pattern::{SparseLinearization, SparsityPattern};
use crate::continuation::error::{ContinuationError, Result};
use crate::continuation::hopf::{lyapunov_from_eigenvectors, HOPF_EIGEN_TOL};
use crate::continuation::problem::Problem;
use nalgebra::{Complex, DVector, Dyn};

/// Inverse iterations for each eigenvector (the shift is an eigenvalue to
/// the location tolerance, so each one gains many digits).
const INVERSE_ITERATIONS: usize = 3;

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
    if !omega.is_finite() || omega <= 0.0 {
        return Err(ContinuationError::InvalidSettings { field: "omega", reason: "must be finite and > 0".into() });
    }
    let n = pattern.n();
    let norm1 = (0..n).map(|j| lin.fx[pattern.col_ptr()[j]..pattern.col_ptr()[j + 1]].iter().map(|v| v.abs()).sum::<f64>()).fold(0.0f64, f64::max);
    // f_x − iωI: exactly singular only by accident; then move the shift off
    // the eigenvalue by a relative 1e-12
    let iw = Complex::new(0.0, omega);
    if let Err(ContinuationError::SingularJacobian { .. }) = cplx.factor(&lin.fx, iw) {
        cplx.factor(&lin.fx, iw * (1.0 + 1e-12))?;
    }
    let mut seed = 0x2545_F491_4F6C_DD1Du64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let mut iterate = |transpose: bool| -> Result<Vec<Complex<f64>>> {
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
    };
    let q = iterate(false)?;
    let pv = iterate(true)?;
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

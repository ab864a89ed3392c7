//! Linear stability of an equilibrium from the eigenvalues of `f_x`.

use super::error::{ContinuationError, Result};
use super::problem::{DimAllocator, StateDim};
use nalgebra::{Complex, DefaultAllocator, OMatrix, OVector};

/// Eigenvalues of the stability Jacobian `f_x` and derived counts.
///
/// An eigenvalue `λ` is *unstable* if `Re λ > tol` (the `stability_tol`
/// setting); it is *complex* if `|Im λ| > 1e-9 (1 + |λ|)`.
#[derive(Clone, Debug)]
pub struct Stability<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// All eigenvalues of `f_x` (unordered).
    pub eigenvalues: OVector<Complex<f64>, N>,
    /// Number of eigenvalues with `Re λ > tol`.
    pub n_unstable: usize,
    /// Number of those unstable eigenvalues that are non-real.
    pub n_unstable_complex: usize,
    /// `n_unstable == 0`.
    pub stable: bool,
}

/// `true` if `λ` is counted as a non-real eigenvalue.
#[inline]
pub(crate) fn is_complex(l: &Complex<f64>) -> bool {
    l.im.abs() > 1e-9 * (1.0 + l.norm())
}

/// Eigenvalues of `a` and stability counts.
///
/// Checks finiteness first (nalgebra's QR iteration would loop forever on NaN
/// and return NaN silently on infinities) and returns
/// [`ContinuationError::NonFinite`], or [`ContinuationError::EigenFailed`] if
/// the solver does not converge or produces non-finite eigenvalues.
pub fn stability<N: StateDim>(a: &OMatrix<f64, N, N>, tol: f64) -> Result<Stability<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    if a.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(ContinuationError::NonFinite { context: "stability Jacobian" });
    }
    let eigenvalues = N::eigenvalues(a)?;
    if eigenvalues.iter().any(|l| !l.re.is_finite() || !l.im.is_finite()) {
        return Err(ContinuationError::EigenFailed { reason: "non-finite eigenvalue".into() });
    }
    let mut n_unstable = 0;
    let mut n_unstable_complex = 0;
    for l in eigenvalues.iter() {
        if l.re > tol {
            n_unstable += 1;
            if is_complex(l) {
                n_unstable_complex += 1;
            }
        }
    }
    Ok(Stability { eigenvalues, n_unstable, n_unstable_complex, stable: n_unstable == 0 })
}

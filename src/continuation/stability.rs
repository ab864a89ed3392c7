//! Linear stability of an equilibrium from the eigenvalues of `f_x`.

use super::error::{ContinuationError, Result};
use super::problem::{DimAllocator, StateDim};
use super::settings::ContinuationSettings;
use nalgebra::{Complex, DefaultAllocator, OMatrix, OVector};

/// Eigenvalues of the stability Jacobian `f_x` and derived counts.
///
/// An eigenvalue `λ` is *unstable* if `Re λ >` [`Stability::threshold`]
/// (from the `stability_tol` and `stability_rounding` settings, see
/// [`stability_scaled`]); it is *complex* (non-real) if
/// `|Im λ| > 1e-9 |λ| + 64 ε ρ`, `ρ = maxᵢ |λᵢ|` the spectral radius (a test
/// relative to the Jacobian's own scale, invariant under `f → s f`; see
/// [`COMPLEX_ROUNDING`]).
#[derive(Clone, Debug)]
pub struct Stability<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// All eigenvalues of `f_x` (unordered).
    pub eigenvalues: OVector<Complex<f64>, N>,
    /// Number of eigenvalues with `Re λ > threshold`. At a continued point
    /// whose spectrum has an eigenvalue within its measured noise (`|Re λ|`
    /// at most [`crate::continuation::NEAR_FLOOR`] times the spectral radius
    /// and within the noise of re-evaluations; the step then carries a
    /// [`crate::continuation::BranchWarning::Precision`] with the noise as
    /// its `floor`), those eigenvalues keep the previous point's
    /// classification instead, so that noise does not flip the count.
    pub n_unstable: usize,
    /// Number of those unstable eigenvalues that are non-real.
    pub n_unstable_complex: usize,
    /// `n_unstable == 0`.
    pub stable: bool,
    /// The threshold on `Re λ` (units of `f_x`, i.e. 1/time): the larger of
    /// the absolute `tol` and `rounding · ε · ‖f_x,bal‖_F` (see [`stability_scaled`]).
    pub threshold: f64,
}

/// The non-real test's rounding allowance in units of `ε ρ` (`ρ` the
/// spectral radius of `f_x`): an imaginary part below `64 ε ρ` is not
/// distinguished from the rounding of a real eigenvalue. Relative to the
/// Jacobian's scale, as the stability threshold's `stability_rounding` is.
pub const COMPLEX_ROUNDING: f64 = 64.0;

/// The absolute part `COMPLEX_ROUNDING · ε · maxᵢ |λᵢ|` of the non-real
/// test [`is_complex`] for the spectrum `ev` (units of `f_x`, 1/time).
pub(crate) fn im_floor<N: StateDim>(ev: &OVector<Complex<f64>, N>) -> f64
where
    DefaultAllocator: DimAllocator<N>,
{
    COMPLEX_ROUNDING * f64::EPSILON * ev.iter().fold(0.0f64, |m, l| m.max(l.norm()))
}

/// `true` if `λ` is counted as a non-real eigenvalue:
/// `|Im λ| > 1e-9 |λ| + floor`, `floor` the spectrum's [`im_floor`].
#[inline]
pub(crate) fn is_complex(l: &Complex<f64>, floor: f64) -> bool {
    l.im.abs() > 1e-9 * l.norm() + floor
}

/// Eigenvalues of `a` and stability counts, with the absolute threshold
/// `Re λ > tol` (the same as [`stability_scaled`] with `rounding = 0`).
pub fn stability<N: StateDim>(a: &OMatrix<f64, N, N>, tol: f64) -> Result<Stability<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    stability_scaled(a, tol, 0.0)
}

/// Eigenvalues of `a` and stability counts, an eigenvalue counting as
/// unstable when
///
/// ```text
/// Re λ > max(tol, rounding · ε · ‖a_bal‖_F),
/// ```
///
/// `a_bal` the Parlett–Reinsch balanced form of `a` (an exact diagonal
/// similarity; the eigenvalues are computed from it) and `ε` the machine
/// epsilon: `ε ‖a_bal‖_F` is the rounding level of the computed eigenvalues,
/// so with `tol = 0` the counts are invariant under `f → s f`.
///
/// Checks finiteness first (nalgebra's QR iteration would loop forever on NaN
/// and return NaN silently on infinities) and returns
/// [`ContinuationError::NonFinite`], or [`ContinuationError::EigenFailed`] if
/// the solver does not converge or produces non-finite eigenvalues.
pub fn stability_scaled<N: StateDim>(a: &OMatrix<f64, N, N>, tol: f64, rounding: f64) -> Result<Stability<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let (eigenvalues, d) = balanced_eigenvalues(a)?;
    let scale = a.map_with_location(|i, j, v| v * d[j] / d[i]).norm();
    Ok(counted(eigenvalues, tol.max(rounding * f64::EPSILON * scale)))
}

fn balanced_eigenvalues<N: StateDim>(a: &OMatrix<f64, N, N>) -> Result<(OVector<Complex<f64>, N>, OVector<f64, N>)>
where
    DefaultAllocator: DimAllocator<N>,
{
    if a.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(ContinuationError::NonFinite { context: "stability Jacobian" });
    }
    let (eigenvalues, d) = N::eigenvalues_balanced(a)?;
    if eigenvalues.iter().any(|l| !l.re.is_finite() || !l.im.is_finite()) {
        return Err(ContinuationError::EigenFailed { reason: "non-finite eigenvalue".into() });
    }
    Ok((eigenvalues, d))
}

fn counted<N: StateDim>(eigenvalues: OVector<Complex<f64>, N>, threshold: f64) -> Stability<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    let mut n_unstable = 0;
    let mut n_unstable_complex = 0;
    let floor = im_floor(&eigenvalues);
    for l in eigenvalues.iter() {
        if l.re > threshold {
            n_unstable += 1;
            if is_complex(l, floor) {
                n_unstable_complex += 1;
            }
        }
    }
    Stability { eigenvalues, n_unstable, n_unstable_complex, stable: n_unstable == 0, threshold }
}

/// [`stability_scaled`] with the thresholds of the settings
/// (`stability_tol`, `stability_rounding`).
pub(crate) fn stability_for<N: StateDim>(a: &OMatrix<f64, N, N>, s: &ContinuationSettings) -> Result<Stability<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    stability_scaled(a, s.stability_tol, s.stability_rounding)
}

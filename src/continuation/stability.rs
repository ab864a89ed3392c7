//! Linear stability of an equilibrium from the eigenvalues of `f_x`, or, for
//! `n = 4` (fixed size), from its characteristic polynomial (Routh–Hurwitz)
//! with the eigenvalues computed on first read.

use super::bialternate::hopf_test_sign;
use super::error::{ContinuationError, Result};
use super::problem::{DimAllocator, StateDim};
use super::settings::ContinuationSettings;
use nalgebra::{Complex, DefaultAllocator, OMatrix, OVector};
use std::sync::OnceLock;

/// Eigenvalues of the stability Jacobian `f_x` and derived counts.
///
/// An eigenvalue `λ` is *unstable* if `Re λ >` [`Stability::threshold`]
/// (from the `stability_tol` and `stability_rounding` settings, see
/// [`stability_scaled`]); it is *complex* (non-real) if
/// `|Im λ| > 1e-9 |λ| + 64 ε ρ`, `ρ = maxᵢ |λᵢ|` the spectral radius (a test
/// relative to the Jacobian's own scale, invariant under `f → s f`; see
/// [`COMPLEX_ROUNDING`]).
///
/// The eigenvalues are read with [`Stability::eigenvalues`]. For a fixed-size
/// `4 x 4` Jacobian the counts and the Hopf test sign may come from the
/// characteristic polynomial of the balanced matrix (Routh–Hurwitz, see
/// [`stability_scaled`]); the eigenvalues are then computed on the first
/// read, by the same solver and from the same balanced matrix as otherwise,
/// so they are identical either way.
#[derive(Clone, Debug)]
pub struct Stability<N: StateDim>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// The eigenvalues, once computed.
    eigen: OnceLock<OVector<Complex<f64>, N>>,
    /// The balanced matrix `a_bal` they are computed from on first read
    /// (`None` when they were computed with the counts).
    balanced: Option<OMatrix<f64, N, N>>,
    /// Sign of the Hopf test function `Π_{i<j} (λᵢ + λⱼ)`.
    hopf_sign: f64,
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

impl<N: StateDim> Stability<N>
where
    DefaultAllocator: DimAllocator<N>,
{
    /// The counts of the eigenvalues `ev` with threshold `threshold`.
    pub(crate) fn counted(ev: OVector<Complex<f64>, N>, threshold: f64) -> Self {
        let mut n_unstable = 0;
        let mut n_unstable_complex = 0;
        let floor = im_floor(&ev);
        for l in ev.iter() {
            if l.re > threshold {
                n_unstable += 1;
                if is_complex(l, floor) {
                    n_unstable_complex += 1;
                }
            }
        }
        Self::with_counts(ev, n_unstable, n_unstable_complex, threshold)
    }

    /// Eigenvalues `ev` with counts computed elsewhere (the sparse path's spectrum).
    pub(crate) fn with_counts(ev: OVector<Complex<f64>, N>, n_unstable: usize, n_unstable_complex: usize, threshold: f64) -> Self {
        let hopf_sign = hopf_test_sign(&ev);
        let eigen = OnceLock::new();
        let _ = eigen.set(ev);
        Stability { eigen, balanced: None, hopf_sign, n_unstable, n_unstable_complex, stable: n_unstable == 0, threshold }
    }

    /// All eigenvalues of `f_x` (unordered). Computed on the first call when
    /// the counts came from the characteristic polynomial
    /// ([`Stability::from_characteristic_polynomial`]); fails only if the
    /// eigenvalue solver fails ([`ContinuationError::EigenFailed`]).
    pub fn eigenvalues(&self) -> Result<&OVector<Complex<f64>, N>> {
        if let Some(ev) = self.eigen.get() {
            return Ok(ev);
        }
        let Some(b) = self.balanced.as_ref() else {
            return Err(ContinuationError::EigenFailed { reason: "no eigenvalues and no matrix to compute them from".into() });
        };
        let ev = balanced_matrix_eigenvalues(b)?;
        Ok(self.eigen.get_or_init(|| ev))
    }

    /// The eigenvalues, by value ([`Stability::eigenvalues`]).
    pub fn into_eigenvalues(self) -> Result<OVector<Complex<f64>, N>> {
        self.eigenvalues()?;
        let mut me = self;
        me.eigen.take().ok_or_else(|| ContinuationError::EigenFailed { reason: "eigenvalues not computed".into() })
    }

    /// Sign of the Hopf test function `φ_H = Π_{i<j} (λᵢ + λⱼ)`, `±1`
    /// (as [`crate::continuation::bialternate::hopf_test_sign`] of the
    /// eigenvalues; from the characteristic polynomial, by Orlando's formula
    /// `Δ₃ = Π_{i<j} (λᵢ + λⱼ)` for `n = 4`, when the counts came from it).
    pub fn hopf_test_sign(&self) -> f64 {
        self.hopf_sign
    }

    /// `true` if the counts and the Hopf test sign came from the
    /// characteristic polynomial (Routh–Hurwitz), the eigenvalues not yet
    /// needed; `false` if they came from the eigenvalues.
    pub fn from_characteristic_polynomial(&self) -> bool {
        self.balanced.is_some()
    }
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

/// Relative margin of the Routh–Hurwitz path: every Hurwitz quantity it
/// reads (`b₁`, `Δ₂`, `Δ₃`, `b₄` of the shifted polynomial, `Δ₃` of the
/// unshifted one) must exceed this times its bound from `‖a_bal‖_F`
/// (`|a_k| ≤ C(4, k) ‖a_bal‖_F^k`), else the eigenvalues decide. It keeps
/// every real part that the polynomial path classifies at least about
/// `1e-9 ‖a_bal‖_F` from the threshold (about `1e-4 ‖a_bal‖_F` for a double
/// root), far above the eigenvalue solver's rounding error.
const RH_GUARD: f64 = 1e-8;

/// Stability counts of `a`, an eigenvalue counting as unstable when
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
/// For a fixed-size `4 x 4` matrix the counts come first from the
/// characteristic polynomial `λ⁴ + a₁λ³ + a₂λ² + a₃λ + a₄` of `a_bal`
/// (from its principal minors), shifted to the threshold `t`: the number of roots of
/// `p(s + t)` with positive real part is the number of sign changes of the
/// Routh column `(1, b₁, Δ₂/b₁, Δ₃/Δ₂, b₄)` (`Δ₂ = b₁b₂ − b₃`,
/// `Δ₃ = b₁b₂b₃ − b₃² − b₁²b₄`), and the sign of the Hopf test function is
/// that of `Δ₃` of `p` itself (Orlando: `Δ₃ = Π_{i<j} (λᵢ + λⱼ)`). That path
/// is taken when every one of these quantities is clear of its rounding
/// level (a relative margin of `1e-8` of its bound from `‖a_bal‖_F`) and at
/// most one root is unstable (so that none is complex); otherwise, and for
/// every other size, the eigenvalues decide, computed at once. On the
/// polynomial path they are computed on the first
/// [`Stability::eigenvalues`] call, from the same balanced matrix by the same
/// solver.
///
/// Checks finiteness first (nalgebra's QR iteration would loop forever on NaN
/// and return NaN silently on infinities) and returns
/// [`ContinuationError::NonFinite`], or [`ContinuationError::EigenFailed`] if
/// the solver does not converge or produces non-finite eigenvalues.
pub fn stability_scaled<N: StateDim>(a: &OMatrix<f64, N, N>, tol: f64, rounding: f64) -> Result<Stability<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    if N::try_to_usize() == Some(4) {
        check_finite(a)?;
        let mut b = a.clone();
        nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
        let scale = b.norm();
        let threshold = tol.max(rounding * f64::EPSILON * scale);
        let h: [[f64; 4]; 4] = std::array::from_fn(|i| std::array::from_fn(|j| b[(i, j)]));
        if let Some((n_unstable, hopf_sign)) = routh_hurwitz_4(&h, threshold, scale) {
            return Ok(Stability { eigen: OnceLock::new(), balanced: Some(b), hopf_sign, n_unstable, n_unstable_complex: 0, stable: n_unstable == 0, threshold });
        }
        return Ok(Stability::counted(balanced_matrix_eigenvalues(&b)?, threshold));
    }
    let (eigenvalues, d) = balanced_eigenvalues(a)?;
    let scale = a.map_with_location(|i, j, v| v * d[j] / d[i]).norm();
    Ok(Stability::counted(eigenvalues, tol.max(rounding * f64::EPSILON * scale)))
}

/// `(number of roots with Re λ > t, sign of Π_{i<j} (λᵢ + λⱼ))` of the 4x4
/// `h` (balanced, Frobenius norm `norm`) from its characteristic polynomial,
/// or `None` when a Hurwitz quantity is within [`RH_GUARD`] of its bound or
/// more than one root is unstable (see [`stability_scaled`]).
fn routh_hurwitz_4(h: &[[f64; 4]; 4], t: f64, norm: f64) -> Option<(usize, f64)> {
    let a = charpoly4_minors(h);
    // |a_k| <= C(4, k) s^k (Hadamard on every principal minor)
    let bound = |s: f64| [4.0 * s, 6.0 * s * s, 4.0 * s * s * s, s * s * s * s];
    let clear = |v: f64, m: f64| v.abs() > RH_GUARD * m;
    let d3_bound = |m: &[f64; 4]| m[0] * m[1] * m[2] + m[2] * m[2] + m[0] * m[0] * m[3];
    let m = bound(norm);
    let (d3, _) = hurwitz_3(&a);
    if !clear(d3, d3_bound(&m)) {
        return None;
    }
    let hopf_sign = if d3 > 0.0 { 1.0 } else { -1.0 };
    // p(s + t): Taylor coefficients at t
    let b = [
        a[0] + 4.0 * t,
        a[1] + t * (3.0 * a[0] + 6.0 * t),
        a[2] + t * (2.0 * a[1] + t * (3.0 * a[0] + 4.0 * t)),
        a[3] + t * (a[2] + t * (a[1] + t * (a[0] + t))),
    ];
    let ms = bound(norm + 2.0 * t);
    let d2 = b[0] * b[1] - b[2];
    let (d3s, _) = hurwitz_3(&b);
    if !(clear(b[0], ms[0]) && clear(d2, ms[0] * ms[1] + ms[2]) && clear(d3s, d3_bound(&ms)) && clear(b[3], ms[3])) {
        return None;
    }
    let n = routh_unstable(&b);
    (n <= 1).then_some((n, hopf_sign))
}

/// `(a₁, a₂, a₃, a₄)` of `det(λI − h) = λ⁴ + a₁λ³ + a₂λ² + a₃λ + a₄` from the
/// principal minors (`a_k = (−1)^k` times the sum of the `k x k` ones), the
/// `3 x 3` ones and the determinant by expansion in the `2 x 2` minors of
/// rows `(0, 1)` and `(2, 3)`.
fn charpoly4_minors(h: &[[f64; 4]; 4]) -> [f64; 4] {
    let m2 = |r: usize, s: usize, c: usize, d: usize| h[r][c] * h[s][d] - h[r][d] * h[s][c];
    // minors of rows (0, 1) and (2, 3), columns (c, d)
    let u = [m2(0, 1, 0, 1), m2(0, 1, 0, 2), m2(0, 1, 0, 3), m2(0, 1, 1, 2), m2(0, 1, 1, 3), m2(0, 1, 2, 3)];
    let l = [m2(2, 3, 0, 1), m2(2, 3, 0, 2), m2(2, 3, 0, 3), m2(2, 3, 1, 2), m2(2, 3, 1, 3), m2(2, 3, 2, 3)];
    let tr = h[0][0] + h[1][1] + h[2][2] + h[3][3];
    let p2 = u[0] + l[5] + m2(0, 2, 0, 2) + m2(0, 3, 0, 3) + m2(1, 2, 1, 2) + m2(1, 3, 1, 3);
    let p3 = (h[2][0] * u[3] - h[2][1] * u[1] + h[2][2] * u[0])
        + (h[3][0] * u[4] - h[3][1] * u[2] + h[3][3] * u[0])
        + (h[0][0] * l[5] - h[0][2] * l[2] + h[0][3] * l[1])
        + (h[1][1] * l[5] - h[1][2] * l[4] + h[1][3] * l[3]);
    let det = u[0] * l[5] - u[1] * l[4] + u[2] * l[3] + u[3] * l[2] - u[4] * l[1] + u[5] * l[0];
    [-tr, p2, -p3, det]
}

/// `Δ₃ = a₁a₂a₃ − a₃² − a₁²a₄` of `λ⁴ + a₁λ³ + a₂λ² + a₃λ + a₄` and the sum
/// of the magnitudes of its terms.
pub fn hurwitz_3(a: &[f64; 4]) -> (f64, f64) {
    let t = [a[0] * a[1] * a[2], a[2] * a[2], a[0] * a[0] * a[3]];
    (t[0] - t[1] - t[2], t.iter().map(|x| x.abs()).sum())
}

/// Number of roots with positive real part of `λ⁴ + a₁λ³ + a₂λ² + a₃λ + a₄`
/// from the sign changes of the first column of the Routh array
/// `(1, a₁, Δ₂/a₁, Δ₃/Δ₂, a₄)` (no zero pivots assumed).
pub fn routh_unstable(a: &[f64; 4]) -> usize {
    let d2 = a[0] * a[1] - a[2];
    let (d3, _) = hurwitz_3(a);
    let col = [1.0, a[0], d2 / a[0], d3 / d2, a[3]];
    col.windows(2).filter(|w| w[0].signum() != w[1].signum()).count()
}

fn check_finite<N: StateDim>(a: &OMatrix<f64, N, N>) -> Result<()>
where
    DefaultAllocator: DimAllocator<N>,
{
    if a.as_slice().iter().any(|v| !v.is_finite()) {
        return Err(ContinuationError::NonFinite { context: "stability Jacobian" });
    }
    Ok(())
}

fn finite_eigenvalues<N: StateDim>(ev: OVector<Complex<f64>, N>) -> Result<OVector<Complex<f64>, N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    if ev.iter().any(|l| !l.re.is_finite() || !l.im.is_finite()) {
        return Err(ContinuationError::EigenFailed { reason: "non-finite eigenvalue".into() });
    }
    Ok(ev)
}

fn balanced_eigenvalues<N: StateDim>(a: &OMatrix<f64, N, N>) -> Result<(OVector<Complex<f64>, N>, OVector<f64, N>)>
where
    DefaultAllocator: DimAllocator<N>,
{
    check_finite(a)?;
    let (eigenvalues, d) = N::eigenvalues_balanced(a)?;
    Ok((finite_eigenvalues(eigenvalues)?, d))
}

/// The eigenvalues of an already balanced fixed-size matrix `b`: the
/// eigenvalues-only QR of [`StateDim::eigenvalues_balanced`] on `b` itself
/// (what that routine does after balancing), its fallback otherwise.
fn balanced_matrix_eigenvalues<N: StateDim>(b: &OMatrix<f64, N, N>) -> Result<OVector<Complex<f64>, N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    let ev = match super::linalg::eigenvalues_hqr(b) {
        Some(ev) => ev,
        None => N::eigenvalues_balanced(b)?.0,
    };
    finite_eigenvalues(ev)
}

/// [`stability_scaled`] with the thresholds of the settings
/// (`stability_tol`, `stability_rounding`).
pub(crate) fn stability_for<N: StateDim>(a: &OMatrix<f64, N, N>, s: &ContinuationSettings) -> Result<Stability<N>>
where
    DefaultAllocator: DimAllocator<N>,
{
    stability_scaled(a, s.stability_tol, s.stability_rounding)
}

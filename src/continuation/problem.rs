//! The user-facing problem definition: an autonomous vector field `x' = f(x, p)`
//! written once, generically over a dual-number scalar.

use super::derivatives::Linearization;
use super::error::{ContinuationError, Result};
use nalgebra::allocator::Allocator;
use nalgebra::{Complex, Const, DefaultAllocator, Dim, Dyn, OMatrix, OVector};

/// Scalar type a residual must be written for (see [`crate::scalar::DualScalar`]).
pub use crate::scalar::DualScalar;

/// Allocator bundle required by the engine for a state dimension `N`.
///
/// Automatically satisfied by `nalgebra::DefaultAllocator` for every
/// [`StateDim`] (i.e. `Const<1>`..`Const<16>` and `Dyn`). Generic user code
/// only needs to write `where DefaultAllocator: DimAllocator<N>`.
pub trait DimAllocator<N: StateDim>:
    Allocator<N> + Allocator<N, N> + Allocator<N::Ext> + Allocator<N::Ext, N::Ext>
{
}
impl<N: StateDim, A> DimAllocator<N> for A where
    A: Allocator<N> + Allocator<N, N> + Allocator<N::Ext> + Allocator<N::Ext, N::Ext>
{
}

/// A state dimension the engine supports: `Const<1>`..`Const<16>` (stack
/// storage, no heap allocation on the hot path) or `Dyn`.
///
/// It knows the dimension `n + 1` of the extended unknown `z = (x, p)` and
/// which eigenvalue routine to use (an eigenvalues-only Hessenberg +
/// Francis QR with nalgebra's real Schur form as fallback for fixed
/// sizes, faer's dense nonsymmetric eigensolver for `Dyn`).
pub trait StateDim: Dim {
    /// The dimension `n + 1` of `z = (x, p)` and of the bordered matrices.
    type Ext: Dim;
    /// `n + 1` as a dimension value.
    fn extended(self) -> Self::Ext;
    /// All eigenvalues of the real square matrix `a` (entries must be finite;
    /// the caller checks this, since nalgebra's QR iteration does not
    /// terminate on NaN).
    fn eigenvalues(a: &OMatrix<f64, Self, Self>) -> Result<OVector<Complex<f64>, Self>>
    where
        DefaultAllocator: Allocator<Self, Self> + Allocator<Self>;

    /// The eigenvalues of `a` ([`StateDim::eigenvalues`]) and the diagonal
    /// `d` of its Parlett–Reinsch balancing (powers of 2): the eigenvalues
    /// are those of `a_bal = D⁻¹ a D`, `(a_bal)ᵢⱼ = aᵢⱼ dⱼ / dᵢ`, whose
    /// rounding level sets the stability threshold
    /// ([`crate::continuation::stability_scaled`]).
    fn eigenvalues_balanced(a: &OMatrix<f64, Self, Self>) -> Result<(OVector<Complex<f64>, Self>, OVector<f64, Self>)>
    where
        DefaultAllocator: Allocator<Self, Self> + Allocator<Self>,
    {
        let mut b = a.clone();
        let d = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
        Ok((Self::eigenvalues(a)?, d))
    }

    /// `f`, `f_x`, `f_p` at `(x, p)`: `n + 1` `Dual64` sweeps
    /// ([`crate::continuation::derivatives::linearize_sweeps`]), measured
    /// faster than one `DualSVec64<n + 1>` pass ([`StateDim::linearize_vector_dual`]).
    fn linearize<P: Problem<N = Self>>(problem: &P, x: &OVector<f64, Self>, p: f64) -> Linearization<Self>
    where
        Self: Sized,
        DefaultAllocator: DimAllocator<Self>;

    /// The same by one `DualSVec64<n + 1>` pass (fixed sizes; `Dyn` falls
    /// back to the sweeps). Kept for comparison in the benchmarks.
    fn linearize_vector_dual<P: Problem<N = Self>>(problem: &P, x: &OVector<f64, Self>, p: f64) -> Linearization<Self>
    where
        Self: Sized,
        DefaultAllocator: DimAllocator<Self>,
    {
        Self::linearize(problem, x, p)
    }
}

macro_rules! impl_state_dim {
    ($($n:literal => $m:literal),* $(,)?) => {$(
        impl StateDim for Const<$n> {
            type Ext = Const<$m>;
            #[inline]
            fn extended(self) -> Const<$m> {
                Const::<$m>
            }
            #[inline]
            fn eigenvalues(a: &OMatrix<f64, Self, Self>) -> Result<OVector<Complex<f64>, Self>> {
                Self::eigenvalues_balanced(a).map(|(ev, _)| ev)
            }
            #[inline]
            fn eigenvalues_balanced(a: &OMatrix<f64, Self, Self>) -> Result<(OVector<Complex<f64>, Self>, OVector<f64, Self>)> {
                // Eigenvalues-only Hessenberg + Francis QR (no Q): ~4x faster
                // than nalgebra's Schur on 4x4; nalgebra as the fallback.
                // Parlett–Reinsch balancing by powers of 2 (an exact
                // similarity, as LAPACK's geev does by default): a badly
                // scaled f_x (the swimmer's at large omega has entries of
                // order omega^2 and 1 in transposed places) otherwise puts
                // the rounding error eps ||f_x|| above a weak real part.
                let mut b = *a;
                let d = nalgebra::linalg::balancing::balance_parlett_reinsch(&mut b);
                if let Some(ev) = super::linalg::eigenvalues_hqr(&b) {
                    return Ok((ev, d));
                }
                let schur = nalgebra::Schur::try_new(b, f64::EPSILON, 200 * $n).ok_or_else(|| {
                    ContinuationError::EigenFailed {
                        reason: "real Schur (Francis QR) iteration did not converge".into(),
                    }
                })?;
                Ok((schur.complex_eigenvalues(), d))
            }
            #[inline]
            fn linearize<P: Problem<N = Self>>(problem: &P, x: &OVector<f64, Self>, p: f64) -> Linearization<Self> {
                // Measured on the swimmer (n = 4): 5 Dual64 sweeps 4.9 us,
                // one DualSVec64<5> pass 7.3 us (its derivative is an
                // Option<SVector>, checked at every operation).
                super::derivatives::linearize_sweeps(problem, x, p)
            }
            #[inline]
            fn linearize_vector_dual<P: Problem<N = Self>>(problem: &P, x: &OVector<f64, Self>, p: f64) -> Linearization<Self> {
                type D = num_dual::DualSVec64<$m>;
                let xd = OVector::<D, Const<$n>>::from_fn(|i, _| D::from_re(x[i]).derivative(i));
                let pd = D::from_re(p).derivative($n);
                let r = problem.residual(&xd, pd);
                let mut f = OVector::<f64, Const<$n>>::zeros();
                let mut fx = OMatrix::<f64, Const<$n>, Const<$n>>::zeros();
                let mut fp = OVector::<f64, Const<$n>>::zeros();
                for i in 0..$n {
                    f[i] = r[i].re;
                    if let Some(e) = &r[i].eps.0 {
                        for j in 0..$n {
                            fx[(i, j)] = e[j];
                        }
                        fp[i] = e[$n];
                    }
                }
                Linearization { f, fx, fp }
            }
        }
    )*};
}
impl_state_dim!(1 => 2, 2 => 3, 3 => 4, 4 => 5, 5 => 6, 6 => 7, 7 => 8, 8 => 9,
    9 => 10, 10 => 11, 11 => 12, 12 => 13, 13 => 14, 14 => 15, 15 => 16, 16 => 17);

impl StateDim for Dyn {
    type Ext = Dyn;
    #[inline]
    fn extended(self) -> Dyn {
        Dyn(self.0 + 1)
    }
    fn eigenvalues(a: &OMatrix<f64, Dyn, Dyn>) -> Result<OVector<Complex<f64>, Dyn>> {
        let n = a.nrows();
        let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[(i, j)]);
        let ev = m.eigenvalues().map_err(|e| ContinuationError::EigenFailed {
            reason: format!("faer eigenvalue solver: {e:?}"),
        })?;
        Ok(OVector::<Complex<f64>, Dyn>::from_iterator(
            n,
            ev.into_iter().map(|c| Complex::new(c.re, c.im)),
        ))
    }
    fn linearize<P: Problem<N = Self>>(problem: &P, x: &OVector<f64, Self>, p: f64) -> Linearization<Self> {
        super::derivatives::linearize_sweeps(problem, x, p)
    }
}

/// An autonomous vector field `x' = f(x, p)`, `x ∈ R^n`, with one scalar
/// parameter `p`, to be continued in `p`.
///
/// The residual is the **true vector field** (not a rescaled version), so its
/// Jacobian `f_x` is also the stability Jacobian of the equilibrium.
/// It is written once, generically over the scalar type
/// `D:` [`DualScalar`]; the engine obtains
///
/// * `f_x`, `f_p` from `n + 1` forward-mode `Dual64` sweeps,
/// * second directional derivatives `B(u, v) = ∂²/∂s∂t f(z + s u + t v)` from `HyperDual64`,
/// * third directional derivatives `C(u, v, w)` from `HyperHyperDual64`,
///
/// so no finite differences are used anywhere.
///
/// ```
/// use nalgebra::{Const, DefaultAllocator, OVector, allocator::Allocator};
/// use nanoswim::continuation::{DualScalar, Problem};
/// /// Cusp normal form x' = p + x - x³.
/// struct Cusp;
/// impl Problem for Cusp {
///     type N = Const<1>;
///     fn dim(&self) -> Const<1> { Const::<1> }
///     fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
///     where DefaultAllocator: Allocator<Const<1>> {
///         OVector::<D, Const<1>>::new(p + x[0] - x[0] * x[0] * x[0])
///     }
/// }
/// ```
pub trait Problem {
    /// State dimension: `Const<k>` (fast, stack storage) or `Dyn`.
    type N: StateDim;

    /// The state dimension `n` as a dimension value (`Const::<k>` or `Dyn(n)`).
    fn dim(&self) -> Self::N;

    /// The vector field `f(x, p)`, generic over the (dual) scalar type.
    fn residual<D: DualScalar>(&self, x: &OVector<D, Self::N>, p: D) -> OVector<D, Self::N>
    where
        DefaultAllocator: Allocator<Self::N>;

    /// `f`, `f_x`, `f_p` at `(x, p)`, exact (the engine's only source of
    /// first derivatives). Default: the generic dual-number sweeps
    /// ([`StateDim::linearize`], `n + 1` `Dual64` passes of
    /// [`Problem::residual`]). Override with a problem-specific exact
    /// linearisation (e.g. the chain rule around sub-expressions that depend on
    /// few variables); it must agree with the derivatives of `residual`, and
    /// return non-finite entries where the residual is undefined.
    fn linearize(&self, x: &OVector<f64, Self::N>, p: f64) -> Linearization<Self::N>
    where
        Self: Sized,
        DefaultAllocator: DimAllocator<Self::N>,
    {
        <Self::N as StateDim>::linearize(self, x, p)
    }

    /// Domain check called on every corrected point (default: accept all).
    /// Return `Err(message)` to stop the continuation with
    /// [`ContinuationError::Domain`].
    fn validate(&self, _x: &OVector<f64, Self::N>, _p: f64) -> std::result::Result<(), String>
    where
        DefaultAllocator: Allocator<Self::N>,
    {
        Ok(())
    }

    /// Positive weights `w_i` of the state components in the continuation
    /// norm `‖(x, p)‖² = (1/n) Σ w_i x_i² + θ² p²` (default: all ones).
    fn state_weights(&self) -> Option<OVector<f64, Self::N>>
    where
        DefaultAllocator: Allocator<Self::N>,
    {
        None
    }

    /// A short name for messages and reports.
    fn name(&self) -> &str {
        "problem"
    }
}

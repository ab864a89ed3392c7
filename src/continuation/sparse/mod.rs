//! Continuation of large sparse problems (discretised PDEs, long chains):
//! sparse Jacobians from coloured dual-number sweeps, sparse LU of the
//! bordered system, and the few eigenvalues next to the imaginary axis.
//!
//! The layering follows BifurcationKit.jl's split between the continuation
//! algorithm, the linear solver of the bordered system and the eigensolver:
//!
//! * **Jacobian**: the problem declares the pattern of `f_x`
//!   ([`SparseProblem::jacobian_pattern`]) or it is found once by dual sweeps
//!   ([`SparsityPattern::detect`]); the columns are coloured so that no two
//!   columns of a colour share a row ([`SparsityPattern::colouring`]), and
//!   `f_x` is assembled from one `Dual64` sweep per colour
//!   ([`linearize_coloured`]): 3 sweeps for a tridiagonal `f_x`, 5 to 7 for a
//!   5-point stencil, whatever `n`.
//! * **Linear solver**: faer's sparse LU of the bordered matrix
//!   `[[f_x, f_p], [c_xᵀ, c_p]]` (robust at folds, where `f_x` is singular), its
//!   symbolic factorisation (COLAMD ordering, elimination tree, supernodes)
//!   computed once per run and reused at every point.
//! * **Eigensolver**: shift-invert Arnoldi on `(f_x − σ I)⁻¹` (at `σ = 0`
//!   through the tangent's bordered LU, else a second sparse LU; Krylov
//!   dimension `2 nev + 2` or what the last solve needed, warm-started from
//!   the previous point's eigenvectors, the Arnoldi factorisation extended
//!   while a wanted Ritz pair has not converged), giving the [`SparseSettings::nev`] eigenvalues nearest
//!   `σ`; each eigenpair is checked by its residual, and Gershgorin's theorem
//!   certifies the unstable count when it confines the right half plane's
//!   eigenvalues to the tracked disc ([`Spectrum::certified`]). When the count
//!   changes between two points both are recomputed with twice as many
//!   eigenvalues.
//! * **Branch switching** ([`switch_branch_sparse`]): at a located branch
//!   point, the crossing branch's tangent from the algebraic bifurcation
//!   equation on the null vectors of the bordered sparse LU (no SVD), and
//!   the dense engine's verified, monitored first point.
//! * **Matrix-free products**: [`jacobian_vector_product`] gives `f_x v + f_p v_p`
//!   from one dual sweep.
//! * **Matrix-free mode** ([`SparseContinuation::matrix_free`]): no Jacobian
//!   is formed; the bordered systems are solved by restarted GMRES
//!   ([`gmres()`]) on those products, preconditioned by a user
//!   [`Preconditioner`] (`≈ f_x⁻¹`; provided: [`IdentityPreconditioner`],
//!   [`SparseLuPreconditioner`]). No eigenvalues in this mode
//!   (`detect.stability` must be `false`); folds are located by bracketing.
//!
//! [`SparseContinuation`] is the driver (same settings, [`Point`] / [`Branch`]
//! output and iterator style as the dense
//! [`Continuation`]); [`continuation_auto`] picks the
//! dense engine below [`SparseSettings::dense_below`] unknowns and the sparse
//! one above.
//!
//! ## Example: 1-D Bratu `u'' + λ eᵘ = 0`, Dirichlet, to its fold
//!
//! ```
//! use nalgebra::{allocator::Allocator, DVector, DefaultAllocator, Dyn, OVector};
//! use nanoswim::continuation::sparse::*;
//! use nanoswim::continuation::*;
//!
//! struct Bratu1 { n: usize }
//! impl Problem for Bratu1 {
//!     type N = Dyn;
//!     fn dim(&self) -> Dyn { Dyn(self.n) }
//!     fn residual<D: DualScalar>(&self, u: &OVector<D, Dyn>, lam: D) -> OVector<D, Dyn>
//!     where DefaultAllocator: Allocator<Dyn> {
//!         let h2 = ((self.n + 1) as f64).powi(2);
//!         OVector::<D, Dyn>::from_fn(self.n, |i, _| {
//!             let l = if i > 0 { u[i - 1] } else { D::from(0.0) };
//!             let r = if i + 1 < self.n { u[i + 1] } else { D::from(0.0) };
//!             (l - u[i] * 2.0 + r) * h2 + lam * u[i].exp()
//!         })
//!     }
//! }
//! impl SparseProblem for Bratu1 {
//!     // tridiagonal (without it, the pattern is detected by n dual sweeps)
//!     fn jacobian_pattern(&self) -> Option<SparsityPattern> { SparsityPattern::banded(self.n, 1, 1).ok() }
//! }
//!
//! let pr = Bratu1 { n: 200 };
//! let settings = ContinuationSettings { ds: 0.1, ds_max: 0.5, p_max: 4.0, max_steps: 200, ..Default::default() };
//! let run = SparseContinuation::new(&pr, &DVector::zeros(200), 0.0, settings, SparseSettings::default()).unwrap();
//! assert_eq!(run.n_colours(), 3);
//! let branch = run.run();
//! let fold = branch.bifurcations.iter().find(|b| b.kind == BifurcationKind::Fold).unwrap();
//! // continuum fold 3.513830719; second-order discretisation error at n = 200
//! assert!((fold.p - 3.513830719).abs() < 1e-4);
//! ```
//!
//! [`Continuation`]: crate::continuation::Continuation
//! [`Point`]: crate::continuation::Point
//! [`Branch`]: crate::continuation::Branch

mod driver;
mod eigen;
mod gmres;
mod hopf;
mod lu;
mod pattern;
mod solver;
mod switching;

pub use driver::SparseContinuation;
pub use eigen::Spectrum;
pub use gmres::{gmres, GmresOutcome, GmresSettings, IdentityPreconditioner, Preconditioner, SparseLuPreconditioner};
pub use switching::{crossing_tangent_sparse, switch_branch_sparse};
pub use pattern::{jacobian_vector_product, linearize_coloured, Colouring, SparseLinearization, SparsityPattern};

use super::error::{ContinuationError, Result};
use super::problem::Problem;
use super::settings::ContinuationSettings;
use super::{Branch, Continuation};
use nalgebra::{DVector, Dyn};

/// A `Dyn`-sized [`Problem`] that can be continued on the sparse path.
///
/// The only addition is the optional sparsity pattern of `f_x`; without it
/// the pattern is detected at the start point ([`SparsityPattern::detect`],
/// `n` dual sweeps once).
pub trait SparseProblem: Problem<N = Dyn> {
    /// The structurally nonzero entries of `f_x` (default: detect them).
    fn jacobian_pattern(&self) -> Option<SparsityPattern> {
        None
    }
}

/// Settings of the sparse path (the rest is [`ContinuationSettings`]): a
/// plain struct with `Default` and [`SparseSettings::validate`].
#[derive(Clone, Debug, PartialEq)]
pub struct SparseSettings {
    /// [`continuation_auto`] uses the dense engine for `n < dense_below`
    /// (default 200: below it the dense eigensolver is cheap).
    pub dense_below: usize,
    /// Number of eigenvalues tracked (nearest the shift), `≥ 1` (default 8).
    pub nev: usize,
    /// Upper limit for the recomputation with `2 nev` when the unstable
    /// count changes (default 64).
    pub nev_max: usize,
    /// Real shift `σ` of the shift-invert transform (default 0: the
    /// eigenvalues nearest the origin, where folds, branch points and
    /// low-frequency Hopf points cross). Finite.
    pub shift: f64,
    /// Convergence tolerance of the Arnoldi iteration (relative, on the
    /// transformed operator), `> 0` (default 1e-12).
    pub eig_tol: f64,
    /// Maximum extensions of the Arnoldi factorisation (each by a quarter of
    /// its dimension, at least 4, at most `n`), `≥ 1` (default 10).
    pub max_restarts: usize,
    /// Krylov subspace dimension of the first Arnoldi pass (0: `2 nev + 2`,
    /// or the dimension the previous point's warm-started solve needed).
    pub krylov_dim: usize,
}

impl Default for SparseSettings {
    fn default() -> Self {
        SparseSettings { dense_below: 200, nev: 8, nev_max: 64, shift: 0.0, eig_tol: 1e-12, max_restarts: 10, krylov_dim: 0 }
    }
}

impl SparseSettings {
    /// Check every field; the first violation as [`ContinuationError::InvalidSettings`].
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &'static str, reason: &str| Err(ContinuationError::InvalidSettings { field, reason: reason.into() });
        if self.nev == 0 {
            return bad("nev", "must be >= 1");
        }
        if self.nev_max < self.nev {
            return bad("nev_max", "must be >= nev");
        }
        if !self.shift.is_finite() {
            return bad("shift", "must be finite");
        }
        if !(self.eig_tol.is_finite() && self.eig_tol > 0.0) {
            return bad("eig_tol", "must be finite and > 0");
        }
        if self.max_restarts == 0 {
            return bad("max_restarts", "must be >= 1");
        }
        Ok(())
    }
}

/// Continue `f(x, p) = 0` from `(x0, p0)` with the dense engine
/// ([`Continuation`]) when `n < sparse.dense_below`, else with
/// [`SparseContinuation`]; the same [`Branch`] either way.
pub fn continuation_auto<P: SparseProblem>(
    problem: &P,
    x0: &DVector<f64>,
    p0: f64,
    settings: ContinuationSettings,
    sparse: SparseSettings,
) -> Result<Branch<Dyn>> {
    sparse.validate()?;
    if problem.dim().0 < sparse.dense_below {
        Ok(Continuation::new(problem, x0, p0, settings)?.run())
    } else {
        Ok(SparseContinuation::new(problem, x0, p0, settings, sparse)?.run())
    }
}

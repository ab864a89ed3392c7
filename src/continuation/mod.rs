//! Generic pseudo-arclength continuation and bifurcation engine for
//! equilibria of autonomous vector fields `x' = f(x, p)`.
//!
//! The design follows BifurcationKit.jl's separation of concerns:
//!
//! * **problem** ([`Problem`]): *what* is continued — the vector field `f(x, p)`,
//!   written once generically over a dual-number scalar ([`DualScalar`]), so
//!   every derivative the engine needs (`f_x`, `f_p`, the second derivative
//!   `B`, the third derivative `C`) is exact and obtained from forward-mode
//!   (hyper-)dual numbers ([`derivatives`]); no finite differences anywhere.
//!   The state dimension is `Const<k>` (stack storage, no heap allocation on the
//!   hot path) or `Dyn` ([`StateDim`]).
//! * **settings** ([`ContinuationSettings`]): *how* it is continued — step
//!   sizes, bounds, Newton tolerances, angle guard, norm weight `θ`, which test
//!   functions to monitor, location tolerance, direction. One validated struct.
//! * **algorithm** ([`Continuation`]): the predictor–corrector iteration, an
//!   [`Iterator`] over [`Point`]s, so the caller can stop, inspect or record as
//!   it goes; [`Continuation::run`] / [`continuation`] collect a [`Branch`].
//!
//! ## Algorithm
//!
//! With `z = (x, p)` and `‖z‖²_w = (1/n) Σ wᵢ xᵢ² + θ² p²`, each step predicts
//! `z_pred = z₀ + Δs τ₀` along the unit tangent and corrects with Newton on the
//! bordered system
//!
//! ```text
//! [ f_x     f_p   ] [Δx]     [        f(x, p)          ]
//! [ W τ₀,xᵀ θ²τ₀,p] [Δp] = − [ ⟨τ₀, z − z_pred⟩_w      ]
//! ```
//!
//! The new tangent solves `[[f_x, f_p], [W τ₀ᵀ]] τ = (0, 1)`. At every point
//! the eigenvalues of `f_x` give the stability ([`Stability`]); test functions
//! (fold: `τ_p`; branch point: `det [[f_x, f_p], [τᵀ]]`; Hopf:
//! `det(2 f_x ⊙ I)`, [`bialternate`]) are monitored, every sign change is
//! located along the arclength, and every change of the number of unstable
//! eigenvalues must be accounted for by them (else the step is bisected, and
//! a [`BranchWarning`] is recorded if that fails) ([`detection`]). Hopf points
//! are located by Newton on their defining system ([`locate_hopf`]) and carry
//! `ω` and the first Lyapunov coefficient ([`first_lyapunov_coefficient`]);
//! folds, once bracketed, by Newton on the minimally augmented fold system;
//! at branch points [`switch_branch`] solves the algebraic bifurcation
//! equation, verifies that it left the continued branch and starts the
//! crossing branch ([`switch_branch_where`] picks the side by a criterion
//! of the caller).
//!
//! ## Example
//!
//! ```
//! use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector1};
//! use nanoswim::continuation::*;
//!
//! struct Cusp; // x' = p + x - x^3
//! impl Problem for Cusp {
//!     type N = Const<1>;
//!     fn dim(&self) -> Const<1> { Const::<1> }
//!     fn residual<D: DualScalar>(&self, x: &OVector<D, Const<1>>, p: D) -> OVector<D, Const<1>>
//!     where DefaultAllocator: Allocator<Const<1>> {
//!         OVector::<D, Const<1>>::new(p + x[0] - x[0] * x[0] * x[0])
//!     }
//! }
//! let settings = ContinuationSettings { p_min: -1.0, p_max: 1.0, ..Default::default() };
//! let branch = continuation(&Cusp, &Vector1::new(-1.5), -1.0, settings).unwrap();
//! let folds: Vec<_> = branch.bifurcations.iter().filter(|b| b.kind == BifurcationKind::Fold).collect();
//! assert_eq!(folds.len(), 2);
//! assert!((folds[0].p - 2.0 / (3.0 * 3f64.sqrt())).abs() < 1e-8);
//! ```

pub mod bialternate;
pub mod codim2;
pub mod derivatives;
pub mod detection;
mod engine;
mod error;
mod fold;
mod branch_point;
mod hopf;
pub mod linalg;
pub mod periodic;
mod newton;
mod solver;
mod point;
mod precision;
mod problem;
mod settings;
pub mod sparse;
mod stability;
mod switching;

pub use derivatives::{linearize, Linearization};
pub use detection::BranchWarning;
pub use engine::{continuation, Continuation, StartPoint};
pub use error::{ContinuationError, Result};
pub(crate) use hopf::criticality_of;
pub use hopf::{first_lyapunov_coefficient, locate_hopf, HopfPoint, HopfSettings, HOPF_EIGEN_TOL};
pub use linalg::Weights;
pub use precision::NEAR_FLOOR;
pub use point::{Accuracy, Bifurcation, BifurcationKind, Branch, Criticality, HopfInfo, Point, StopReason};
pub use problem::{DimAllocator, DualScalar, Problem, StateDim};
pub use settings::{ContinuationSettings, Detection, Direction, ParameterMap, StepControl};
pub use stability::{hurwitz_3, routh_unstable, stability, stability_scaled, Stability, COMPLEX_ROUNDING};
pub use switching::{crossing_tangent, switch_branch, switch_branch_where, Side};

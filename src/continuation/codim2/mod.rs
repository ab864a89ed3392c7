//! Two-parameter continuation: curves of folds, Hopf points and
//! symmetry-breaking branch points, and the codimension-two points on them.
//!
//! A two-parameter field `x' = f(x, p1, p2)` is a [`Problem2`]; freezing one
//! parameter ([`Freeze`]) gives a one-parameter [`crate::continuation::Problem`]
//! for the engine, whose folds, Hopf and branch points start the curves here.
//!
//! ## Minimally augmented systems
//!
//! A curve of codimension-one points is the solution set of a regular
//! system in `(z, p2)` ([`CurveSystem`], after Govaerts and BifurcationKit.jl):
//!
//! ```text
//! fold:   f(x, p1, p2) = 0,  σ = 0,   [[f_x,      b], [cᵀ, 0]] (v, σ) = (0, 1),   z = (x, p1)
//! Hopf:   f(x, p1, p2) = 0,  σ = 0,   [[f_x − iω, b], [cᴴ, 0]] (v, σ) = (0, 1),   z = (x, ω, p1)
//! BP:     f_S(x_S, p1, p2) = 0, σ_A = 0  (block of f_x on the symmetry-breaking coordinates)
//! ```
//!
//! `σ` is a smooth scalar (complex for Hopf) that vanishes exactly where the
//! bordered block is singular; `v` is then its null vector. The system is
//! continued in `p2` by the one-parameter engine (so the step control, the
//! chord corrector and the iterator are the engine's). Its Jacobian is in
//! closed form, `σ_z = −wᴴ (A_z) v` with `(f_x)_z v` from hyper-dual
//! passes along the null vector `v` ([`CurveSystem`]'s
//! [`crate::continuation::Problem::linearize`]), or, where the problem
//! gives its Jacobian in closed form ([`Problem2::jacobian2`]), from one
//! `Dual64` pass of that Jacobian along `v` (symmetry of second derivatives).
//!
//! ## Codimension-two points ([`Codim2Kind`])
//!
//! | curve | point | test function |
//! |---|---|---|
//! | fold | cusp | `⟨w, B(v, v)⟩` |
//! | fold | Bogdanov–Takens | `⟨w, v⟩` |
//! | fold | fold-Hopf | `Π Re λ` over complex pairs |
//! | Hopf | Bogdanov–Takens | `ω` |
//! | Hopf | generalised Hopf | `l1` ([`crate::continuation::first_lyapunov_coefficient`]) |
//! | Hopf | fold-Hopf | product of the real eigenvalues besides `±iω` |
//! | Hopf | double Hopf | `Π Re λ` over the other complex pairs |
//!
//! (`v`, `w` unit right and left null vectors of `f_x`, `B` the exact second
//! derivative.) A Hopf curve starts at a Bogdanov–Takens point by
//! [`hopf_start_near_bogdanov_takens`].
//!
//! ## Example: the cusp
//!
//! ```
//! use nalgebra::{allocator::Allocator, Const, DefaultAllocator, OVector, Vector1};
//! use nanoswim::continuation::DualScalar;
//! use nanoswim::continuation::codim2::*;
//!
//! struct Cusp; // x' = mu + lambda x - x^3, p1 = mu, p2 = lambda
//! impl Problem2 for Cusp {
//!     type N = Const<1>;
//!     fn dim(&self) -> Const<1> { Const::<1> }
//!     fn residual2<D: DualScalar>(&self, x: &OVector<D, Const<1>>, mu: D, lambda: D) -> OVector<D, Const<1>>
//!     where DefaultAllocator: Allocator<Const<1>> {
//!         OVector::<D, Const<1>>::new(mu + lambda * x[0] - x[0] * x[0] * x[0])
//!     }
//! }
//! // the fold at lambda = 3, x = 1: mu = -2
//! let start = CurveStart { x: Vector1::new(1.0), p1: -2.0, p2: 3.0, omega: 0.0 };
//! let mut s = CurveSettings::default();
//! s.continuation.p_min = -1.0;
//! s.continuation.p_max = 3.5;
//! s.continuation.direction = nanoswim::continuation::Direction::Backward;
//! let curve = continue_curve(&Cusp, CurveKind::Fold, &start, &s, false).unwrap();
//! let cusp = curve.special.iter().find(|c| c.kind == Codim2Kind::Cusp).unwrap();
//! assert!(cusp.point.p2.abs() < 1e-9 && cusp.point.p1.abs() < 1e-9);
//! ```

mod curve;
mod dense;
mod problem2;
mod systems;

pub use curve::{
    continue_curve, continue_system, hopf_start_near_bogdanov_takens, Codim2Kind, Codim2Point, Curve, CurveContinuation, CurvePoint,
    CurveSettings, CurveStart, CurveStep, CurveStop, TestValues,
};
pub use problem2::{Free, Freeze, Problem2};
pub use systems::{CurveKind, CurveSystem};

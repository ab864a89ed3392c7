//! # nanoswim
//!
//! Nonlinear dynamics of a flexible two-link magnetic nano-swimmer (magnetic
//! head, passive tail, torsion-spring joint) in Stokes flow under a rotating
//! magnetic field, after Z. Chapnik and Y. Or, "Spatial dynamics of flexible
//! nano-swimmers under a rotating magnetic field" (where the paper's printed
//! formulas disagree with the model, the library follows the model; see
//! `docs/errata.md`).
//!
//! ```
//! use nanoswim::analysis::{bifurcation_diagram, DiagramSettings};
//! use nanoswim::model::{ModelVariant, Params, Swimmer};
//!
//! // the paper's simplified swimmer at joint stiffness alpha = k/(b m) = 1
//! // (the second argument is the default frequency omega = Omega t_m)
//! let sw = Swimmer::new(Params::paper_simplified(1.0, 1.0)?, ModelVariant::FirstPrinciples)?;
//! // tumbling and helical branches with stability, continued up to omega = 20
//! let d = bifurcation_diagram(&sw, &DiagramSettings { omega_max: 20.0, ..Default::default() })?;
//! let w0 = d.omega_0.as_ref().map(|b| b.point.omega).unwrap();
//! // the engine's branch point is the closed-form junction of the branches
//! let closed = nanoswim::branches::omega_0(&sw)?.omega;
//! assert!((w0 - closed).abs() < 1e-6 * closed);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The crate is layered; imports run one way, from presentation down to physics:
//!
//! * [`model`]: parameters (dimensionless [`model::Params`], SI
//!   [`model::PhysicalParams`]), the first-principles 7-DOF model
//!   `A(q) q' = b(q,t)`, its reduction to the time-invariant 4-DOF system in
//!   the frame rotating with the field, and the orientation charts (ZXZ Euler
//!   and a regular exponential chart).
//! * [`branches`]: closed-form synchronous solutions (planar tumbling, helical
//!   swimming, conic fields) and their observables (speed, pitch, cone
//!   angles, optima).
//! * [`continuation`]: a generic pseudo-arclength continuation and bifurcation
//!   engine for any `f(x, p) = 0` written over dual numbers; it knows
//!   nothing of the swimmer.
//! * [`analysis`]: the swimmer in the continuation engine:
//!   [`analysis::bifurcation_diagram`] (`omega_0`, step-out),
//!   [`analysis::conic_diagram`] (axial fields).
//! * [`simulate`]: time integration and motion-regime classification, frequency sweeps.
//! * [`plot`]: pictures (SVG/PNG) of data, physics-free.
//! * [`report`]: the numbers, tables, CSV/JSON records and figures of the
//!   command-line tool, built from the layers above.
//! * [`scalar`]: the dual-number scalar trait every vector field is written over.
//!
//! The `nanoswim` binary (`cargo run --release -- help`) drives the report
//! layer: `paper` (the paper's claims checked, every figure), `summary`,
//! `physical`, `branch`, `simulate`, `sweep`. The repository's `docs/`
//! directory holds the derivation (`model.md`), the conventions, including
//! the `+`/`-` twin labels (`conventions.md`), the errata, the closed forms
//! (`branches.md`), the simulations (`simulation.md`), the comparison with the
//! paper (`paper-comparison.md`) and the benchmarks (`performance.md`).
//!
//! [`prelude`] gathers the usual names; [`nalgebra`] and [`num_dual`] are
//! re-exported at the versions the public API uses.

/// The `nalgebra` this crate is built with: vectors and matrices of the
/// public API ([`continuation::Problem`], [`model`] states) are its types, so
/// `use nanoswim::nalgebra` avoids pinning a second, possibly different, copy.
pub use nalgebra;
/// The `num-dual` this crate is built with (the dual numbers behind [`scalar::DualScalar`]).
pub use num_dual;

/// The names most programs need, for `use nanoswim::prelude::*`: the
/// continuation engine (without its `Result` alias, so a user's own
/// `Result<T, E>` keeps working), the model, the swimmer analysis and the
/// simulation entry points.
pub mod prelude {
    pub use crate::analysis::{bifurcation_diagram, conic_diagram, ConicSettings, Diagram, DiagramSettings, StepOut};
    pub use crate::continuation::{
        continuation, switch_branch, Bifurcation, BifurcationKind, Branch, Continuation, ContinuationError,
        ContinuationSettings, Detection, DimAllocator, Direction, DualScalar, Point, Problem, Side, StartPoint,
        StateDim, StopReason,
    };
    pub use crate::model::{ModelError, ModelVariant, Params, PhysicalParams, Swimmer, Units};
    pub use crate::simulate::{simulate, sweep, Regime, RunSettings, SimError};
}

pub mod analysis;
pub mod branches;
pub mod scalar;
pub mod continuation;
pub mod model;
pub mod plot;
pub mod report;
pub mod simulate;

/// The README's code blocks, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

//! # nanoswim
//!
//! Nonlinear dynamics of a flexible two-link magnetic nano-swimmer (magnetic
//! head, passive tail, torsion-spring joint) in Stokes flow under a rotating
//! magnetic field.
//!
//! The crate is layered; imports run one way, from presentation down to physics:
//!
//! * [`model`]: parameters, the first-principles 7-DOF model `A(q) q' = b(q,t)`,
//!   its reduction to the time-invariant 4-DOF system in the frame rotating with
//!   the field, and the orientation charts (ZXZ Euler and a regular chart).
//! * [`branches`]: closed-form synchronous solutions (planar tumbling, helical
//!   swimming) and their observables (speed, pitch, cone angles).
//! * [`continuation`]: a generic pseudo-arclength continuation and bifurcation
//!   engine for any `f(x, p) = 0` written over dual numbers.
//! * [`analysis`]: the swimmer in the continuation engine: `omega_0`, step-out, diagrams.
//! * [`simulate`]: time integration and motion-regime classification.
//! * [`plot`]: pictures (SVG/PNG) of branches and sweeps.
//! * [`report`]: the numbers, tables, CSV/JSON records and figures of the `nanoswim` CLI.
//! * [`scalar`]: the dual-number scalar trait every vector field is written over.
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

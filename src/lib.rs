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
//! * [`scalar`]: the dual-number scalar trait every vector field is written over.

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

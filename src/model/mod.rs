//! The physical model: parameters, the first-principles two-link swimmer,
//! its reduction to the rotating frame, and orientation charts.
//!
//! * [`params`] / [`physical`]: dimensionless and physical parameter sets.
//! * [`resistance`]: the articulated resistance matrix from per-link drag and joint kinematics.
//! * [`full`]: the 7-DOF lab-frame system `A(q) q' = b(q, t)`.
//! * [`swimmer`]: body-frame balance in the frame rotating with the field.
//! * [`reduced`]: the 4-DOF system `A'(q_a) q_a' = g(q_a)` in the ZXZ Euler chart.
//! * [`regular`]: the same dynamics in exponential coordinates, regular at `theta = pi`.
//! * [`slip`]: a twist-swing chart in which motions that slip behind the field are periodic orbits.
//! * [`chart`]: rotations, Euler angles with an explicit gimbal lock, SO(3) exp/log.
//! * [`variant`]: first-principles versus the paper's printed coefficients.
//!
//! Every function of the state is generic over [`DualScalar`], so that exact
//! derivatives come from dual numbers.

pub mod chart;
pub mod error;
pub mod full;
pub(crate) mod linalg;
pub mod params;
pub mod physical;
pub mod reduced;
pub mod regular;
pub mod resistance;
pub mod scalar;
pub mod slip;
pub mod swimmer;
pub mod variant;

pub use chart::{EulerAngles, ExpChart};
pub use error::ModelError;
pub use params::{DragCoefficients, LinkDrag, Params};
pub use physical::{PhysicalParams, Units};
pub use regular::{euler_to_regular, regular_to_euler};
pub use resistance::ReducedResistance;
pub use slip::SlipChart;
pub use crate::scalar::DualScalar;
pub use swimmer::{BodyRates, FieldInput, FieldInputs, Swimmer};
pub use variant::ModelVariant;

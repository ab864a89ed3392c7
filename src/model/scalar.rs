//! The scalar type the physics is written in (see [`crate::scalar`]).
pub use crate::scalar::DualScalar;
pub(crate) use crate::scalar::c;
#[cfg(test)]
pub(crate) use crate::scalar::seeded;

//! Time integration of the full model.
//!
//! One test binary per area (each binary links the whole crate; fewer binaries build faster).

#[path = "../common/mod.rs"]
mod common;

mod simulate_equilibrium;
mod simulate_errors;
mod simulate_frames;
mod simulate_regimes;
mod simulate_vs_continuation;

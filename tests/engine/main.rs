//! The generic engine against textbook problems: equilibria, detection, periodic orbits, two-parameter curves.
//!
//! One test binary per area (each binary links the whole crate; fewer binaries build faster).

#[path = "../common/mod.rs"]
mod common;

mod codim2_normal_forms;
mod continuation_detection;
mod continuation_engine;
mod continuation_errors;
mod continuation_robustness;
mod continuation_steps;
mod continuation_textbook;
mod cycle_fold;
mod periodic_textbook;
mod stability_routh;

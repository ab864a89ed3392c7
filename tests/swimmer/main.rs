//! The swimmer's model, closed-form branches and analyses against independent sources.
//!
//! One test binary per area (each binary links the whole crate; fewer binaries build faster).

#[path = "../common/mod.rs"]
mod common;

mod analysis_asynchronous;
mod analysis_conic;
mod analysis_families;
mod analysis_curves;
mod analysis_cycle_fold;
mod analysis_orbit;
mod analysis_swimmer;
mod analysis_trust;
mod branches_asymptotic;
mod branches_equilibria;
mod branches_observables;
mod branches_optima_independent;
mod design_optimum;
mod continuation_swimmer;
mod model_independent_drag;
mod model_invariants;
mod model_paper_tables;
mod model_physical;

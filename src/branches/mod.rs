//! Closed-form synchronous solutions (relative equilibria in the frame rotating
//! with the field): planar tumbling and spatial helical swimming.
//!
//! See `docs/branches.md` for the formulas, domains and branch naming.
//!
//! * [`asymptotic`]: the large-`omega` expansion of the weak eigenvalue pair of branch 1.
//! * [`coefficients`]: the equilibrium coefficients read off the model's `R_rot(delta)`.
//! * [`tumbling`]: planar tumbling (`theta = pi`, `h = 0`).
//! * [`helical`]: spatial helical solutions in closed form (`h = 0`).
//! * [`conic`]: helical solutions for any `h` via a scalar equation.
//! * [`observables`](mod@observables): speed, pitch, cone angles at a state.
//! * [`branch`]: branches as values: [`Branch`], [`BranchPoint`].
//! * [`optimum`]: optimum frequencies `omega_v`, `omega_z` on a branch.
//! * [`solve`]: the bracketed root finder with relative tolerance.
//! * [`error`]: the error type, [`BranchError`].

pub mod asymptotic;
pub mod branch;
pub mod coefficients;
pub mod conic;
pub mod error;
pub mod helical;
pub mod observables;
pub mod optimum;
pub mod solve;
pub mod tumbling;

pub use asymptotic::{weak_pair, WeakPairExpansion};
pub use branch::{
    helical_at, helical_branch_by_delta, helical_branches, helical_components, helical_point, helical_point_at_delta, helical_states_in, omega_0,
    tumbling_branch, tumbling_point, Branch, BranchKind, BranchPoint, HelicalComponent, Junction,
};
pub use coefficients::Coefficients;
pub use conic::{scalar_equation, scalar_equation_scaled, ConicTrial};
pub use error::BranchError;
pub use helical::{HelicalClosedForm, Twin};
pub use observables::{equilibrium_vz, observables, Observables};
pub use optimum::{golden_max, golden_section, helical_optimum, optimum_on_branch, Optimum, Quantity};
pub use solve::{find_root, find_root_scaled, find_roots_in, find_roots_in_scaled, RootTolerance, MAX_GRID};
pub use tumbling::{tumbling_delta, tumbling_deltas, tumbling_existence, tumbling_omega, tumbling_phase, TumblingState};

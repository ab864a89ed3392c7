//! The swimmer in the continuation engine: branches of synchronous motion in
//! `omega`, their stability, the tumbling-to-helical pitchfork `omega_0`, and
//! the step-out.
//!
//! This layer joins [`crate::model`] (the physics), [`crate::branches`]
//! (closed forms and observables) and [`crate::continuation`] (the generic
//! numerics). Stability is judged from the eigenvalues of the Jacobian of the
//! rotating-frame field in exponential coordinates, which are the same in any
//! chart at an equilibrium and free of the Euler chart's artifact at
//! `theta = pi` (`docs/errata.md` item 13).

pub mod asynchronous;
pub mod branch;
pub mod conic;
pub mod curves;
pub mod cycle_fold;
pub mod diagram;
pub mod error;
pub mod helical;
pub mod homotopy;
pub mod maps;
pub mod orbit;
pub mod problem;

pub use asynchronous::{asynchronous_motion, AsynchronousMotion, AsynchronousSettings, MotionKind, SampledMeans};
pub use branch::{continue_branch, start_from_guess, SwimmerBifurcation, SwimmerBranch, SwimmerPoint};
pub use cycle_fold::{cycle_fold_curve, first_cycle_fold, CycleFoldPointSw, CycleFoldSettings, SwimmerCycleFoldCurve};
pub use curves::{conic_fold_curves, generalized_hopf_points, omega0_curve, physical_step_out_curve, step_out_curve, AlphaProblem, CurveParam, PhysicalCurve, PhysicalParam, SwimmerProblem2, SwimmerCurve, SwimmerCurvePoint, SwimmerCurveSettings, SwimmerSpecialPoint};
pub use conic::{conic_closed_form_at, conic_diagram, point_twin, ConicDiagram, ConicFamily, ConicRoot, ConicSettings, StabilityChange};
pub use diagram::{bifurcation_diagram, first_loss_of_stability, step_out_search, Diagram, DiagramSettings, HelicalBranch, SearchReason, StepOut};
pub use error::AnalysisError;
pub use maps::{design_map, design_optimum, dimensionless_map, is_stable, map_cell, optimum_at, stable_synchronous, DesignMap, DesignOptimum, DimensionlessMap, MapAxis, MapBoundary, MapCell, MapSettings, OptimumPoint};
pub use homotopy::{a3_homotopy, a3_one_parameter_hopf, drag_homotopy, A3Hopf, DragHomotopy, HopfTurn};
pub use helical::{locate_hopf, ClosedFormHopf, HelicalLinearization};
pub use problem::{SlipProblem, SwimmerProblem};

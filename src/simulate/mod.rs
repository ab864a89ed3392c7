//! Time integration of the swimmer and classification of its motion regimes.
//!
//! * [`integrate()`]: the full 7-DOF motion in the lab frame (time-dependent
//!   field) or in the frame rotating with the field, with the orientation as a
//!   unit quaternion (regular everywhere, including the planar states
//!   `theta = 0, pi` where the ZXZ Euler chart locks); output in Euler angles
//!   with the gimbal lock flagged. Solver: explicit Dormand-Prince from
//!   `ode_solvers` (see `docs/simulation.md` for why).
//! * [`classify`]: tumbling, helical or asynchronous over a window of whole
//!   field periods, with the evidence (spans, slip rate, mean velocity).
//! * [`run_swimmer`] / [`simulate`]: transient + windows until settled; the
//!   plain [`SimulationReport`] (regime, `V_z` in um/s, slip in Hz, final angles).
//! * [`sweep()`]: mean `V_z` and regime over a list of frequencies in parallel,
//!   transitions by [`bisect`]ion.
//!
//! Units: time `t_m`, length `l_1` (see [`crate::model::params`]); physical
//! units through [`crate::model::Units`].

pub mod error;
pub mod integrate;
pub mod regime;
pub mod run;
pub mod sweep;

pub use error::SimError;
pub use integrate::{integrate, Frame, IntegratorSettings, Method, Sample, SolverStats, State, Trajectory, MAX_SAMPLES, MAX_SPAN, MAX_TOL, MIN_H_MAX};
pub use regime::{classify, unwrap_angles, ClassifySettings, Evidence, PhaseKind, Regime};
pub use run::{run_swimmer, simulate, RunResult, RunSettings, SimulationReport, Uncertainty, MAX_RUN_TIME, MAX_SAMPLES_PER_PERIOD, MAX_WINDOW_PERIODS};
pub use sweep::{bisect, linear_frequencies, sweep, sweep_with_progress, Sweep, Transition, MAX_FREQUENCIES};

//! Time integration of the swimmer in the lab frame and in the frame rotating
//! with the field, in a regular orientation chart (unit quaternions).
//!
//! # Equations
//!
//! Units: time `t_m`, length `l_1`, torque `b m` (see [`crate::model::params`]).
//! The head orientation is carried as a quaternion `q` (4 numbers), integrated with the
//! body angular velocity `w`:
//!
//! `q' = (1/2) q ⊗ (0, w)`,
//!
//! and the rotation used by the vector field is that of `q / |q|`, so the flow
//! on SO(3) is exact whatever the (tolerance-sized) drift of `|q|`; outputs are
//! renormalised. Nothing divides by `sin(theta)`: the planar (tumbling) states
//! `theta = 0, pi` are ordinary points.
//!
//! * **Rotating frame** ([`Frame::Rotating`]): `q` describes
//!   `Q = R_z(-omega t) R_1`, the head orientation relative to the frame turning
//!   with the field, `Q' = Q [w_rel]_x`, and with
//!   `(w_rel, delta', v_body) =` [`Swimmer::body_rates`]`(Q, delta)`
//!   (time-invariant),
//!   `delta' = delta'`, `r' = R_z(omega t) Q v_body` (lab position of the head centre).
//!   This honours the model variant.
//! * **Lab frame** ([`Frame::Lab`]): `q` describes `R_1` itself and the full
//!   7-DOF balance is solved at each time with the time-dependent field
//!   `B(t)/b = (cos omega t, sin omega t, h)`:
//!   `R(delta) (v_body, w, delta') = (0, t_1 x R_1^T B(t), -alpha delta)`,
//!   with `R` the first-principles [`articulated_resistance`] (7x7), then
//!   `R_1' = R_1 [w]_x`, `r' = R_1 v_body`. This formulation does not use
//!   the reduction to the rotating frame, so agreement of the two frames is a
//!   real check of it (see `tests/simulate/simulate_frames.rs`).
//!
//! The ODE solver is the explicit Dormand-Prince pair of the `ode_solvers`
//! crate (see `docs/simulation.md` for the measured comparison with the implicit
//! BDF/SDIRK solvers of `diffsol`).

use super::error::{check_count, check_positive, SimError};
use crate::model::chart::{euler_zxz, rot_z, EulerAngles};
use crate::model::resistance::articulated_resistance;
use crate::model::{ModelError, ModelVariant, Swimmer};
use nalgebra::{Matrix3, Matrix4x3, Rotation3, SMatrix, SVector, UnitQuaternion, Vector3, Vector4};
use ode_solvers::dop_shared::{IntegrationError, OutputType, System};
use std::cell::RefCell;

/// Which Dormand-Prince method of `ode_solvers` to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Method {
    /// Order 5(4) with dense output of order 4 (`ode_solvers::Dopri5`); the default.
    #[default]
    Dopri5,
    /// Order 8(5,3) (`ode_solvers::Dop853`). Measured on this system (ode_solvers 0.6.2)
    /// it takes 20 to 150 times more steps than [`Method::Dopri5`] and stalls at
    /// `rtol <= 1e-9` (see `docs/simulation.md`); kept for comparison only.
    Dop853,
}

/// Integrator settings; every field is the caller's, validated by
/// [`IntegratorSettings::validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorSettings {
    /// Method.
    pub method: Method,
    /// Relative tolerance, `> 0` (default `1e-10`).
    pub rtol: f64,
    /// Absolute tolerance, `> 0` (default `1e-12`), on the quaternion,
    /// `delta` (rad) and position (`l_1`).
    pub atol: f64,
    /// Largest step in `t_m`; `None`: no limit beyond the span.
    pub h_max: Option<f64>,
    /// Maximum number of steps of one call (default `10_000_000`).
    pub max_steps: u32,
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        IntegratorSettings { method: Method::default(), rtol: 1e-10, atol: 1e-12, h_max: None, max_steps: 10_000_000 }
    }
}

impl IntegratorSettings {
    /// Check: `rtol`, `atol` finite, `1e-15 <= rtol <= 1e-3` and
    /// `0 < atol <= 1e-3` (looser tolerances classify noise as motion),
    /// `h_max >= 1e-9 t_m` if given, `max_steps > 0`.
    pub fn validate(&self) -> Result<(), SimError> {
        check_positive("rtol", self.rtol)?;
        check_positive("atol", self.atol)?;
        if self.rtol < 1e-15 {
            return Err(SimError::InvalidSetting { name: "rtol", value: self.rtol, reason: "must be >= 1e-15 (below double precision)" });
        }
        if self.rtol > MAX_TOL {
            return Err(SimError::InvalidSetting { name: "rtol", value: self.rtol, reason: "must be <= 1e-3 (the regime classification needs accurate spans)" });
        }
        if self.atol > MAX_TOL {
            return Err(SimError::InvalidSetting { name: "atol", value: self.atol, reason: "must be <= 1e-3 (the regime classification needs accurate spans)" });
        }
        if let Some(h) = self.h_max {
            check_positive("h_max", h)?;
            if h < MIN_H_MAX {
                return Err(SimError::InvalidSetting { name: "h_max", value: h, reason: "must be >= 1e-9 t_m (smaller steps cannot cover a field period)" });
            }
        }
        if self.max_steps == 0 {
            return Err(SimError::InvalidSetting { name: "max_steps", value: 0.0, reason: "must be > 0" });
        }
        Ok(())
    }

    /// The same settings with both tolerances replaced.
    pub fn with_tolerances(mut self, rtol: f64, atol: f64) -> Self {
        self.rtol = rtol;
        self.atol = atol;
        self
    }
}

/// Loosest accepted `rtol` and `atol` of [`IntegratorSettings`].
pub const MAX_TOL: f64 = 1e-3;
/// Smallest accepted [`IntegratorSettings::h_max`] (`t_m`).
pub const MIN_H_MAX: f64 = 1e-9;
/// Most output samples of one [`integrate`] call (each sample holds ~40
/// numbers: the limit keeps a call below a few hundred MB).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Longest span of one [`integrate`] call (`t_m`): beyond it even the
/// largest stable steps of the swimmer exceed any reasonable `max_steps`.
pub const MAX_SPAN: f64 = 1e7;

/// Which equations are integrated (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Frame {
    /// Full 7-DOF balance in the lab with the time-dependent field (first principles only).
    Lab,
    /// Time-invariant body-frame balance relative to the rotating field (default).
    #[default]
    Rotating,
}

/// A state of the swimmer at time `t` (lab description).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time in `t_m`.
    pub t: f64,
    /// Head-centre position `(x, y, z)` in the lab, units `l_1`.
    pub position: Vector3<f64>,
    /// Head orientation `R_1` in the lab (rotation matrix; body axes `x'` = head axis, `z'` = joint axis).
    pub orientation: Matrix3<f64>,
    /// Joint angle `delta` (rad).
    pub delta: f64,
}

impl State {
    /// From the paper's lab coordinates `(x, y, z, phi, theta, psi, delta)` at
    /// time `t`, `R_1 = R_z(phi) R_x(theta) R_z(psi)`.
    pub fn from_euler(t: f64, position: Vector3<f64>, phi: f64, theta: f64, psi: f64, delta: f64) -> Self {
        State { t, position, orientation: euler_zxz(phi, theta, psi), delta }
    }

    /// The paper's start: `t = 0`, origin, `phi = psi = 0`, `theta = 1 rad`, `delta = 2 rad`.
    pub fn paper_start() -> Self {
        Self::from_euler(0.0, Vector3::zeros(), 0.0, 1.0, 0.0, 2.0)
    }

    /// From an orientation relative to the rotating frame, `R_1 = R_z(omega t) Q`.
    pub fn from_relative(t: f64, omega: f64, position: Vector3<f64>, q: Matrix3<f64>, delta: f64) -> Self {
        State { t, position, orientation: rot_z(omega * t) * q, delta }
    }

    /// `Q = R_z(-omega t) R_1`, the orientation relative to the rotating frame.
    pub fn relative_orientation(&self, omega: f64) -> Matrix3<f64> {
        rot_z(-omega * self.t) * self.orientation
    }

    /// Finite entries and `R_1` a rotation (`|R^T R - I|_F < 1e-8`, `det > 0`).
    pub fn validate(&self) -> Result<(), SimError> {
        let fin = |name: &'static str, v: f64| if v.is_finite() { Ok(()) } else { Err(SimError::NonFiniteStart { name, value: v }) };
        fin("t", self.t)?;
        for (n, v) in ["x", "y", "z"].iter().zip(self.position.iter()) {
            fin(n, *v)?;
        }
        for v in self.orientation.iter() {
            fin("orientation", *v)?;
        }
        fin("delta", self.delta)?;
        let dev = (self.orientation.transpose() * self.orientation - Matrix3::identity()).norm();
        let det = self.orientation.determinant();
        if !(dev < 1e-8 && det > 0.0) {
            return Err(SimError::NotARotation { deviation: dev, det });
        }
        Ok(())
    }
}

/// One output sample of a trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time in `t_m`.
    pub t: f64,
    /// Head-centre position in the lab (`l_1`).
    pub position: Vector3<f64>,
    /// Lab orientation `R_1`.
    pub orientation: Matrix3<f64>,
    /// Orientation relative to the rotating frame, `Q = R_z(-omega t) R_1`.
    pub relative: Matrix3<f64>,
    /// Joint angle `delta` (rad).
    pub delta: f64,
    /// Lab ZXZ Euler angles `(phi, theta, psi)` of `R_1` (`first` = `phi`), gimbal lock flagged.
    pub lab_euler: EulerAngles,
    /// Rotating-frame angles `(beta, theta, psi)` of `Q` (`first` = `beta = phi - omega t`), gimbal lock flagged.
    pub rotating_euler: EulerAngles,
}

impl Sample {
    /// The sample as a [`State`] (to continue integrating from it).
    pub fn state(&self) -> State {
        State { t: self.t, position: self.position, orientation: self.orientation, delta: self.delta }
    }
}

/// Work done by the integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SolverStats {
    /// Right-hand-side evaluations.
    pub evaluations: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected steps.
    pub rejected: u64,
}

impl SolverStats {
    fn add(&mut self, s: &ode_solvers::dop_shared::Stats) {
        self.evaluations += s.num_eval as u64;
        self.accepted += s.accepted_steps as u64;
        self.rejected += s.rejected_steps as u64;
    }
}

/// An integrated trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Field frequency `omega` (units `1/t_m`).
    pub omega: f64,
    /// Which equations produced it.
    pub frame: Frame,
    /// Samples at `t0 + k dt_out`, `k = 0, 1, ...` up to `t_end` (the last one
    /// is at `t_end` when the span is a whole number of output steps).
    pub samples: Vec<Sample>,
    /// Solver work.
    pub stats: SolverStats,
}

impl Trajectory {
    /// The last sample.
    pub fn last(&self) -> Option<&Sample> {
        self.samples.last()
    }
}

type V8 = ode_solvers::SVector<f64, 8>;

fn quat_matrix(q: &Vector4<f64>) -> Matrix3<f64> {
    let n = q.norm();
    let (w, x, y, z) = (q[0] / n, q[1] / n, q[2] / n, q[3] / n);
    Matrix3::new(
        1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
        2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
        2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y),
    )
}

fn matrix_quat(m: &Matrix3<f64>) -> Vector4<f64> {
    let uq = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(m));
    Vector4::new(uq.w, uq.i, uq.j, uq.k)
}

/// `(1/2) q ⊗ (0, w)`.
fn quat_rate(q: &Vector4<f64>, w: &Vector3<f64>) -> Vector4<f64> {
    let m = Matrix4x3::new(-q[1], -q[2], -q[3], q[0], -q[3], q[2], q[3], q[0], -q[1], -q[2], q[1], q[0]);
    m * w * 0.5
}

struct Rhs<'a> {
    sw: &'a Swimmer,
    frame: Frame,
    t0: f64,
    error: RefCell<Option<ModelError>>,
}

impl Rhs<'_> {
    /// State layout: `[q (4), delta, position (3)]`; `q` is `Q` (rotating) or `R_1` (lab).
    fn eval(&self, t: f64, y: &V8) -> Result<V8, ModelError> {
        let q = Vector4::new(y[0], y[1], y[2], y[3]);
        let delta = y[4];
        for v in y.iter() {
            if !v.is_finite() {
                return Err(ModelError::NonFiniteState { name: "integrator state", value: *v });
            }
        }
        if delta.abs() >= std::f64::consts::PI {
            return Err(ModelError::LinksOverlap { delta });
        }
        let rot = quat_matrix(&q);
        let omega = self.sw.params().omega;
        let (w, dd, vel) = match self.frame {
            Frame::Rotating => {
                let r = self.sw.body_rates(&rot, delta)?;
                (r.w_rel, r.delta_dot, rot_z(omega * t) * rot * r.v_body)
            }
            Frame::Lab => {
                let p = self.sw.params();
                let res: SMatrix<f64, 7, 7> = articulated_resistance(&p.drag, p.eta, delta);
                let bb = rot.transpose() * self.sw.field(t);
                let f = SVector::<f64, 7>::from_column_slice(&[0.0, 0.0, 0.0, 0.0, -bb[2], bb[1], -p.alpha * delta]);
                let xi = res.lu().solve(&f).ok_or(ModelError::Singular { reason: "articulated resistance R(delta)" })?;
                let v = Vector3::new(xi[0], xi[1], xi[2]);
                (Vector3::new(xi[3], xi[4], xi[5]), xi[6], rot * v)
            }
        };
        let dq = quat_rate(&q, &w);
        Ok(V8::from_column_slice(&[dq[0], dq[1], dq[2], dq[3], dd, vel[0], vel[1], vel[2]]))
    }
}

/// The solver owns its system; it gets a reference so that a model error
/// recorded during the run can be read afterwards.
struct RhsRef<'a, 'b>(&'a Rhs<'b>);

impl System<f64, V8> for RhsRef<'_, '_> {
    fn system(&self, s: f64, y: &V8, dy: &mut V8) {
        let rhs = self.0;
        if rhs.error.borrow().is_some() {
            *dy = V8::zeros();
            return;
        }
        match rhs.eval(rhs.t0 + s, y) {
            Ok(d) => *dy = d,
            Err(e) => {
                *rhs.error.borrow_mut() = Some(e);
                *dy = V8::zeros();
            }
        }
    }

    fn solout(&mut self, _x: f64, _y: &V8, _dy: &V8) -> bool {
        self.0.error.borrow().is_some()
    }
}

fn sample_of(t: f64, y: &V8, frame: Frame, omega: f64) -> Sample {
    let q = Vector4::new(y[0], y[1], y[2], y[3]);
    let m = quat_matrix(&q);
    let (orientation, relative) = match frame {
        Frame::Rotating => (rot_z(omega * t) * m, m),
        Frame::Lab => (m, rot_z(-omega * t) * m),
    };
    Sample {
        t,
        position: Vector3::new(y[5], y[6], y[7]),
        orientation,
        relative,
        delta: y[4],
        lab_euler: EulerAngles::from_rotation(&orientation),
        rotating_euler: EulerAngles::from_rotation(&relative),
    }
}

/// Integrate from `start` to `t_end` (both in `t_m`), with samples every
/// `dt_out` (`t_m`) starting at `start.t`.
///
/// Errors: [`SimError::EmptySpan`] unless `t_end > start.t` (both finite);
/// [`SimError::InvalidSetting`] for `dt_out <= 0` or bad settings;
/// [`SimError::TooLarge`] for more than [`MAX_SAMPLES`] samples, a span beyond [`MAX_SPAN`], or a span
/// that `h_max` cannot cover in `max_steps`;
/// [`SimError::NonFiniteStart`] / [`SimError::NotARotation`] for a bad start;
/// [`SimError::LabFrameVariant`] for the lab frame with
/// [`ModelVariant::PaperPrinted`]; [`SimError::Model`] when the model refuses
/// a state on the way (including `|delta|` reaching `pi`:
/// [`ModelError::LinksOverlap`]); [`SimError::Integrator`] when the solver gives up.
pub fn integrate(
    sw: &Swimmer,
    frame: Frame,
    start: &State,
    t_end: f64,
    dt_out: f64,
    settings: &IntegratorSettings,
) -> Result<Trajectory, SimError> {
    settings.validate()?;
    start.validate()?;
    if !(t_end.is_finite() && t_end > start.t) {
        return Err(SimError::EmptySpan { t0: start.t, t_end });
    }
    check_positive("dt_out", dt_out)?;
    if frame == Frame::Lab && sw.variant() != ModelVariant::FirstPrinciples {
        return Err(SimError::LabFrameVariant);
    }
    let omega = sw.params().omega;
    let t0 = start.t;
    let span = t_end - t0;
    check_count("output samples (t_end - t0) / dt_out", (span / dt_out).floor() + 1.0, MAX_SAMPLES as f64, "use a larger dt_out or a shorter span")?;
    check_count("span t_end - t0 (t_m)", span, MAX_SPAN, "integrate a shorter span")?;
    if let Some(h) = settings.h_max {
        check_count("steps (t_end - t0) / h_max", (span / h).ceil(), settings.max_steps as f64, "use a larger h_max, a shorter span or more max_steps")?;
    }
    let m0 = match frame {
        Frame::Rotating => start.relative_orientation(omega),
        Frame::Lab => start.orientation,
    };
    let q0 = matrix_quat(&m0);
    let y0 = V8::from_column_slice(&[q0[0], q0[1], q0[2], q0[3], start.delta, start.position[0], start.position[1], start.position[2]]);
    // ode_solvers' dense output compares |x|, so it is run in s = t - t0 >= 0.
    // Its dense output at the very end point extrapolates from the previous
    // step when the last step is short (ode_solvers 0.6.2), so the solver is run
    // half an output step past `t_end` and every kept sample is interpolated
    // inside an accepted step.
    let s_end = span + 0.5 * dt_out;
    let rhs = Rhs { sw, frame, t0, error: RefCell::new(None) };
    let h_max = settings.h_max.unwrap_or(s_end).min(s_end);
    let n_stiff = u32::MAX; // stiffness is handled by stability-limited steps; see docs/simulation.md
    let (res, xs, ys): (Result<_, IntegrationError>, Vec<f64>, Vec<V8>) = match settings.method {
        Method::Dopri5 => {
            let mut s = ode_solvers::Dopri5::from_param(
                RhsRef(&rhs), 0.0, s_end, dt_out, y0, settings.rtol, settings.atol, 0.9, 0.04, 0.2, 10.0, h_max, 0.0,
                settings.max_steps, n_stiff, OutputType::Dense,
            );
            let r = s.integrate();
            (r, s.x_out().clone(), s.y_out().clone())
        }
        Method::Dop853 => {
            let mut s = ode_solvers::Dop853::from_param(
                RhsRef(&rhs), 0.0, s_end, dt_out, y0, settings.rtol, settings.atol, 0.9, 0.0, 0.333, 6.0, h_max, 0.0,
                settings.max_steps, n_stiff, OutputType::Dense,
            );
            let r = s.integrate();
            (r, s.x_out().clone(), s.y_out().clone())
        }
    };
    if let Some(e) = rhs.error.borrow_mut().take() {
        return Err(SimError::Model(e));
    }
    let stats = res.map_err(|e| {
        let t = match &e {
            IntegrationError::MaxNumStepReached { x, .. } => *x,
            IntegrationError::StepSizeUnderflow { x } => *x,
            IntegrationError::StiffnessDetected { x } => *x,
        };
        SimError::Integrator { t: t0 + t, reason: e.to_string() }
    })?;
    let mut st = SolverStats::default();
    st.add(&stats);
    let mut samples = Vec::with_capacity(xs.len());
    let eps = 1e-9 * dt_out;
    for (k, (s, y)) in xs.iter().zip(ys.iter()).enumerate() {
        if *s > span + eps {
            break;
        }
        // index-based output times (the solver accumulates s += dt_out)
        let tk = if (s - span).abs() <= eps { t_end } else { t0 + k as f64 * dt_out };
        samples.push(sample_of(tk, y, frame, omega));
    }
    Ok(Trajectory { omega, frame, samples, stats: st })
}


//! Classification of the steady motion: planar tumbling, synchronous helical
//! swimming, or asynchronous motion.
//!
//! Over an analysis window of whole field periods `T = 2 pi / |omega|` after
//! the transient, with the rotating-frame angles `(beta, theta, psi)` of
//! `Q = R_z(-omega t) R_1` and the joint angle `delta`:
//!
//! * the **phase** is `beta` unwrapped in time; when the window is planar
//!   (`max |sin theta| < planar_tol`) `beta` is not defined (gimbal lock of the
//!   ZXZ chart, `docs/errata.md` item 13) and the physical in-plane phase `beta - psi`
//!   (at `theta = pi`) or `beta + psi` (at `theta = 0`) is used instead;
//! * the **spans** are `max - min` of the phase, `theta` and `delta` over the window;
//! * the **slip rate** is the phase drift per time over `2 pi`:
//!   `s = (phase(t_b) - phase(t_a)) / (2 pi (t_b - t_a))` in `1/t_m`
//!   (`s / t_m` in Hz). It is negative when the swimmer falls behind the field
//!   (for `omega > 0`): `|s|` field turns per unit time are missed;
//! * the **mean velocity** is `(r(t_b) - r(t_a)) / (t_b - t_a)` in `l_1/t_m`
//!   (lab frame), over whole periods when the samples fall on the period grid
//!   (as [`crate::simulate::run_swimmer`] arranges).
//!
//! Decision ([`ClassifySettings`], defaults `span_tol = 1e-6` rad, `planar_tol = 1e-6`):
//! all three spans `< span_tol` means synchronous, then **tumbling** if
//! `max |sin theta| < planar_tol`, else **helical**; otherwise **asynchronous**
//! (the phase or the shape keeps moving: nonzero slip, or a periodic
//! oscillation of `beta`, `theta`, `delta` as after a Hopf bifurcation).

use super::error::{check_positive, SimError};
use super::integrate::Trajectory;
use nalgebra::Vector3;
use std::f64::consts::PI;

/// The motion regimes of the paper (Figs. tumb, Heli, Asin).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Regime {
    /// Planar tumbling: the swimmer lies in the `x-y` plane (`sin theta = 0`)
    /// and turns rigidly with the field; `V_z = 0`.
    Tumbling,
    /// Synchronous helical swimming: `beta`, `theta`, `delta` constant, `sin theta != 0`.
    Helical,
    /// Asynchronous: the rotating-frame state keeps moving (phase slip or oscillation).
    Asynchronous,
}

impl Regime {
    /// `"tumbling"`, `"helical"` or `"asynchronous"`.
    pub fn name(&self) -> &'static str {
        match self {
            Regime::Tumbling => "tumbling",
            Regime::Helical => "helical",
            Regime::Asynchronous => "asynchronous",
        }
    }

    /// True for the two synchronous regimes.
    pub fn is_synchronous(&self) -> bool {
        !matches!(self, Regime::Asynchronous)
    }
}

impl std::fmt::Display for Regime {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which angle served as the phase (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhaseKind {
    /// `beta` itself (non-planar window).
    Beta,
    /// `beta - psi` (planar window at `theta = pi`).
    BetaMinusPsi,
    /// `beta + psi` (planar window at `theta = 0`).
    BetaPlusPsi,
}

/// Thresholds of the classification.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClassifySettings {
    /// Largest span (rad) of phase, `theta`, `delta` for a synchronous state (default `1e-6`).
    pub span_tol: f64,
    /// Largest `|sin theta|` for a planar state (default `1e-6`).
    pub planar_tol: f64,
}

impl Default for ClassifySettings {
    fn default() -> Self {
        ClassifySettings { span_tol: 1e-6, planar_tol: 1e-6 }
    }
}

impl ClassifySettings {
    /// Both thresholds finite and `> 0`.
    pub fn validate(&self) -> Result<(), SimError> {
        check_positive("span_tol", self.span_tol)?;
        check_positive("planar_tol", self.planar_tol)?;
        Ok(())
    }
}

/// The evidence behind a classification (module documentation for definitions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evidence {
    /// Window start (`t_m`).
    pub t_start: f64,
    /// Window end (`t_m`).
    pub t_end: f64,
    /// Window length in field periods (`(t_end - t_start) |omega| / 2 pi`).
    pub periods: f64,
    /// Which angle is the phase.
    pub phase_kind: PhaseKind,
    /// Span of the unwrapped phase (rad).
    pub beta_span: f64,
    /// Span of `theta` (rad).
    pub theta_span: f64,
    /// Span of `delta` (rad).
    pub delta_span: f64,
    /// `max |sin theta|` over the window.
    pub max_sin_theta: f64,
    /// Slip rate of the phase in `1/t_m` (turns per `t_m`; negative: lagging).
    pub slip_rate: f64,
    /// Mean lab velocity of the head centre, `t_m V / l_1`.
    pub mean_velocity: Vector3<f64>,
    /// Phase (rad, wrapped to `[-pi, pi)`) at the window end.
    pub final_phase: f64,
    /// `theta` at the window end (rad).
    pub final_theta: f64,
    /// `delta` at the window end (rad).
    pub final_delta: f64,
}

impl Evidence {
    /// Largest of the three spans.
    pub fn max_span(&self) -> f64 {
        self.beta_span.max(self.theta_span).max(self.delta_span)
    }
}

fn span(v: impl Iterator<Item = f64>) -> f64 {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    hi - lo
}

/// Unwrap a sequence of angles (remove `2 pi` jumps between neighbours).
pub fn unwrap_angles(a: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(a.len());
    let mut offset = 0.0;
    for (i, &x) in a.iter().enumerate() {
        if i > 0 {
            let d = x - a[i - 1];
            offset -= (d / (2.0 * PI)).round() * 2.0 * PI;
        }
        out.push(x + offset);
    }
    out
}

/// Classify the part of `traj` with `t >= t_from` (use `f64::NEG_INFINITY`
/// for all of it).
///
/// Errors: [`SimError::StaticField`] for `omega = 0`, [`SimError::TooShort`]
/// with fewer than 3 samples in the window, [`SimError::InvalidSetting`] for bad thresholds.
pub fn classify(traj: &Trajectory, t_from: f64, settings: &ClassifySettings) -> Result<(Regime, Evidence), SimError> {
    settings.validate()?;
    if traj.omega == 0.0 {
        return Err(SimError::StaticField);
    }
    let w: Vec<_> = traj.samples.iter().filter(|s| s.t >= t_from).collect();
    if w.len() < 3 {
        return Err(SimError::TooShort { reason: "fewer than 3 samples in the analysis window" });
    }
    let max_sin = w.iter().map(|s| s.rotating_euler.theta.sin().abs()).fold(0.0, f64::max);
    let planar = max_sin < settings.planar_tol;
    let last = w[w.len() - 1];
    let first = w[0];
    let phase_kind = if !planar {
        PhaseKind::Beta
    } else if last.rotating_euler.theta > 0.5 * PI {
        PhaseKind::BetaMinusPsi
    } else {
        PhaseKind::BetaPlusPsi
    };
    let raw: Vec<f64> = w
        .iter()
        .map(|s| {
            let e = &s.rotating_euler;
            match phase_kind {
                PhaseKind::Beta => e.first,
                PhaseKind::BetaMinusPsi => e.first - e.psi,
                PhaseKind::BetaPlusPsi => e.first + e.psi,
            }
        })
        .collect();
    let phase = unwrap_angles(&raw);
    let dt = last.t - first.t;
    let ev = Evidence {
        t_start: first.t,
        t_end: last.t,
        periods: dt * traj.omega.abs() / (2.0 * PI),
        phase_kind,
        beta_span: span(phase.iter().copied()),
        theta_span: span(w.iter().map(|s| s.rotating_euler.theta)),
        delta_span: span(w.iter().map(|s| s.delta)),
        max_sin_theta: max_sin,
        slip_rate: (phase[phase.len() - 1] - phase[0]) / (2.0 * PI * dt),
        mean_velocity: (last.position - first.position) / dt,
        final_phase: crate::model::chart::wrap_pi(raw[raw.len() - 1]),
        final_theta: last.rotating_euler.theta,
        final_delta: last.delta,
    };
    let synchronous = ev.max_span() < settings.span_tol;
    let regime = match (synchronous, planar) {
        (true, true) => Regime::Tumbling,
        (true, false) => Regime::Helical,
        (false, _) => Regime::Asynchronous,
    };
    Ok((regime, ev))
}

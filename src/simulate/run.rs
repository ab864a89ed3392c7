//! A complete run: transient, analysis windows until the motion has settled,
//! regime and mean velocity; plus the plain report the CLI prints.

use super::error::{check_count, check_positive, SimError};
use super::integrate::{integrate, Frame, IntegratorSettings, SolverStats, State, Trajectory, MAX_SAMPLES};
use super::regime::{classify, ClassifySettings, Evidence, PhaseKind, Regime};
use crate::model::{ModelVariant, PhysicalParams, Swimmer, Units};
use std::f64::consts::PI;

/// Settings of a run ([`run_swimmer`]); validated by [`RunSettings::validate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Start state (default: the paper's, [`State::paper_start`]).
    pub start: State,
    /// Which equations (default [`Frame::Rotating`]).
    pub frame: Frame,
    /// ODE solver settings.
    pub integrator: IntegratorSettings,
    /// Classification thresholds.
    pub classify: ClassifySettings,
    /// Minimum transient before the first window, `t_m` (default 100; rounded up to whole periods).
    pub transient: f64,
    /// Minimum window length in field periods (default 20).
    pub window_periods: usize,
    /// Minimum window length in `t_m` (default 30; the window is the larger, in whole periods).
    pub window_time: f64,
    /// Samples per field period in the window (default 32).
    pub samples_per_period: usize,
    /// Give up waiting for the spans to settle after this time, `t_m` (default 2000).
    pub max_time: f64,
    /// A window whose largest span is below `decay_ratio` times the previous
    /// one is still decaying: integrate another window (default 0.8).
    pub decay_ratio: f64,
    /// Asynchronous motion: further windows are integrated until the means
    /// of `V_z` and of the slip rate over all windows since the motion was
    /// found asynchronous change by at most `mean_tol` relative between the
    /// first and the second half of those windows (default `1e-4`), or
    /// `max_time` is reached ([`RunResult::uncertainty`]).
    pub mean_tol: f64,
}

impl Default for RunSettings {
    fn default() -> Self {
        RunSettings {
            start: State::paper_start(),
            frame: Frame::Rotating,
            integrator: IntegratorSettings::default(),
            classify: ClassifySettings::default(),
            transient: 100.0,
            window_periods: 20,
            window_time: 30.0,
            samples_per_period: 32,
            max_time: 2000.0,
            decay_ratio: 0.8,
            mean_tol: 1e-4,
        }
    }
}

/// Longest accepted [`RunSettings::max_time`] and the longest time a run may
/// have to integrate before its first classification (`t_m`).
pub const MAX_RUN_TIME: f64 = 1e6;
/// Largest accepted [`RunSettings::window_periods`].
pub const MAX_WINDOW_PERIODS: usize = 100_000;
/// Largest accepted [`RunSettings::samples_per_period`].
pub const MAX_SAMPLES_PER_PERIOD: usize = 10_000;
/// Probe of the up-front cost check: this many solver steps over
/// `min(PROBE_TIME, T)` from the start state ...
const PROBE_STEPS: u32 = 50_000;
/// ... in `t_m`.
const PROBE_TIME: f64 = 0.1;

impl RunSettings {
    /// Check every field (`transient >= 0`, lengths and counts `> 0`,
    /// `max_time > transient`, `0 < decay_ratio < 1`) and the limits that
    /// keep a run bounded: `max_time <= MAX_RUN_TIME`, `window_time <= max_time`,
    /// `window_periods <= MAX_WINDOW_PERIODS`,
    /// `4 <= samples_per_period <= MAX_SAMPLES_PER_PERIOD` and
    /// `window_periods * samples_per_period <= MAX_SAMPLES`.
    pub fn validate(&self) -> Result<(), SimError> {
        self.start.validate()?;
        self.integrator.validate()?;
        self.classify.validate()?;
        if !(self.transient.is_finite() && self.transient >= 0.0) {
            return Err(SimError::InvalidSetting { name: "transient", value: self.transient, reason: "must be finite and >= 0" });
        }
        check_positive("window_time", self.window_time)?;
        check_positive("max_time", self.max_time)?;
        if self.max_time <= self.transient {
            return Err(SimError::InvalidSetting { name: "max_time", value: self.max_time, reason: "must exceed the transient" });
        }
        if self.window_periods == 0 {
            return Err(SimError::InvalidSetting { name: "window_periods", value: 0.0, reason: "must be > 0" });
        }
        if self.samples_per_period < 4 {
            return Err(SimError::InvalidSetting { name: "samples_per_period", value: self.samples_per_period as f64, reason: "must be >= 4" });
        }
        if !(self.mean_tol > 0.0 && self.mean_tol < 1.0) {
            return Err(SimError::InvalidSetting { name: "mean_tol", value: self.mean_tol, reason: "must be in (0, 1)" });
        }
        if !(self.decay_ratio > 0.0 && self.decay_ratio < 1.0) {
            return Err(SimError::InvalidSetting { name: "decay_ratio", value: self.decay_ratio, reason: "must be in (0, 1)" });
        }
        if self.max_time > MAX_RUN_TIME {
            return Err(SimError::InvalidSetting { name: "max_time", value: self.max_time, reason: "must be <= 1e6 t_m (MAX_RUN_TIME)" });
        }
        if self.window_time > self.max_time {
            return Err(SimError::InvalidSetting { name: "window_time", value: self.window_time, reason: "must be <= max_time" });
        }
        check_count("window_periods", self.window_periods as f64, MAX_WINDOW_PERIODS as f64, "too many periods per window")?;
        check_count("samples_per_period", self.samples_per_period as f64, MAX_SAMPLES_PER_PERIOD as f64, "too many samples per period")?;
        check_count(
            "window_periods * samples_per_period",
            self.window_periods as f64 * self.samples_per_period as f64,
            MAX_SAMPLES as f64,
            "too many samples per window",
        )?;
        Ok(())
    }
}

/// Why a run is refused before it starts: `None` if it may go ahead.
///
/// Checks, in this order, with `T = 2 pi / |omega|` and `n_win` the window in periods:
/// 1. the time integrated before the first classification,
///    `(ceil(transient / T) + n_win) T`, is at most [`MAX_RUN_TIME`] (slow fields);
/// 2. a window holds at most [`MAX_SAMPLES`] samples (fast fields);
/// 3. a probe of [`PROBE_STEPS`] solver steps covers `min(0.1, T)` from the start
///    (a stiff or violently fast system otherwise), and for `|omega| >= 1` the
///    probe's step rate times the window length is at most `max_steps`
///    (the window integration would hit the step limit).
///
/// Model errors met by the probe (non-finite rates, links overlapping) are returned as such.
fn refusal(sw: &Swimmer, settings: &RunSettings) -> Result<Option<String>, SimError> {
    let omega = sw.params().omega;
    if omega == 0.0 {
        return Err(SimError::StaticField);
    }
    let period = 2.0 * PI / omega.abs();
    let n_tr = (settings.transient / period).ceil();
    let n_win = (settings.window_periods as f64).max((settings.window_time / period).ceil());
    let t_first = (n_tr + n_win) * period;
    if !(t_first <= MAX_RUN_TIME) {
        return Ok(Some(format!(
            "the field period is {period:.3e} t_m (omega = {omega:.3e}): too slow to integrate: the transient and first window span {} periods = {t_first:.3e} t_m, more than {MAX_RUN_TIME:e} t_m; use a faster field, or the continuation (`nanoswim physical`, `analysis::bifurcation_diagram`) whose tumbling branch covers slow fields",
            n_tr + n_win
        )));
    }
    let window_samples = n_win * settings.samples_per_period as f64;
    if window_samples > MAX_SAMPLES as f64 {
        return Ok(Some(format!(
            "the field period is {period:.3e} t_m (omega = {omega:.3e}): too fast to integrate: a window of {:.3e} t_m holds {n_win:.3e} periods, {window_samples:.3e} samples (limit {:e}); use a slower field",
            n_win * period,
            MAX_SAMPLES as f64
        )));
    }
    let tau = PROBE_TIME.min(period);
    let probe_settings = IntegratorSettings { max_steps: PROBE_STEPS.min(settings.integrator.max_steps), ..settings.integrator };
    let start = settings.start;
    match integrate(sw, settings.frame, &start, start.t + tau, tau, &probe_settings) {
        Ok(tr) => {
            let rate = (tr.stats.accepted + tr.stats.rejected) as f64 / tau;
            let est = rate * n_win * period;
            if omega.abs() >= 1.0 && est > settings.integrator.max_steps as f64 {
                return Ok(Some(format!(
                    "omega = {omega:.3e} is too fast to integrate: the solver takes {rate:.3e} steps per t_m, a window of {:.3e} t_m needs about {est:.3e} steps (max_steps = {:e}); use a slower field",
                    n_win * period,
                    settings.integrator.max_steps as f64
                )));
            }
            Ok(None)
        }
        Err(SimError::Integrator { .. }) => {
            let p = sw.params();
            Ok(Some(format!(
                "the swimmer is too stiff to integrate (alpha = {:.3e}, omega = {omega:.3e}, h = {:e}): {} solver steps cover less than {tau:e} t_m",
                p.alpha, p.h, probe_settings.max_steps
            )))
        }
        Err(e) => Err(e),
    }
}

/// The up-front checks of [`run_swimmer`] for a [`simulate`] call, without integrating
/// beyond the short probe (used by [`crate::simulate::sweep()`] before a sweep starts).
pub(crate) fn check_cost(physical: &PhysicalParams, f_hz: f64, variant: ModelVariant, settings: &RunSettings) -> Result<(), SimError> {
    let params = physical.to_params(f_hz)?;
    let units = physical.units()?;
    let sw = Swimmer::new(params, variant)?;
    match refusal(&sw, settings)? {
        None => Ok(()),
        Some(cause) => Err(in_hz(cause, f_hz, &units)),
    }
}

fn in_hz(cause: String, f_hz: f64, units: &Units) -> SimError {
    SimError::TooCostly { cause: format!("f = {f_hz:e} Hz (t_m = {:.3e} s): {cause}", units.t_m) }
}

/// Estimated errors of the long-time means ([`RunResult::uncertainty`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Uncertainty {
    /// Of the mean `V_z`, `l_1/t_m`.
    pub vz: f64,
    /// Of the slip rate, turns per `t_m`.
    pub slip_rate: f64,
}

/// Outcome of [`run_swimmer`].
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// The regime of the last window.
    pub regime: Regime,
    /// Its evidence.
    pub evidence: Evidence,
    /// False when `max_time` was reached while the spans were still shrinking
    /// (the regime is then provisional: slow convergence near a bifurcation),
    /// or, for asynchronous motion, before the means converged to `mean_tol`.
    pub settled: bool,
    /// Estimated error of the evidence's mean `V_z` (`l_1/t_m`) and slip
    /// rate (turns per `t_m`): half the difference of their means over the
    /// first and the second half of the asynchronous windows (0 for a
    /// synchronous state, whose window is steady).
    pub uncertainty: Uncertainty,
    /// The last analysis window (samples every `T / samples_per_period`).
    pub window: Trajectory,
    /// Solver work of the whole run.
    pub stats: SolverStats,
}

/// Integrate `sw` from `settings.start` through the transient, then window
/// after window of whole field periods until the motion is synchronous, or the
/// spans stop shrinking (asynchronous), or `max_time` is reached; classify the last window.
///
/// Errors: those of [`integrate`] and [`classify`], [`SimError::StaticField`]
/// for `omega = 0`, and [`SimError::TooCostly`] before any integration when
/// the run would be too slow (field period beyond [`MAX_RUN_TIME`] /
/// `window_periods`, a window beyond [`MAX_SAMPLES`] samples, a system too
/// stiff or fast for `max_steps`); the check costs a probe of at most 50 000
/// solver steps.
pub fn run_swimmer(sw: &Swimmer, settings: &RunSettings) -> Result<RunResult, SimError> {
    settings.validate()?;
    if let Some(cause) = refusal(sw, settings)? {
        return Err(SimError::TooCostly { cause });
    }
    run_checked(sw, settings)
}

fn run_checked(sw: &Swimmer, settings: &RunSettings) -> Result<RunResult, SimError> {
    let omega = sw.params().omega;
    let period = 2.0 * PI / omega.abs();
    let mut stats = SolverStats::default();
    let mut state = settings.start;
    let t0 = state.t;
    let n_tr = (settings.transient / period).ceil();
    if n_tr > 0.0 {
        let tr = integrate(sw, settings.frame, &state, t0 + n_tr * period, period, &settings.integrator)?;
        add(&mut stats, &tr.stats);
        state = tr.last().ok_or(SimError::TooShort { reason: "empty transient" })?.state();
    }
    let n_win = (settings.window_periods as f64).max((settings.window_time / period).ceil());
    let dt = period / settings.samples_per_period as f64;
    let mut prev: Option<f64> = None;
    loop {
        let t_a = state.t;
        let w = integrate(sw, settings.frame, &state, t_a + n_win * period, dt, &settings.integrator)?;
        add(&mut stats, &w.stats);
        let (regime, ev) = classify(&w, f64::NEG_INFINITY, &settings.classify)?;
        let span = ev.max_span();
        let decaying = prev.is_none_or(|p| span < settings.decay_ratio * p);
        let at_limit = ev.t_end - t0 >= settings.max_time;
        if regime.is_synchronous() || !decaying || at_limit {
            let settled = regime.is_synchronous() || !decaying;
            if regime.is_synchronous() || at_limit {
                return Ok(RunResult { regime, evidence: ev, settled, window: w, stats, uncertainty: Uncertainty::default() });
            }
            return converge_means(sw, settings, t0, n_win * period, dt, w, ev, stats);
        }
        prev = Some(span);
        state = w.last().ok_or(SimError::TooShort { reason: "empty window" })?.state();
    }
}

/// Crossings of the unwrapped phase through the section `level + 2 pi j`
/// (a Poincaré section: the state is the same point of a one-slip orbit at
/// every crossing), as `(t, z, j)` with `t` and `z` interpolated linearly.
struct Sections {
    level: f64,
    /// Unwrapped phase at the last sample seen (continuity across windows).
    last: Option<(f64, f64, f64)>,
    /// Every crossing so far.
    events: Vec<(f64, f64, f64)>,
}

impl Sections {
    fn feed(&mut self, w: &Trajectory) {
        let raw: Vec<f64> = w.samples.iter().map(|s| s.rotating_euler.first).collect();
        let mut ph = super::regime::unwrap_angles(&raw);
        if let (Some((_, _, p_last)), Some(p0)) = (self.last, ph.first().copied()) {
            let shift = 2.0 * PI * ((p_last - p0) / (2.0 * PI)).round();
            ph.iter_mut().for_each(|v| *v += shift);
        }
        for (s, p) in w.samples.iter().zip(&ph) {
            let cur = (s.t, s.position[2], *p);
            if let Some((t0, z0, p0)) = self.last {
                let (k0, k1) = (((p0 - self.level) / (2.0 * PI)).floor(), ((cur.2 - self.level) / (2.0 * PI)).floor());
                if k0 != k1 && cur.2 != p0 {
                    let j = k0.max(k1);
                    let a = ((self.level + 2.0 * PI * j) - p0) / (cur.2 - p0);
                    self.events.push((t0 + a * (cur.0 - t0), z0 + a * (cur.1 - z0), j));
                }
            } else {
                self.level = cur.2;
                self.events.push((cur.0, cur.1, 0.0));
            }
            self.last = Some(cur);
        }
    }

    /// Mean `V_z` and slip rate between events `a` and `b`.
    fn mean(&self, a: usize, b: usize) -> (f64, f64) {
        let (ea, eb) = (self.events[a], self.events[b]);
        ((eb.1 - ea.1) / (eb.0 - ea.0), (eb.2 - ea.2) / (eb.0 - ea.0))
    }
}

/// Asynchronous motion: integrate further windows of length `len` after `w`
/// until the means over whole slips (between crossings of one phase section,
/// [`Sections`]) agree between the first and the second half of the
/// windows to `mean_tol` (or `max_time`); the evidence then carries those
/// means, the spans and final values of the last window.
#[allow(clippy::too_many_arguments)]
fn converge_means(
    sw: &Swimmer,
    settings: &RunSettings,
    t0: f64,
    len: f64,
    dt: f64,
    mut w: Trajectory,
    mut ev: Evidence,
    mut stats: SolverStats,
) -> Result<RunResult, SimError> {
    let first = ev;
    let mut sec = Sections { level: 0.0, last: None, events: Vec::new() };
    sec.feed(&w);
    // index of the last event at the end of each window
    let mut ends = vec![sec.events.len() - 1];
    loop {
        let n = sec.events.len();
        let enough = ends.len() >= 4 && n >= 3;
        let (vz, slip, unc) = if enough && sec.events[n - 1].2 != sec.events[0].2 {
            let mid = ends[ends.len() / 2];
            let all = sec.mean(0, n - 1);
            let (a, b) = (sec.mean(0, mid), sec.mean(mid, n - 1));
            (all.0, all.1, Uncertainty { vz: 0.5 * (a.0 - b.0).abs(), slip_rate: 0.5 * (a.1 - b.1).abs() })
        } else {
            (ev.mean_velocity[2], ev.slip_rate, Uncertainty { vz: f64::INFINITY, slip_rate: f64::INFINITY })
        };
        let converged = enough && unc.vz <= settings.mean_tol * vz.abs() && unc.slip_rate <= settings.mean_tol * slip.abs();
        let at_limit = ev.t_end - t0 + len > settings.max_time;
        if converged || at_limit {
            let mut e = ev;
            e.t_start = first.t_start;
            e.periods = (e.t_end - e.t_start) / (2.0 * PI) * sw.params().omega.abs();
            e.mean_velocity[2] = vz;
            e.slip_rate = slip;
            return Ok(RunResult { regime: Regime::Asynchronous, evidence: e, settled: converged, window: w, stats, uncertainty: unc });
        }
        let state = w.last().ok_or(SimError::TooShort { reason: "empty window" })?.state();
        w = integrate(sw, settings.frame, &state, state.t + len, dt, &settings.integrator)?;
        add(&mut stats, &w.stats);
        ev = classify(&w, f64::NEG_INFINITY, &settings.classify)?.1;
        sec.feed(&w);
        ends.push(sec.events.len() - 1);
    }
}

fn add(total: &mut SolverStats, s: &SolverStats) {
    total.evaluations += s.evaluations;
    total.accepted += s.accepted;
    total.rejected += s.rejected;
}

/// The plain result of one simulation at a field frequency (what `nanoswim simulate` prints).
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationReport {
    /// Field frequency `f` (Hz).
    pub f_hz: f64,
    /// `omega = 2 pi f t_m` (dimensionless).
    pub omega: f64,
    /// The regime; [`Regime::name`] gives `"tumbling" | "helical" | "asynchronous"`.
    pub regime: Regime,
    /// Mean lab `V_z` over the analysis window (whole periods), um/s.
    pub vz_um_s: f64,
    /// The same, nondimensional `t_m V_z / l_1`.
    pub vz: f64,
    /// Slip frequency of the phase, Hz (signed: negative when lagging; ~0 when synchronous).
    pub slip_hz: f64,
    /// Final joint angle `delta` (rad).
    pub delta: f64,
    /// Final `theta` (rad) of the rotating-frame ZXZ angles.
    pub theta: f64,
    /// Final phase lag `beta = phi - Omega t` (rad, in `[-pi, pi)`); for tumbling
    /// the in-plane phase `beta - psi` (the only physical combination at
    /// `theta = pi`); `None` when asynchronous.
    pub beta: Option<f64>,
    /// Full evidence (nondimensional).
    pub evidence: Evidence,
    /// See [`RunResult::settled`].
    pub settled: bool,
    /// Estimated error of `vz_um_s` (um/s), see [`RunResult::uncertainty`].
    pub vz_uncertainty_um_s: f64,
    /// Estimated error of `slip_hz` (Hz).
    pub slip_uncertainty_hz: f64,
    /// Solver work.
    pub stats: SolverStats,
}

impl SimulationReport {
    /// Build from a run and the units.
    pub fn from_run(run: &RunResult, omega: f64, units: &Units) -> Self {
        let ev = run.evidence;
        SimulationReport {
            f_hz: units.hz(omega),
            omega,
            regime: run.regime,
            vz_um_s: units.um_per_s(ev.mean_velocity[2]),
            vz: ev.mean_velocity[2],
            slip_hz: ev.slip_rate / units.t_m,
            delta: ev.final_delta,
            theta: ev.final_theta,
            beta: if run.regime.is_synchronous() {
                Some(ev.final_phase)
            } else {
                None
            },
            evidence: ev,
            settled: run.settled,
            vz_uncertainty_um_s: units.um_per_s(run.uncertainty.vz),
            slip_uncertainty_hz: run.uncertainty.slip_rate / units.t_m,
            stats: run.stats,
        }
    }

    /// Which angle `beta` reports (see [`SimulationReport::beta`]).
    pub fn beta_kind(&self) -> PhaseKind {
        self.evidence.phase_kind
    }
}

/// Simulate the swimmer of physical parameters `physical` at field frequency
/// `f_hz` (Hz, nonzero) with `variant`, from `settings.start`.
///
/// Errors: invalid physical parameters ([`SimError::Model`]), `f_hz = 0`
/// ([`SimError::StaticField`]), and those of [`run_swimmer`].
pub fn simulate(physical: &PhysicalParams, f_hz: f64, variant: ModelVariant, settings: &RunSettings) -> Result<SimulationReport, SimError> {
    settings.validate()?;
    let params = physical.to_params(f_hz)?;
    let units = physical.units()?;
    let sw = Swimmer::new(params, variant)?;
    if let Some(cause) = refusal(&sw, settings)? {
        return Err(in_hz(cause, f_hz, &units));
    }
    let run = run_checked(&sw, settings)?;
    Ok(SimulationReport::from_run(&run, params.omega, &units))
}

//! The motion beyond step-out, computed rather than averaged: a time
//! integration finds where the swimmer settles, and the periodic orbit it
//! settles on is computed by collocation.
//!
//! Above the step-out the head can no longer turn with the field. In the
//! frame rotating with the field its orientation then keeps moving: it falls
//! behind by whole turns (slips) while its shape oscillates. Such a motion is
//! a periodic orbit of the rotating-frame field when it repeats after `k`
//! slips: in the twist-swing chart ([`SlipChart`]) the twist `gamma`
//! advances by `-2 pi k` per period, a rotation. [`asynchronous_motion`]
//!
//! 1. integrates the full rotating-frame balance ([`crate::simulate`]) from
//!    `start` through a transient;
//! 2. samples the motion, in a slip chart chosen to keep its singular
//!    direction far from the sampled orientations, and finds the smallest
//!    number of slips (or, without slip, of oscillations) after which the
//!    state returns to itself (the *closure*);
//! 3. corrects that stretch to a periodic orbit by collocation Newton
//!    ([`crate::continuation::periodic`]) and computes its Floquet multipliers.
//!
//! The answer ([`MotionKind`]): `Periodic` (a stable orbit: mean `V_z` and
//! slip rate exact to the collocation accuracy), `QuasiPeriodic` (no
//! closing stretch within `max_slips`, or the orbit found is unstable
//! through a complex pair: the motion winds on a torus; the long-time means
//! of the simulation are given with an error estimate), or `Synchronous`
//! (the integration settles on an equilibrium: there is no asynchronous
//! motion from this start).

use super::error::AnalysisError;
use super::orbit::{summarize, OrbitChart, SwimmerOrbit};
use super::problem::SlipProblem;
use crate::continuation::periodic::{adapted_mesh_orbit, Orbit, OrbitContinuation, OrbitSettings};
use crate::continuation::ContinuationError;
use crate::model::{SlipChart, Swimmer};
use crate::simulate::{integrate, Frame, IntegratorSettings, Sample, State};
use std::f64::consts::PI;

/// Settings of [`asynchronous_motion`].
#[derive(Debug, Clone, PartialEq)]
pub struct AsynchronousSettings {
    /// Start of the integration (default: the paper's start, [`State::paper_start`]).
    pub start: State,
    /// Transient before sampling, `t_m` (default 300).
    pub transient: f64,
    /// Largest number of slips (or oscillations) per period searched (default 6).
    pub max_slips: u32,
    /// Longest sampled stretch after the transient, `t_m` (default 600).
    pub max_window: f64,
    /// Samples per field period (default 64).
    pub samples_per_period: usize,
    /// Largest difference (rad) of the swing coordinates and `delta` between
    /// the two ends of a stretch tried as a periodic orbit's guess (default 0.2).
    pub closure_tol: f64,
    /// Collocation settings of the orbit (default NTST 80, NCOL 4).
    pub orbit: OrbitSettings,
    /// Integrator settings (default [`IntegratorSettings::default`]).
    pub integrator: IntegratorSettings,
}

impl Default for AsynchronousSettings {
    fn default() -> Self {
        AsynchronousSettings {
            start: State::paper_start(),
            transient: 300.0,
            max_slips: 6,
            max_window: 600.0,
            samples_per_period: 64,
            closure_tol: 0.2,
            orbit: OrbitSettings { ntst: 80, ncol: 4, p_min: 0.0, ..OrbitSettings::default() },
            integrator: IntegratorSettings::default(),
        }
    }
}

impl AsynchronousSettings {
    /// Check the fields (`transient >= 0`, `max_window > 0`, `max_slips >= 1`,
    /// `samples_per_period >= 8`, `0 < closure_tol < pi`) and the nested settings.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        let bad = |field, reason| Err(AnalysisError::InvalidSettings { field, reason });
        if !(self.transient.is_finite() && self.transient >= 0.0) {
            return bad("transient", "must be finite and >= 0");
        }
        if !(self.max_window.is_finite() && self.max_window > 0.0) {
            return bad("max_window", "must be finite and > 0");
        }
        if self.max_slips == 0 || self.max_slips > 1000 {
            return bad("max_slips", "must lie in 1..=1000");
        }
        if self.samples_per_period < 8 || self.samples_per_period > 10_000 {
            return bad("samples_per_period", "must lie in 8..=10000");
        }
        if !(self.closure_tol > 0.0 && self.closure_tol < PI) {
            return bad("closure_tol", "must lie in (0, pi)");
        }
        self.orbit.validate()?;
        self.integrator.validate().map_err(|e| AnalysisError::Simulation(Box::new(e)))?;
        self.start.validate().map_err(|e| AnalysisError::Simulation(Box::new(e)))?;
        Ok(())
    }
}

/// What the motion from a start is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MotionKind {
    /// A stable periodic orbit of the rotating-frame field.
    Periodic,
    /// No closing orbit (or an orbit unstable through a complex pair of
    /// multipliers): motion on a torus, described by long-time means.
    QuasiPeriodic,
    /// The integration settled on an equilibrium (tumbling or helical): no asynchronous motion.
    Synchronous,
}

impl MotionKind {
    /// `"periodic"`, `"quasi-periodic"` or `"none"` (the command line's `kind`).
    pub fn name(&self) -> &'static str {
        match self {
            MotionKind::Periodic => "periodic",
            MotionKind::QuasiPeriodic => "quasi-periodic",
            MotionKind::Synchronous => "none",
        }
    }
}

/// Long-time means of the sampled motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampledMeans {
    /// Length of the sampled stretch, `t_m`.
    pub time: f64,
    /// Mean lab `V_z t_m / l_1` over it (head-centre displacement over time).
    pub mean_vz: f64,
    /// Standard error of `mean_vz` from the spread of the means of 8 equal sub-stretches.
    pub mean_vz_error: f64,
    /// Mean slip rate (twist turns per `t_m`, negative when lagging).
    pub slip_rate: f64,
}

/// The result of [`asynchronous_motion`].
#[derive(Debug, Clone)]
pub struct AsynchronousMotion {
    /// What the motion is.
    pub kind: MotionKind,
    /// The periodic orbit (for `Periodic`; for `QuasiPeriodic` the unstable
    /// orbit found, if any).
    pub orbit: Option<SwimmerOrbit>,
    /// Means of the sampled integration after the transient.
    pub sampled: SampledMeans,
    /// One sentence on how the kind was decided.
    pub reason: String,
}

/// Slip-chart coordinates of samples, unwrapped in time.
fn chart_samples(chart: &SlipChart, samples: &[Sample]) -> Option<Vec<[f64; 4]>> {
    let mut out = Vec::with_capacity(samples.len());
    let mut g = 0.0;
    for (i, s) in samples.iter().enumerate() {
        // the first twist in (-pi, pi], then each nearest its predecessor
        let c = chart.coordinates(&s.relative, if i == 0 { 0.0 } else { g })?;
        g = c[0];
        out.push([c[0], c[1], c[2], s.delta]);
    }
    Some(out)
}

fn lerp(a: &[f64; 4], b: &[f64; 4], w: f64) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| a[i] + (b[i] - a[i]) * w)
}

/// Times (and interpolated states) where `signal` crosses `level` upward.
fn crossings(t: &[f64], x: &[[f64; 4]], signal: impl Fn(&[f64; 4]) -> f64, level: f64) -> Vec<(f64, [f64; 4])> {
    let mut out = Vec::new();
    for i in 1..x.len() {
        let (s0, s1) = (signal(&x[i - 1]) - level, signal(&x[i]) - level);
        if s0 < 0.0 && s1 >= 0.0 {
            let w = s0 / (s0 - s1);
            out.push((t[i - 1] + w * (t[i] - t[i - 1]), lerp(&x[i - 1], &x[i], w)));
        }
    }
    out
}

/// Slip events (the twist crossing its first value minus whole turns) or,
/// without slip, upward crossings of `delta`'s mid-range.
fn events(t: &[f64], x: &[[f64; 4]]) -> Vec<(f64, [f64; 4])> {
    let n = x.len();
    let turns = (x[n - 1][0] - x[0][0]) / (2.0 * PI);
    if turns.abs() >= 1.0 {
        let s = turns.signum();
        let g0 = x[0][0];
        let mut ev = vec![(t[0], x[0])];
        let mut from = 0;
        for k in 1..=(turns.abs().floor() as usize) {
            let level = s * (g0 + s * 2.0 * PI * k as f64);
            // the first crossing after the previous event
            if let Some(e) = crossings(&t[from..], &x[from..], |v| s * v[0], level).into_iter().next() {
                from += t[from..].iter().position(|&ti| ti >= e.0).unwrap_or(0).saturating_sub(1);
                ev.push(e);
            }
        }
        ev
    } else {
        let lo = x.iter().map(|v| v[3]).fold(f64::INFINITY, f64::min);
        let hi = x.iter().map(|v| v[3]).fold(f64::NEG_INFINITY, f64::max);
        crossings(t, x, |v| v[3], 0.5 * (lo + hi))
    }
}

/// `settings` for correcting one orbit at `p` with `rotation`: the
/// parameter interval widened to hold `p`.
fn one_orbit(settings: &OrbitSettings, p: f64, rotation: Vec<f64>) -> OrbitSettings {
    OrbitSettings { rotation, p_min: settings.p_min.min(p), p_max: settings.p_max.max(p), ..settings.clone() }
}

/// The corrected start orbit of a new continuation.
fn start_orbit(c: Result<OrbitContinuation<'_, SlipProblem>, ContinuationError>) -> Result<Orbit, ContinuationError> {
    match c?.next_point() {
        Some(Ok(p)) => Ok(p.orbit),
        Some(Err(e)) => Err(e),
        None => Err(ContinuationError::NonFinite { context: "no start orbit" }),
    }
}

/// Correct the stretch `[events[a], events[b]]` of the samples to an orbit.
fn correct_stretch(
    problem: &SlipProblem,
    omega: f64,
    t: &[f64],
    x: &[[f64; 4]],
    ea: &(f64, [f64; 4]),
    eb: &(f64, [f64; 4]),
    settings: &OrbitSettings,
) -> Result<Orbit, ContinuationError> {
    let (ta, xa) = *ea;
    let (tb, xb) = *eb;
    let eps = 1e-9 * (tb - ta);
    let mut ts = vec![ta];
    let mut xs = vec![xa.to_vec()];
    for (ti, xi) in t.iter().zip(x) {
        if *ti > ta + eps && *ti < tb - eps {
            ts.push(*ti);
            xs.push(xi.to_vec());
        }
    }
    ts.push(tb);
    xs.push(xb.to_vec());
    let os = one_orbit(settings, omega, vec![2.0 * PI * ((xb[0] - xa[0]) / (2.0 * PI)).round(), 0.0, 0.0, 0.0]);
    start_orbit(OrbitContinuation::from_time_series(problem, &ts, &xs, omega, os))
}

/// The shortest orbit covering `o`: if `o` (with `m` slips or oscillations)
/// repeats itself after `d < m` of them, the stretch `[0, d/m]` corrected on
/// its own (an orbit found from a slowly decaying transient can be the
/// `m/d`-fold cover of the true one).
fn shortest_cover(problem: &SlipProblem, o: &Orbit, m: usize, settings: &OrbitSettings) -> Option<Orbit> {
    let x0 = o.eval(0.0);
    let scale = 1.0 + x0.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for d in (1..m).filter(|d| m % d == 0) {
        let f = d as f64 / m as f64;
        let xd = o.eval(f);
        let off = (0..4).map(|i| (xd[i] - x0[i] - f * o.rotation[i]).abs()).fold(0.0, f64::max);
        if off <= 1e-6 * scale {
            let k = 40 * settings.ntst;
            let ts: Vec<f64> = (0..=k).map(|i| f * o.period * i as f64 / k as f64).collect();
            let xs: Vec<Vec<f64>> = (0..=k).map(|i| o.eval(f * i as f64 / k as f64)).collect();
            let os = one_orbit(settings, o.p, o.rotation.iter().map(|r| r * f).collect());
            if let Ok(p) = start_orbit(OrbitContinuation::from_time_series(problem, &ts, &xs, o.p, os)) {
                return Some(p);
            }
        }
    }
    None
}

/// Accuracy target of the trivial Floquet multiplier, `|μ_triv - 1|`.
pub const TRIVIAL_MULTIPLIER_TARGET: f64 = 1e-9;

/// Refine the mesh of a corrected orbit until its trivial multiplier is
/// within [`TRIVIAL_MULTIPLIER_TARGET`] of 1: redistribute the mesh by AUTO's
/// rule and correct again; if that is not enough, halve every interval
/// (up to 8 times the original `NTST`).
fn refine(sw: &Swimmer, problem: &SlipProblem, mut o: Orbit, settings: &OrbitSettings) -> Result<Orbit, AnalysisError> {
    let err = |orb: &Orbit| -> Result<f64, AnalysisError> { Ok(OrbitChart::Slip(problem.chart).multipliers(sw, orb)?.trivial_error()) };
    // correct `orb` on its own mesh
    let corrected = |orb: &Orbit| {
        let os = OrbitSettings { ntst: orb.ntst, ..one_orbit(settings, orb.p, orb.rotation.clone()) };
        start_orbit(OrbitContinuation::from_orbit(problem, orb, os)).ok()
    };
    let limit = 8 * settings.ntst;
    let mut err_o = err(&o)?;
    for _ in 0..6 {
        if err_o <= TRIVIAL_MULTIPLIER_TARGET {
            break;
        }
        let a = adapted_mesh_orbit(&o)?;
        let Some(c) = corrected(&a) else { break };
        let err_c = err(&c)?;
        if err_c <= TRIVIAL_MULTIPLIER_TARGET || a.ntst * 2 > limit {
            (o, err_o) = (c, err_c);
            continue;
        }
        // halve every interval of the adapted mesh
        let mut mesh = Vec::with_capacity(2 * a.ntst + 1);
        for w in a.mesh.windows(2) {
            mesh.push(w[0]);
            mesh.push(0.5 * (w[0] + w[1]));
        }
        mesh.push(1.0);
        match corrected(&c.remesh(&mesh)) {
            Some(c2) => {
                err_o = err(&c2)?;
                o = c2;
            }
            None => {
                o = c;
                break;
            }
        }
    }
    Ok(o)
}

/// Find the asynchronous motion of `sw` (at its own `omega`) from
/// `settings.start`; see the module documentation.
///
/// The search integrates in chunks of 20 field periods after the transient
/// and, after each, tries the stretches ending at the latest event, shortest
/// first, whose ends differ by at most `closure_tol`; it stops at the first
/// that corrects, or after `max_window`.
///
/// Errors: invalid settings, the integrator's errors
/// ([`AnalysisError::Simulation`]), and [`AnalysisError::InvalidSettings`]
/// for `omega = 0`. A motion that does not close is not an error: it is
/// reported as quasi-periodic with its means.
pub fn asynchronous_motion(sw: &Swimmer, settings: &AsynchronousSettings) -> Result<AsynchronousMotion, AnalysisError> {
    settings.validate()?;
    let omega = sw.params().omega;
    if !(omega.is_finite() && omega != 0.0) {
        return Err(AnalysisError::InvalidSettings { field: "omega", reason: "the field must rotate (omega != 0)" });
    }
    let sim = |e| AnalysisError::Simulation(Box::new(e));
    let period = 2.0 * PI / omega.abs();
    let dt = period / settings.samples_per_period as f64;
    let mut state = settings.start;
    if settings.transient > 0.0 {
        let tr = integrate(sw, Frame::Rotating, &state, state.t + settings.transient, settings.transient, &settings.integrator).map_err(sim)?;
        state = tr.last().ok_or(AnalysisError::InvalidSettings { field: "transient", reason: "empty transient" })?.state();
    }
    let chunk = 20.0 * period;
    let mut samples: Vec<Sample> = Vec::new();
    let mut tried = std::collections::HashSet::new();
    let mut found = None;
    let mut last_failure = None;
    let mut chart;
    let mut x: Vec<[f64; 4]>;
    let mut t: Vec<f64>;
    let t_first = state.t;
    loop {
        let w = integrate(sw, Frame::Rotating, &state, state.t + chunk, dt, &settings.integrator).map_err(sim)?;
        state = w.last().ok_or(AnalysisError::InvalidSettings { field: "max_window", reason: "empty window" })?.state();
        let skip = usize::from(!samples.is_empty());
        samples.extend(w.samples.into_iter().skip(skip));
        let done = state.t - t_first >= settings.max_window;
        // chart and coordinates of everything sampled so far
        chart = SlipChart::avoiding(samples.iter().map(|s| &s.relative)).0;
        let Some(xc) = chart_samples(&chart, &samples) else {
            return Err(AnalysisError::InvalidSettings { field: "start", reason: "the motion covers every orientation: no slip chart holds it" });
        };
        x = xc;
        t = samples.iter().map(|s| s.t).collect();
        let tail = &x[x.len() * 3 / 4..];
        let tail_spread = (0..4)
            .map(|i| tail.iter().map(|v| v[i]).fold(f64::NEG_INFINITY, f64::max) - tail.iter().map(|v| v[i]).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max);
        if tail_spread < 1e-6 && state.t - t_first >= 2.0 * chunk {
            let sampled = means(&samples, &t, &x);
            return Ok(AsynchronousMotion {
                kind: MotionKind::Synchronous,
                orbit: None,
                sampled,
                reason: format!("the integration settles on an equilibrium (spread {tail_spread:.1e} rad over the last quarter)"),
            });
        }
        let ev = events(&t, &x);
        if let Some(last) = ev.len().checked_sub(1) {
            let problem = SlipProblem::new(*sw, chart);
            for m in 1..=(settings.max_slips as usize).min(last) {
                let (ea, eb) = (&ev[last - m], &ev[last]);
                let d = (1..4).map(|i| (eb.1[i] - ea.1[i]).abs()).fold(0.0, f64::max);
                if d > settings.closure_tol || !tried.insert((m, (eb.0 / period).round() as i64)) {
                    continue;
                }
                match correct_stretch(&problem, omega, &t, &x, ea, eb, &settings.orbit) {
                    Ok(o) => {
                        let o = shortest_cover(&problem, &o, m, &settings.orbit).unwrap_or(o);
                        found = Some((refine(sw, &problem, o, &settings.orbit)?, d));
                        break;
                    }
                    Err(e) => last_failure = Some((m, d, e)),
                }
            }
        }
        if found.is_some() || done {
            break;
        }
    }
    let sampled = means(&samples, &t, &x);
    let Some((o, d)) = found else {
        let reason = match last_failure {
            Some((m, d, e)) => format!("the best stretch ({m} events, ends {d:.1e} rad apart) does not correct to an orbit ({e}): the motion is not periodic"),
            None => format!("no stretch of up to {} events closes to {} rad in {:.0} t_m: the motion is not periodic", settings.max_slips, settings.closure_tol, sampled.time),
        };
        return Ok(AsynchronousMotion { kind: MotionKind::QuasiPeriodic, orbit: None, sampled, reason });
    };
    let orbit = summarize(sw, &OrbitChart::Slip(chart), &o)?;
    let what = if orbit.slips > 0 { format!("{} slip(s)", orbit.slips) } else { "an oscillation without slip".into() };
    let outside_pair = orbit.multipliers.iter().any(|mu| mu.norm() > 1.0 && mu.im.abs() > 1e-9 * mu.norm());
    let (kind, reason) = if orbit.stable {
        (MotionKind::Periodic, format!("a stable periodic orbit with {what} per period (found from a stretch closing to {d:.1e} rad)"))
    } else if outside_pair {
        (MotionKind::QuasiPeriodic, format!("the orbit with {what} per period found near the simulated motion is unstable through a complex pair of multipliers (|mu| = {:.6}): the motion is not on it; the means are the simulation's", orbit.multipliers[0].norm()))
    } else {
        (MotionKind::Periodic, format!("a periodic orbit with {what} per period, unstable through a real multiplier"))
    };
    Ok(AsynchronousMotion { kind, orbit: Some(orbit), sampled, reason })
}

/// Long-time means over the samples, and their spread over 8 equal parts.
fn means(samples: &[Sample], t: &[f64], x: &[[f64; 4]]) -> SampledMeans {
    let n = samples.len();
    let span = t[n - 1] - t[0];
    let part = |a: usize, b: usize| (samples[b].position[2] - samples[a].position[2]) / (t[b] - t[a]);
    let mean_vz = part(0, n - 1);
    let parts: Vec<f64> = (0..8).map(|k| part(k * (n - 1) / 8, (k + 1) * (n - 1) / 8)).collect();
    let var = parts.iter().map(|v| (v - mean_vz).powi(2)).sum::<f64>() / 7.0;
    let slip_rate = (x[n - 1][0] - x[0][0]) / (2.0 * PI * span);
    SampledMeans { time: span, mean_vz, mean_vz_error: (var / 8.0).sqrt(), slip_rate }
}

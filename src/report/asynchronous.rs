//! The asynchronous regime's pictures at the paper's nominal physical
//! parameters (spheroid drag, first-principles coupling), written by
//! `nanoswim paper`:
//!
//! | file stem | content |
//! | --- | --- |
//! | `vz_regimes` | mean `V_z` (um/s) vs `f` (Hz, log axis, 0.5–300 Hz): the continued equilibrium branches (tumbling, both helical twins) and the continued one-slip orbit family (its collocation mean), stable solid, unstable dashed; the hysteresis window shaded; `simulate`'s whole-slip averages as dots |
//! | `series_4hz`, `series_20hz`, `series_40hz` | the paper's time series: head position `x, y, z` (um) and the angles `theta`, `psi`, `delta`, `beta` (rotating frame) against time from the paper's start, titled with the regime `simulate` finds |
//! | `orbit_20hz` | `delta` and `theta` over one period of the 20 Hz one-slip orbit ([`asynchronous_motion`]), with a simulation after its transient overlaid |
//!
//! The data ([`AsynchronousFigures`]) is computed once by
//! [`asynchronous_figures`] and drawn by [`AsynchronousFigures::drawings`].

use super::figures::{continued_branches, split_by_stability, Drawing};
use super::summary::PhysicalSummary;
use super::ReportError;
use crate::analysis::orbit::{continue_orbit_family, SwimmerOrbit};
use crate::analysis::{asynchronous_motion, AsynchronousSettings};
use crate::continuation::periodic::{CycleBifurcationKind, OrbitSettings};
use crate::continuation::Direction;
use crate::model::chart::EulerAngles;
use crate::model::{ModelVariant, Swimmer, Units};
use crate::plot::{Band, Chart, Color, Figure, LegendPosition, Series};
use crate::simulate::{integrate, simulate, Frame, IntegratorSettings, RunSettings, SimulationReport, State};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Frequency range of the average-speed figure (Hz).
pub const SPEED_RANGE_HZ: (f64, f64) = (0.5, 300.0);
/// Where the one-slip orbit family is started ([`asynchronous_motion`]), Hz.
pub const ORBIT_START_HZ: f64 = 20.0;
/// Frequencies (Hz) of the simulation dots of the average-speed figure.
pub const DOT_FREQUENCIES_HZ: [f64; 12] = [0.5, 1.0, 2.0, 4.0, 7.0, 10.0, 13.0, 16.0, 20.0, 25.0, 30.0, 40.0];
/// Frequencies (Hz) of the time-series figures (the paper's three).
pub const SERIES_FREQUENCIES_HZ: [f64; 3] = [4.0, 20.0, 40.0];
/// The regimes the paper reports at [`SERIES_FREQUENCIES_HZ`].
pub const PAPER_REGIMES: [&str; 3] = ["tumbling", "helical", "asynchronous"];
/// Physical time shown by the time-series figures (s).
pub const SERIES_SPAN_S: f64 = 1.5;
/// File stems of the figures, in the order of [`AsynchronousFigures::drawings`].
pub const STEMS: [&str; 5] = ["vz_regimes", "series_4hz", "series_20hz", "series_40hz", "orbit_20hz"];

/// One time series of the paper's figures: a lab-frame integration from
/// [`State::paper_start`] over [`SERIES_SPAN_S`].
#[derive(Debug, Clone)]
pub struct TimeSeries {
    /// Field frequency (Hz).
    pub f_hz: f64,
    /// The regime `simulate` finds at `f_hz` (`tumbling`, `helical`, `asynchronous`).
    pub regime: String,
    /// Samples: time (s), position `(x, y, z)` (um), `theta`, `psi`, `delta`, `beta` (rad).
    pub rows: Vec<[f64; 8]>,
}

/// A simulated stretch after the transient, at phases of the computed orbit.
#[derive(Debug, Clone)]
pub struct PhasedSamples {
    /// `(phase t/T in [0, 1), delta, theta)` of each sample.
    pub points: Vec<(f64, f64, f64)>,
    /// Transient integrated before the stretch (`t_m`).
    pub transient: f64,
}

/// Samples `(f_hz, value, stable)` of one curve.
pub type StabilityCurve = Vec<(f64, f64, bool)>;

/// The data of the asynchronous regime's figures (see the module documentation).
#[derive(Debug, Clone)]
pub struct AsynchronousFigures {
    /// Time and length units of the nominal parameters.
    pub units: Units,
    /// The equilibrium branches `(label, [(f_hz, V_z um/s, stable)])`.
    pub equilibria: Vec<(String, StabilityCurve)>,
    /// The one-slip orbit at [`ORBIT_START_HZ`] from [`asynchronous_motion`].
    pub start: SwimmerOrbit,
    /// The continued one-slip family in increasing continuation order
    /// (down to just below its Neimark–Sacker point, up to 300 Hz).
    pub family: Vec<SwimmerOrbit>,
    /// The family's lowest Neimark–Sacker point (Hz, see [`one_slip_family`]): its lower end as a stable orbit.
    pub neimark_sacker_hz: Option<f64>,
    /// Every located bifurcation of cycles of the family `(kind, f_hz)`, by frequency.
    pub bifurcations: Vec<(CycleBifurcationKind, f64)>,
    /// The fold of the stable helical branch (the step-out, Hz).
    pub helical_fold_hz: Option<f64>,
    /// `simulate` at [`DOT_FREQUENCIES_HZ`].
    pub dots: Vec<SimulationReport>,
    /// The paper's three time series.
    pub series: Vec<TimeSeries>,
    /// A simulation after its transient, at the phases of `start`.
    pub phased: PhasedSamples,
    /// Wall time of the orbit family's continuation (s).
    pub family_seconds: f64,
}

/// The nominal swimmer at `f_hz`.
fn nominal_swimmer(ps: &PhysicalSummary, f_hz: f64) -> Result<Swimmer, ReportError> {
    Ok(Swimmer::new(ps.physical.to_params(f_hz)?, ps.summary.model)?)
}

fn sim(e: crate::simulate::SimError) -> ReportError {
    ReportError::Analysis(crate::analysis::AnalysisError::Simulation(Box::new(e)))
}

/// The result of [`one_slip_family`].
#[derive(Debug, Clone)]
pub struct OneSlipFamily {
    /// The orbits in continuation order, from the lower end up.
    pub orbits: Vec<SwimmerOrbit>,
    /// The lowest Neimark–Sacker point (Hz).
    pub neimark_sacker_hz: Option<f64>,
    /// Every located bifurcation of cycles `(kind, f_hz)`, by frequency.
    pub bifurcations: Vec<(CycleBifurcationKind, f64)>,
}

/// The one-slip family through `start`, continued down to `f_lo` and up to
/// `f_hi` (Hz); returns the orbits in continuation order (from the lower
/// end up) and the lowest-frequency Neimark–Sacker point located above
/// `f_lo` (Hz): where the family, continued down, loses its stability for
/// good (a second, short unstable stretch lies between two Neimark–Sacker
/// points near 18.2–18.3 Hz).
///
/// Downward the steps are short (the family turns near its lower end);
/// upward, where the orbit changes slowly with `omega`, steps of up to
/// `Δω = 4` (about 5.5 Hz) cover 20–300 Hz in some fifty steps.
pub fn one_slip_family(sw: &Swimmer, units: &Units, start: &SwimmerOrbit, f_lo: f64, f_hi: f64) -> Result<OneSlipFamily, ReportError> {
    let base = OrbitSettings { ntst: 80, ncol: 4, ds: 0.02, adapt_every: 3, p_min: units.omega(f_lo), p_max: units.omega(f_hi), ..OrbitSettings::default() };
    let down = continue_orbit_family(sw, start, OrbitSettings { ds_max: 0.1, max_steps: 120, direction: Direction::Backward, ..base.clone() })?;
    let up = continue_orbit_family(sw, start, OrbitSettings { ds: 0.2, ds_max: 4.0, max_steps: 200, direction: Direction::Forward, ..base })?;
    let ns = down
        .bifurcations
        .iter()
        .filter(|b| b.kind == CycleBifurcationKind::NeimarkSacker && b.orbit.p < start.omega)
        .map(|b| b.orbit.p)
        .fold(f64::INFINITY, f64::min);
    let mut bifurcations: Vec<(CycleBifurcationKind, f64)> = down.bifurcations.iter().chain(&up.bifurcations).map(|b| (b.kind, units.hz(b.orbit.p))).collect();
    bifurcations.sort_by(|a, b| a.1.total_cmp(&b.1));
    let mut orbits: Vec<SwimmerOrbit> = down.orbits.into_iter().rev().collect();
    orbits.extend(up.orbits.into_iter().skip(1));
    Ok(OneSlipFamily { orbits, neimark_sacker_hz: ns.is_finite().then(|| units.hz(ns)), bifurcations })
}

/// Wrapped angles with a gap (NaN) where they jump by more than pi.
fn with_wrap_gaps(pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(pts.len() + 8);
    for (i, p) in pts.iter().enumerate() {
        if i > 0 && (p.1 - pts[i - 1].1).abs() > PI {
            out.push((f64::NAN, f64::NAN));
        }
        out.push(*p);
    }
    out
}

/// The time series at `f_hz`: integrate the lab-frame balance from the
/// paper's start over [`SERIES_SPAN_S`], 3000 samples.
pub fn time_series(ps: &PhysicalSummary, f_hz: f64, regime: &str) -> Result<TimeSeries, ReportError> {
    let sw = nominal_swimmer(ps, f_hz)?;
    let u = ps.units;
    let t_end = SERIES_SPAN_S / u.t_m;
    let tr = integrate(&sw, Frame::Lab, &State::paper_start(), t_end, t_end / 3000.0, &IntegratorSettings::default()).map_err(sim)?;
    let rows = tr
        .samples
        .iter()
        .map(|s| {
            let e = s.rotating_euler;
            [s.t * u.t_m, u.um(s.position[0]), u.um(s.position[1]), u.um(s.position[2]), e.theta, e.psi, s.delta, e.first]
        })
        .collect();
    Ok(TimeSeries { f_hz, regime: regime.to_string(), rows })
}

/// A rotating-frame integration from the paper's start through `transient`
/// (`t_m`), then one period of `orbit` sampled 64 times; each sample placed
/// at the phase of the first sample's nearest orbit point (orientation
/// relative to the field and `delta`) plus the elapsed time over the period.
pub fn phased_samples(sw: &Swimmer, orbit: &SwimmerOrbit, transient: f64) -> Result<PhasedSamples, ReportError> {
    let st = IntegratorSettings::default();
    let tr = integrate(sw, Frame::Rotating, &State::paper_start(), transient, transient, &st).map_err(sim)?;
    let s0 = tr.last().ok_or_else(|| ReportError::Invalid("empty transient".into()))?.state();
    let w = integrate(sw, Frame::Rotating, &s0, s0.t + orbit.period, orbit.period / 64.0, &st).map_err(sim)?;
    let first = &w.samples[0];
    let dist = |tau: f64| {
        let x = orbit.orbit.eval(tau);
        (orbit.chart.rotation(&x) - first.relative).amax() + (x[3] - first.delta).abs()
    };
    let n = 2000;
    let mut tau0 = (0..n).map(|k| k as f64 / n as f64).min_by(|a, b| dist(*a).total_cmp(&dist(*b))).unwrap_or(0.0);
    // refine by golden-section search on one grid cell either side
    let (mut a, mut b) = (tau0 - 1.0 / n as f64, tau0 + 1.0 / n as f64);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..40 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if dist(c) < dist(d) {
            b = d;
        } else {
            a = c;
        }
    }
    tau0 = 0.5 * (a + b);
    let points = w
        .samples
        .iter()
        .take(64)
        .map(|s| ((tau0 + (s.t - first.t) / orbit.period).rem_euclid(1.0), s.delta, s.rotating_euler.theta))
        .collect();
    Ok(PhasedSamples { points, transient })
}

/// Compute every figure's data at the nominal parameters of `ps` (its model
/// variant; `nanoswim paper` passes the first-principles summary).
///
/// Errors: no one-slip orbit at [`ORBIT_START_HZ`] ([`ReportError::Invalid`]),
/// and the errors of the continuation and the simulations.
pub fn asynchronous_figures(ps: &PhysicalSummary) -> Result<AsynchronousFigures, ReportError> {
    let u = ps.units;
    let sw = nominal_swimmer(ps, ORBIT_START_HZ)?;
    let m = asynchronous_motion(&sw, &AsynchronousSettings::default())?;
    let start = m.orbit.filter(|o| o.stable && o.slips == 1).ok_or_else(|| ReportError::Invalid(format!("no stable one-slip orbit at {ORBIT_START_HZ} Hz: {}", m.reason)))?;
    let t0 = std::time::Instant::now();
    let OneSlipFamily { orbits: family, neimark_sacker_hz, bifurcations } = one_slip_family(&sw, &u, &start, 14.5, SPEED_RANGE_HZ.1)?;
    let family_seconds = t0.elapsed().as_secs_f64();
    let dots = DOT_FREQUENCIES_HZ
        .par_iter()
        .map(|&f| simulate(&ps.physical, f, ps.summary.model, &RunSettings::default()))
        .collect::<Result<Vec<_>, _>>()
        .map_err(sim)?;
    let series = SERIES_FREQUENCIES_HZ
        .iter()
        .map(|&f| {
            let regime = dots.iter().find(|d| d.f_hz == f).map_or("unknown", |d| d.regime.name());
            time_series(ps, f, regime)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let phased = phased_samples(&sw, &start, AsynchronousSettings::default().transient)?;
    let equilibria = continued_branches(&ps.summary)
        .into_iter()
        .map(|(label, b)| {
            // a continued helical branch runs through both twins (closed
            // through delta = 0): each twin keeps the points of its sign
            let sign = if label.starts_with("helical +") {
                1.0
            } else if label.starts_with("helical −") {
                -1.0
            } else {
                0.0
            };
            let scale = b.points.iter().map(|p| p.vz.abs()).fold(0.0, f64::max);
            let pts = b
                .points
                .iter()
                .map(|p| {
                    let keep = sign == 0.0 || sign * p.vz >= -1e-9 * scale;
                    (u.hz(p.omega), if keep { u.um_per_s(p.vz) } else { f64::NAN }, p.stable())
                })
                .filter(|p| p.0 >= SPEED_RANGE_HZ.0 && p.0 <= SPEED_RANGE_HZ.1)
                .collect();
            (label.split(';').next().unwrap_or(&label).trim_end_matches(')').to_string() + if sign != 0.0 { ")" } else { "" }, pts)
        })
        .collect();
    Ok(AsynchronousFigures { units: u, equilibria, start, family, neimark_sacker_hz, bifurcations, helical_fold_hz: ps.step_out_hz(), dots, series, phased, family_seconds })
}

impl AsynchronousFigures {
    /// The family as `(f_hz, mean V_z um/s, stable)`, in continuation order.
    pub fn family_points(&self) -> Vec<(f64, f64, bool)> {
        self.family.iter().map(|o| (self.units.hz(o.omega), self.units.um_per_s(o.mean_vz), o.stable)).collect()
    }

    /// One panel of the average-speed figure over `range` (Hz).
    fn speed_panel(&self, title: &str, range: (f64, f64), log_x: bool, legend: bool) -> Chart {
        let inside = |f: f64| f >= range.0 && f <= range.1;
        let mut c = Chart::new(title, "field frequency f (Hz)", "mean V_z (μm/s)")
            .log_x(log_x)
            .x_range(range.0, range.1)
            .legend(if legend { LegendPosition::LowerRight } else { LegendPosition::None });
        if let (Some(a), Some(b)) = (self.neimark_sacker_hz, self.helical_fold_hz) {
            if a < b {
                c = c.with_band(Band::new(a, b).label(format!("hysteresis {a:.2}–{b:.2} Hz")));
            }
        }
        let mut ys = Vec::new();
        let curves = self.equilibria.iter().map(|(l, p)| (l.as_str(), p.clone())).chain([("asynchronous, one slip per period (orbit mean)", self.family_points())]);
        for (i, (label, pts)) in curves.enumerate() {
            ys.extend(pts.iter().filter(|p| inside(p.0) && p.1.is_finite()).map(|p| p.1));
            // stable solid (in the legend), unstable dashed (the title says so)
            let (st, un) = split_by_stability(&pts);
            let color = Color::Palette(if label.starts_with("asynchronous") { 6 } else { i % 6 });
            if !st.is_empty() {
                c = c.with_series(Series::new(label, st).color(color).width(3));
            }
            if !un.is_empty() {
                c = c.with_series(Series::unlabeled(un).dashed().color(color).width(2));
            }
        }
        let dots: Vec<(f64, f64)> = self.dots.iter().map(|d| (d.f_hz, d.vz_um_s)).filter(|p| inside(p.0)).collect();
        ys.extend(dots.iter().map(|p| p.1));
        c = c.with_series(Series::new("simulate (whole-slip averages)", dots).width(0).markers(true).color(Color::Palette(1)));
        let lo = ys.iter().copied().fold(0.0, f64::min);
        let hi = ys.iter().copied().fold(0.0, f64::max);
        // room below the data for the legend
        let span = (hi - lo).max(0.1);
        c.y_range(lo - if legend { 0.6 } else { 0.1 } * span, hi + 0.1 * span)
    }

    /// The average-speed figure: 0.5–300 Hz (log axis) with the legend, and
    /// the hysteresis window enlarged (12–21 Hz, linear).
    pub fn speed_figure(&self) -> Figure {
        Figure::new(2)
            .title("Mean swimming speed across the regimes (nominal parameters, first principles): stable solid, unstable dashed")
            .panel_size(900, 640)
            .with_panel(self.speed_panel("tumbling, helical, asynchronous", SPEED_RANGE_HZ, true, true))
            .with_panel(self.speed_panel("around step-out: the hysteresis window", (12.0, 21.0), false, false))
    }

    /// The time-series figure of `self.series[k]`.
    pub fn series_figure(&self, k: usize) -> Figure {
        let s = &self.series[k];
        let col = |i: usize| -> Vec<(f64, f64)> { s.rows.iter().map(|r| (r[0], r[i])).collect() };
        let paper = PAPER_REGIMES.get(k).copied().unwrap_or("?");
        let traj = Chart::new("head position", "time t (s)", "position (μm)")
            .with_series(Series::new("x", col(1)).color(Color::Palette(0)))
            .with_series(Series::new("y", col(2)).color(Color::Palette(1)))
            .with_series(Series::new("z", col(3)).color(Color::Palette(2)).width(3))
            .legend(LegendPosition::None);
        let angles = Chart::new("angles (rotating frame)", "time t (s)", "angle (rad)")
            .with_series(Series::new("θ", col(4)).color(Color::Palette(0)))
            .with_series(Series::new("ψ", with_wrap_gaps(col(5))).color(Color::Palette(1)))
            .with_series(Series::new("δ", col(6)).color(Color::Palette(2)).width(3))
            .with_series(Series::new("β", with_wrap_gaps(col(7))).color(Color::Palette(3)).dashed())
            .legend(LegendPosition::None);
        Figure::new(2)
            .title(format!("{} Hz: {} (the paper: {paper}); x blue, y vermillion, z green; θ blue, ψ vermillion, δ green, β purple dashed", s.f_hz, s.regime))
            .panel_size(760, 520)
            .with_panel(traj)
            .with_panel(angles)
    }

    /// The orbit figure: `delta` and `theta` over one period of `start`.
    pub fn orbit_figure(&self) -> Figure {
        let ts = self.start.orbit.time_series();
        let t = self.start.period;
        let d: Vec<(f64, f64)> = ts.iter().map(|(s, x)| (s / t, x[3])).chain([(1.0, self.start.orbit.eval(1.0)[3])]).collect();
        let th: Vec<(f64, f64)> = ts
            .iter()
            .map(|(s, x)| (s / t, EulerAngles::from_rotation(&self.start.chart.rotation(x)).theta))
            .chain([(1.0, EulerAngles::from_rotation(&self.start.chart.rotation(&self.start.orbit.eval(1.0))).theta)])
            .collect();
        let p = &self.phased.points;
        let sim_label = format!("simulation after {:.0} t_m", self.phased.transient);
        let panel = |name: &str, curve: Vec<(f64, f64)>, dots: Vec<(f64, f64)>| {
            Chart::new(format!("{name} over one period"), "phase t / T", format!("{name} (rad)"))
                .x_range(0.0, 1.0)
                .with_series(Series::new("orbit (collocation)", curve).color(Color::Palette(0)).width(3))
                .with_series(Series::new(sim_label.clone(), dots).width(0).markers(true).color(Color::Palette(1)))
                .legend(LegendPosition::None)
        };
        let u = &self.units;
        Figure::new(2)
            .title(format!(
                "{ORBIT_START_HZ} Hz one-slip orbit: period {:.4} s, slip {:.3} Hz, mean V_z {:.4} μm/s (line: orbit; dots: simulation)",
                t * u.t_m,
                self.start.slip_rate / u.t_m,
                u.um_per_s(self.start.mean_vz)
            ))
            .panel_size(760, 520)
            .with_panel(panel("δ", d, p.iter().map(|q| (q.0, q.1)).collect()))
            .with_panel(panel("θ", th, p.iter().map(|q| (q.0, q.2)).collect()))
    }

    /// Every figure with its stem, in the order of [`STEMS`].
    pub fn drawings(&self) -> Vec<(String, Drawing)> {
        let mut v = vec![(STEMS[0].to_string(), Drawing::Figure(self.speed_figure()))];
        for k in 0..self.series.len() {
            v.push((STEMS[1 + k].to_string(), Drawing::Figure(self.series_figure(k))));
        }
        v.push((STEMS[4].to_string(), Drawing::Figure(self.orbit_figure())));
        v
    }
}

/// The model variant of these figures (the nominal physical parameters' first-principles coupling).
pub const VARIANT: ModelVariant = ModelVariant::FirstPrinciples;

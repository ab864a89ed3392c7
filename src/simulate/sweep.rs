//! Frequency sweeps: mean `V_z` and regime versus field frequency (the paper's
//! Fig. Speed), in parallel over frequencies, and the transition frequencies by
//! bisection on the regime.

use super::error::{check_count, SimError};
use super::regime::Regime;
use super::run::{simulate, RunSettings, SimulationReport};
use crate::model::{ModelVariant, PhysicalParams};
use rayon::prelude::*;

/// Most frequencies of one sweep ([`linear_frequencies`], [`sweep()`]).
pub const MAX_FREQUENCIES: usize = 100_000;

/// `n` equally spaced frequencies from `f_min` to `f_max` (Hz), both included
/// (`2 <= n <= MAX_FREQUENCIES`, `0 < f_min < f_max`, finite); `n = 1` gives `[f_min]`.
pub fn linear_frequencies(f_min: f64, f_max: f64, n: usize) -> Result<Vec<f64>, SimError> {
    check_count("n", n as f64, MAX_FREQUENCIES as f64, "too many frequencies for one sweep")?;
    if !(f_min.is_finite() && f_min > 0.0) {
        return Err(SimError::InvalidSetting { name: "f_min", value: f_min, reason: "must be finite and > 0" });
    }
    if n == 0 {
        return Err(SimError::InvalidSetting { name: "n", value: 0.0, reason: "must be >= 1" });
    }
    if n == 1 {
        return Ok(vec![f_min]);
    }
    if !(f_max.is_finite() && f_max > f_min) {
        return Err(SimError::InvalidSetting { name: "f_max", value: f_max, reason: "must be finite and > f_min" });
    }
    Ok((0..n).map(|i| f_min + (f_max - f_min) * i as f64 / (n - 1) as f64).collect())
}

/// A regime change between two frequencies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transition {
    /// Regime below.
    pub from: Regime,
    /// Regime above.
    pub to: Regime,
    /// Final bracket `(f_lo, f_hi)` (Hz), `f_hi - f_lo <= tol`.
    pub bracket: (f64, f64),
    /// Its midpoint (Hz): the transition frequency.
    pub f_hz: f64,
}

/// The result of [`sweep`].
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    /// One report per frequency, in the given order.
    pub points: Vec<SimulationReport>,
    /// Regime changes between neighbouring frequencies (in increasing frequency), refined by bisection.
    pub transitions: Vec<Transition>,
}

/// Simulate every frequency (in parallel, rayon), then refine each regime
/// change between neighbours (sorted by frequency) by bisection to `tol_hz`.
///
/// Bisection assumes one change inside each bracket; the regime near a
/// bifurcation converges slowly, so the located frequency is as good as the
/// run's `max_time` allows (see `docs/simulation.md`).
///
/// Errors: no frequencies or more than [`MAX_FREQUENCIES`], a bad `tol_hz`,
/// and the first error of [`simulate`] (settings and a too costly run are
/// refused before any integration).
pub fn sweep(
    physical: &PhysicalParams,
    variant: ModelVariant,
    freqs_hz: &[f64],
    settings: &RunSettings,
    tol_hz: f64,
) -> Result<Sweep, SimError> {
    sweep_with_progress(physical, variant, freqs_hz, settings, tol_hz, &|_, _| {})
}

/// [`sweep()`] calling `progress(0, total)` once the up-front checks have
/// passed, then `progress(done, total)` after each simulated frequency (from
/// the worker threads, in completion order).
pub fn sweep_with_progress(
    physical: &PhysicalParams,
    variant: ModelVariant,
    freqs_hz: &[f64],
    settings: &RunSettings,
    tol_hz: f64,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Sweep, SimError> {
    if freqs_hz.is_empty() {
        return Err(SimError::InvalidSetting { name: "freqs_hz", value: 0.0, reason: "needs at least one frequency" });
    }
    check_count("freqs_hz.len()", freqs_hz.len() as f64, MAX_FREQUENCIES as f64, "too many frequencies for one sweep")?;
    super::error::check_positive("tol_hz", tol_hz)?;
    settings.validate()?;
    // the cheap up-front checks of every frequency before any integration
    for &f in freqs_hz {
        super::run::check_cost(physical, f, variant, settings)?;
    }
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = freqs_hz.len();
    progress(0, total);
    let points: Vec<SimulationReport> = freqs_hz
        .par_iter()
        .map(|&f| {
            let r = simulate(physical, f, variant, settings);
            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, total);
            r
        })
        .collect::<Result<_, _>>()?;
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].f_hz.total_cmp(&points[b].f_hz));
    let brackets: Vec<(f64, Regime, f64, Regime)> = order
        .windows(2)
        .filter(|w| points[w[0]].regime != points[w[1]].regime)
        .map(|w| (freqs_hz[w[0]], points[w[0]].regime, freqs_hz[w[1]], points[w[1]].regime))
        .collect();
    let transitions = brackets
        .par_iter()
        .map(|&(lo, rl, hi, rh)| bisect_impl(physical, variant, ((lo, rl), (hi, rh)), settings, tol_hz, false))
        .collect::<Result<_, _>>()?;
    Ok(Sweep { points, transitions })
}

/// Bisection on the regime between `lo = (f, regime)` and `hi = (f, regime)`
/// (different regimes) down to a bracket of width `tol_hz`.
///
/// Both ends are simulated first: an end whose regime is not the one given
/// is a [`SimError::BracketMismatch`] (a bracket that does not bracket).
pub fn bisect(
    physical: &PhysicalParams,
    variant: ModelVariant,
    lo: (f64, Regime),
    hi: (f64, Regime),
    settings: &RunSettings,
    tol_hz: f64,
) -> Result<Transition, SimError> {
    bisect_impl(physical, variant, (lo, hi), settings, tol_hz, true)
}

/// [`bisect`]; `verify`: simulate both ends first (false when the caller just did).
fn bisect_impl(physical: &PhysicalParams, variant: ModelVariant, ends: ((f64, Regime), (f64, Regime)), settings: &RunSettings, tol_hz: f64, verify: bool) -> Result<Transition, SimError> {
    super::error::check_positive("tol_hz", tol_hz)?;
    let ((mut a, ra), (mut b, rb)) = ends;
    if ra == rb {
        return Err(SimError::InvalidSetting { name: "bracket", value: a, reason: "both ends have the same regime" });
    }
    if !(a.is_finite() && b.is_finite()) {
        return Err(SimError::InvalidSetting { name: "bracket", value: if a.is_finite() { b } else { a }, reason: "bracket ends must be finite" });
    }
    if verify {
        for (f, claimed) in [ends.0, ends.1] {
            let found = simulate(physical, f, variant, settings)?.regime;
            if found != claimed {
                return Err(SimError::BracketMismatch { f_hz: f, claimed, found });
            }
        }
    }
    let mut guard = 0;
    while (b - a).abs() > tol_hz && guard < 60 {
        let m = 0.5 * (a + b);
        let r = simulate(physical, m, variant, settings)?.regime;
        if r == ra {
            a = m;
        } else {
            b = m;
        }
        guard += 1;
    }
    Ok(Transition { from: ra, to: rb, bracket: (a, b), f_hz: 0.5 * (a + b) })
}

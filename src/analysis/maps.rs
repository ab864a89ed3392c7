//! The paper's design maps: swimming speed and pitch on the stable
//! synchronous (helical) branch over the field frequency `f` and one design
//! parameter (`eta`, `h` or `k`), their region boundaries as continued
//! curves, and the design optimum.
//!
//! * **Grid values.** At each `(f, y)` the parameters are
//!   [`PhysicalParams`] with `y` set ([`MapAxis::set`]); the synchronous
//!   states at `omega = 2 pi f t_m` are the closed forms of
//!   [`crate::branches::helical_at`] (`h = 0`: exact in `delta`; `h != 0`:
//!   the roots of the conic scalar equation), and a state is stable when the
//!   Jacobian of the rotating-frame field, taken in an exponential chart
//!   centred at it ([`Swimmer::regular_linearization`], exact dual numbers),
//!   has no eigenvalue with positive real part (Routh–Hurwitz count of its
//!   characteristic polynomial). The cell holds `|V_z|` (um/s) and
//!   `|Delta z|` (um per field turn) of the stable state (for `h = 0` the
//!   twin swimming towards `+z`), or nothing (grey) where no stable synchronous state exists.
//! * **Boundaries** are curves of [`super::curves`]: `omega_0` (the
//!   tumbling-to-helical pitchfork) and the step-out, continued in two
//!   parameters, and for `h > 0` the folds of the conic families; each is
//!   mapped to Hz by the same `t_m` (which depends only on the head and `b`,
//!   so it is the same at every `eta`, `h`, `k`).
//! * **Optimum** ([`design_optimum`]): the maximum of `|V_z|` (or the pitch)
//!   in `omega` at each `y` is the stationary point `dq/d delta = 0` of the
//!   closed-form branch ([`crate::branches::helical_optimum`], an exact
//!   derivative), i.e. the curve `omega_v(y)` of folds of `V_z` in `omega`;
//!   the best point on it maximises `q_max(y)` (golden section in `ln y`), or
//!   is the end of the stable range.

use super::curves::{conic_fold_curves, omega0_curve, step_out_curve, CurveParam, SwimmerCurve, SwimmerCurveSettings};
use super::error::AnalysisError;
use super::helical::{characteristic_polynomial, routh_unstable};
use crate::branches::{golden_section, helical_at, helical_components, helical_optimum, helical_states_in, BranchKind, BranchPoint, Quantity, Twin};
use crate::model::chart::euler_zxz;
use crate::model::{ExpChart, ModelVariant, Params, PhysicalParams, Swimmer, Units};
use nalgebra::Vector4;
use rayon::prelude::*;

/// The design parameter on a map's vertical axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MapAxis {
    /// Tail-to-head length ratio `eta = l_2 / l_1` (the tail's length
    /// changes, its radius and the head stay: spheroid drag of the new tail).
    Eta,
    /// Axial field component `h` (over the rotating amplitude `b`).
    H,
    /// Joint stiffness `k` (N m per rad).
    K,
}

impl MapAxis {
    /// `"eta"`, `"h"` or `"k"`.
    pub fn name(self) -> &'static str {
        match self {
            MapAxis::Eta => "eta",
            MapAxis::H => "h",
            MapAxis::K => "k",
        }
    }

    /// The axis caption with units.
    pub fn label(self) -> &'static str {
        match self {
            MapAxis::Eta => "η = l₂ / l₁",
            MapAxis::H => "h (axial field / b)",
            MapAxis::K => "k (10⁻¹⁷ N m)",
        }
    }

    /// The factor from SI to the plotted unit (`k` in `1e-17 N m`).
    pub fn plot_scale(self) -> f64 {
        match self {
            MapAxis::K => 1e17,
            _ => 1.0,
        }
    }

    /// The value of the parameter in `pp`.
    pub fn of(self, pp: &PhysicalParams) -> f64 {
        match self {
            MapAxis::Eta => pp.l2 / pp.l1,
            MapAxis::H => pp.h,
            MapAxis::K => pp.k,
        }
    }

    /// `pp` with the parameter set to `v` (`eta`: `l_2 = eta l_1`).
    pub fn set(self, pp: &PhysicalParams, v: f64) -> PhysicalParams {
        let mut q = *pp;
        match self {
            MapAxis::Eta => q.l2 = v * pp.l1,
            MapAxis::H => q.h = v,
            MapAxis::K => q.k = v,
        }
        q
    }

    /// `v` is in the map's domain: `eta > 0` with a tail longer than its
    /// diameter, `h >= 0` finite, `k > 0` finite.
    pub fn admits(self, pp: &PhysicalParams, v: f64) -> bool {
        v.is_finite()
            && match self {
                MapAxis::Eta => v > 0.0 && v * pp.l1 > 2.0 * pp.radius2,
                MapAxis::H => v >= 0.0,
                MapAxis::K => v > 0.0,
            }
    }
}

/// Settings of one design map.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSettings {
    /// The vertical axis.
    pub axis: MapAxis,
    /// Frequency range `(f_min, f_max)` in Hz, `0 < f_min < f_max`.
    pub f_hz: (f64, f64),
    /// Range of the parameter `(min, max)`, `min < max`, both in its domain.
    pub y: (f64, f64),
    /// Grid points per axis (`>= 2`).
    pub n: usize,
    /// Model variant.
    pub variant: ModelVariant,
}

impl MapSettings {
    /// The paper's ranges at `n` points per axis: `f` in 0.25–20 Hz and
    /// `eta` in 0.25–3, `h` in 0–1, `k` in 1–8 × 1e-17 N m.
    pub fn paper(axis: MapAxis, n: usize, variant: ModelVariant) -> Self {
        let y = match axis {
            MapAxis::Eta => (0.25, 3.0),
            MapAxis::H => (0.0, 1.0),
            MapAxis::K => (1e-17, 8e-17),
        };
        MapSettings { axis, f_hz: (0.25, 20.0), y, n, variant }
    }

    /// Errors: `f_min >= f_max` or not positive and finite, a `y` bound
    /// outside the domain ([`MapAxis::admits`]) or `min >= max`, `n < 2`.
    pub fn validate(&self, pp: &PhysicalParams) -> Result<(), AnalysisError> {
        let (f0, f1) = self.f_hz;
        if !(f0.is_finite() && f1.is_finite() && f0 > 0.0 && f0 < f1) {
            return Err(AnalysisError::InvalidSettings { field: "f", reason: "need finite 0 < f_min < f_max (Hz)" });
        }
        let (y0, y1) = self.y;
        if !(self.axis.admits(pp, y0) && self.axis.admits(pp, y1)) {
            return Err(AnalysisError::InvalidSettings { field: "y", reason: "a bound of the parameter is outside its domain (eta > 2 r_2 / l_1, h >= 0, k > 0)" });
        }
        if y0 >= y1 {
            return Err(AnalysisError::InvalidSettings { field: "y", reason: "need min < max" });
        }
        if self.n < 2 || self.n > 2000 {
            return Err(AnalysisError::InvalidSettings { field: "n", reason: "need 2 <= n <= 2000 grid points per axis" });
        }
        Ok(())
    }

    /// The grid's frequencies (Hz) and parameter values, uniform.
    pub fn grid(&self) -> (Vec<f64>, Vec<f64>) {
        let lin = |(a, b): (f64, f64)| (0..self.n).map(|i| a + (b - a) * i as f64 / (self.n - 1) as f64).collect::<Vec<_>>();
        (lin(self.f_hz), lin(self.y))
    }
}

/// The stable synchronous state at one grid point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapCell {
    /// The branch (for `h = 0` the twin swimming towards `+z`).
    pub kind: BranchKind,
    /// The state.
    pub point: BranchPoint,
    /// `|V_z|` in um/s.
    pub speed_um_s: f64,
    /// `|Delta z|` in um per field turn.
    pub pitch_um: f64,
}

impl MapCell {
    /// `{index+}` or `{index-}` by swimming direction (docs/conventions.md).
    pub fn branch_name(&self) -> String {
        match self.kind {
            BranchKind::Helical { index, .. } => format!("{{{index}{}}}", if self.point.vz > 0.0 { "+" } else { "-" }),
            k => k.name(),
        }
    }

    /// The cell's value of `q` (um/s or um).
    pub fn value(&self, q: Quantity) -> f64 {
        match q {
            Quantity::Speed => self.speed_um_s,
            Quantity::Pitch => self.pitch_um,
        }
    }
}

/// A region boundary drawn on a map: `(f_hz, y)` along a continued curve.
#[derive(Debug, Clone, PartialEq)]
pub struct MapBoundary {
    /// `"omega0"`, `"step-out"` or `"conic fold"`.
    pub name: &'static str,
    /// `"pitchfork"`, `"hopf"` or `"fold"`.
    pub kind: &'static str,
    /// Points `(f in Hz, y in SI)`.
    pub points: Vec<(f64, f64)>,
}

/// One design map's grid (both quantities) and boundaries.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignMap {
    /// The settings.
    pub settings: MapSettings,
    /// Frequencies (Hz) of the grid columns.
    pub f_hz: Vec<f64>,
    /// Parameter values of the grid rows.
    pub y: Vec<f64>,
    /// `cells[j * f_hz.len() + i]` at `(f_hz[i], y[j])`; `None`: no stable synchronous state.
    pub cells: Vec<Option<MapCell>>,
    /// The boundaries that could be continued in the map's window.
    pub boundaries: Vec<MapBoundary>,
    /// Why a boundary is missing (e.g. no step-out in this model).
    pub notes: Vec<String>,
}

impl DesignMap {
    /// The values of `q` in grid order (`None`: empty cell).
    pub fn values(&self, q: Quantity) -> Vec<Option<f64>> {
        self.cells.iter().map(|c| c.map(|c| c.value(q))).collect()
    }
}

/// Whether the equilibrium `p` of `sw` is linearly stable: no eigenvalue of
/// the exact Jacobian in a chart centred at it has a positive real part
/// (Routh–Hurwitz sign count).
pub fn is_stable(sw: &Swimmer, p: &BranchPoint) -> Result<bool, AnalysisError> {
    let chart = ExpChart::new(euler_zxz(p.qa[0], p.qa[1], p.qa[2]));
    let (_, j, _) = sw.regular_linearization(&chart, &Vector4::new(0.0, 0.0, 0.0, p.delta), p.omega)?;
    Ok(routh_unstable(&characteristic_polynomial(&j)) == 0)
}

/// Every helical state of `sw` at its own `omega`, both twins: for `h = 0`
/// all roots `delta` of the scalar equation `omega^2 P^2 + K^2 - 1 = 0` in
/// each existence component (a component folds in `omega`, so it can hold
/// several), states from the closed forms; for `h != 0` the conic roots of
/// [`helical_at`].
pub fn synchronous_states(sw: &Swimmer) -> Result<Vec<(BranchKind, BranchPoint)>, AnalysisError> {
    if sw.params().h != 0.0 {
        return Ok(helical_at(sw, sw.params().omega)?);
    }
    Ok(helical_states_in(sw, sw.params().omega, &helical_components(sw)?)?)
}

/// The stable synchronous state of `sw` at its own `omega`, if any: the
/// first (lowest branch index) that swims towards `+z`, else (for `h != 0`,
/// where the twins differ) the first stable one.
pub fn stable_synchronous(sw: &Swimmer) -> Result<Option<(BranchKind, BranchPoint)>, AnalysisError> {
    pick_stable(sw, synchronous_states(sw)?)
}

fn pick_stable(sw: &Swimmer, states: Vec<(BranchKind, BranchPoint)>) -> Result<Option<(BranchKind, BranchPoint)>, AnalysisError> {
    let mut first = None;
    for (kind, p) in states {
        if (p.vz > 0.0 || first.is_none()) && is_stable(sw, &p)? {
            if p.vz > 0.0 {
                return Ok(Some((kind, p)));
            }
            first = Some((kind, p));
        }
    }
    Ok(first)
}

/// The map cell at `(f_hz, y)`: the stable synchronous state of
/// `axis.set(pp, y)` at `f_hz`, in physical units.
pub fn map_cell(pp: &PhysicalParams, variant: ModelVariant, axis: MapAxis, y: f64, f_hz: f64) -> Result<Option<MapCell>, AnalysisError> {
    Ok(map_row(pp, variant, axis, y, &[f_hz])?.pop().flatten())
}

/// The cells `(f, y)` for every `f` of `f_hz` (one scan of the existence
/// components for the row at `h = 0`).
fn map_row(pp: &PhysicalParams, variant: ModelVariant, axis: MapAxis, y: f64, f_hz: &[f64]) -> Result<Vec<Option<MapCell>>, AnalysisError> {
    let q = axis.set(pp, y);
    let units = q.units()?;
    let planar = q.h == 0.0;
    let comps = if planar { helical_components(&Swimmer::new(q.to_params(1.0)?, variant)?)? } else { Vec::new() };
    f_hz.iter()
        .map(|&f| {
            let sw = Swimmer::new(q.to_params(f)?, variant)?;
            let states = if planar { helical_states_in(&sw, sw.params().omega, &comps)? } else { helical_at(&sw, sw.params().omega)? };
            Ok(pick_stable(&sw, states)?.map(|(kind, point)| MapCell { kind, point, speed_um_s: units.um_per_s(point.vz.abs()), pitch_um: units.um(point.pitch.abs()) }))
        })
        .collect()
}

/// The design map of `settings` around the physical parameters `pp`: the
/// grid (in parallel) and the boundaries ([`map_boundaries`]).
pub fn design_map(pp: &PhysicalParams, settings: &MapSettings) -> Result<DesignMap, AnalysisError> {
    settings.validate(pp)?;
    let (fs, ys) = settings.grid();
    let rows = ys.par_iter().map(|&y| map_row(pp, settings.variant, settings.axis, y, &fs)).collect::<Result<Vec<_>, _>>()?;
    let cells: Vec<Option<MapCell>> = rows.into_iter().flatten().collect();
    let (boundaries, notes) = map_boundaries(pp, settings);
    Ok(DesignMap { settings: settings.clone(), f_hz: fs, y: ys, cells, boundaries, notes })
}

/// The dimensionless swimmer of `pp` at the map parameter `y` (`omega = 1`).
fn swimmer_at(pp: &PhysicalParams, variant: ModelVariant, axis: MapAxis, y: f64) -> Result<Swimmer, AnalysisError> {
    Ok(Swimmer::new(axis.set(pp, y).to_params(1.0)?, variant)?)
}

fn to_hz(units: &Units, c: &SwimmerCurve, y_of: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    c.points.iter().map(|p| (units.hz(p.omega), y_of(p.value))).collect()
}

/// The boundaries of a map as continued curves, in `(f in Hz, y)`:
///
/// * `k`: `omega_0(alpha)` and the step-out curve in `alpha` (`alpha = k / (b m)`);
/// * `h`: the step-out curve in `h` and, for `h > 0`, the conic fold curves
///   (which replace `omega_0`), continued from `h = max(y_min, 0.02)`;
/// * `eta` (tail length, spheroid drag): the step-out curve in `eta` with
///   the tail's spheroid drag in the dual scalar ([`CurveParam::EtaSpheroid`]),
///   started at the nominal `eta` (clamped into the range), and `omega_0`
///   of the closed form ([`crate::branches::omega_0`]) at each of `4 n`
///   values of `eta` (exact at each, not a grid contour).
///
/// A curve that cannot be started (no step-out in the model, no fold in
/// range) is left out, with a note saying why.
pub fn map_boundaries(pp: &PhysicalParams, settings: &MapSettings) -> (Vec<MapBoundary>, Vec<String>) {
    let mut out = Vec::new();
    let mut notes = Vec::new();
    let Ok(units) = pp.units() else {
        return (out, vec!["invalid physical parameters".into()]);
    };
    let (y0, y1) = settings.y;
    let v = settings.variant;
    let wmax = units.omega(settings.f_hz.1) * 1.5;
    let mut push = |r: Result<Vec<MapBoundary>, AnalysisError>, what: &str| match r {
        Ok(b) => out.extend(b),
        Err(e) => notes.push(format!("{what}: {e}")),
    };
    match settings.axis {
        MapAxis::K => {
            let bm = pp.b * pp.moment();
            let (a0, a1) = (y0 / bm, y1 / bm);
            let r = (|| {
                let sw = swimmer_at(pp, v, MapAxis::K, pp.k.clamp(y0, y1))?;
                let mut s = SwimmerCurveSettings::new(a0, a1);
                s.omega_max = wmax;
                let c = omega0_curve(&sw, &s)?;
                Ok(vec![MapBoundary { name: "omega0", kind: "pitchfork", points: to_hz(&units, &c, |a| a * bm) }])
            })();
            push(r, "omega0");
            let r = (|| {
                let sw = swimmer_at(pp, v, MapAxis::K, pp.k.clamp(y0, y1))?;
                let mut s = SwimmerCurveSettings::new(a0, a1);
                s.omega_max = wmax;
                let c = step_out_curve(&sw, (pp.k.clamp(y0, y1)) / bm, &s)?;
                let kind = c.points.first().map_or("fold", |p| p.kind);
                Ok(vec![MapBoundary { name: "step-out", kind, points: to_hz(&units, &c, |a| a * bm) }])
            })();
            push(r, "step-out");
        }
        MapAxis::H => {
            let r = (|| {
                let sw = swimmer_at(pp, v, MapAxis::H, 0.0)?;
                let mut s = SwimmerCurveSettings::for_param(CurveParam::H, y0, y1);
                s.omega_max = wmax;
                let c = step_out_curve(&sw, y0, &s)?;
                let kind = c.points.first().map_or("fold", |p| p.kind);
                Ok(vec![MapBoundary { name: "step-out", kind, points: to_hz(&units, &c, |h| h) }])
            })();
            push(r, "step-out");
            let r = (|| {
                let from = y0.max(0.02);
                if from >= y1 {
                    return Ok(Vec::new());
                }
                let sw = swimmer_at(pp, v, MapAxis::H, from)?;
                let mut s = SwimmerCurveSettings::for_param(CurveParam::H, from, y1);
                s.omega_max = wmax;
                let cs = conic_fold_curves(&sw, &super::ConicSettings::default(), &s)?;
                Ok(cs.iter().map(|c| MapBoundary { name: "conic fold", kind: "fold", points: to_hz(&units, c, |h| h) }).collect())
            })();
            push(r, "conic folds");
            if y0 == 0.0 {
                if let Ok(j) = swimmer_at(pp, v, MapAxis::H, 0.0).and_then(|sw| Ok(crate::branches::omega_0(&sw)?)) {
                    out.push(MapBoundary { name: "omega0", kind: "pitchfork", points: vec![(units.hz(j.omega), 0.0)] });
                }
            }
        }
        MapAxis::Eta => {
            let m = 4 * settings.n.max(8);
            let pts: Vec<(f64, f64)> = (0..=m)
                .filter_map(|i| {
                    let e = y0 + (y1 - y0) * i as f64 / m as f64;
                    let sw = swimmer_at(pp, v, MapAxis::Eta, e).ok()?;
                    let j = crate::branches::omega_0(&sw).ok()?;
                    Some((units.hz(j.omega), e))
                })
                .collect();
            if pts.is_empty() {
                notes.push("omega0: no junction with tumbling in the eta range".into());
            } else {
                out.push(MapBoundary { name: "omega0", kind: "pitchfork", points: pts });
            }
            let r = (|| -> Result<MapBoundary, AnalysisError> {
                let start = (pp.l2 / pp.l1).clamp(y0, y1);
                let sw = swimmer_at(pp, v, MapAxis::Eta, start)?;
                let mut s = SwimmerCurveSettings::for_param(CurveParam::EtaSpheroid(*pp), y0, y1);
                s.omega_max = wmax;
                let c = step_out_curve(&sw, start, &s)?;
                let kind = c.points.first().map_or("fold", |p| p.kind);
                Ok(MapBoundary { name: "step-out", kind, points: to_hz(&units, &c, |e| e) })
            })();
            match r {
                Ok(b) => out.push(b),
                Err(e) => notes.push(format!("step-out: {e}")),
            }
        }
    }
    (out, notes)
}

/// The dimensionless map: the paper's simplified swimmer
/// ([`Params::slender`], `h = 0`) at joint stiffness `alpha` over
/// `(omega, eta)`, with `omega_0(eta)` and the step-out curve continued in
/// `eta` ([`CurveParam::Eta`]). Values `|t_m V_z / l_1|` and `|Delta z / l_1|`.
#[derive(Debug, Clone, PartialEq)]
pub struct DimensionlessMap {
    /// Frequencies `omega` of the grid columns.
    pub omega: Vec<f64>,
    /// `eta` of the grid rows.
    pub eta: Vec<f64>,
    /// `(|V_z|, |Delta z|)` per cell (grid order as in [`DesignMap`]).
    pub cells: Vec<Option<(f64, f64)>>,
    /// Boundaries `(omega, eta)`.
    pub boundaries: Vec<MapBoundary>,
    /// Missing boundaries, and why.
    pub notes: Vec<String>,
}

/// The dimensionless design map over `omega` in `omega_range` and `eta` in
/// `eta_range`, `n` points per axis (see [`DimensionlessMap`]).
pub fn dimensionless_map(alpha: f64, variant: ModelVariant, omega_range: (f64, f64), eta_range: (f64, f64), n: usize) -> Result<DimensionlessMap, AnalysisError> {
    let ok = |(a, b): (f64, f64)| a.is_finite() && b.is_finite() && a > 0.0 && a < b;
    if !(ok(omega_range) && ok(eta_range) && n >= 2 && alpha > 0.0) {
        return Err(AnalysisError::InvalidSettings { field: "range", reason: "need 0 < min < max for omega and eta, n >= 2, alpha > 0" });
    }
    let lin = |(a, b): (f64, f64)| (0..n).map(|i| a + (b - a) * i as f64 / (n - 1) as f64).collect::<Vec<_>>();
    let (ws, es) = (lin(omega_range), lin(eta_range));
    let rows = es
        .par_iter()
        .map(|&e| {
            let comps = helical_components(&Swimmer::new(Params::slender(alpha, 1.0, e, 0.0)?, variant)?)?;
            ws.iter()
                .map(|&w| {
                    let sw = Swimmer::new(Params::slender(alpha, w, e, 0.0)?, variant)?;
                    Ok(pick_stable(&sw, helical_states_in(&sw, sw.params().omega, &comps)?)?.map(|(_, p)| (p.vz.abs(), p.pitch.abs())))
                })
                .collect::<Result<Vec<_>, AnalysisError>>()
        })
        .collect::<Result<Vec<_>, AnalysisError>>()?;
    let cells: Vec<Option<(f64, f64)>> = rows.into_iter().flatten().collect();
    let mut boundaries = Vec::new();
    let mut notes = Vec::new();
    let sw = Swimmer::new(Params::slender(alpha, 1.0, 1.0, 0.0)?, variant)?;
    let mut s = SwimmerCurveSettings::for_param(CurveParam::Eta, eta_range.0, eta_range.1);
    s.omega_max = 1.5 * omega_range.1;
    match omega0_curve(&sw, &s) {
        Ok(c) => boundaries.push(MapBoundary { name: "omega0", kind: "pitchfork", points: c.points.iter().map(|p| (p.omega, p.value)).collect() }),
        Err(e) => notes.push(format!("omega0: {e}")),
    }
    let start = 1.0f64.clamp(eta_range.0, eta_range.1);
    match step_out_curve(&sw, start, &s) {
        Ok(c) => boundaries.push(MapBoundary { name: "step-out", kind: c.points.first().map_or("fold", |p| p.kind), points: c.points.iter().map(|p| (p.omega, p.value)).collect() }),
        Err(e) => notes.push(format!("step-out: {e}")),
    }
    Ok(DimensionlessMap { omega: ws, eta: es, cells, boundaries, notes })
}

/// One point of the optimum curve `omega_v(y)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimumPoint {
    /// The parameter (SI).
    pub y: f64,
    /// The optimal frequency `omega_v` (or `omega_z` for the pitch), dimensionless.
    pub omega: f64,
    /// The same in Hz.
    pub f_hz: f64,
    /// The maximum in physical units (um/s or um).
    pub value: f64,
    /// The state there is stable.
    pub stable: bool,
}

/// The design optimum over `(f, y)`.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignOptimum {
    /// What is maximised.
    pub quantity: Quantity,
    /// The parameter.
    pub axis: MapAxis,
    /// The curve of maxima in `omega` along `y` (ascending `y`).
    pub curve: Vec<OptimumPoint>,
    /// The best stable point on it.
    pub best: OptimumPoint,
    /// The best point is interior (`d q_max / d y = 0`); `false`: at an end
    /// of the stable part of the range.
    pub interior: bool,
}

/// The maximum of `q` in `omega` on the branch `{1}` at `y` (`h = 0`),
/// the stationary point of the closed form, and its stability.
pub fn optimum_at(pp: &PhysicalParams, variant: ModelVariant, axis: MapAxis, q: Quantity, y: f64) -> Result<OptimumPoint, AnalysisError> {
    let p = axis.set(pp, y);
    let units = p.units()?;
    let sw = swimmer_at(pp, variant, axis, y)?;
    let o = helical_optimum(&sw, 1, Twin::Minus, q)?;
    let at = Swimmer::new(sw.params().with_omega(o.omega), variant)?;
    let stable = is_stable(&at, &o.point)?;
    let value = match q {
        Quantity::Speed => units.um_per_s(o.value),
        Quantity::Pitch => units.um(o.value),
    };
    Ok(OptimumPoint { y, omega: o.omega, f_hz: units.hz(o.omega), value, stable })
}

/// The fastest (or longest-pitch) stable swimmer over `(f, y)` for
/// `y` in `y_range` (`eta` or `k`; `h = 0`): the curve of maxima in `omega`
/// at `n` values of `y` ([`optimum_at`]), and its best stable point,
/// refined by golden section in `y` between the neighbours of the best
/// sample (to a relative width `1e-10`), or the end of the stable part.
pub fn design_optimum(pp: &PhysicalParams, variant: ModelVariant, axis: MapAxis, q: Quantity, y_range: (f64, f64), n: usize) -> Result<DesignOptimum, AnalysisError> {
    if axis == MapAxis::H {
        return Err(AnalysisError::InvalidSettings { field: "axis", reason: "the optimum curve is computed on the closed-form branch (h = 0): eta or k" });
    }
    let (y0, y1) = y_range;
    if !(axis.admits(pp, y0) && axis.admits(pp, y1) && y0 < y1 && n >= 3) {
        return Err(AnalysisError::InvalidSettings { field: "y", reason: "need min < max in the domain and n >= 3" });
    }
    let ys: Vec<f64> = (0..n).map(|i| y0 * (y1 / y0).powf(i as f64 / (n - 1) as f64)).collect();
    let curve: Vec<OptimumPoint> = ys.par_iter().filter_map(|&y| optimum_at(pp, variant, axis, q, y).ok()).collect();
    let (ib, _) = curve
        .iter()
        .enumerate()
        .filter(|(_, p)| p.stable)
        .max_by(|a, b| a.1.value.total_cmp(&b.1.value))
        .ok_or(AnalysisError::InvalidSettings { field: "y", reason: "no stable optimum in the range" })?;
    let interior = ib > 0 && ib + 1 < curve.len() && curve[ib - 1].stable && curve[ib + 1].stable;
    if !interior {
        return Ok(DesignOptimum { quantity: q, axis, best: curve[ib], curve, interior: false });
    }
    let f = |ly: f64| optimum_at(pp, variant, axis, q, ly.exp()).map(|p| if p.stable { p.value } else { f64::NEG_INFINITY }).unwrap_or(f64::NEG_INFINITY);
    let ly = golden_section(f, curve[ib - 1].y.ln(), curve[ib + 1].y.ln(), 1e-10);
    let best = optimum_at(pp, variant, axis, q, ly.exp())?;
    Ok(DesignOptimum { quantity: q, axis, best, curve, interior: true })
}

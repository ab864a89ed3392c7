//! The paper's design maps as figures ([`crate::analysis::maps`]): speed and
//! pitch on the stable synchronous branch over `(f, eta)`, `(f, h)`,
//! `(f, k)` in physical units at the paper's nominal parameters, the same
//! over `(omega, eta)` in dimensionless units, each with its region
//! boundaries as continued curves; and the two line plots, speed and pitch
//! against `eta` at a fixed frequency (stable branch only).

use std::path::{Path, PathBuf};

use super::ReportError;
use crate::analysis::{design_map, dimensionless_map, map_cell, DesignMap, DimensionlessMap, MapAxis, MapBoundary, MapSettings};
use crate::branches::Quantity;
use crate::model::{ModelVariant, PhysicalParams};
use crate::plot::{Chart, Color, Heatmap, LineStyle, Series};

/// Grid points per axis of the maps written by `paper`.
pub const PAPER_MAP_N: usize = 40;

/// The fixed frequency (Hz) of the two line plots over `eta`.
pub const LINE_F_HZ: f64 = 5.0;

/// The stems [`build_maps`] writes (each `.svg` and `.png`).
pub fn map_stems() -> Vec<String> {
    let mut v = Vec::new();
    for axis in ["eta", "h", "k", "eta_dimensionless"] {
        for q in ["speed", "pitch"] {
            v.push(format!("map_{q}_{axis}"));
        }
    }
    v.push("line_speed_eta".into());
    v.push("line_pitch_eta".into());
    v
}

fn q_name(q: Quantity) -> &'static str {
    match q {
        Quantity::Speed => "speed",
        Quantity::Pitch => "pitch",
    }
}

fn boundary_series(b: &MapBoundary, k: usize, y_scale: f64) -> Series {
    let pts: Vec<(f64, f64)> = b.points.iter().map(|&(x, y)| (x, y * y_scale)).collect();
    let label = match b.name {
        "omega0" => "ω₀ (tumbling ↔ helical)".to_string(),
        "step-out" => format!("step-out ({})", b.kind),
        other => format!("{other} {}", k + 1),
    };
    let color = match b.name {
        "omega0" => Color::Rgb(0, 0, 0),
        "step-out" => Color::Rgb(230, 60, 40),
        _ => Color::Rgb(255, 150, 0),
    };
    let s = Series::new(label, pts).color(color).width(3);
    if b.kind == "fold" && b.name != "step-out" {
        s.style(LineStyle::Dashed)
    } else {
        s
    }
}

/// One physical map as a colour map: `q` in um/s or um over `(f, y)`.
pub fn map_heatmap(m: &DesignMap, q: Quantity, model: &str) -> Heatmap {
    let axis = m.settings.axis;
    let sc = axis.plot_scale();
    let (title, unit) = match q {
        Quantity::Speed => ("Swimming speed |V_z|", "|V_z| (µm/s)"),
        Quantity::Pitch => ("Pitch |Δz| per field turn", "|Δz| (µm)"),
    };
    let h = Heatmap::new(format!("{title} over (f, {}) — {model}", axis.name()), "f (Hz)", axis.label(), unit, m.f_hz.clone(), m.y.iter().map(|y| y * sc).collect()).with_values(m.values(q));
    add_boundaries(h, &m.boundaries, sc)
}

/// The boundaries with at least two points as lines; curves of one name are
/// numbered from 1.
fn add_boundaries(mut h: Heatmap, bs: &[MapBoundary], y_scale: f64) -> Heatmap {
    for (i, b) in bs.iter().enumerate().filter(|(_, b)| b.points.len() >= 2) {
        let k = bs[..i].iter().filter(|o| o.name == b.name && o.points.len() >= 2).count();
        h = h.with_line(boundary_series(b, k, y_scale));
    }
    h
}

/// The dimensionless map as a colour map: `|t_m V_z / l_1|` or `|Delta z / l_1|` over `(omega, eta)`.
pub fn dimensionless_heatmap(d: &DimensionlessMap, q: Quantity, alpha: f64, model: &str) -> Heatmap {
    let (title, unit) = match q {
        Quantity::Speed => ("Speed |t_m V_z / l₁|", "|t_m V_z / l₁|"),
        Quantity::Pitch => ("Pitch |Δz / l₁|", "|Δz / l₁|"),
    };
    let vals = d.cells.iter().map(|c| c.map(|(v, p)| if q == Quantity::Speed { v } else { p })).collect();
    let h = Heatmap::new(format!("{title}, slender links, α = {alpha:.3} — {model}"), "ω = Ω t_m", "η = l₂ / l₁", unit, d.omega.clone(), d.eta.clone()).with_values(vals);
    add_boundaries(h, &d.boundaries, 1.0)
}

/// `q` against `eta` at `f_hz` on the stable synchronous branch (gaps where
/// there is none), `n` values of `eta` in `eta_range`.
pub fn eta_line_chart(pp: &PhysicalParams, variant: ModelVariant, f_hz: f64, q: Quantity, eta_range: (f64, f64), n: usize) -> Result<Chart, ReportError> {
    let mut pts = Vec::with_capacity(n);
    for i in 0..n {
        let e = eta_range.0 + (eta_range.1 - eta_range.0) * i as f64 / (n - 1) as f64;
        let v = map_cell(pp, variant, MapAxis::Eta, e, f_hz)?.map_or(f64::NAN, |c| c.value(q));
        pts.push((e, v));
    }
    let (title, y) = match q {
        Quantity::Speed => ("Swimming speed against η", "|V_z| (µm/s)"),
        Quantity::Pitch => ("Pitch against η", "|Δz| (µm)"),
    };
    Ok(Chart::new(format!("{title} at f = {f_hz} Hz — {}", variant.name()), "η = l₂ / l₁", y).with_series(Series::new("stable synchronous branch", pts)))
}

/// A figure of [`build_maps`].
#[derive(Debug, Clone)]
pub enum MapDrawing {
    /// A colour map.
    Map(Heatmap),
    /// A line chart.
    Line(Chart),
}

impl MapDrawing {
    /// Writes `dir/stem.svg` and `dir/stem.png`.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, ReportError> {
        Ok(match self {
            MapDrawing::Map(h) => h.save(dir, stem)?,
            MapDrawing::Line(c) => c.save(dir, stem)?,
        })
    }
}

/// The eight maps and two line plots of the paper for `variant` at the
/// nominal parameters, `n` grid points per axis, in the order of [`map_stems`].
pub fn build_maps(variant: ModelVariant, n: usize) -> Result<Vec<(String, MapDrawing)>, ReportError> {
    let pp = PhysicalParams::paper_nominal();
    let model = variant.name();
    let mut out = Vec::new();
    for axis in [MapAxis::Eta, MapAxis::H, MapAxis::K] {
        let m = design_map(&pp, &MapSettings::paper(axis, n, variant))?;
        for q in [Quantity::Speed, Quantity::Pitch] {
            out.push((format!("map_{}_{}", q_name(q), axis.name()), MapDrawing::Map(map_heatmap(&m, q, model))));
        }
    }
    let alpha = pp.alpha();
    let d = dimensionless_map(alpha, variant, (0.25, 40.0), (0.25, 3.0), n)?;
    for q in [Quantity::Speed, Quantity::Pitch] {
        out.push((format!("map_{}_eta_dimensionless", q_name(q)), MapDrawing::Map(dimensionless_heatmap(&d, q, alpha, model))));
    }
    for q in [Quantity::Speed, Quantity::Pitch] {
        out.push((format!("line_{}_eta", q_name(q)), MapDrawing::Line(eta_line_chart(&pp, variant, LINE_F_HZ, q, (0.25, 3.0), 4 * n)?)));
    }
    Ok(out)
}

/// Writes every figure of [`build_maps`] to `dir`.
pub fn write_maps(dir: &Path, variant: ModelVariant, n: usize) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    for (stem, d) in build_maps(variant, n)? {
        files.extend(d.save(dir, &stem)?);
    }
    Ok(files)
}

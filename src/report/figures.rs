//! The paper's figures, built from analysis results and closed forms and
//! drawn with [`crate::plot`] (SVG + PNG each).
//!
//! Per model variant `<v>` (`first-principles`, `paper-printed`), for the
//! paper's simplified model at the nominal `alpha` unless stated:
//!
//! | file stem | paper figure | content |
//! | --- | --- | --- |
//! | `delta_stab_<v>` | DeltaStab | `delta` vs `omega` (log axis): continued tumbling and helical branches, stable solid, unstable dashed, closed forms dotted; `omega_0`, step-out and located bifurcations marked |
//! | `vz_<v>` | Vz | `V_z` vs `omega` (nondimensional) and vs `f` (um/s vs Hz, nominal physical set), `omega_v` marked |
//! | `dz_<v>` | Dz | pitch `Delta z` per field turn, same two panels, `omega_z` marked |
//! | `cone_<v>` | Cone | cone angles `gamma_1`, `gamma_2` of head and tail on helical branch `{1+}` |
//! | `sol_eta_<v>` | SolEta | `delta` vs `omega` for `eta` = 0.5, 0.8, 1, 1.5, 2, 3 (closed forms; stability not computed) |
//! | `delta_conic02_<v>`, `delta_conic1_<v>` | DeltaCOnic02, DeltaCOnic1 | `delta` vs `omega` for `h = 0.2`, `h = 1`: families continued by [`crate::analysis::conic_diagram`] with stability, conic closed forms dotted (closed forms only, "no stability", if the continuation fails) |
//! | `dz01_<v>`, `dz00_<v>` | DZ01, DZ00 | pitch vs `omega` for `h = 0.1` and `h = 0`, same sources |
//!
//! and, for both variants in one chart, `w_to_del_planar` (Fig. WtoDelPlanar):
//! `omega / alpha = delta / r_dz(delta)` on planar tumbling.

use super::summary::{physical_swimmer, simplified_swimmer, PhysicalSummary, Resolution, Summary};
use super::ReportError;
use crate::analysis::{SwimmerBranch, SwimmerPoint};
use crate::branches::{self, Branch, BranchKind, Twin};
use crate::continuation::BifurcationKind;
use crate::model::{ModelVariant, Params, Swimmer};
use crate::plot::{Chart, Color, Figure, LegendPosition, Marker, MarkerShape, Series};
use std::path::{Path, PathBuf};

/// `eta` values of Fig. SolEta.
pub const ETA_FAMILY: [f64; 6] = [0.5, 0.8, 1.0, 1.5, 2.0, 3.0];

/// Axis caption of the dimensionless frequency.
const OMEGA: &str = "ω = Ω t_m";

/// Points of one curve, `(x, y)`; NaN marks a gap.
pub type Polyline = Vec<(f64, f64)>;

/// Split `(x, y, stable)` samples into a stable and an unstable polyline
/// (NaN gaps elsewhere). Each segment is drawn exactly once, in the style of
/// its first point: the segment from a stable to an unstable point is solid,
/// from an unstable to a stable point dashed, so the curve is continuous.
pub fn split_by_stability(pts: &[(f64, f64, bool)]) -> (Polyline, Polyline) {
    let gap = (f64::NAN, f64::NAN);
    let mut st = Vec::with_capacity(pts.len());
    let mut un = Vec::with_capacity(pts.len());
    for (i, &(x, y, s)) in pts.iter().enumerate() {
        let prev = i.checked_sub(1).map(|j| pts[j].2);
        st.push(if s || prev == Some(true) { (x, y) } else { gap });
        un.push(if !s || prev == Some(false) {
            (x, y)
        } else {
            gap
        });
    }
    let drawable = |v: &Vec<(f64, f64)>| v.iter().any(|p| p.0.is_finite() && p.1.is_finite());
    (
        if drawable(&st) { st } else { Vec::new() },
        if drawable(&un) { un } else { Vec::new() },
    )
}

fn finite_any(v: &[(f64, f64)], log_x: bool) -> bool {
    v.iter()
        .any(|p| p.0.is_finite() && p.1.is_finite() && (!log_x || p.0 > 0.0))
}

/// Add `pts` to `chart` as a stable (solid) and an unstable (dashed) series of colour `c`.
fn add_stability_series(
    mut chart: Chart,
    label: &str,
    pts: &[(f64, f64, bool)],
    c: usize,
) -> Chart {
    let (st, un) = split_by_stability(pts);
    if finite_any(&st, chart.log_x) {
        chart = chart.with_series(
            // later branches thinner: mirror twins share delta and stay visible
            Series::new(format!("{label}, stable"), st)
                .color(Color::Palette(c))
                .width(4 - c.min(2) as u32),
        );
    }
    if finite_any(&un, chart.log_x) {
        chart = chart.with_series(
            Series::new(format!("{label}, unstable"), un)
                .dashed()
                .color(Color::Palette(c))
                .width(2),
        );
    }
    chart
}

fn add_series(chart: Chart, s: Series) -> Chart {
    if finite_any(&s.points, chart.log_x) {
        chart.with_series(s)
    } else {
        chart
    }
}

fn bif_markers(mut chart: Chart, b: &SwimmerBranch, y: fn(&SwimmerPoint) -> f64) -> Chart {
    for bf in &b.bifurcations {
        let (shape, legend, text) = match bf.kind {
            BifurcationKind::BranchPoint => (MarkerShape::Square, "branch point", "BP"),
            BifurcationKind::Fold => (MarkerShape::Triangle, "fold", "LP"),
            BifurcationKind::Hopf => (MarkerShape::Cross, "Hopf", "H"),
        };
        let (x, yv) = (bf.point.omega, y(&bf.point));
        if x.is_finite() && yv.is_finite() && (!chart.log_x || x > 0.0) {
            chart = chart.with_marker(
                Marker::new(x, yv)
                    .shape(shape)
                    .legend(legend)
                    .label(text)
                    .size(6),
            );
        }
    }
    chart
}

fn branch_pts(b: &SwimmerBranch, y: fn(&SwimmerPoint) -> f64) -> Vec<(f64, f64, bool)> {
    b.points
        .iter()
        .map(|p| (p.omega, y(p), p.stable()))
        .collect()
}

/// The continued branches of a summary: `(label, branch)` with tumbling
/// first, then each helical branch of the diagram.
pub fn continued_branches(s: &Summary) -> Vec<(String, &SwimmerBranch)> {
    let mut out = Vec::new();
    if let Some(d) = &s.diagram {
        out.push(("tumbling".to_string(), &d.tumbling));
        for h in &d.helical {
            out.push((
                format!("helical {}", if h.twin > 0 { "+" } else { "−" }),
                &h.branch,
            ));
        }
    }
    out
}

/// Closed-form helical branch `{1 twin}` (`h = 0`), points in `delta` order
/// (so that a fold in `omega` is drawn as the curve it is).
fn closed_helical(sw: &Swimmer, twin: Twin, n: usize) -> Option<Branch> {
    let mut b = branches::helical_branch_by_delta(sw, 1, twin, n).ok()?;
    b.points.sort_by(|a, c| a.delta.total_cmp(&c.delta));
    Some(b)
}

/// Closed-form planar tumbling as `(omega, delta)`: `omega = tumbling_omega(delta)`
/// on a geometric grid of joint angles up to the end of existence
/// ([`branches::tumbling_existence`]), restricted to `omega <= omega_max`.
fn closed_tumbling(sw: &Swimmer, omega_max: f64, n: usize) -> Vec<(f64, f64)> {
    let Ok((_, d_max)) = branches::tumbling_existence(sw) else {
        return Vec::new();
    };
    let n = n.max(10);
    let d_min = 1e-3f64;
    (0..=n)
        .map(|i| d_min * (d_max / d_min).powf(i as f64 / n as f64))
        .filter_map(|d| branches::tumbling_omega(sw, d).ok().map(|w| (w, d)))
        .filter(|(w, _)| *w <= omega_max)
        .collect()
}

fn log_grid_range(s: &Summary) -> (f64, f64) {
    (0.05, s.search_limit.max(1.0))
}

/// Fig. DeltaStab: `delta` vs `omega` with stability.
pub fn delta_stab(s: &Summary) -> Chart {
    let (x0, x1) = log_grid_range(s);
    let title = format!(
        "Joint angle of synchronous states — {}, α = {:.3}",
        s.model.name(),
        s.alpha
    );
    let mut c = Chart::new(title, format!("{OMEGA} (log scale)"), "joint angle δ (rad)")
        .log_x(true)
        .x_range(x0, x1)
        .legend(LegendPosition::UpperRight)
        .size(1100, 720);
    let d_max = continued_branches(s)
        .iter()
        .flat_map(|(_, b)| b.points.iter().map(|p| p.delta))
        .chain(s.delta_at_omega_0)
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    if d_max > 0.0 {
        c = c.y_range(0.0, 1.5 * d_max);
    }
    for (i, (label, b)) in continued_branches(s).into_iter().enumerate() {
        c = add_stability_series(c, label.as_str(), &branch_pts(b, |p| p.delta), i % 6);
        c = bif_markers(c, b, |p| p.delta);
    }
    special_markers(c, s)
}

fn special_markers(mut c: Chart, s: &Summary) -> Chart {
    if let (Some(w), Some(d)) = (s.omega_0, s.delta_at_omega_0) {
        c = c.with_marker(
            Marker::new(w, d)
                .shape(MarkerShape::Circle)
                .label("ω₀")
                .legend(format!("ω₀ = {w:.3} (continuation)"))
                .size(7)
                .color(Color::Palette(6)),
        );
    }
    if let Some(so) = &s.step_out {
        c = c.with_marker(
            Marker::new(so.omega, so.delta)
                .shape(MarkerShape::Triangle)
                .label("ωs")
                .legend(format!("step-out ({}) ω = {:.3}", so.kind, so.omega))
                .size(8)
                .color(Color::Palette(1)),
        );
    }
    c
}

fn quantity_chart(s: &Summary, sw: &Swimmer, res: &Resolution, which: Quantity2) -> Chart {
    let (ylabel, title) = match which {
        Quantity2::Vz => ("speed t_m V_z / l₁", "Swimming speed"),
        Quantity2::Pitch => ("pitch Δz / l₁ per field turn", "Pitch"),
    };
    let y: fn(&SwimmerPoint) -> f64 = match which {
        Quantity2::Vz => |p| p.vz.abs(),
        Quantity2::Pitch => |p| p.pitch.abs(),
    };
    let xmax = axis_max(s);
    let mut c = Chart::new(
        format!("{title} (simplified model, α = {:.3})", s.alpha),
        OMEGA,
        ylabel,
    )
    .x_range(0.0, xmax)
    .legend(LegendPosition::UpperRight);
    if let Some(so) = &s.step_out {
        if so.omega < xmax {
            c = c.with_band(
                crate::plot::Band::new(so.omega, xmax)
                    .label(format!("beyond step-out (ω = {:.2})", so.omega)),
            );
        }
    }
    if let Some(h) = closed_helical(sw, Twin::Plus, res.samples) {
        let pts = h
            .points
            .iter()
            .filter(|p| p.omega <= xmax * 1.2)
            .map(|p| {
                (
                    p.omega,
                    match which {
                        Quantity2::Vz => p.vz.abs(),
                        Quantity2::Pitch => p.pitch.abs(),
                    },
                )
            })
            .collect();
        c = add_series(
            c,
            Series::new("helical {1±}, closed form", pts)
                .dotted()
                .color(Color::Rgb(60, 60, 60))
                .width(2),
        );
    }
    for (i, (label, b)) in continued_branches(s).into_iter().enumerate() {
        if label == "tumbling" {
            c = add_stability_series(c, "tumbling (V_z = 0)", &branch_pts(b, y), i % 6);
            continue;
        }
        c = add_stability_series(c, &label, &branch_pts(b, y), i % 6);
    }
    let (w, v, name) = match which {
        Quantity2::Vz => (s.omega_v, s.v_max, "ω_v"),
        Quantity2::Pitch => (s.omega_z, s.pitch_max, "ω_z"),
    };
    if let (Some(w), Some(v)) = (w, v) {
        c = c.with_marker(
            Marker::new(w, v)
                .shape(MarkerShape::Square)
                .label(name)
                .legend(format!("max {v:.4} at {name} = {w:.3}"))
                .size(7)
                .color(Color::Palette(1)),
        );
    }
    if let Some(w0) = s.omega_0 {
        c = c.with_marker(
            Marker::new(w0, 0.0)
                .shape(MarkerShape::Circle)
                .label("ω₀")
                .legend(format!("ω₀ = {w0:.3}"))
                .size(6)
                .color(Color::Palette(6)),
        );
    }
    c
}

/// Largest `omega` shown on linear frequency axes: the step-out if found,
/// else a few times the optimum frequencies (within the search limit).
fn axis_max(s: &Summary) -> f64 {
    let base = s.omega_v.unwrap_or(1.0).max(s.omega_0.unwrap_or(0.0));
    let mut x = 5.0 * base;
    if let Some(so) = &s.step_out {
        // show a nearby step-out, but do not squash the optimum for a far one
        if so.omega < 8.0 * base {
            x = x.max(1.1 * so.omega);
        }
    }
    x.min(s.search_limit.max(1.0))
}

#[derive(Clone, Copy)]
enum Quantity2 {
    Vz,
    Pitch,
}

/// The physical panel of Figs. Vz / Dz: speed (um/s) or pitch (um/cycle) vs `f` (Hz).
fn physical_quantity_chart(
    p: &PhysicalSummary,
    sw: &Swimmer,
    res: &Resolution,
    which: Quantity2,
) -> Chart {
    let u = p.units;
    let s = &p.summary;
    let (ylabel, title) = match which {
        Quantity2::Vz => ("speed V_z (μm/s)", "Speed, nominal physical parameters"),
        Quantity2::Pitch => (
            "pitch Δz (μm per cycle)",
            "Pitch, nominal physical parameters",
        ),
    };
    let conv = move |pt: &SwimmerPoint| match which {
        Quantity2::Vz => u.um_per_s(pt.vz.abs()),
        Quantity2::Pitch => u.um(pt.pitch.abs()),
    };
    let claim_f = match which {
        Quantity2::Vz => super::paper::claims::F_V_HZ,
        Quantity2::Pitch => super::paper::claims::F_Z_HZ,
    };
    let fmax = u.hz(axis_max(s)).max(1.15 * claim_f);
    let mut c = Chart::new(
        format!("{title} ({})", s.model.name()),
        "field frequency f (Hz)",
        ylabel,
    )
    .x_range(0.0, fmax);
    if let Some(f) = p.step_out_hz() {
        if f < fmax {
            c = c.with_band(
                crate::plot::Band::new(f, fmax).label(format!("beyond step-out ({:.1} Hz)", f)),
            );
        }
    }
    if let Some(h) = closed_helical(sw, Twin::Plus, res.samples) {
        let pts = h
            .points
            .iter()
            .filter(|q| q.omega <= axis_max(s) * 1.2)
            .map(|q| {
                (
                    u.hz(q.omega),
                    match which {
                        Quantity2::Vz => u.um_per_s(q.vz.abs()),
                        Quantity2::Pitch => u.um(q.pitch.abs()),
                    },
                )
            })
            .collect();
        c = add_series(
            c,
            Series::new("helical {1±}, closed form", pts)
                .dotted()
                .color(Color::Rgb(60, 60, 60))
                .width(2),
        );
    }
    for (i, (label, b)) in continued_branches(s).into_iter().enumerate() {
        if label == "tumbling" {
            continue;
        }
        let pts: Vec<(f64, f64, bool)> = b
            .points
            .iter()
            .map(|q| (u.hz(q.omega), conv(q), q.stable()))
            .collect();
        c = add_stability_series(c, &label, &pts, i % 6);
    }
    let claim = match which {
        Quantity2::Vz => (
            super::paper::claims::F_V_HZ,
            super::paper::claims::V_MAX_UM_S,
        ),
        Quantity2::Pitch => (
            super::paper::claims::F_Z_HZ,
            super::paper::claims::PITCH_MAX_UM,
        ),
    };
    let ours = match which {
        Quantity2::Vz => (p.f_v_hz(), p.v_max_um_s()),
        Quantity2::Pitch => (p.f_z_hz(), p.pitch_max_um()),
    };
    if let (Some(f), Some(v)) = ours {
        c = c.with_marker(
            Marker::new(f, v)
                .shape(MarkerShape::Square)
                .legend(format!("max {v:.3} at {f:.2} Hz"))
                .size(7)
                .color(Color::Palette(1)),
        );
    }
    // room above the data for the legend, the paper's point included
    let ymax = ours.1.unwrap_or(0.0).max(claim.1);
    if ymax.is_finite() && ymax > 0.0 {
        c = c.y_range(-0.04 * ymax, 1.5 * ymax);
    }
    c.legend(LegendPosition::UpperLeft).with_marker(
        Marker::new(claim.0, claim.1)
            .shape(MarkerShape::Cross)
            .legend(format!("paper: {} at {} Hz", claim.1, claim.0))
            .size(8)
            .color(Color::Palette(3)),
    )
}

/// Fig. Cone: cone angles of head and tail on the helical branch.
pub fn cone(s: &Summary, sw: &Swimmer, res: &Resolution) -> Chart {
    let xmax = axis_max(s);
    let mut c = Chart::new(
        format!(
            "Cone angles on helical branch {{1+}} — {} model",
            s.model.name()
        ),
        OMEGA,
        "cone angle (deg)",
    )
    .x_range(0.0, xmax)
    .legend(LegendPosition::UpperRight);
    let deg = 180.0 / std::f64::consts::PI;
    if let Some(h) = closed_helical(sw, Twin::Plus, res.samples) {
        let f = |g: fn(&branches::BranchPoint) -> f64| -> Vec<(f64, f64)> {
            h.points
                .iter()
                .filter(|p| p.omega <= xmax * 1.2)
                .map(|p| (p.omega, g(p) * deg))
                .collect()
        };
        c = add_series(
            c,
            Series::new("γ₁ head, closed form", f(|p| p.gamma1))
                .dotted()
                .color(Color::Palette(0))
                .width(2),
        );
        c = add_series(
            c,
            Series::new("γ₂ tail, closed form", f(|p| p.gamma2))
                .dotted()
                .color(Color::Palette(1))
                .width(2),
        );
    }
    if let Some(b) = s.stable_helical.as_ref() {
        let g1: Vec<(f64, f64, bool)> = b
            .points
            .iter()
            .map(|p| (p.omega, p.gamma1 * deg, p.stable()))
            .collect();
        let g2: Vec<(f64, f64, bool)> = b
            .points
            .iter()
            .map(|p| (p.omega, p.gamma2 * deg, p.stable()))
            .collect();
        c = add_stability_series(c, "γ₁ head", &g1, 0);
        c = add_stability_series(c, "γ₂ tail", &g2, 1);
    }
    if let Some(w0) = s.omega_0 {
        c = c.with_marker(
            Marker::new(w0, 90.0)
                .label("ω₀")
                .legend(format!("ω₀ = {w0:.3} (planar: 90°)"))
                .size(6)
                .color(Color::Palette(6)),
        );
    }
    c
}

/// Fig. WtoDelPlanar: `omega / alpha = delta / r_dz(delta)` on planar
/// tumbling ([`branches::tumbling_omega`]), both variants.
pub fn w_to_del_planar(alpha: f64, n: usize) -> Result<Chart, ReportError> {
    let mut c = Chart::new(
        "Planar tumbling: frequency over stiffness vs joint angle",
        "joint angle δ (rad)",
        "ω / α",
    )
    .legend(LegendPosition::UpperLeft);
    for (i, v) in ModelVariant::ALL.into_iter().enumerate() {
        let sw = simplified_swimmer(alpha, v)?;
        let pts: Vec<(f64, f64)> = (1..n)
            .map(|k| std::f64::consts::PI * k as f64 / n as f64)
            .map(|d| {
                (
                    d,
                    branches::tumbling_omega(&sw, d).map_or(f64::NAN, |w| w / alpha),
                )
            })
            .collect();
        let s = Series::new(v.name(), pts).color(Color::Palette(i)).width(3);
        c = add_series(c, if i == 1 { s.dashed() } else { s });
        if let Ok(j) = branches::omega_0(&sw) {
            c = c.with_marker(
                Marker::new(j.delta, j.omega / alpha)
                    .label("ω₀")
                    .legend(format!("ω₀/α, {}", v.name()))
                    .color(Color::Palette(i))
                    .size(6),
            );
        }
    }
    Ok(c)
}

/// Fig. SolEta: `delta` vs `omega` on tumbling and helical branch `{1+}`
/// for each `eta` of [`ETA_FAMILY`] (closed forms, stability not computed).
pub fn sol_eta(alpha: f64, v: ModelVariant, res: &Resolution) -> Result<Chart, ReportError> {
    let mut c = Chart::new(
        format!(
            "η family, closed forms (no stability) — {}, α = {alpha:.3}",
            v.name()
        ),
        format!("{OMEGA} (log scale)"),
        "joint angle δ (rad)",
    )
    .log_x(true)
    .legend(LegendPosition::UpperRight);
    let mut xmax: f64 = 1.0;
    for (i, &eta) in ETA_FAMILY.iter().enumerate() {
        let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, 0.0)?, v)?;
        if let Some(h) = closed_helical(&sw, Twin::Plus, res.samples) {
            let pts: Vec<(f64, f64)> = h.points.iter().map(|p| (p.omega, p.delta)).collect();
            xmax = xmax.max(pts.iter().map(|p| p.0).fold(0.0, f64::max).min(200.0));
            c = add_series(
                c,
                Series::new(format!("η = {eta}, helical"), pts)
                    .color(Color::Palette(i))
                    .width(3),
            );
        }
        if let Ok(j) = branches::omega_0(&sw) {
            let pts = closed_tumbling(&sw, j.omega, res.samples / 2);
            let ser = if i == 0 {
                Series::new("tumbling (dashed, each η)", pts)
            } else {
                Series::unlabeled(pts)
            };
            c = add_series(c, ser.dashed().color(Color::Palette(i)).width(2));
            c = c.with_marker(
                Marker::new(j.omega, j.delta)
                    .color(Color::Palette(i))
                    .size(5),
            );
        }
    }
    Ok(c.x_range(0.01, xmax.clamp(2.0, 200.0)))
}

/// Helical branches for an axial field `h` (conic closed forms, all
/// branches found in `(omega_start, omega_max)`), both twins.
fn conic_branches(
    alpha: f64,
    h: f64,
    v: ModelVariant,
    omega_max: f64,
    res: &Resolution,
) -> Result<Vec<Branch>, ReportError> {
    let sw = Swimmer::new(Params::slender(alpha, 1.0, 1.0, h)?, v)?;
    Ok(branches::helical_branches(
        &sw,
        (0.05, omega_max),
        res.samples,
    )?)
}

/// The helical families at axial field `h` continued by
/// [`crate::analysis::conic_diagram`] (stability from the eigenvalues),
/// drawn as `delta` (`pitch = false`) or pitch vs `omega`, stable solid,
/// unstable dashed, located bifurcations and step-outs marked; the conic
/// closed forms ([`branches::helical_branches`]) dotted underneath.
/// `None` if the continuation fails or finds no family.
fn conic_continued_chart(
    alpha: f64,
    h: f64,
    v: ModelVariant,
    omega_max: f64,
    res: &Resolution,
    pitch: bool,
) -> Option<Chart> {
    let sw = Swimmer::new(Params::slender(alpha, 1.0, 1.0, h).ok()?, v).ok()?;
    let settings = crate::analysis::ConicSettings {
        omega_start: (0.25 * omega_max).min(2.0),
        omega_min: 0.05,
        omega_max,
        ..Default::default()
    };
    let d = crate::analysis::conic_diagram(&sw, &settings).ok()?;
    if d.families.is_empty() {
        return None;
    }
    let (title, ylabel) = if pitch {
        (
            format!(
                "Pitch at axial field h = {h} — {}, α = {alpha:.3}",
                v.name()
            ),
            "pitch Δz / l₁ per field turn",
        )
    } else {
        (
            format!("Axial field h = {h} — {}, α = {alpha:.3}", v.name()),
            "joint angle δ (rad)",
        )
    };
    let y: fn(&SwimmerPoint) -> f64 = if pitch { |p| p.pitch } else { |p| p.delta };
    let mut c = Chart::new(title, OMEGA, ylabel)
        .x_range(0.0, omega_max)
        .legend(LegendPosition::UpperRight);
    if let Ok(bs) = branches::helical_branches(&sw, (0.05, omega_max), res.samples) {
        for (i, b) in bs.iter().enumerate() {
            let pts = b
                .points
                .iter()
                .map(|p| (p.omega, if pitch { p.pitch } else { p.delta }))
                .collect();
            let ser = if i == 0 {
                Series::new("closed form", pts)
            } else {
                Series::unlabeled(pts)
            };
            c = add_series(c, ser.dotted().color(Color::Rgb(90, 90, 90)).width(2));
        }
    }
    for (i, f) in d.families.iter().enumerate() {
        let label = format!(
            "s = {}, V_z {} 0",
            f.twin.symbol(),
            if f.sense > 0 { ">" } else { "<" }
        );
        c = add_stability_series(c, &label, &branch_pts(&f.branch, y), i % 6);
        c = bif_markers(c, &f.branch, y);
        if let Some(so) = &f.step_out {
            if let Some(w) = so.omega() {
                let yv = f
                    .branch
                    .points
                    .iter()
                    .min_by(|a, b| (a.omega - w).abs().total_cmp(&(b.omega - w).abs()))
                    .map(y);
                if let Some(yv) = yv {
                    c = c.with_marker(
                        Marker::new(w, yv)
                            .shape(MarkerShape::Triangle)
                            .legend(format!("step-out ({})", so.kind()))
                            .size(8)
                            .color(Color::Palette(1)),
                    );
                }
            }
        }
    }
    Some(c)
}

fn kind_label(k: &BranchKind) -> String {
    k.name()
}

/// Figs. DeltaCOnic02 / DeltaCOnic1: `delta` vs `omega` at axial field `h`.
pub fn delta_conic(
    alpha: f64,
    h: f64,
    v: ModelVariant,
    omega_max: f64,
    res: &Resolution,
) -> Result<Chart, ReportError> {
    if let Some(c) = conic_continued_chart(alpha, h, v, omega_max, res, false) {
        return Ok(c);
    }
    let bs = conic_branches(alpha, h, v, omega_max, res)?;
    let c = Chart::new(
        format!(
            "Axial field h = {h}, conic closed form (no stability) — {}",
            v.name()
        ),
        OMEGA,
        "joint angle δ (rad)",
    )
    .x_range(0.0, omega_max)
    .legend(LegendPosition::UpperRight);
    Ok(closed_form_series(c, &bs, omega_max, 1.5, |p| p.delta))
}

/// Closed-form branches `bs` as series of `y(point)` against `omega` (up to
/// `1.2 omega_max`), twin `-` dashed; a note at `(omega_max/2, y_note)` when
/// there is none.
fn closed_form_series(mut c: Chart, bs: &[Branch], omega_max: f64, y_note: f64, y: impl Fn(&branches::BranchPoint) -> f64) -> Chart {
    for (i, b) in bs.iter().enumerate() {
        let pts: Vec<(f64, f64)> = b.points.iter().filter(|p| p.omega <= 1.2 * omega_max).map(|p| (p.omega, y(p))).collect();
        let s = Series::new(kind_label(&b.kind), pts).color(Color::Palette(i)).width(3);
        let minus = matches!(b.kind, BranchKind::Helical { twin: Twin::Minus, .. });
        c = add_series(c, if minus { s.dashed() } else { s });
    }
    if c.series.is_empty() {
        c = c.with_marker(Marker::new(0.5 * omega_max, y_note).label("no helical solution found").size(1));
    }
    c
}

/// Figs. DZ01 / DZ00: pitch vs `omega` at axial field `h` (`h = 0`: closed
/// form of branch `{1+}`; else conic).
pub fn dz_conic(
    alpha: f64,
    h: f64,
    v: ModelVariant,
    omega_max: f64,
    res: &Resolution,
) -> Result<Chart, ReportError> {
    if let Some(c) = conic_continued_chart(alpha, h, v, omega_max, res, true) {
        return Ok(c);
    }
    let c = Chart::new(
        format!(
            "Pitch at h = {h}, closed form (no stability) — {}",
            v.name()
        ),
        OMEGA,
        "pitch Δz / l₁ per field turn",
    )
    .x_range(0.0, omega_max)
    .legend(LegendPosition::UpperRight);
    let bs = if h == 0.0 {
        let sw = simplified_swimmer(alpha, v)?;
        Twin::BOTH
            .into_iter()
            .filter_map(|t| closed_helical(&sw, t, res.samples))
            .collect()
    } else {
        conic_branches(alpha, h, v, omega_max, res)?
    };
    Ok(closed_form_series(c, &bs, omega_max, 0.0, |p| p.pitch))
}

fn save_chart(
    c: &Chart,
    dir: &Path,
    stem: &str,
    files: &mut Vec<PathBuf>,
) -> Result<(), ReportError> {
    files.extend(c.save(dir, stem)?);
    Ok(())
}

/// Every figure stem [`write_all`] writes (each as `.svg` and `.png`).
pub fn figure_stems() -> Vec<String> {
    let mut v = vec!["w_to_del_planar".to_string()];
    for m in ModelVariant::ALL {
        for s in [
            "delta_stab",
            "vz",
            "dz",
            "cone",
            "sol_eta",
            "delta_conic02",
            "delta_conic1",
            "dz01",
            "dz00",
        ] {
            v.push(format!("{s}_{}", m.name()));
        }
    }
    v
}

/// Write every figure (see the module documentation) to `dir`: `simplified`
/// and `physical` hold one summary per variant, in [`ModelVariant::ALL`] order.
pub fn write_all(
    dir: &Path,
    physical: &[PhysicalSummary],
    simplified: &[PhysicalSummary],
    res: &Resolution,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    let alpha = simplified
        .first()
        .map_or(physical.first().map_or(0.4, |p| p.summary.alpha), |p| {
            p.summary.alpha
        });
    progress("[paper] figure w_to_del_planar");
    save_chart(
        &w_to_del_planar(alpha, res.samples)?,
        dir,
        "w_to_del_planar",
        &mut files,
    )?;
    for (ps, ss) in physical.iter().zip(simplified) {
        let v = ss.summary.model;
        let name = v.name();
        let s = &ss.summary;
        let sw = simplified_swimmer(s.alpha, v)?;
        let (psw, _) = physical_swimmer(&ps.physical, v)?;
        progress(&format!(
            "[paper] figures for the {name} model: DeltaStab, Vz, Dz, Cone"
        ));
        save_chart(
            &delta_stab(s),
            dir,
            &format!("delta_stab_{name}"),
            &mut files,
        )?;
        for (q, stem) in [(Quantity2::Vz, "vz"), (Quantity2::Pitch, "dz")] {
            let fig = Figure::new(2)
                .title(format!(
                    "{} — {} model",
                    if stem == "vz" {
                        "Swimming speed V_z"
                    } else {
                        "Pitch Δz per field turn"
                    },
                    name
                ))
                .panel_size(760, 520)
                .with_panel(quantity_chart(s, &sw, res, q))
                .with_panel(physical_quantity_chart(ps, &psw, res, q));
            files.extend(fig.save(dir, &format!("{stem}_{name}"))?);
        }
        save_chart(&cone(s, &sw, res), dir, &format!("cone_{name}"), &mut files)?;
        progress(&format!(
            "[paper] figures for the {name} model: SolEta, conic h = 0.2, h = 1, DZ h = 0.1, h = 0"
        ));
        save_chart(
            &sol_eta(s.alpha, v, res)?,
            dir,
            &format!("sol_eta_{name}"),
            &mut files,
        )?;
        let wmax = 5.0 * s.omega_v.unwrap_or(2.0).max(1.0);
        save_chart(
            &delta_conic(s.alpha, 0.2, v, wmax, res)?,
            dir,
            &format!("delta_conic02_{name}"),
            &mut files,
        )?;
        save_chart(
            &delta_conic(s.alpha, 1.0, v, wmax, res)?,
            dir,
            &format!("delta_conic1_{name}"),
            &mut files,
        )?;
        save_chart(
            &dz_conic(s.alpha, 0.1, v, wmax, res)?,
            dir,
            &format!("dz01_{name}"),
            &mut files,
        )?;
        save_chart(
            &dz_conic(s.alpha, 0.0, v, wmax, res)?,
            dir,
            &format!("dz00_{name}"),
            &mut files,
        )?;
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::split_by_stability;

    #[test]
    fn stability_split_shares_the_change_points() {
        let pts = [
            (0.0, 0.0, true),
            (1.0, 1.0, true),
            (2.0, 2.0, false),
            (3.0, 3.0, false),
            (4.0, 4.0, true),
        ];
        let (st, un) = split_by_stability(&pts);
        assert_eq!(st.len(), 5);
        assert_eq!(un.len(), 5);
        // solid: 0-1, 1-2 (stable to unstable); dashed: 2-3, 3-4 (unstable to stable)
        assert_eq!(&st[..3], &[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]);
        assert!(st[3].0.is_nan());
        assert!(un[0].0.is_nan() && un[1].0.is_nan());
        assert_eq!(&un[2..], &[(2.0, 2.0), (3.0, 3.0), (4.0, 4.0)]);
        let all_stable = [(0.0, 0.0, true), (1.0, 1.0, true)];
        let (st, un) = split_by_stability(&all_stable);
        assert_eq!(st.len(), 2);
        assert!(un.is_empty());
    }
}

//! The paper's figures, built from analysis results and closed forms and
//! drawn with [`crate::plot`] (SVG + PNG each).
//!
//! Per model variant `<v>` (`first-principles`, `paper-printed`), for the
//! paper's simplified model at the nominal `alpha` unless stated:
//!
//! | file stem | paper figure | content |
//! | --- | --- | --- |
//! | `delta_stab_<v>` | DeltaStab | `delta` vs `omega` (log axis): continued tumbling and helical branches, stable solid, unstable dashed; `omega_0`, step-out and located bifurcations marked |
//! | `vz_<v>` | Vz | `|V_z|` vs `omega` (nondimensional) and vs `f` (um/s vs Hz, nominal physical set), `omega_v` marked |
//! | `dz_<v>` | Dz | `|Delta z|` per field turn, same two panels, `omega_z` marked |
//! | `cone_<v>` | Cone | cone angles `gamma_1`, `gamma_2` of head and tail on the stable helical branch `{1+}` (continued and closed form, the same twin), tumbling's 90 deg below `omega_0` |
//! | `sol_eta_<v>` | SolEta | six panels, one per `eta` = 0.5, 0.8, 1, 1.5, 2, 3: `delta` vs `omega`, continued with stability as in DeltaStab |
//! | `delta_conic02_<v>`, `delta_conic1_<v>` | DeltaCOnic02, DeltaCOnic1 | `delta` vs `omega` for `h = 0.2`, `h = 1`: every family continued by [`crate::analysis::conic_diagram`] with stability, conic closed forms dotted |
//! | `dz01_<v>`, `dz00_<v>` | DZ01, DZ00 | speed `t_m V_z / l_1` (signed) vs `omega` for `h = 0.2`, `h = 1`, every family, the largest `|V_z|` of each marked |
//! | `pitch_conic01_<v>`, `pitch_conic00_<v>` | (extra) | pitch `Delta z / l_1` vs `omega` for `h = 0.1` and `h = 0` |
//! | `beta_e_planar_<v>` | BetaEsol | phase `beta_e` of both planar tumbling states vs `omega`, with stability ([`super::planar`]) |
//! | `tumbling_eigen_<v>` | BetaEEigl | `max Re lambda` of both planar tumbling states vs `omega` |
//!
//! and, for both variants in one chart, `w_to_del_planar` (Fig. WtoDelPlanar):
//! `omega / alpha = delta / r_dz(delta)` on planar tumbling; `a3_homotopy`
//! (extra, [`a3_homotopy_chart`]): the printed model's Hopf step-out
//! continued through the `a_3` homotopy towards first principles, `omega`
//! against `t`, with the one-parameter engine's Hopf points at fixed `t`
//! and `omega_s(1) / sqrt(t)` overlaid; `cycle_fold` (extra,
//! [`super::cycle_fold`]): the printed model's Hopf curve `omega_s(alpha)`
//! with its generalised Hopf points and the fold-of-cycles curve from the
//! lower one over `alpha` in `[0.2, alpha_GH]`; then the
//! asynchronous regime's figures at the nominal physical parameters
//! ([`super::asynchronous`]: `vz_regimes`, `series_4hz`, `series_20hz`,
//! `series_40hz`, `orbit_20hz`).
//!
//! Twins are labelled by swimming direction everywhere: `+` swims towards
//! `+z` (mean `V_z > 0`), `-` towards `-z` ([`swim_symbol`]). At `h = 0`
//! the twins are mirror images with the same `delta`, `|V_z|` and cone
//! angles; their curves coincide, which the legends say.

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
pub(crate) fn add_stability_series(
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
        chart = bif_marker(chart, bf.kind, bf.point.omega, y(&bf.point));
    }
    chart
}

/// A located bifurcation of `kind` at `(x, y)`: square "BP", triangle "LP", cross "H".
fn bif_marker(chart: Chart, kind: BifurcationKind, x: f64, y: f64) -> Chart {
    let (shape, legend, text) = match kind {
        BifurcationKind::BranchPoint => (MarkerShape::Square, "branch point", "BP"),
        BifurcationKind::Fold => (MarkerShape::Triangle, "fold", "LP"),
        BifurcationKind::Hopf => (MarkerShape::Cross, "Hopf", "H"),
    };
    let same = |m: &Marker| {
        m.label.as_deref() == Some(text) && (m.x - x).abs() <= 1e-6 * (1.0 + x.abs()) && (m.y - y).abs() <= 1e-6 * (1.0 + y.abs())
    };
    // the families of a conic diagram share their junction: mark it once
    if chart.markers.iter().any(same) {
        chart
    } else if x.is_finite() && y.is_finite() && (!chart.log_x || x > 0.0) {
        chart.with_marker(Marker::new(x, y).shape(shape).legend(legend).label(text).size(6))
    } else {
        chart
    }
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
        if let Some(t2) = &d.tumbling_2 {
            out.push(("tumbling T2".to_string(), t2));
        }
        let both = d.helical.iter().any(|h| h.twin > 0) && d.helical.iter().any(|h| h.twin < 0);
        for h in &d.helical {
            let from = if h.from_tumbling == 2 { ", from T2" } else { "" };
            let label = if h.twin > 0 {
                format!("helical + (V_z > 0{from})")
            } else if both {
                format!("helical − (V_z < 0{from}; mirror of +, coincides)")
            } else {
                format!("helical − (V_z < 0{from})")
            };
            out.push((label, &h.branch));
        }
    }
    out
}

/// The branches drawn in a chart where mirror twins coincide (`delta`,
/// `|V_z|`, `|Delta z|` at `h = 0`): [`continued_branches`] with the `-`
/// twin left out when a `+` twin is present, the `+` twin labelled as both.
fn drawn_branches(s: &Summary) -> Vec<(String, &SwimmerBranch)> {
    let all = continued_branches(s);
    let both = all.iter().any(|(l, _)| l.starts_with("helical +")) && all.iter().any(|(l, _)| l.starts_with("helical −"));
    all.into_iter()
        .filter(|(l, _)| !(both && l.starts_with("helical −")))
        .map(|(l, b)| {
            if both && l.starts_with("helical +") {
                let from = if l.contains("from T2") { "from T2, " } else { "" };
                (format!("helical ± ({from}mirror twins coincide)"), b)
            } else {
                (l, b)
            }
        })
        .collect()
}

/// The user-facing twin symbol of a helical state: `"+"` if it swims towards
/// `+z` (`V_z > 0`), `"-"` otherwise. The internal mirror sign `s_psi`
/// ([`Twin`]) is never shown: at `h = 0` the twin `s_psi = +1` swims towards `-z`.
pub fn swim_symbol(vz: f64) -> &'static str {
    if vz > 0.0 {
        "+"
    } else {
        "-"
    }
}

/// Median `V_z` of a closed-form branch (its swimming direction).
fn median_vz(b: &Branch) -> f64 {
    let mut v: Vec<f64> = b.points.iter().map(|p| p.vz).filter(|v| v.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// `{index sign}` of a closed-form branch with the user-facing sign
/// ([`swim_symbol`] of its median `V_z`); other kinds by [`BranchKind::name`].
pub fn user_label(b: &Branch) -> String {
    match b.kind {
        BranchKind::Helical { index, .. } => format!("{{{index}{}}}", swim_symbol(median_vz(b))),
        ref k => k.name(),
    }
}

/// Closed-form helical branch `{1 +}` or `{1 -}` (`h = 0`) by swimming
/// direction: the mirror twin whose `V_z` has the sign of `sign`.
fn closed_helical_swimming(sw: &Swimmer, sign: f64, n: usize) -> Option<Branch> {
    Twin::BOTH
        .into_iter()
        .filter_map(|t| closed_helical(sw, t, n))
        .find(|b| median_vz(b) * sign > 0.0)
}

/// Closed-form helical branch `{1 twin}` (`h = 0`), points in `delta` order
/// (so that a fold in `omega` is drawn as the curve it is).
fn closed_helical(sw: &Swimmer, twin: Twin, n: usize) -> Option<Branch> {
    let mut b = branches::helical_branch_by_delta(sw, 1, twin, n).ok()?;
    b.points.sort_by(|a, c| a.delta.total_cmp(&c.delta));
    Some(b)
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
    let d_max = drawn_branches(s)
        .iter()
        .flat_map(|(_, b)| b.points.iter().map(|p| p.delta))
        .chain(s.delta_at_omega_0)
        .filter(|d| d.is_finite())
        .fold(0.0, f64::max);
    if d_max > 0.0 {
        c = c.y_range(0.0, 1.5 * d_max);
    }
    for (i, (label, b)) in drawn_branches(s).into_iter().enumerate() {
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
        Quantity2::Vz => ("speed |t_m V_z| / l₁ (both twins)", "Swimming speed"),
        Quantity2::Pitch => ("pitch |Δz| / l₁ per field turn (both twins)", "Pitch"),
    };
    let y: fn(&SwimmerPoint) -> f64 = match which {
        Quantity2::Vz => |p| p.vz.abs(),
        Quantity2::Pitch => |p| p.pitch.abs(),
    };
    let xmax = axis_max(s);
    let model = if sw.params().is_paper_simplified() { "simplified model" } else { "slender links" };
    let mut c = Chart::new(
        format!("{title} ({model}, α = {:.3})", s.alpha),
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
    if let Some(h) = closed_helical_swimming(sw, 1.0, res.samples) {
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
            Series::new("helical {1±}, closed form (twins coincide)", pts)
                .dotted()
                .color(Color::Rgb(60, 60, 60))
                .width(2),
        );
    }
    for (i, (label, b)) in drawn_branches(s).into_iter().enumerate() {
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

/// The points of `b` to draw in a mirror-blind panel (`|V_z|`, `|Delta z|`
/// at `h = 0`): a closed branch (fold, `delta = 0`, mirror state) is cut at
/// its first `delta = 0`, since at `h = 0` the rest is the mirror image of the
/// part drawn (same `|V_z|`, pitch and stability) and would retrace it.
fn once_round(b: &SwimmerBranch) -> &[SwimmerPoint] {
    let p = &b.points;
    if !b.closed {
        return p;
    }
    match p.windows(2).position(|w| w[0].delta * w[1].delta <= 0.0) {
        // keep the point nearer delta = 0
        Some(i) => &p[..if p[i + 1].delta.abs() < p[i].delta.abs() { i + 2 } else { i + 1 }],
        None => p,
    }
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
        Quantity2::Vz => ("speed |V_z| (μm/s)", "Speed, nominal physical parameters"),
        Quantity2::Pitch => (
            "pitch |Δz| (μm per cycle)",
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
    if let Some(h) = closed_helical_swimming(sw, 1.0, res.samples) {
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
            Series::new("helical {1±}, closed form (twins coincide)", pts)
                .dotted()
                .color(Color::Rgb(60, 60, 60))
                .width(2),
        );
    }
    for (i, (label, b)) in drawn_branches(s).into_iter().enumerate() {
        if label == "tumbling" {
            continue;
        }
        let pts: Vec<(f64, f64, bool)> = once_round(b)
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

/// Fig. Cone: cone angles of head and tail on the stable helical branch
/// `{1-}` (continued, and its closed form: the same twin), and tumbling's
/// `gamma_1 = gamma_2 = 90 deg` below `omega_0` (its stable continued points
/// and the branch point). The `-` twin is drawn
/// because its cone angles decrease from 90 deg as in the paper's figure
/// (the paper's `{1+}` is this twin, see docs/conventions.md); the mirror
/// twin `{1+}` has `180 deg - gamma`.
pub fn cone(s: &Summary, sw: &Swimmer, res: &Resolution) -> Chart {
    let xmax = axis_max(s);
    let minus = s
        .diagram
        .as_ref()
        .and_then(|d| d.helical.iter().find(|h| h.twin < 0))
        .map(|h| &h.branch);
    let branch = minus.or(s.stable_helical.as_ref());
    let sign = branch
        .and_then(|b| b.points.get(b.points.len() / 2))
        .map_or(-1.0, |p| if p.vz > 0.0 { 1.0 } else { -1.0 });
    let mut c = Chart::new(
        format!(
            "Cone angles on the stable helical branch {{1{}}} — {} model",
            swim_symbol(sign),
            s.model.name()
        ),
        OMEGA,
        format!("cone angle (deg); twin {{1{}}}: 180° − γ", swim_symbol(-sign)),
    )
    .x_range(0.0, xmax)
    .legend(LegendPosition::UpperRight);
    let deg = 180.0 / std::f64::consts::PI;
    if let Some(h) = closed_helical_swimming(sw, sign, res.samples) {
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
    if let Some(d) = &s.diagram {
        let w0 = s.omega_0.unwrap_or(f64::INFINITY);
        // the stable tumbling points, up to the located branch point omega_0
        // where the helical branch leaves them (the end of the curve whatever
        // the continuation's step)
        let t: Vec<(f64, f64, bool)> = d
            .tumbling
            .points
            .iter()
            .filter(|p| p.omega < w0 && p.stable())
            .chain(d.omega_0.as_ref().map(|b| &b.point))
            .map(|p| (p.omega, p.gamma1 * deg, true))
            .collect();
        c = add_stability_series(c, "tumbling, γ₁ = γ₂ = 90°", &t, 2);
    }
    if let Some(b) = branch {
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
                .legend(format!("ω₀ = {w0:.3}"))
                .size(6)
                .color(Color::Palette(6)),
        );
    }
    c.y_range(0.0, 100.0)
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

/// Values of `t` at which [`a3_homotopy_chart`] marks the one-parameter Hopf points.
pub const A3_CHECKS: [f64; 8] = [1.0, 0.75, 0.5, 0.25, 0.1, 0.05, 0.02, 0.01];

/// The `a_3` homotopy ([`crate::analysis::a3_homotopy`]) of the paper's
/// simplified swimmer at `alpha`: the Hopf step-out `omega_s(t)` continued
/// from the printed model (`t = 1`) towards first principles (`t -> 0`, cut
/// at `omega = 500`), `t` on a log axis; as independent checks the Hopf points
/// the one-parameter engine finds at each fixed `t` of [`A3_CHECKS`]
/// ([`crate::analysis::a3_one_parameter_hopf`]) and the limit law
/// `omega_s(1) / sqrt(t)` (dashed).
pub fn a3_homotopy_chart(alpha: f64) -> Result<Chart, ReportError> {
    let sw = simplified_swimmer(alpha, ModelVariant::PaperPrinted)?;
    let curve = crate::analysis::a3_homotopy(&sw, &[], 500.0)?;
    let checks = crate::analysis::a3_one_parameter_hopf(&sw, &A3_CHECKS)?;
    let w1 = checks[0].omega;
    let pts: Vec<(f64, f64)> = curve.points.iter().map(|p| (p.value, p.omega)).collect();
    let t_min = pts.iter().map(|p| p.0).fold(1.0, f64::min);
    let law: Vec<(f64, f64)> = (0..=40).map(|k| t_min.powf(1.0 - k as f64 / 40.0)).map(|t| (t, w1 / t.sqrt())).collect();
    let mut c = Chart::new(
        format!("Hopf step-out, a₃ printed → first principles, α = {alpha:.4}"),
        "homotopy parameter t (a₃ = (1 − t) a₃ᶠᵖ + t a₃ᵖʳⁱⁿᵗᵉᵈ)",
        "ω of the Hopf point",
    )
    .log_x(true)
    .legend(LegendPosition::UpperRight)
    .with_series(Series::new("continued Hopf curve", pts).color(Color::Palette(0)).width(3))
    .with_series(Series::new("ω_s(1) / √t", law).color(Color::Palette(1)).dashed());
    for h in &checks {
        let m = Marker::new(h.t, h.omega).shape(MarkerShape::Square).color(Color::Palette(2)).size(6);
        c = c.with_marker(m.legend("one-parameter engine at fixed t"));
    }
    Ok(c)
}

/// Fig. SolEta: one panel per `eta` of [`ETA_FAMILY`], each the
/// DeltaStab chart ([`delta_stab`]) of that `eta`: tumbling and helical
/// branches continued from `omega_0` with stability. `summaries` holds one
/// [`Summary`] per `eta`, in order (see [`sol_eta_summaries`]).
pub fn sol_eta(summaries: &[Summary], v: ModelVariant) -> Figure {
    let mut f = Figure::new(3)
        .title(format!(
            "Joint angle for six tail lengths η = l₂/l₁ — {}, α = {:.3}",
            v.name(),
            summaries.first().map_or(f64::NAN, |s| s.alpha)
        ))
        .panel_size(700, 500);
    for s in summaries {
        let mut c = delta_stab(s);
        c.title = format!("η = {}", s.eta);
        f = f.with_panel(c);
    }
    f
}

/// The summaries (continued diagrams) of Fig. SolEta: the simplified model
/// at `alpha` for each `eta` of [`ETA_FAMILY`], continued up to
/// `omega_max = 30`.
pub fn sol_eta_summaries(alpha: f64, v: ModelVariant, res: &Resolution) -> Result<Vec<Summary>, ReportError> {
    let mut r = res.clone();
    r.diagram.omega_max = r.diagram.omega_max.min(30.0);
    ETA_FAMILY
        .iter()
        .map(|&eta| {
            let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, 0.0)?, v)?;
            super::summary::summarize(&sw, &r)
        })
        .collect()
}

/// What a conic figure plots against `omega`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConicQuantity {
    /// Joint angle `delta` (rad).
    Delta,
    /// Speed `t_m V_z / l_1`, signed.
    Speed,
    /// Pitch `Delta z / l_1` per field turn, signed.
    Pitch,
}

impl ConicQuantity {
    fn of(self, p: &SwimmerPoint) -> f64 {
        match self {
            ConicQuantity::Delta => p.delta,
            ConicQuantity::Speed => p.vz,
            ConicQuantity::Pitch => p.pitch,
        }
    }
    fn of_closed(self, p: &branches::BranchPoint) -> f64 {
        match self {
            ConicQuantity::Delta => p.delta,
            ConicQuantity::Speed => p.vz,
            ConicQuantity::Pitch => p.pitch,
        }
    }
    fn caption(self) -> &'static str {
        match self {
            ConicQuantity::Delta => "joint angle δ (rad)",
            ConicQuantity::Speed => "speed t_m V_z / l₁",
            ConicQuantity::Pitch => "pitch Δz / l₁ per field turn",
        }
    }
    fn title(self) -> &'static str {
        match self {
            ConicQuantity::Delta => "Joint angle",
            ConicQuantity::Speed => "Swimming speed",
            ConicQuantity::Pitch => "Pitch",
        }
    }
}

/// Labels `{i±}` of conic families by swimming direction: `+` for
/// `sense > 0`, numbered by order within each sign.
pub fn family_labels(senses: &[i8]) -> Vec<String> {
    let (mut np, mut nm) = (0, 0);
    senses
        .iter()
        .map(|&s| {
            if s > 0 {
                np += 1;
                format!("{{{np}+}}")
            } else {
                nm += 1;
                format!("{{{nm}-}}")
            }
        })
        .collect()
}

/// The conic figures (DeltaCOnic02, DeltaCOnic1, DZ01, DZ00 and the pitch
/// views): `q` against `omega` at axial field `h` for every helical family
/// continued by [`crate::analysis::conic_diagram`] (stable solid, unstable
/// dashed, located bifurcations and step-outs marked; for the speed the
/// largest `|V_z|` of each family marked), the conic closed forms
/// ([`branches::helical_branches`]) dotted underneath. If the continuation
/// fails or finds no family, the closed forms alone, titled "no stability".
pub fn conic_chart(
    alpha: f64,
    h: f64,
    v: ModelVariant,
    omega_max: f64,
    res: &Resolution,
    q: ConicQuantity,
) -> Result<Chart, ReportError> {
    let sw = Swimmer::new(Params::slender(alpha, 1.0, 1.0, h)?, v)?;
    let settings = crate::analysis::ConicSettings {
        omega_start: (0.25 * omega_max).min(2.0),
        omega_min: 0.05,
        omega_max,
        ..Default::default()
    };
    let d = crate::analysis::conic_diagram(&sw, &settings).ok().filter(|d| !d.families.is_empty());
    let mut c = Chart::new(
        format!(
            "{} at axial field h = {h}{} — {}, α = {alpha:.3}",
            q.title(),
            if d.is_none() { ", closed form (no stability)" } else { "" },
            v.name()
        ),
        OMEGA,
        q.caption(),
    )
    .x_range(0.0, omega_max)
    .legend(LegendPosition::UpperRight);
    let closed = if h == 0.0 {
        Twin::BOTH
            .into_iter()
            .filter_map(|t| closed_helical(&sw, t, res.samples))
            .collect()
    } else {
        branches::helical_branches(&sw, (0.05, omega_max), res.samples).unwrap_or_default()
    };
    let Some(d) = d else {
        return Ok(closed_form_series(c, &closed, omega_max, q, false));
    };
    c = closed_form_series(c, &closed, omega_max, q, true);
    let senses: Vec<i8> = d.families.iter().map(|f| f.sense).collect();
    let labels = family_labels(&senses);
    let y = |p: &SwimmerPoint| q.of(p);
    for (i, (f, label)) in d.families.iter().zip(&labels).enumerate() {
        let pts: Vec<(f64, f64, bool)> = f.branch.points.iter().map(|p| (p.omega, y(p), p.stable())).collect();
        c = add_stability_series(c, label, &pts, i % 6);
        for bf in &f.branch.bifurcations {
            c = bif_marker(c, bf.kind, bf.point.omega, y(&bf.point));
        }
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
        if q == ConicQuantity::Speed {
            if let Some(p) = f
                .branch
                .points
                .iter()
                .filter(|p| p.omega <= omega_max)
                .max_by(|a, b| a.vz.abs().total_cmp(&b.vz.abs()))
            {
                c = c.with_marker(
                    Marker::new(p.omega, p.vz)
                        .shape(MarkerShape::Square)
                        .legend("largest |V_z| of a family")
                        .size(5)
                        .color(Color::Palette(6)),
                );
            }
        }
    }
    Ok(c)
}

/// Closed-form branches `bs` as series of `q` against `omega` (up to
/// `1.2 omega_max`): grey dotted under continued curves (`underneath`),
/// else coloured, twin `-` dashed; a note when there is none.
fn closed_form_series(mut c: Chart, bs: &[Branch], omega_max: f64, q: ConicQuantity, underneath: bool) -> Chart {
    for (i, b) in bs.iter().enumerate() {
        let pts: Vec<(f64, f64)> = b
            .points
            .iter()
            .filter(|p| p.omega <= 1.2 * omega_max)
            .map(|p| (p.omega, q.of_closed(p)))
            .collect();
        let s = if underneath {
            let s = if i == 0 { Series::new("closed forms", pts) } else { Series::unlabeled(pts) };
            s.dotted().color(Color::Rgb(90, 90, 90)).width(2)
        } else {
            let s = Series::new(format!("{}, closed form", user_label(b)), pts).color(Color::Palette(i)).width(3);
            if median_vz(b) < 0.0 {
                s.dashed()
            } else {
                s
            }
        };
        c = add_series(c, s);
    }
    if c.series.is_empty() {
        c = c.with_marker(Marker::new(0.5 * omega_max, 0.5).label("no helical solution found").size(1));
    }
    c
}

/// Figure stems written per model variant, in order.
pub const VARIANT_STEMS: [&str; 13] = [
    "delta_stab",
    "vz",
    "dz",
    "cone",
    "sol_eta",
    "delta_conic02",
    "delta_conic1",
    "dz01",
    "dz00",
    "pitch_conic01",
    "pitch_conic00",
    "beta_e_planar",
    "tumbling_eigen",
];

/// Every figure stem [`write_all`] writes (each as `.svg` and `.png`).
pub fn figure_stems() -> Vec<String> {
    let mut v = vec!["w_to_del_planar".to_string(), "a3_homotopy".to_string(), "cycle_fold".to_string()];
    for m in ModelVariant::ALL {
        for s in VARIANT_STEMS {
            v.push(format!("{s}_{}", m.name()));
        }
    }
    v.extend(super::asynchronous::STEMS.iter().map(|s| s.to_string()));
    v
}

/// Largest `omega` of the conic figures: five times the optimum frequency.
pub fn conic_omega_max(s: &Summary) -> f64 {
    5.0 * s.omega_v.unwrap_or(2.0).max(1.0)
}

/// One figure of [`build_all`]: a single chart or a grid of panels.
#[derive(Debug, Clone)]
pub enum Drawing {
    /// One chart.
    Chart(Chart),
    /// Several panels.
    Figure(Figure),
}

impl Drawing {
    /// The charts drawn (one, or every panel).
    pub fn charts(&self) -> Vec<&Chart> {
        match self {
            Drawing::Chart(c) => vec![c],
            Drawing::Figure(f) => f.panels.iter().collect(),
        }
    }

    /// The layout of every chart as drawn (see [`Chart::layout`]).
    pub fn layouts(&self) -> Result<Vec<crate::plot::Layout>, crate::plot::PlotError> {
        match self {
            Drawing::Chart(c) => Ok(vec![c.layout()?]),
            Drawing::Figure(f) => f.layouts(),
        }
    }

    /// Writes `dir/stem.svg` and `dir/stem.png`.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, ReportError> {
        Ok(match self {
            Drawing::Chart(c) => c.save(dir, stem)?,
            Drawing::Figure(f) => f.save(dir, stem)?,
        })
    }
}

/// Every figure (see the module documentation) as data, with its stem, in
/// the order of [`figure_stems`], but for the asynchronous regime's figures
/// ([`asynchronous_drawings`]): `simplified` and `physical` hold one
/// summary per variant, in [`ModelVariant::ALL`] order.
pub fn build_all(
    physical: &[PhysicalSummary],
    simplified: &[PhysicalSummary],
    res: &Resolution,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<(String, Drawing)>, ReportError> {
    let mut out = Vec::new();
    let alpha = simplified
        .first()
        .map_or(physical.first().map_or(0.4, |p| p.summary.alpha), |p| {
            p.summary.alpha
        });
    progress("[paper] figure w_to_del_planar");
    out.push(("w_to_del_planar".to_string(), Drawing::Chart(w_to_del_planar(alpha, res.samples)?)));
    progress("[paper] figure a3_homotopy (the printed model's Hopf step-out through the a_3 homotopy)");
    out.push(("a3_homotopy".to_string(), Drawing::Chart(a3_homotopy_chart(alpha)?)));
    progress(&format!(
        "[paper] figure cycle_fold (the printed model's Hopf curve over alpha in [{}, {}], its generalised Hopf points, the fold-of-cycles curve from the lower one down to alpha = {})",
        super::cycle_fold::HOPF_RANGE.0,
        super::cycle_fold::HOPF_RANGE.1,
        super::cycle_fold::CYCLE_FOLD_FROM
    ));
    out.push(("cycle_fold".to_string(), Drawing::Figure(super::cycle_fold::cycle_fold_figure()?.figure)));
    for (ps, ss) in physical.iter().zip(simplified) {
        let v = ss.summary.model;
        let name = v.name();
        let s = &ss.summary;
        let sw = simplified_swimmer(s.alpha, v)?;
        let (psw, _) = physical_swimmer(&ps.physical, v)?;
        progress(&format!(
            "[paper] figures for the {name} model: DeltaStab, Vz, Dz, Cone, BetaEsol, BetaEEigl"
        ));
        out.push((format!("delta_stab_{name}"), Drawing::Chart(delta_stab(s))));
        for (q, stem) in [(Quantity2::Vz, "vz"), (Quantity2::Pitch, "dz")] {
            let fig = Figure::new(2)
                .title(format!(
                    "{} — {} model",
                    if stem == "vz" {
                        "Swimming speed |V_z|"
                    } else {
                        "Pitch |Δz| per field turn"
                    },
                    name
                ))
                .panel_size(760, 520)
                .with_panel(quantity_chart(s, &sw, res, q))
                .with_panel(physical_quantity_chart(ps, &psw, res, q));
            out.push((format!("{stem}_{name}"), Drawing::Figure(fig)));
        }
        out.push((format!("cone_{name}"), Drawing::Chart(cone(s, &sw, res))));
        progress(&format!(
            "[paper] figures for the {name} model: SolEta (six continued diagrams), conic h = 0.2, h = 1 (delta, speed), pitch h = 0.1, h = 0"
        ));
        let sums = sol_eta_summaries(s.alpha, v, res)?;
        out.push((format!("sol_eta_{name}"), Drawing::Figure(sol_eta(&sums, v))));
        let wmax = conic_omega_max(s);
        for (h, q, stem) in [
            (0.2, ConicQuantity::Delta, "delta_conic02"),
            (1.0, ConicQuantity::Delta, "delta_conic1"),
            (0.2, ConicQuantity::Speed, "dz01"),
            (1.0, ConicQuantity::Speed, "dz00"),
            (0.1, ConicQuantity::Pitch, "pitch_conic01"),
            (0.0, ConicQuantity::Pitch, "pitch_conic00"),
        ] {
            out.push((format!("{stem}_{name}"), Drawing::Chart(conic_chart(s.alpha, h, v, wmax, res, q)?)));
        }
        let title = format!("{name}, α = {:.3}", s.alpha);
        out.push((format!("beta_e_planar_{name}"), Drawing::Chart(super::planar::beta_e_planar(&sw, &title, res.samples)?)));
        out.push((format!("tumbling_eigen_{name}"), Drawing::Chart(super::planar::tumbling_eigen(&sw, &title, res.samples)?)));
    }
    Ok(out)
}

/// The asynchronous regime's figures ([`super::asynchronous`]) of the
/// first-principles summary in `physical` (none without one), with their data.
pub fn asynchronous_drawings(
    physical: &[PhysicalSummary],
    progress: &mut dyn FnMut(&str),
) -> Result<Option<super::asynchronous::AsynchronousFigures>, ReportError> {
    let Some(ps) = physical.iter().find(|p| p.summary.model == super::asynchronous::VARIANT) else {
        return Ok(None);
    };
    progress("[paper] the asynchronous regime (nominal parameters, first principles): one-slip orbit family 14.5-300 Hz, simulations, time series at 4, 20, 40 Hz, the 20 Hz orbit");
    let a = super::asynchronous::asynchronous_figures(ps)?;
    progress(&format!(
        "[paper] one-slip family: {} orbits over {:.2}-{:.1} Hz in {:.2} s, lowest Neimark-Sacker point at {} Hz; bifurcations of cycles: {}",
        a.family.len(),
        a.family.iter().map(|o| a.units.hz(o.omega)).fold(f64::INFINITY, f64::min),
        a.family.iter().map(|o| a.units.hz(o.omega)).fold(0.0, f64::max),
        a.family_seconds,
        a.neimark_sacker_hz.map_or("-".into(), |f| format!("{f:.3}")),
        a.bifurcations.iter().map(|(k, f)| format!("{k:?} {f:.3} Hz")).collect::<Vec<_>>().join(", ")
    ));
    Ok(Some(a))
}

/// Write every figure of [`build_all`] and [`asynchronous_drawings`] to `dir` (SVG and PNG each).
pub fn write_all(
    dir: &Path,
    physical: &[PhysicalSummary],
    simplified: &[PhysicalSummary],
    res: &Resolution,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<PathBuf>, ReportError> {
    let mut files = Vec::new();
    for (stem, d) in build_all(physical, simplified, res, progress)? {
        files.extend(d.save(dir, &stem)?);
    }
    if let Some(a) = asynchronous_drawings(physical, progress)? {
        for (stem, d) in a.drawings() {
            files.extend(d.save(dir, &stem)?);
        }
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

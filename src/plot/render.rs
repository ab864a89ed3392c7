//! Drawing with `plotters` onto any backend, plus SVG/PNG file output.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// Pixel coordinate on the drawing backend.
type BackendCoord = (i32, i32);
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{register_font, FontStyle};
use plotters_backend::DrawingErrorKind;

use super::chart::{Chart, Prepared};
use super::layout::{LabelBox, Layout, Rect};
use super::raster::RasterBackend;
use super::style::{LegendPosition, LineStyle, MarkerShape};
use super::PlotError;

/// CSS font-family list written into SVG text; also the name under which the
/// embedded font is registered for raster output.
pub(crate) const FONT_FAMILY: &str = "DejaVu Sans, Verdana, sans-serif";

/// The embedded DejaVu Sans (Bitstream Vera licence, see
/// `assets/fonts/DejaVuSans-LICENSE.txt`). Covers Latin, Greek (ω, δ, μ, …),
/// sub/superscript digits and common math symbols.
static FONT_TTF: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The embedded font parsed for the raster backend.
fn raster_font() -> Result<&'static ab_glyph::FontRef<'static>, PlotError> {
    static FONT: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();
    FONT.get_or_init(|| ab_glyph::FontRef::try_from_slice(FONT_TTF).ok())
        .as_ref()
        .ok_or_else(|| PlotError::Backend("embedded font could not be parsed".into()))
}

/// Registers the embedded font with plotters once per process.
pub(crate) fn ensure_font() -> Result<(), PlotError> {
    static OK: OnceLock<bool> = OnceLock::new();
    let ok = *OK.get_or_init(|| {
        // "sans-serif" too, so any plotters default text style also resolves.
        register_font(FONT_FAMILY, FontStyle::Normal, FONT_TTF).is_ok()
            && register_font("sans-serif", FontStyle::Normal, FONT_TTF).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Backend(
            "embedded font could not be parsed".into(),
        ))
    }
}

pub(crate) fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FontFamily::Name(FONT_FAMILY), size)).color(&BLACK)
}

/// Text style with the embedded font for titles drawn outside a chart.
pub(crate) fn title_style(size: f64) -> TextStyle<'static> {
    font(size)
}

pub(crate) fn be<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

pub(crate) fn rgb((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}

/// Draws `chart` filling `area` (any plotters backend) and returns the
/// layout drawn. Validates first. See [`super::layout`] for how the legend
/// and the marker labels are placed.
pub(crate) fn draw_chart<DB: DrawingBackend>(
    chart: &Chart,
    area: &DrawingArea<DB, Shift>,
) -> Result<Layout, PlotError> {
    let base = chart.prepare()?;
    ensure_font()?;
    area.fill(&WHITE).map_err(be)?;
    let (w, h) = area.dim_in_pixel();
    let s = (w as f64 / 900.0).min(h as f64 / 600.0).clamp(0.85, 2.5);
    let body = if chart.title.trim().is_empty() {
        area.clone()
    } else {
        area.titled(&chart.title, font(27.0 * s)).map_err(be)?
    };
    // Headroom added above the y range until the legend covers no data.
    let mut chosen: Option<(Chart, Prepared, Plan)> = None;
    for head in [0.0, 0.12, 0.25, 0.4, 0.6, 0.8, 1.0] {
        let mut c = chart.clone();
        if head > 0.0 {
            let (y0, y1) = base.y;
            c.y_range = Some((y0, y1 + head * (y1 - y0)));
        }
        let prep = c.prepare()?;
        let plan = with_context(&body, &c, &prep, s, None)?;
        let clear = plan.legend_clear;
        if clear || chosen.is_none() {
            chosen = Some((c, prep, plan));
        }
        if clear {
            break;
        }
    }
    let (c, prep, plan) = chosen.expect("at least one layout is planned");
    with_context(&body, &c, &prep, s, Some(&plan))?;
    Ok(plan.layout)
}

/// Builds the coordinate system of `chart` on `area` and either plans the
/// layout (`draw = None`) or draws the chart with the given plan.
fn with_context<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    prep: &Prepared,
    s: f64,
    draw: Option<&Plan>,
) -> Result<Plan, PlotError> {
    let (x0, x1) = prep.x;
    let (y0, y1) = prep.y;
    let mut builder = ChartBuilder::on(area);
    builder
        .margin((18.0 * s) as u32)
        .x_label_area_size((58.0 * s) as u32)
        .y_label_area_size((84.0 * s) as u32);
    if chart.log_x {
        let (bold, light) = log_ticks(x0, x1);
        let xs = (x0..x1)
            .log_scale()
            .with_key_points(bold)
            .with_light_points(light);
        let mut ctx = builder.build_cartesian_2d(xs, y0..y1).map_err(be)?;
        stage(&mut ctx, chart, prep, s, draw)
    } else {
        let mut ctx = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(be)?;
        stage(&mut ctx, chart, prep, s, draw)
    }
}

fn stage<'a, DB, X>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    chart: &Chart,
    prep: &Prepared,
    s: f64,
    draw: Option<&Plan>,
) -> Result<Plan, PlotError>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    match draw {
        None => Ok(plan(ctx, chart, prep, s)),
        Some(p) => {
            draw_body(ctx, chart, prep, s, p)?;
            Ok(p.clone())
        }
    }
}

/// Width and height in pixels of `text` at font size `size` (the metrics
/// the PNG is drawn with).
pub(crate) fn text_extent(text: &str, size: f64) -> (f64, f64) {
    match raster_font() {
        Ok(f) => {
            let (w, h) = super::raster::measure(f, text, size);
            (w as f64, h as f64)
        }
        Err(_) => (0.62 * size * text.chars().count() as f64, 1.2 * size),
    }
}

/// One legend line: its text and the sample drawn before it.
#[derive(Clone)]
struct Entry {
    text: String,
    sample: GlyphKind,
}

/// The planned layout plus what the renderer needs to draw it.
#[derive(Clone)]
struct Plan {
    layout: Layout,
    entries: Vec<Entry>,
    legend_clear: bool,
    legend_font: f64,
    label_font: f64,
    sample_len: i32,
}

/// Legend entries of a chart: labelled series, then one line per distinct
/// marker legend (text, shape, colour).
fn legend_entries(chart: &Chart, s: f64) -> Vec<Entry> {
    let mut out = Vec::new();
    let ls = (36.0 * s) as i32;
    for (i, series) in chart.series.iter().enumerate() {
        let Some(label) = series.label.as_deref().filter(|l| !l.is_empty()) else {
            continue;
        };
        let color = rgb(series.color.for_series(i));
        let w = series.width.min(50);
        let style = ShapeStyle { color: color.to_rgba(), filled: false, stroke_width: w };
        let (dash, gap) = dash_pattern(series.style, w);
        let r = (w as i32 + 2).max(3);
        out.push(Entry {
            text: label.to_string(),
            sample: GlyphKind::Line {
                len: if w == 0 { 0 } else { ls },
                style,
                dash: (series.style != LineStyle::Solid).then_some((dash, gap)),
                dot: (series.markers || w == 0).then_some((r, color)),
            },
        });
    }
    let mut seen: Vec<(String, MarkerShape, (u8, u8, u8))> = Vec::new();
    for m in &chart.markers {
        let Some(entry) = m.legend.as_deref().filter(|l| !l.is_empty()) else {
            continue;
        };
        let color = m.color.for_marker();
        let key = (entry.to_string(), m.shape, color);
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        out.push(Entry {
            text: entry.to_string(),
            sample: GlyphKind::Shape { shape: m.shape, r: m.size.clamp(1, 100) as i32, color: rgb(color) },
        });
    }
    out
}

/// Plans the legend position and the label boxes on `ctx` (see [`super::layout`]).
fn plan<'a, DB, X>(
    ctx: &ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    chart: &Chart,
    prep: &Prepared,
    s: f64,
) -> Plan
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (xr, yr) = ctx.plotting_area().get_pixel_range();
    let (ox, oy) = (xr.start, yr.start);
    let (pw, ph) = ((xr.end - xr.start) as f64, (yr.end - yr.start) as f64);
    let plot = Rect::at(0.0, 0.0, pw, ph);
    let to_px = |p: (f64, f64)| {
        let (x, y) = ctx.backend_coord(&p);
        ((x - ox) as f64, (y - oy) as f64)
    };
    let series: Vec<Vec<Vec<(f64, f64)>>> = chart
        .series
        .iter()
        .zip(&prep.segments)
        .map(|(sr, segs)| {
            if sr.width == 0 && !sr.markers {
                return Vec::new();
            }
            segs.iter().map(|seg| seg.iter().map(|&p| to_px(p)).collect()).collect()
        })
        .collect();
    let markers: Vec<Option<Rect>> = chart
        .markers
        .iter()
        .zip(&prep.markers_inside)
        .map(|(m, inside)| {
            inside.then(|| {
                let (x, y) = to_px((m.x, m.y));
                Rect::around(x, y, m.size.clamp(1, 100) as f64 + 1.5)
            })
        })
        .collect();

    // Band captions (drawn at the top of each visible band).
    let band_labels: Vec<Rect> = chart
        .bands
        .iter()
        .zip(&prep.bands)
        .filter_map(|(b, vis)| {
            let (a, c) = (*vis)?;
            let text = b.label.as_deref().filter(|l| !l.is_empty())?;
            let xc = if chart.log_x { (a * c).sqrt() } else { 0.5 * (a + c) };
            let (px, _) = to_px((xc, prep.y.1));
            let (tw, th) = text_extent(text, 16.0 * s);
            Some(Rect::at(px - 0.5 * tw, 6.0 * s, tw, th))
        })
        .collect();

    // Legend.
    let legend_font = 17.0 * s;
    let entries = legend_entries(chart, s);
    let sample_len = (36.0 * s) as i32;
    let mut legend = None;
    let mut legend_clear = true;
    if !entries.is_empty() && chart.legend != LegendPosition::None {
        let pad = 8.0 * s;
        let (_, th) = text_extent("Ag", legend_font);
        let row = 1.4 * th;
        let tw = entries.iter().map(|e| text_extent(&e.text, legend_font).0).fold(0.0, f64::max);
        let (w, h) = (2.0 * pad + sample_len as f64 + 8.0 * s + tw, 2.0 * pad + row * entries.len() as f64);
        let m = 10.0 * s;
        let at = |p: LegendPosition| -> Rect {
            let (x, y) = match p {
                LegendPosition::UpperLeft => (m, m),
                LegendPosition::LowerLeft => (m, ph - m - h),
                LegendPosition::LowerRight => (pw - m - w, ph - m - h),
                LegendPosition::UpperMiddle => (0.5 * (pw - w), m),
                LegendPosition::LowerMiddle => (0.5 * (pw - w), ph - m - h),
                LegendPosition::UpperRight | LegendPosition::None => (pw - m - w, m),
            };
            Rect::at(x, y, w, h)
        };
        let free = |r: &Rect| {
            let g = r.inflate(2.0);
            plot.contains(r)
                && !series.iter().flatten().any(|seg| g.hits_polyline(seg))
                && !markers.iter().flatten().any(|mk| g.overlaps(mk))
                && !band_labels.iter().any(|b| g.overlaps(b))
        };
        let mut order = vec![chart.legend];
        for p in [
            LegendPosition::UpperRight,
            LegendPosition::UpperLeft,
            LegendPosition::UpperMiddle,
            LegendPosition::LowerRight,
            LegendPosition::LowerLeft,
            LegendPosition::LowerMiddle,
        ] {
            if !order.contains(&p) {
                order.push(p);
            }
        }
        let pick = order.iter().map(|&p| at(p)).find(|r| free(r));
        legend_clear = pick.is_some();
        legend = Some(pick.unwrap_or_else(|| at(chart.legend)));
    }

    // Labels.
    let label_font = 16.0 * s;
    let mut labels: Vec<LabelBox> = Vec::new();
    for (i, (m, mb)) in chart.markers.iter().zip(&markers).enumerate() {
        let (Some(text), Some(mb)) = (m.label.as_deref().filter(|l| !l.is_empty()), mb) else {
            continue;
        };
        let (tw, th) = text_extent(text, label_font);
        let (cx, cy) = (0.5 * (mb.x0 + mb.x1), 0.5 * (mb.y0 + mb.y1));
        let mut candidates = Vec::new();
        for g in [3.0, 14.0, 28.0, 44.0, 64.0, 90.0] {
            let g = g * s.max(1.0);
            for (x, y) in [
                (mb.x1 + g, cy - 0.5 * th),
                (mb.x1 + g, mb.y0 - g - th),
                (cx - 0.5 * tw, mb.y0 - g - th),
                (mb.x1 + g, mb.y1 + g),
                (cx - 0.5 * tw, mb.y1 + g),
                (mb.x0 - g - tw, cy - 0.5 * th),
                (mb.x0 - g - tw, mb.y0 - g - th),
                (mb.x0 - g - tw, mb.y1 + g),
            ] {
                candidates.push((Rect::at(x, y, tw, th), g > 3.5 * s.max(1.0)));
            }
        }
        let conflicts = |r: &Rect, lines: bool| -> usize {
            let mut n = 0;
            if !plot.contains(r) {
                n += 100;
            }
            n += labels.iter().filter(|l| l.rect.overlaps(r)).count() * 10;
            n += markers.iter().flatten().filter(|mk| mk.overlaps(r)).count() * 10;
            if legend.is_some_and(|l| l.overlaps(r)) {
                n += 10;
            }
            n += band_labels.iter().filter(|b| b.overlaps(r)).count() * 10;
            if lines {
                n += series.iter().flatten().filter(|seg| r.inflate(1.0).hits_polyline(seg)).count();
            }
            n
        };
        let best = candidates
            .iter()
            .find(|(r, _)| conflicts(r, true) == 0)
            .or_else(|| candidates.iter().find(|(r, _)| conflicts(r, false) == 0))
            .or_else(|| candidates.iter().min_by_key(|(r, _)| conflicts(r, false)))
            .copied();
        if let Some((rect, leader)) = best {
            labels.push(LabelBox { marker: i, text: text.to_string(), rect, leader });
        }
    }

    Plan {
        layout: Layout {
            plot,
            x_range: prep.x,
            y_range: prep.y,
            series,
            markers,
            labels,
            legend,
            legend_entries: entries.iter().map(|e| e.text.clone()).collect(),
            band_labels,
        },
        entries,
        legend_clear,
        legend_font,
        label_font,
        sample_len,
    }
}

/// Labelled and minor (grid-only) tick positions for a log axis on
/// `[x0, x1]`: decades, plus 2 and 5 (or every integer multiple) when the
/// range spans few decades.
fn log_ticks(x0: f64, x1: f64) -> (Vec<f64>, Vec<f64>) {
    let (k0, k1) = (x0.log10().floor() as i32, x1.log10().ceil() as i32);
    let decades = x1.log10() - x0.log10();
    let mults_for = |m: &[f64]| -> Vec<f64> {
        (k0..=k1)
            .flat_map(|k| m.iter().map(move |&m| m * 10f64.powi(k)))
            .filter(|&v| v >= x0 * (1.0 - 1e-12) && v <= x1 * (1.0 + 1e-12))
            .collect()
    };
    // Thin out decades when there are very many of them.
    let step = ((decades / 10.0).ceil() as i32).max(1);
    let decade_ticks: Vec<f64> = (k0..=k1)
        .filter(|k| k.rem_euclid(step) == 0)
        .map(|k| 10f64.powi(k))
        .filter(|&v| v >= x0 * (1.0 - 1e-12) && v <= x1 * (1.0 + 1e-12))
        .collect();
    let mut bold = if decades <= 1.2 {
        mults_for(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
    } else if decades <= 3.0 {
        mults_for(&[1.0, 2.0, 5.0])
    } else {
        decade_ticks
    };
    if bold.len() < 2 {
        // Very narrow window: fall back to evenly spaced (linear) ticks.
        bold = (0..=4).map(|i| x0 + (x1 - x0) * i as f64 / 4.0).collect();
    }
    let light = if decades <= 8.0 {
        mults_for(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
            .into_iter()
            .filter(|v| !bold.iter().any(|b| (b - v).abs() <= 1e-9 * v.abs()))
            .collect()
    } else {
        Vec::new()
    };
    (bold, light)
}

/// Pretty tick label: `span` is the axis span (linear axes) or `None` (log).
pub(crate) fn fmt_tick(v: f64, span: Option<f64>) -> String {
    if let Some(span) = span {
        if v.abs() <= 1e-9 * span {
            return "0".into();
        }
    }
    if v == 0.0 || !v.is_finite() {
        return "0".into();
    }
    let a = v.abs();
    let mag = a.log10().floor();
    if !(1e-3..1e5).contains(&a) {
        // Scientific with ≤ 3 significant digits: "1.5e-4".
        let p = 10f64.powf(2.0 - mag);
        let r = (v * p).round() / p;
        return format!("{r:e}");
    }
    match span {
        Some(span) => {
            let step_mag = (span / 8.0).log10().floor();
            let decimals = (1.0 - step_mag).clamp(0.0, 12.0) as usize;
            let s = format!("{v:.decimals$}");
            let s = if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                s
            };
            if s == "-0" {
                "0".into()
            } else {
                s
            }
        }
        None => {
            let p = 10f64.powf(3.0 - mag);
            format!("{}", (v * p).round() / p)
        }
    }
}

/// What a [`Glyph`] draws around its anchor pixel.
#[derive(Clone)]
enum GlyphKind {
    /// A marker shape of radius `r`.
    Shape {
        shape: MarkerShape,
        r: i32,
        color: RGBColor,
    },
    /// A legend line sample of length `len` starting at the anchor, optionally
    /// dashed `(dash, gap)` and with a dot in the middle.
    Line {
        len: i32,
        style: ShapeStyle,
        dash: Option<(u32, u32)>,
        dot: Option<(i32, RGBColor)>,
    },
}

/// A pixel-sized element anchored at one coordinate. Unlike composed
/// plotters elements it does not carry the backend type, so it can be used
/// in legends of non-`'static` backends (SVG strings, borrowed buffers).
#[derive(Clone)]
struct Glyph<C> {
    at: C,
    kind: GlyphKind,
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a Glyph<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Glyph<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut pos: I,
        backend: &mut DB,
        _parent_dim: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = pos.next() else {
            return Ok(());
        };
        match &self.kind {
            GlyphKind::Shape { shape, r, color } => draw_shape(backend, *shape, (x, y), *r, *color),
            GlyphKind::Line {
                len,
                style,
                dash,
                dot,
            } => {
                match dash {
                    None => backend.draw_path([(x, y), (x + len, y)], style)?,
                    Some((d, g)) => {
                        let (d, g) = ((*d).max(1) as i32, *g as i32);
                        let mut t = 0;
                        while t < *len {
                            backend.draw_path([(x + t, y), (x + (t + d).min(*len), y)], style)?;
                            t += d + g;
                        }
                    }
                }
                if let Some((r, c)) = dot {
                    draw_shape(backend, MarkerShape::Circle, (x + len / 2, y), *r, *c)?;
                }
                Ok(())
            }
        }
    }
}

fn draw_shape<DB: DrawingBackend>(
    backend: &mut DB,
    shape: MarkerShape,
    (x, y): BackendCoord,
    r: i32,
    color: RGBColor,
) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
    let fill = color.filled();
    let edge = WHITE.stroke_width(1);
    match shape {
        MarkerShape::Circle => {
            backend.draw_circle((x, y), r as u32, &fill, true)?;
            backend.draw_circle((x, y), r as u32, &edge, false)
        }
        MarkerShape::Square => {
            backend.draw_rect((x - r, y - r), (x + r, y + r), &fill, true)?;
            backend.draw_rect((x - r, y - r), (x + r, y + r), &edge, false)
        }
        MarkerShape::Cross => {
            let st = color.stroke_width(3);
            backend.draw_path([(x - r, y - r), (x + r, y + r)], &st)?;
            backend.draw_path([(x - r, y + r), (x + r, y - r)], &st)
        }
        MarkerShape::Triangle => {
            let r = r + 1;
            let h = (r as f64 * 0.866) as i32;
            let pts = [
                (x, y - r),
                (x - h - 1, y + r / 2 + 1),
                (x + h + 1, y + r / 2 + 1),
            ];
            backend.fill_polygon(pts, &fill)?;
            backend.draw_path([pts[0], pts[1], pts[2], pts[0]], &edge)
        }
    }
}

/// The dashes of the pixel polyline `pts`: pieces of arc length `dash`
/// separated by gaps of arc length `gap`, the pattern running on across
/// vertices.
pub(crate) fn dash_polyline(pts: &[(f64, f64)], dash: f64, gap: f64) -> Vec<Vec<(i32, i32)>> {
    let px = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
    let mut out = Vec::new();
    let (dash, gap) = (dash.max(1.0), gap.max(0.0));
    let mut on = true;
    let mut left = dash;
    let mut cur: Vec<(i32, i32)> = pts.first().map(|&p| vec![px(p)]).unwrap_or_default();
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
        let mut t = 0.0;
        while len - t > left {
            t += left;
            let q = (a.0 + (b.0 - a.0) * t / len, a.1 + (b.1 - a.1) * t / len);
            if on {
                cur.push(px(q));
                if cur.len() >= 2 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            } else {
                cur = vec![px(q)];
            }
            on = !on;
            left = if on { dash } else { gap };
        }
        left -= len - t;
        if on {
            cur.push(px(b));
        }
    }
    if on && cur.len() >= 2 {
        out.push(cur);
    }
    out
}

/// Dash length and gap (pixels) for a stroke of width `w`.
pub(crate) fn dash_pattern(style: LineStyle, w: u32) -> (u32, u32) {
    match style {
        LineStyle::Dashed => (4 * w + 6, 4 * w + 3),
        LineStyle::Dotted => (w.max(1), 2 * w + 2),
        LineStyle::Solid => (0, 0),
    }
}

fn draw_body<'a, DB, X>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<X, RangedCoordf64>>,
    chart: &Chart,
    prep: &Prepared,
    s: f64,
    plan: &Plan,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (x0, x1) = prep.x;
    let (y0, y1) = prep.y;
    let x_span = (!chart.log_x).then_some(x1 - x0);
    let y_span = y1 - y0;
    let xf = move |v: &f64| fmt_tick(*v, x_span);
    let yf = move |v: &f64| fmt_tick(*v, Some(y_span));

    // Bands below everything else.
    for (i, (band, vis)) in chart.bands.iter().zip(&prep.bands).enumerate() {
        let Some((a, b)) = *vis else { continue };
        let c = rgb(band.color.for_band(i));
        ctx.draw_series(std::iter::once(Rectangle::new(
            [(a, y0), (b, y1)],
            c.mix(0.22).filled(),
        )))
        .map_err(be)?;
        if let Some(label) = band.label.as_deref().filter(|l| !l.is_empty()) {
            let xc = if chart.log_x {
                (a * b).sqrt()
            } else {
                0.5 * (a + b)
            };
            let style = font(16.0 * s).pos(Pos::new(HPos::Center, VPos::Top));
            ctx.draw_series(std::iter::once(
                EmptyElement::at((xc, y1))
                    + Text::new(label.to_string(), (0, (6.0 * s) as i32), style),
            ))
            .map_err(be)?;
        }
    }

    ctx.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .axis_desc_style(font(21.0 * s))
        .label_style(font(17.0 * s))
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .x_labels(9)
        .y_labels(8)
        .max_light_lines(4)
        .bold_line_style(RGBColor(200, 200, 200).stroke_width(1))
        .light_line_style(RGBColor(238, 238, 238).stroke_width(1))
        .axis_style(BLACK.stroke_width(1))
        .draw()
        .map_err(be)?;

    for (i, (series, segs)) in chart.series.iter().zip(&prep.segments).enumerate() {
        let color = rgb(series.color.for_series(i));
        let w = series.width.min(50);
        let style = ShapeStyle {
            color: color.to_rgba(),
            filled: false,
            stroke_width: w,
        };
        let (dash, gap) = dash_pattern(series.style, w);
        if series.style == LineStyle::Solid {
            for seg in segs.iter().filter(|seg| seg.len() >= 2 && w > 0) {
                ctx.draw_series(LineSeries::new(seg.iter().copied(), style))
                    .map_err(be)?;
            }
        } else if w > 0 {
            // dashes laid out along the arc length in pixels, so that a
            // densely sampled curve is dashed too (not one dash per sample)
            let pa = ctx.plotting_area().strip_coord_spec();
            for seg in plan.layout.series.get(i).into_iter().flatten() {
                for piece in dash_polyline(seg, dash as f64, gap as f64) {
                    pa.draw(&PathElement::new(piece, style)).map_err(be)?;
                }
            }
        }
        let r = (w as i32 + 2).max(3);
        if series.markers {
            ctx.draw_series(
                segs.iter()
                    .flatten()
                    .map(|&p| Circle::new(p, r, color.filled())),
            )
            .map_err(be)?;
        }
    }

    // Special points on top, largest first so that small glyphs stay visible.
    let mut order: Vec<usize> = (0..chart.markers.len()).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(chart.markers[i].size));
    for i in order {
        let m = &chart.markers[i];
        if !prep.markers_inside[i] {
            continue;
        }
        let r = m.size.clamp(1, 100) as i32;
        let (shape, c) = (m.shape, rgb(m.color.for_marker()));
        ctx.draw_series(std::iter::once(Glyph {
            at: (m.x, m.y),
            kind: GlyphKind::Shape { shape, r, color: c },
        }))
        .map_err(be)?;
    }

    // Labels and legend in pixels of the plotting area, as planned.
    let pa = ctx.plotting_area().strip_coord_spec();
    let lay = &plan.layout;
    for l in &lay.labels {
        if l.leader {
            if let Some(Some(mb)) = lay.markers.get(l.marker) {
                let c = (0.5 * (mb.x0 + mb.x1), 0.5 * (mb.y0 + mb.y1));
                let t = (
                    c.0.clamp(l.rect.x0, l.rect.x1),
                    c.1.clamp(l.rect.y0, l.rect.y1),
                );
                let px = |p: (f64, f64)| (p.0.round() as i32, p.1.round() as i32);
                pa.draw(&PathElement::new(vec![px(c), px(t)], RGBColor(110, 110, 110).stroke_width(1)))
                    .map_err(be)?;
            }
        }
        let style = font(plan.label_font).pos(Pos::new(HPos::Left, VPos::Top));
        pa.draw(&Text::new(
            l.text.clone(),
            (l.rect.x0.round() as i32, l.rect.y0.round() as i32),
            style,
        ))
        .map_err(be)?;
    }
    if let Some(r) = lay.legend {
        let (x0, y0, x1, y1) = (r.x0.round() as i32, r.y0.round() as i32, r.x1.round() as i32, r.y1.round() as i32);
        pa.draw(&Rectangle::new([(x0, y0), (x1, y1)], WHITE.mix(0.92).filled()))
            .map_err(be)?;
        pa.draw(&Rectangle::new([(x0, y0), (x1, y1)], RGBColor(120, 120, 120).stroke_width(1)))
            .map_err(be)?;
        let pad = 8.0 * s;
        let row = if plan.entries.is_empty() {
            0.0
        } else {
            (r.height() - 2.0 * pad) / plan.entries.len() as f64
        };
        for (k, e) in plan.entries.iter().enumerate() {
            let yc = (r.y0 + pad + row * (k as f64 + 0.5)).round() as i32;
            let xs = (r.x0 + pad).round() as i32;
            let at = match &e.sample {
                GlyphKind::Shape { .. } => (xs + plan.sample_len / 2, yc),
                GlyphKind::Line { .. } => (xs, yc),
            };
            pa.draw(&Glyph { at, kind: e.sample.clone() }).map_err(be)?;
            let style = font(plan.legend_font).pos(Pos::new(HPos::Left, VPos::Center));
            pa.draw(&Text::new(
                e.text.clone(),
                (xs + plan.sample_len + (8.0 * s) as i32, yc),
                style,
            ))
            .map_err(be)?;
        }
    }
    Ok(())
}

/// Renders `draw` into an SVG document string of size `(w, h)`.
pub(crate) fn svg_string(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<String, PlotError> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        draw(&root)?;
        root.present().map_err(be)?;
    }
    Ok(out)
}

/// Renders `draw` into a packed 8-bit RGB buffer of size `(w, h)`.
pub(crate) fn rgb_buffer(
    size: (u32, u32),
    draw: impl FnOnce(&DrawingArea<RasterBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<Vec<u8>, PlotError> {
    let (w, h) = size;
    let font = raster_font()?;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = RasterBackend::new(&mut buf, size, font).into_drawing_area();
        draw(&root)?;
        root.present().map_err(be)?;
    }
    Ok(buf)
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> PlotError + '_ {
    move |source| PlotError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `text` to `path`.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), PlotError> {
    std::fs::write(path, text).map_err(io_err(path))
}

/// Encodes a packed RGB buffer as PNG at `path`.
pub(crate) fn write_png(path: &Path, (w, h): (u32, u32), rgb: &[u8]) -> Result<(), PlotError> {
    let file = File::create(path).map_err(io_err(path))?;
    let mut enc = png::Encoder::new(BufWriter::new(file), w, h);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let png_err = |e: png::EncodingError| match e {
        png::EncodingError::IoError(source) => PlotError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => PlotError::Backend(other.to_string()),
    };
    let mut writer = enc.write_header().map_err(png_err)?;
    writer.write_image_data(rgb).map_err(png_err)?;
    writer.finish().map_err(png_err)
}

/// Creates `dir` (and parents) and returns `dir/stem.svg`, `dir/stem.png`.
pub(crate) fn output_paths(dir: &Path, stem: &str) -> Result<(PathBuf, PathBuf), PlotError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    Ok((
        dir.join(format!("{stem}.svg")),
        dir.join(format!("{stem}.png")),
    ))
}

impl Chart {
    /// The layout the renderer draws: plot area, curves, marker and label
    /// boxes, legend box, all in pixels (see [`super::layout`]). Check it
    /// with [`Layout::collisions`].
    pub fn layout(&self) -> Result<Layout, PlotError> {
        let mut out = None;
        svg_string(self.size, |root| {
            out = Some(draw_chart(self, root)?);
            Ok(())
        })?;
        out.ok_or(PlotError::EmptyChart)
    }

    /// Renders the chart as an SVG document (text as `<text>` elements with
    /// font-family `"DejaVu Sans, Verdana, sans-serif"`).
    pub fn render_svg(&self) -> Result<String, PlotError> {
        svg_string(self.size, |root| draw_chart(self, root).map(|_| ()))
    }

    /// Renders the chart into a packed 8-bit RGB pixel buffer of
    /// `size.0 * size.1 * 3` bytes, row-major, top row first. Text uses the
    /// embedded font, so no system fonts are needed.
    pub fn render_rgb(&self) -> Result<Vec<u8>, PlotError> {
        self.prepare()?;
        rgb_buffer(self.size, |root| draw_chart(self, root).map(|_| ()))
    }

    /// Writes the chart as SVG to `path` (the parent directory must exist).
    pub fn save_svg(&self, path: &Path) -> Result<(), PlotError> {
        let svg = self.render_svg()?;
        write_text(path, &svg)
    }

    /// Writes the chart as an RGB PNG of `size` pixels to `path` (the parent
    /// directory must exist).
    pub fn save_png(&self, path: &Path) -> Result<(), PlotError> {
        let rgb = self.render_rgb()?;
        write_png(path, self.size, &rgb)
    }

    /// Creates `dir` if needed and writes `dir/stem.svg` and `dir/stem.png`;
    /// returns both paths (SVG first). Nothing is written if the chart is
    /// invalid.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
        self.validate()?;
        let (svg, png) = output_paths(dir, stem)?;
        self.save_svg(&svg)?;
        self.save_png(&png)?;
        Ok(vec![svg, png])
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_tick;

    #[test]
    fn tick_labels_are_tidy() {
        assert_eq!(fmt_tick(0.30000000000000004, Some(1.0)), "0.3");
        assert_eq!(fmt_tick(2.0, Some(10.0)), "2");
        assert_eq!(fmt_tick(1e-17, Some(2.0)), "0");
        assert_eq!(fmt_tick(-0.25, Some(0.5)), "-0.25");
        assert_eq!(fmt_tick(0.2, None), "0.2");
        assert_eq!(fmt_tick(1.5e-4, None), "1.5e-4");
        assert_eq!(fmt_tick(200000.0, Some(1e6)), "2e5");
    }

    #[test]
    fn dashes_run_on_across_dense_samples() {
        // 100 px sampled every 1 px: the pattern (10 on, 5 off) spans samples
        let pts: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64, 0.0)).collect();
        let d = super::dash_polyline(&pts, 10.0, 5.0);
        assert_eq!(d.len(), 7, "{d:?}");
        assert_eq!(d[0].first(), Some(&(0, 0)));
        assert_eq!(d[0].last(), Some(&(10, 0)));
        assert_eq!(d[1].first(), Some(&(15, 0)));
        assert_eq!(d[6].first(), Some(&(90, 0)));
    }

    #[test]
    fn log_ticks_adapt_to_span() {
        let (bold, light) = super::log_ticks(0.01, 100.0);
        assert_eq!(bold.len(), 5);
        assert!(light.contains(&0.2) || light.iter().any(|v| (v - 0.2).abs() < 1e-12));
        let (bold, _) = super::log_ticks(0.1, 3.0);
        assert!(bold.len() >= 4, "{bold:?}");
        let (bold, _) = super::log_ticks(1.0, 1.5);
        assert!(bold.len() >= 2);
    }
}

//! Colour maps: a value on a rectangular grid drawn as coloured cells, a
//! colour bar beside the plot, and polylines (region boundaries) on top.
//!
//! The grid is given by its cell centres `xs` (ascending) and `ys`
//! (ascending) and `values[j * xs.len() + i]` at `(xs[i], ys[j])`; each cell
//! spans half-way to its neighbours (so the grid need not be uniform).
//! `None` (or a non-finite value) is an empty cell, drawn in [`EMPTY_GREY`].
//! Colours run through a viridis-like sequential scale from the smallest to
//! the largest finite value (or a fixed [`Heatmap::value_range`]).
//! [`Heatmap::layout`] returns the pixel boxes drawn, for tests.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::layout::Rect;
use super::render::{be, dash_pattern, dash_polyline, ensure_font, fmt_tick, font, output_paths, rgb, rgb_buffer, svg_string, text_extent, write_png, write_text};
use super::style::LineStyle;
use super::{PlotError, Series};

/// The colour of an empty cell (no value).
pub const EMPTY_GREY: (u8, u8, u8) = (200, 200, 200);

/// Control points of the sequential scale (viridis at 0, 1/4, 1/2, 3/4, 1).
const SCALE: [(u8, u8, u8); 5] = [(68, 1, 84), (59, 82, 139), (33, 145, 140), (94, 201, 98), (253, 231, 37)];

/// The scale's colour at `t` in `[0, 1]` (clamped), linear between the
/// control points.
pub fn color_at(t: f64) -> (u8, u8, u8) {
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (SCALE.len() - 1) as f64;
    let k = (x.floor() as usize).min(SCALE.len() - 2);
    let f = x - k as f64;
    let (a, b) = (SCALE[k], SCALE[k + 1]);
    let l = |p: u8, q: u8| (p as f64 + f * (q as f64 - p as f64)).round() as u8;
    (l(a.0, b.0), l(a.1, b.1), l(a.2, b.2))
}

/// A colour map with overlaid polylines.
#[derive(Debug, Clone, PartialEq)]
pub struct Heatmap {
    /// Title above the plot.
    pub title: String,
    /// Horizontal axis caption, units included.
    pub x_label: String,
    /// Vertical axis caption, units included.
    pub y_label: String,
    /// Caption of the colour bar (the value and its units).
    pub value_label: String,
    /// Cell centres along x, ascending.
    pub xs: Vec<f64>,
    /// Cell centres along y, ascending.
    pub ys: Vec<f64>,
    /// `values[j * xs.len() + i]` at `(xs[i], ys[j])`; `None`: empty cell.
    pub values: Vec<Option<f64>>,
    /// Fixed colour range; `None`: the finite values' extent.
    pub value_range: Option<(f64, f64)>,
    /// Polylines drawn over the cells (clipped to the grid's extent); their
    /// labels go into the legend below the colour bar.
    pub lines: Vec<Series>,
    /// Output size in pixels.
    pub size: (u32, u32),
}

/// The pixel boxes of a drawn [`Heatmap`] (whole-picture coordinates).
#[derive(Debug, Clone, PartialEq)]
pub struct HeatmapLayout {
    /// The plotting area.
    pub plot: Rect,
    /// The colour bar.
    pub colorbar: Rect,
    /// The colour range drawn `(min, max)`.
    pub value_range: (f64, f64),
    /// The colour bar's tick values, ascending, and their label boxes.
    pub ticks: Vec<(f64, Rect)>,
    /// Number of cells drawn with a colour, and number drawn grey.
    pub cells: (usize, usize),
    /// Per line: its drawn polylines in pixels (after clipping).
    pub lines: Vec<Vec<Vec<(f64, f64)>>>,
    /// The legend box (labelled lines), if any.
    pub legend: Option<Rect>,
}

impl HeatmapLayout {
    /// Every clash in words: colour bar or legend over the plot, tick labels
    /// overlapping, a line leaving the plot. Empty when clean.
    pub fn collisions(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.colorbar.overlaps(&self.plot) {
            out.push("colour bar over the plot".to_string());
        }
        if let Some(l) = &self.legend {
            if l.overlaps(&self.plot) {
                out.push("legend over the plot".to_string());
            }
            if l.overlaps(&self.colorbar) || self.ticks.iter().any(|(_, r)| r.overlaps(l)) {
                out.push("legend over the colour bar".to_string());
            }
        }
        for w in self.ticks.windows(2) {
            if w[0].1.overlaps(&w[1].1) {
                out.push(format!("colour-bar ticks {} and {} overlap", w[0].0, w[1].0));
            }
        }
        let inside = self.plot.inflate(1.0);
        for (i, l) in self.lines.iter().enumerate() {
            if l.iter().flatten().any(|&(x, y)| !(x >= inside.x0 && x <= inside.x1 && y >= inside.y0 && y <= inside.y1)) {
                out.push(format!("line #{i} leaves the plot"));
            }
        }
        out
    }
}

impl Heatmap {
    /// An empty map of the given captions on the grid `xs` × `ys`
    /// (all cells empty), 900 × 640 px.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>, value_label: impl Into<String>, xs: Vec<f64>, ys: Vec<f64>) -> Self {
        let n = xs.len() * ys.len();
        Heatmap { title: title.into(), x_label: x_label.into(), y_label: y_label.into(), value_label: value_label.into(), xs, ys, values: vec![None; n], value_range: None, lines: Vec::new(), size: (900, 640) }
    }

    /// Sets the values (row-major in y, see [`Heatmap::values`]).
    pub fn with_values(mut self, values: Vec<Option<f64>>) -> Self {
        self.values = values;
        self
    }

    /// Appends an overlaid polyline.
    pub fn with_line(mut self, line: Series) -> Self {
        self.lines.push(line);
        self
    }

    /// Checks the grid: at least 2 × 2 finite ascending centres, one value per
    /// cell, a finite non-empty colour range, a size within 50..=10000 px.
    pub fn validate(&self) -> Result<(), PlotError> {
        self.prepare().map(|_| ())
    }

    fn prepare(&self) -> Result<Prep, PlotError> {
        let (w, h) = self.size;
        if !(50..=10000).contains(&w) || !(50..=10000).contains(&h) {
            return Err(PlotError::InvalidSize { width: w, height: h });
        }
        let edges = |c: &[f64], axis: char| -> Result<Vec<f64>, PlotError> {
            let bad = PlotError::InvalidRange { axis, min: c.first().copied().unwrap_or(f64::NAN), max: c.last().copied().unwrap_or(f64::NAN) };
            if c.len() < 2 || c.iter().any(|v| !v.is_finite()) || c.windows(2).any(|p| p[1] <= p[0]) {
                return Err(bad);
            }
            let mut e = Vec::with_capacity(c.len() + 1);
            e.push(c[0] - 0.5 * (c[1] - c[0]));
            e.extend(c.windows(2).map(|p| 0.5 * (p[0] + p[1])));
            e.push(c[c.len() - 1] + 0.5 * (c[c.len() - 1] - c[c.len() - 2]));
            Ok(e)
        };
        let xe = edges(&self.xs, 'x')?;
        let ye = edges(&self.ys, 'y')?;
        if self.values.len() != self.xs.len() * self.ys.len() {
            return Err(PlotError::NonFinite { series: format!("heatmap values: {} for a {} x {} grid", self.values.len(), self.xs.len(), self.ys.len()) });
        }
        let finite = self.values.iter().flatten().copied().filter(|v| v.is_finite());
        let (lo, hi) = match self.value_range {
            Some(r) => r,
            None => finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v))),
        };
        let (lo, hi) = if lo.is_finite() && hi.is_finite() && lo == hi { (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0)) } else { (lo, hi) };
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(PlotError::InvalidRange { axis: 'z', min: lo, max: hi });
        }
        Ok(Prep { xe, ye, range: (lo, hi) })
    }

    /// The layout drawn (see [`HeatmapLayout`]).
    pub fn layout(&self) -> Result<HeatmapLayout, PlotError> {
        let mut out = None;
        svg_string(self.size, |root| {
            out = Some(self.draw(root)?);
            Ok(())
        })?;
        out.ok_or(PlotError::EmptyChart)
    }

    /// The map as an SVG document.
    pub fn render_svg(&self) -> Result<String, PlotError> {
        svg_string(self.size, |root| self.draw(root).map(|_| ()))
    }

    /// Writes `dir/stem.svg` and `dir/stem.png` (creating `dir`); returns both paths.
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
        self.validate()?;
        let (svg, png) = output_paths(dir, stem)?;
        write_text(&svg, &self.render_svg()?)?;
        let buf = rgb_buffer(self.size, |root| self.draw(root).map(|_| ()))?;
        write_png(&png, self.size, &buf)?;
        Ok(vec![svg, png])
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<HeatmapLayout, PlotError> {
        let prep = self.prepare()?;
        ensure_font()?;
        root.fill(&WHITE).map_err(be)?;
        let (w, h) = root.dim_in_pixel();
        let s = (w as f64 / 900.0).min(h as f64 / 640.0).clamp(0.6, 2.5);
        let side = (190.0 * s) as u32;
        let (main, bar_area) = root.split_horizontally(w.saturating_sub(side));
        let body = if self.title.trim().is_empty() { main.clone() } else { main.titled(&self.title, font(24.0 * s)).map_err(be)? };
        let (x0, x1) = (prep.xe[0], prep.xe[prep.xe.len() - 1]);
        let (y0, y1) = (prep.ye[0], prep.ye[prep.ye.len() - 1]);
        let mut ctx = ChartBuilder::on(&body)
            .margin((14.0 * s) as u32)
            .x_label_area_size((54.0 * s) as u32)
            .y_label_area_size((76.0 * s) as u32)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(be)?;
        ctx.configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style(font(15.0 * s))
            .axis_desc_style(font(18.0 * s))
            .x_label_formatter(&|v| fmt_tick(*v, Some(x1 - x0)))
            .y_label_formatter(&|v| fmt_tick(*v, Some(y1 - y0)))
            .draw()
            .map_err(be)?;
        let (lo, hi) = prep.range;
        let nx = self.xs.len();
        let mut cells = (0usize, 0usize);
        for (j, yw) in prep.ye.windows(2).enumerate() {
            for (i, xw) in prep.xe.windows(2).enumerate() {
                let v = self.values[j * nx + i].filter(|v| v.is_finite());
                let c = match v {
                    Some(v) => {
                        cells.0 += 1;
                        color_at((v - lo) / (hi - lo))
                    }
                    None => {
                        cells.1 += 1;
                        EMPTY_GREY
                    }
                };
                ctx.draw_series(std::iter::once(Rectangle::new([(xw[0], yw[0]), (xw[1], yw[1])], rgb(c).filled()))).map_err(be)?;
            }
        }
        // overlaid lines, clipped to the grid (non-finite points are gaps)
        let (xr, yr) = ctx.plotting_area().get_pixel_range();
        let (bx, by) = body.get_base_pixel();
        let plot = Rect::at((bx + xr.start) as f64, (by + yr.start) as f64, (xr.end - xr.start) as f64, (yr.end - yr.start) as f64);
        let mut lines_px = Vec::new();
        let mut legend_items: Vec<LegendItem> = Vec::new();
        for (k, line) in self.lines.iter().enumerate() {
            let color = line.color.for_series(k);
            let width = line.width.clamp(1, 20);
            let mut segs: Vec<Vec<(f64, f64)>> = Vec::new();
            let mut cur: Vec<(f64, f64)> = Vec::new();
            for &(x, y) in &line.points {
                if x.is_finite() && y.is_finite() && x >= x0 && x <= x1 && y >= y0 && y <= y1 {
                    cur.push((x, y));
                } else if !cur.is_empty() {
                    segs.push(std::mem::take(&mut cur));
                }
            }
            if !cur.is_empty() {
                segs.push(cur);
            }
            let mut px_segs = Vec::new();
            for seg in &segs {
                let px: Vec<(f64, f64)> = seg
                    .iter()
                    .map(|p| {
                        let (a, b) = ctx.backend_coord(p);
                        ((a + bx) as f64, (b + by) as f64)
                    })
                    .collect();
                let style = ShapeStyle { color: rgb(color).to_rgba(), filled: false, stroke_width: width };
                let local: Vec<(f64, f64)> = px.iter().map(|&(a, b)| (a - bx as f64, b - by as f64)).collect();
                if line.style == LineStyle::Solid || local.len() < 2 {
                    body.draw(&PathElement::new(local.iter().map(|&(a, b)| (a.round() as i32, b.round() as i32)).collect::<Vec<_>>(), style)).map_err(be)?;
                } else {
                    let (dash, gap) = dash_pattern(line.style, width);
                    for d in dash_polyline(&local, dash as f64, gap as f64) {
                        body.draw(&PathElement::new(d, style)).map_err(be)?;
                    }
                }
                px_segs.push(px);
            }
            lines_px.push(px_segs);
            if let Some(l) = line.label.as_deref().filter(|l| !l.is_empty()) {
                legend_items.push((l.to_string(), color, line.style, width));
            }
        }
        // colour bar: a vertical strip in the side area, ticks to its right
        let (sx, _) = bar_area.get_base_pixel();
        let bar_w = 22.0 * s;
        let bar = Rect::at(sx as f64 + 14.0 * s, plot.y0, bar_w, 0.55 * plot.height());
        let steps = 64;
        for k in 0..steps {
            let t0 = k as f64 / steps as f64;
            let t1 = (k + 1) as f64 / steps as f64;
            let ya = bar.y1 - t1 * bar.height();
            let yb = bar.y1 - t0 * bar.height();
            let c = color_at(0.5 * (t0 + t1));
            root.draw(&Rectangle::new([(bar.x0.round() as i32, ya.floor() as i32), (bar.x1.round() as i32, yb.ceil() as i32)], rgb(c).filled())).map_err(be)?;
        }
        root.draw(&Rectangle::new([(bar.x0.round() as i32, bar.y0.round() as i32), (bar.x1.round() as i32, bar.y1.round() as i32)], BLACK.stroke_width(1))).map_err(be)?;
        let tick_font = 14.0 * s;
        let mut ticks = Vec::new();
        for v in nice_ticks(lo, hi) {
            let y = bar.y1 - (v - lo) / (hi - lo) * bar.height();
            let text = fmt_tick(v, Some(hi - lo));
            let (tw, th) = text_extent(&text, tick_font);
            let r = Rect::at(bar.x1 + 6.0 * s, y - 0.5 * th, tw, th);
            root.draw(&PathElement::new(vec![(bar.x1.round() as i32, y.round() as i32), ((bar.x1 + 4.0 * s).round() as i32, y.round() as i32)], BLACK.stroke_width(1))).map_err(be)?;
            root.draw(&Text::new(text, (r.x0.round() as i32, y.round() as i32), font(tick_font).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(be)?;
            ticks.push((v, r));
        }
        // the bar's caption above it would collide with the title: below it
        let cap_font = 15.0 * s;
        let (_, ch) = text_extent(&self.value_label, cap_font);
        let cap_y = bar.y1 + 10.0 * s;
        root.draw(&Text::new(self.value_label.clone(), (bar.x0.round() as i32, cap_y.round() as i32), font(cap_font).pos(Pos::new(HPos::Left, VPos::Top)))).map_err(be)?;
        // legend of the lines, below the caption
        let legend = if legend_items.is_empty() {
            None
        } else {
            let lf = 13.0 * s;
            let (_, th) = text_extent("Ag", lf);
            let row = 1.5 * th;
            let top = cap_y + ch + 14.0 * s;
            let sample = 26.0 * s;
            let tw = legend_items.iter().map(|it| text_extent(&it.0, lf).0).fold(0.0, f64::max);
            let r = Rect::at(bar.x0, top, sample + 6.0 * s + tw, row * legend_items.len() as f64);
            for (k, (text, color, style, width)) in legend_items.iter().enumerate() {
                let y = top + row * (k as f64 + 0.5);
                let st = ShapeStyle { color: rgb(*color).to_rgba(), filled: false, stroke_width: *width };
                let seg = [(r.x0, y), (r.x0 + sample, y)];
                if *style == LineStyle::Solid {
                    root.draw(&PathElement::new(vec![(seg[0].0 as i32, y as i32), (seg[1].0 as i32, y as i32)], st)).map_err(be)?;
                } else {
                    let (d, g) = dash_pattern(*style, *width);
                    for piece in dash_polyline(&seg, d as f64, g as f64) {
                        root.draw(&PathElement::new(piece, st)).map_err(be)?;
                    }
                }
                root.draw(&Text::new(text.clone(), ((r.x0 + sample + 6.0 * s) as i32, y as i32), font(lf).pos(Pos::new(HPos::Left, VPos::Center)))).map_err(be)?;
            }
            Some(r)
        };
        Ok(HeatmapLayout { plot, colorbar: bar, value_range: (lo, hi), ticks, cells, lines: lines_px, legend })
    }
}

/// A legend line: text, colour, style, width.
type LegendItem = (String, (u8, u8, u8), LineStyle, u32);

struct Prep {
    xe: Vec<f64>,
    ye: Vec<f64>,
    range: (f64, f64),
}

/// Round tick values inside `[lo, hi]`: steps of 1, 2 or 5 times a power of
/// ten, 3 to 7 of them.
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    let raw = span / 5.0;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * p).find(|st| span / st <= 6.0).unwrap_or(10.0 * p);
    let first = (lo / step).ceil() * step;
    let mut out = Vec::new();
    let mut v = first;
    while v <= hi + 1e-9 * span {
        out.push(if v.abs() < 1e-12 * span { 0.0 } else { v });
        v += step;
    }
    out
}

#[cfg(test)]
mod tests {
    #[test]
    fn scale_ends_and_ticks() {
        assert_eq!(super::color_at(0.0), (68, 1, 84));
        assert_eq!(super::color_at(1.0), (253, 231, 37));
        let t = super::nice_ticks(0.0, 37.0);
        assert_eq!(t, vec![0.0, 10.0, 20.0, 30.0]);
    }
}

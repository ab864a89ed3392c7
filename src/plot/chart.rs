//! Chart description types (pure data) and their validation / preparation
//! into drawable, clipped polylines.

use super::style::{Color, LegendPosition, LineStyle, MarkerShape};
use super::PlotError;

/// Default output size in pixels (PNG) / user units (SVG).
pub const DEFAULT_SIZE: (u32, u32) = (900, 600);

/// One curve: a polyline through `points`, in order.
///
/// Points with a non-finite coordinate (NaN, ±∞) — and, on a log-x chart,
/// points with `x <= 0` — are *gaps*: the polyline is split there into
/// separate segments, so a branch with a hole is drawn with a hole.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend entry; `None` keeps the series out of the legend.
    pub label: Option<String>,
    /// Data points `(x, y)` in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Solid, dashed or dotted stroke.
    pub style: LineStyle,
    /// Line colour ([`Color::Auto`]: palette entry of the series index).
    pub color: Color,
    /// Stroke width in pixels (0 draws no line, only markers if enabled;
    /// values above 50 are drawn as 50).
    pub width: u32,
    /// Also draw a small filled circle at every finite data point.
    pub markers: bool,
}

impl Series {
    /// A solid, automatically coloured, 2 px wide line without point markers.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: Some(label.into()),
            points,
            style: LineStyle::Solid,
            color: Color::Auto,
            width: 2,
            markers: false,
        }
    }

    /// Like [`Series::new`] but without a legend entry.
    pub fn unlabeled(points: Vec<(f64, f64)>) -> Self {
        Series {
            label: None,
            ..Series::new("", points)
        }
    }

    /// Builds a series from separate `x` and `y` slices (zipped; the
    /// shorter one decides the length).
    pub fn from_xy(label: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        Series::new(label, x.iter().copied().zip(y.iter().copied()).collect())
    }

    /// Sets the line style.
    pub fn style(mut self, style: LineStyle) -> Self {
        self.style = style;
        self
    }

    /// Shorthand for `.style(LineStyle::Dashed)`.
    pub fn dashed(self) -> Self {
        self.style(LineStyle::Dashed)
    }

    /// Shorthand for `.style(LineStyle::Dotted)`.
    pub fn dotted(self) -> Self {
        self.style(LineStyle::Dotted)
    }

    /// Sets the colour.
    pub fn color(mut self, color: Color) -> Self {
        self.color = color;
        self
    }

    /// Sets the stroke width in pixels.
    pub fn width(mut self, width: u32) -> Self {
        self.width = width;
        self
    }

    /// Enables or disables per-point markers.
    pub fn markers(mut self, on: bool) -> Self {
        self.markers = on;
        self
    }

    /// Name used in error messages: the label, or `#index`.
    pub(crate) fn name(&self, index: usize) -> String {
        match &self.label {
            Some(l) if !l.is_empty() => l.clone(),
            _ => format!("#{index}"),
        }
    }
}

/// A single special point (e.g. a fold or Hopf bifurcation).
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Abscissa.
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// Text drawn next to the point (e.g. `"LP"`, `"H₁"`).
    pub label: Option<String>,
    /// Legend entry for this kind of point (e.g. `"fold"`); markers sharing
    /// the same entry text, shape and colour produce one legend line.
    pub legend: Option<String>,
    /// Glyph shape.
    pub shape: MarkerShape,
    /// Colour ([`Color::Auto`]: black).
    pub color: Color,
    /// Glyph radius in pixels (drawn clamped to 1..=100).
    pub size: u32,
}

impl Marker {
    /// A black circle of radius 5 px at `(x, y)` without text.
    pub fn new(x: f64, y: f64) -> Self {
        Marker {
            x,
            y,
            label: None,
            legend: None,
            shape: MarkerShape::Circle,
            color: Color::Auto,
            size: 5,
        }
    }

    /// Sets the text drawn next to the point.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// Sets the legend entry.
    pub fn legend(mut self, legend: impl Into<String>) -> Self {
        self.legend = Some(legend.into());
        self
    }

    /// Sets the shape.
    pub fn shape(mut self, shape: MarkerShape) -> Self {
        self.shape = shape;
        self
    }

    /// Sets the colour.
    pub fn color(mut self, color: Color) -> Self {
        self.color = color;
        self
    }

    /// Sets the glyph radius in pixels.
    pub fn size(mut self, size: u32) -> Self {
        self.size = size;
        self
    }
}

/// A translucent vertical strip `x0 ≤ x ≤ x1` spanning the full height of
/// the plot (e.g. a motion regime). `±∞` bounds extend to the plot edge.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Left edge (may be `-∞`).
    pub x0: f64,
    /// Right edge (may be `+∞`).
    pub x1: f64,
    /// Text drawn at the top of the strip.
    pub label: Option<String>,
    /// Fill colour, drawn at low opacity ([`Color::Auto`]: light palette hues).
    pub color: Color,
}

impl Band {
    /// An automatically coloured band between `x0` and `x1` (either order).
    pub fn new(x0: f64, x1: f64) -> Self {
        Band {
            x0,
            x1,
            label: None,
            color: Color::Auto,
        }
    }

    /// Sets the text drawn at the top of the strip.
    pub fn label(mut self, label: impl Into<String>) -> Self {
        self.label = Some(label.into());
        self
    }

    /// Sets the colour.
    pub fn color(mut self, color: Color) -> Self {
        self.color = color;
        self
    }
}

/// A complete 2-D line chart: the only input the renderer needs.
///
/// Build with [`Chart::new`] and the chained setters, or fill the public
/// fields directly; write with [`Chart::save_svg`], [`Chart::save_png`] or
/// [`Chart::save`].
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title above the plot (empty: no title, more room for the plot).
    pub title: String,
    /// Horizontal axis caption, units included (any Unicode, e.g. `"ω / ω₀"`).
    pub x_label: String,
    /// Vertical axis caption, units included.
    pub y_label: String,
    /// Curves, drawn in order (later on top).
    pub series: Vec<Series>,
    /// Special points, drawn above all curves.
    pub markers: Vec<Marker>,
    /// Shaded vertical regions, drawn below all curves.
    pub bands: Vec<Band>,
    /// Fixed x range `(min, max)`; `None`: data extent plus a small margin.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range `(min, max)`; `None`: data extent plus a small margin.
    pub y_range: Option<(f64, f64)>,
    /// Logarithmic x axis (e.g. for frequency sweeps).
    pub log_x: bool,
    /// Legend placement (only labelled items appear).
    pub legend: LegendPosition,
    /// Output size `(width, height)` in pixels; default [`DEFAULT_SIZE`].
    pub size: (u32, u32),
}

impl Default for Chart {
    fn default() -> Self {
        Chart::new("", "", "")
    }
}

impl Chart {
    /// An empty chart with the given title and axis captions, default size,
    /// linear axes, automatic ranges and the legend at the upper right.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Chart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            markers: Vec::new(),
            bands: Vec::new(),
            x_range: None,
            y_range: None,
            log_x: false,
            legend: LegendPosition::UpperRight,
            size: DEFAULT_SIZE,
        }
    }

    /// Appends a series.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Appends a marker.
    pub fn with_marker(mut self, marker: Marker) -> Self {
        self.markers.push(marker);
        self
    }

    /// Appends a band.
    pub fn with_band(mut self, band: Band) -> Self {
        self.bands.push(band);
        self
    }

    /// Fixes the x range.
    pub fn x_range(mut self, min: f64, max: f64) -> Self {
        self.x_range = Some((min, max));
        self
    }

    /// Fixes the y range.
    pub fn y_range(mut self, min: f64, max: f64) -> Self {
        self.y_range = Some((min, max));
        self
    }

    /// Switches the logarithmic x axis on or off.
    pub fn log_x(mut self, on: bool) -> Self {
        self.log_x = on;
        self
    }

    /// Sets the legend position.
    pub fn legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }

    /// Sets the output size in pixels.
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// Checks the chart and resolves ranges, gaps and clipping without
    /// drawing anything. Rendering calls this first, so every error the
    /// `save_*` methods can report (other than I/O and backend failures)
    /// is reported here too.
    pub fn validate(&self) -> Result<(), PlotError> {
        self.prepare().map(|_| ())
    }

    /// Validation + preparation shared by all back-ends.
    pub(crate) fn prepare(&self) -> Result<Prepared, PlotError> {
        let (w, h) = self.size;
        if !size_ok((w, h)) {
            return Err(PlotError::InvalidSize {
                width: w,
                height: h,
            });
        }
        if self.series.iter().all(|s| s.points.is_empty()) && self.markers.is_empty() {
            return Err(PlotError::EmptyChart);
        }
        let log = self.log_x;
        let usable = |x: f64, y: f64| x.is_finite() && y.is_finite() && (!log || x > 0.0);
        for (i, s) in self.series.iter().enumerate() {
            if !s.points.is_empty() && !s.points.iter().any(|&(x, y)| usable(x, y)) {
                return Err(PlotError::NonFinite { series: s.name(i) });
            }
        }
        for (i, m) in self.markers.iter().enumerate() {
            if !usable(m.x, m.y) {
                let name = m
                    .label
                    .clone()
                    .or_else(|| m.legend.clone())
                    .unwrap_or_default();
                return Err(PlotError::NonFinite {
                    series: format!("marker #{i} {name}").trim_end().to_string(),
                });
            }
        }
        for (i, b) in self.bands.iter().enumerate() {
            if b.x0.is_nan() || b.x1.is_nan() {
                return Err(PlotError::NonFinite {
                    series: format!("band #{i}"),
                });
            }
        }

        // Data extent (in "u" space: log10 x on log charts).
        let to_u = |x: f64| if log { x.log10() } else { x };
        let mut xs: Vec<f64> = Vec::new();
        let mut ys: Vec<f64> = Vec::new();
        for s in &self.series {
            for &(x, y) in &s.points {
                if usable(x, y) {
                    xs.push(to_u(x));
                    ys.push(y);
                }
            }
        }
        for m in &self.markers {
            xs.push(to_u(m.x));
            ys.push(m.y);
        }
        for b in &self.bands {
            for x in [b.x0, b.x1] {
                if x.is_finite() && (!log || x > 0.0) {
                    xs.push(to_u(x));
                }
            }
        }

        let (u0, u1) = match self.x_range {
            Some((a, b)) => {
                if !(a.is_finite() && b.is_finite() && a < b && (!log || a > 0.0))
                    || !wide_enough(a, b)
                {
                    return Err(PlotError::InvalidRange {
                        axis: 'x',
                        min: a,
                        max: b,
                    });
                }
                (to_u(a), to_u(b))
            }
            None => auto_range(&xs, 0.03).ok_or(PlotError::InvalidRange {
                axis: 'x',
                min: f64::NAN,
                max: f64::NAN,
            })?,
        };
        let (y0, y1) = match self.y_range {
            Some((a, b)) => {
                if !(a.is_finite() && b.is_finite() && a < b && wide_enough(a, b)) {
                    return Err(PlotError::InvalidRange {
                        axis: 'y',
                        min: a,
                        max: b,
                    });
                }
                (a, b)
            }
            None => {
                // Auto y: only points inside the x window count.
                let inside: Vec<f64> = xs
                    .iter()
                    .zip(ys.iter())
                    .filter(|(u, _)| **u >= u0 && **u <= u1)
                    .map(|(_, y)| *y)
                    .collect();
                let src = if inside.is_empty() { &ys } else { &inside };
                auto_range(src, 0.06).ok_or(PlotError::InvalidRange {
                    axis: 'y',
                    min: f64::NAN,
                    max: f64::NAN,
                })?
            }
        };
        let from_u = |u: f64| if log { 10f64.powf(u) } else { u };
        let (x0, x1) = (from_u(u0), from_u(u1));
        if !(x0.is_finite() && x1.is_finite() && x0 < x1 && (x1 - x0).is_finite()) {
            return Err(PlotError::InvalidRange {
                axis: 'x',
                min: x0,
                max: x1,
            });
        }
        if !(y1 - y0 > 0.0 && (y1 - y0).is_finite()) {
            return Err(PlotError::InvalidRange {
                axis: 'y',
                min: y0,
                max: y1,
            });
        }

        // Split at gaps, clip to the window (in u space), map back.
        let window = (u0, u1, y0, y1);
        let segments = self
            .series
            .iter()
            .map(|s| {
                let mut out = Vec::new();
                let mut run: Vec<(f64, f64)> = Vec::new();
                for &(x, y) in &s.points {
                    if usable(x, y) {
                        run.push((to_u(x), y));
                    } else if !run.is_empty() {
                        clip_polyline(&run, window, &mut out);
                        run.clear();
                    }
                }
                clip_polyline(&run, window, &mut out);
                out.into_iter()
                    .map(|seg| {
                        seg.into_iter()
                            .map(|(u, y)| (from_u(u).clamp(x0, x1), y))
                            .collect()
                    })
                    .collect()
            })
            .collect();
        let markers_inside = self
            .markers
            .iter()
            .map(|m| {
                let u = to_u(m.x);
                u >= u0 && u <= u1 && m.y >= y0 && m.y <= y1
            })
            .collect();
        let bands = self
            .bands
            .iter()
            .map(|b| {
                let (a, c) = if b.x0 <= b.x1 {
                    (b.x0, b.x1)
                } else {
                    (b.x1, b.x0)
                };
                let a = if a.is_finite() && (!log || a > 0.0) {
                    a.max(x0)
                } else {
                    x0
                };
                let c = if c.is_finite() { c.min(x1) } else { x1 };
                (a < c).then_some((a, c))
            })
            .collect();
        Ok(Prepared {
            x: (x0, x1),
            y: (y0, y1),
            segments,
            markers_inside,
            bands,
        })
    }
}

/// A validated chart: ranges resolved, polylines split and clipped.
#[derive(Debug, Clone)]
pub(crate) struct Prepared {
    /// Final x range (data units, not log).
    pub x: (f64, f64),
    /// Final y range.
    pub y: (f64, f64),
    /// Per series: its drawable segments (each ≥ 1 point, inside the window).
    pub segments: Vec<Vec<Vec<(f64, f64)>>>,
    /// Per marker: whether it lies inside the window.
    pub markers_inside: Vec<bool>,
    /// Per band: its visible x extent, if any.
    pub bands: Vec<Option<(f64, f64)>>,
}

/// Whether a picture size is within 50..=10000 px per side.
pub(crate) fn size_ok((w, h): (u32, u32)) -> bool {
    (50..=MAX_SIDE).contains(&w) && (50..=MAX_SIDE).contains(&h)
}

/// Largest accepted picture side in pixels.
pub(crate) const MAX_SIDE: u32 = 10_000;

/// Whether `[a, b]` is resolvable in f64 tick arithmetic (relative span
/// above 1e-9).
fn wide_enough(a: f64, b: f64) -> bool {
    b - a > 1e-9 * a.abs().max(b.abs())
}

/// `[min, max]` of `v` widened by `margin` × span on each side; degenerate
/// spans get a unit-ish window. `None` if empty or non-finite.
fn auto_range(v: &[f64], margin: f64) -> Option<(f64, f64)> {
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lo.is_finite() && hi.is_finite()) {
        return None;
    }
    let span = hi - lo;
    if !span.is_finite() {
        return None;
    }
    let (a, b) = if span > 1e-9 * lo.abs().max(hi.abs()) && span.is_finite() {
        (lo - margin * span, hi + margin * span)
    } else {
        let mid = 0.5 * (lo + hi);
        let d = if mid.abs() < 1e-300 {
            1.0
        } else {
            0.1 * mid.abs()
        };
        let (lo, hi) = (mid, mid);
        (lo - d, hi + d)
    };
    (a.is_finite() && b.is_finite() && a < b).then_some((a, b))
}

/// The parameter interval `[t0, t1]` of the segment `p + t (q - p)`,
/// `0 <= t <= 1`, inside the rectangle `(x0, x1, y0, y1)` (Liang–Barsky);
/// `None` if it misses. `strict`: only the open interior counts (touching
/// an edge is a miss).
pub(crate) fn liang_barsky(
    p: (f64, f64),
    q: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    strict: bool,
) -> Option<(f64, f64)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pk, qk) in [(-dx, p.0 - x0), (dx, x1 - p.0), (-dy, p.1 - y0), (dy, y1 - p.1)] {
        if pk == 0.0 {
            if qk < 0.0 || (strict && qk <= 0.0) {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 || (strict && t0 >= t1) {
                return None;
            }
        }
    }
    Some((t0, t1))
}

/// Clips the polyline `pts` to the rectangle `(x0, x1, y0, y1)` and appends
/// the visible pieces to `out` (Liang–Barsky per segment).
fn clip_polyline(
    pts: &[(f64, f64)],
    (x0, x1, y0, y1): (f64, f64, f64, f64),
    out: &mut Vec<Vec<(f64, f64)>>,
) {
    let inside = |p: (f64, f64)| p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1;
    if pts.len() == 1 {
        if inside(pts[0]) {
            out.push(vec![pts[0]]);
        }
        return;
    }
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for w in pts.windows(2) {
        let (p, q) = (w[0], w[1]);
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let clip = liang_barsky(p, q, (x0, x1, y0, y1), false);
        let visible = clip.is_some();
        let (t0, t1) = clip.unwrap_or((0.0, 1.0));
        if !visible {
            if cur.len() > 1 {
                out.push(std::mem::take(&mut cur));
            }
            cur.clear();
            continue;
        }
        let a = (p.0 + t0 * dx, p.1 + t0 * dy);
        let b = (p.0 + t1 * dx, p.1 + t1 * dy);
        if cur.is_empty() || t0 > 0.0 {
            if cur.len() > 1 {
                out.push(std::mem::take(&mut cur));
            }
            cur = vec![a];
        }
        cur.push(b);
        if t1 < 1.0 {
            out.push(std::mem::take(&mut cur));
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_keeps_inside_and_cuts_outside() {
        let mut out = Vec::new();
        clip_polyline(
            &[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.5, 0.5)],
            (-1.0, 1.0, -1.0, 1.0),
            &mut out,
        );
        assert_eq!(out.len(), 2);
        assert_eq!(out[0], vec![(0.0, 0.0), (1.0, 0.0)]);
        assert_eq!(out[1].last(), Some(&(0.5, 0.5)));
        assert!((out[1][0].0 - 1.0).abs() < 1e-12 && (out[1][0].1 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn auto_range_has_margin() {
        let (a, b) = auto_range(&[0.0, 10.0], 0.05).unwrap();
        assert!((a + 0.5).abs() < 1e-12 && (b - 10.5).abs() < 1e-12);
        let (a, b) = auto_range(&[3.0], 0.05).unwrap();
        assert!(a < 3.0 && b > 3.0);
        assert!(auto_range(&[], 0.05).is_none());
    }

    #[test]
    fn nan_splits_series() {
        let c = Chart::new("t", "x", "y").with_series(Series::new(
            "s",
            vec![
                (0.0, 0.0),
                (1.0, 1.0),
                (f64::NAN, 0.0),
                (2.0, 0.0),
                (3.0, 1.0),
            ],
        ));
        let p = c.prepare().unwrap();
        assert_eq!(p.segments[0].len(), 2);
    }
}

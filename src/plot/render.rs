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
fn ensure_font() -> Result<(), PlotError> {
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

fn font(size: f64) -> TextStyle<'static> {
    TextStyle::from((FontFamily::Name(FONT_FAMILY), size)).color(&BLACK)
}

/// Text style with the embedded font for titles drawn outside a chart.
pub(crate) fn title_style(size: f64) -> TextStyle<'static> {
    font(size)
}

fn be<E: std::fmt::Display>(e: E) -> PlotError {
    PlotError::Backend(e.to_string())
}

fn rgb((r, g, b): (u8, u8, u8)) -> RGBColor {
    RGBColor(r, g, b)
}

/// Draws `chart` filling `area` (any plotters backend). Validates first.
pub(crate) fn draw_chart<DB: DrawingBackend>(
    chart: &Chart,
    area: &DrawingArea<DB, Shift>,
) -> Result<(), PlotError> {
    let prep = chart.prepare()?;
    ensure_font()?;
    area.fill(&WHITE).map_err(be)?;
    let (w, h) = area.dim_in_pixel();
    let s = (w as f64 / 900.0).min(h as f64 / 600.0).clamp(0.85, 2.5);
    let (x0, x1) = prep.x;
    let (y0, y1) = prep.y;
    let mut builder = ChartBuilder::on(area);
    if !chart.title.trim().is_empty() {
        builder.caption(&chart.title, font(27.0 * s));
    }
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
        draw_body(&mut ctx, chart, &prep, s)
    } else {
        let mut ctx = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(be)?;
        draw_body(&mut ctx, chart, &prep, s)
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
fn fmt_tick(v: f64, span: Option<f64>) -> String {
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

/// Dash length and gap (pixels) for a stroke of width `w`.
fn dash_pattern(style: LineStyle, w: u32) -> (u32, u32) {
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

    let mut any_legend = false;
    for (i, (series, segs)) in chart.series.iter().zip(&prep.segments).enumerate() {
        let color = rgb(series.color.for_series(i));
        let w = series.width.min(50);
        let style = ShapeStyle {
            color: color.to_rgba(),
            filled: false,
            stroke_width: w,
        };
        let (dash, gap) = dash_pattern(series.style, w);
        for seg in segs.iter().filter(|seg| seg.len() >= 2 && w > 0) {
            match series.style {
                LineStyle::Solid => ctx
                    .draw_series(LineSeries::new(seg.iter().copied(), style))
                    .map(|_| ()),
                _ => ctx
                    .draw_series(DashedLineSeries::new(seg.iter().copied(), dash, gap, style))
                    .map(|_| ()),
            }
            .map_err(be)?;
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
        if let Some(label) = series.label.as_deref().filter(|l| !l.is_empty()) {
            any_legend = true;
            let line_style = series.style;
            let markers = series.markers || w == 0;
            let ls = (36.0 * s) as i32;
            ctx.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                .map_err(be)?
                .label(label)
                .legend(move |(x, y)| Glyph {
                    at: (x, y),
                    kind: GlyphKind::Line {
                        len: if w == 0 { 0 } else { ls },
                        style,
                        dash: (line_style != LineStyle::Solid).then_some((dash, gap)),
                        dot: markers.then_some((r, color)),
                    },
                });
        }
    }

    // Special points on top.
    let mut legend_seen: Vec<(String, MarkerShape, (u8, u8, u8))> = Vec::new();
    for (m, inside) in chart.markers.iter().zip(&prep.markers_inside) {
        let color = m.color.for_marker();
        let r = m.size.clamp(1, 100) as i32;
        if *inside {
            let (shape, c) = (m.shape, rgb(color));
            ctx.draw_series(std::iter::once(Glyph {
                at: (m.x, m.y),
                kind: GlyphKind::Shape { shape, r, color: c },
            }))
            .map_err(be)?;
            if let Some(label) = m.label.as_deref().filter(|l| !l.is_empty()) {
                let style = font(16.0 * s).pos(Pos::new(HPos::Left, VPos::Bottom));
                ctx.draw_series(std::iter::once(
                    EmptyElement::at((m.x, m.y))
                        + Text::new(label.to_string(), (r + 3, -(r + 2)), style),
                ))
                .map_err(be)?;
            }
        }
        if let Some(entry) = m.legend.as_deref().filter(|l| !l.is_empty()) {
            let key = (entry.to_string(), m.shape, color);
            if !legend_seen.contains(&key) {
                legend_seen.push(key);
                any_legend = true;
                let (shape, c) = (m.shape, rgb(color));
                let off = (12.0 * s) as i32;
                ctx.draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
                    .map_err(be)?
                    .label(entry)
                    .legend(move |(x, y)| Glyph {
                        at: (x + off, y),
                        kind: GlyphKind::Shape { shape, r, color: c },
                    });
            }
        }
    }

    if any_legend && chart.legend != LegendPosition::None {
        let pos = match chart.legend {
            LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
            LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
            LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
            LegendPosition::UpperMiddle => SeriesLabelPosition::UpperMiddle,
            LegendPosition::LowerMiddle => SeriesLabelPosition::LowerMiddle,
            LegendPosition::UpperRight | LegendPosition::None => SeriesLabelPosition::UpperRight,
        };
        ctx.configure_series_labels()
            .position(pos)
            .margin((12.0 * s) as u32)
            .legend_area_size((46.0 * s) as u32)
            .label_font(font(17.0 * s))
            .background_style(WHITE.mix(0.9))
            .border_style(RGBColor(120, 120, 120))
            .draw()
            .map_err(be)?;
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
    /// Renders the chart as an SVG document (text as `<text>` elements with
    /// font-family `"DejaVu Sans, Verdana, sans-serif"`).
    pub fn render_svg(&self) -> Result<String, PlotError> {
        svg_string(self.size, |root| draw_chart(self, root))
    }

    /// Renders the chart into a packed 8-bit RGB pixel buffer of
    /// `size.0 * size.1 * 3` bytes, row-major, top row first. Text uses the
    /// embedded font, so no system fonts are needed.
    pub fn render_rgb(&self) -> Result<Vec<u8>, PlotError> {
        self.prepare()?;
        rgb_buffer(self.size, |root| draw_chart(self, root))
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

//! A grid of chart panels written as one picture.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::chart::Chart;
use super::layout::Layout;
use super::render::{self, draw_chart};
use super::PlotError;

/// Several [`Chart`]s laid out row by row in a grid with `cols` columns
/// (e.g. speed and pitch against frequency, side by side).
///
/// Each panel gets `panel_size` pixels; the panels' own `size` fields are
/// ignored. An optional overall title sits above the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Overall title (empty: none).
    pub title: String,
    /// Panels in row-major order.
    pub panels: Vec<Chart>,
    /// Number of columns (`0` is treated as `1`).
    pub cols: usize,
    /// Size of one panel in pixels.
    pub panel_size: (u32, u32),
}

impl Figure {
    /// An empty figure with `cols` columns and 600×420 px panels.
    pub fn new(cols: usize) -> Self {
        Figure {
            title: String::new(),
            panels: Vec::new(),
            cols,
            panel_size: (600, 420),
        }
    }

    /// Sets the overall title.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = title.into();
        self
    }

    /// Appends a panel.
    pub fn with_panel(mut self, chart: Chart) -> Self {
        self.panels.push(chart);
        self
    }

    /// Sets the size of one panel in pixels.
    pub fn panel_size(mut self, width: u32, height: u32) -> Self {
        self.panel_size = (width, height);
        self
    }

    fn grid(&self) -> (usize, usize) {
        let cols = self.cols.max(1).min(self.panels.len().max(1));
        (self.panels.len().div_ceil(cols), cols)
    }

    fn title_height(&self) -> u32 {
        if self.title.trim().is_empty() {
            0
        } else {
            50
        }
    }

    /// Total output size in pixels: the panel grid plus the title strip.
    pub fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        let clamp = |v: u64| v.min(u32::MAX as u64) as u32;
        (
            clamp(self.panel_size.0 as u64 * cols as u64),
            clamp(self.panel_size.1 as u64 * rows as u64 + self.title_height() as u64),
        )
    }

    /// Checks every panel (see [`Chart::validate`]); an empty figure is
    /// [`PlotError::EmptyChart`].
    pub fn validate(&self) -> Result<(), PlotError> {
        if self.panels.is_empty() {
            return Err(PlotError::EmptyChart);
        }
        let (width, height) = self.size();
        if !super::chart::size_ok((width, height)) {
            return Err(PlotError::InvalidSize { width, height });
        }
        for p in &self.panels {
            let mut p = p.clone();
            p.size = self.panel_size;
            p.validate()?;
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<Vec<Layout>, PlotError> {
        self.validate()?;
        root.fill(&WHITE)
            .map_err(|e| PlotError::Backend(e.to_string()))?;
        let th = self.title_height();
        let (top, body) = root.split_vertically(th);
        if th > 0 {
            draw_chart_title(&top, &self.title)?;
        }
        let (rows, cols) = self.grid();
        let mut out = Vec::with_capacity(self.panels.len());
        for (area, chart) in body.split_evenly((rows, cols)).iter().zip(&self.panels) {
            out.push(draw_chart(chart, area)?);
        }
        Ok(out)
    }

    /// The layout of every panel as drawn (see [`Chart::layout`]).
    pub fn layouts(&self) -> Result<Vec<Layout>, PlotError> {
        self.validate()?;
        let mut out = Vec::new();
        render::svg_string(self.size(), |root| {
            out = self.draw(root)?;
            Ok(())
        })?;
        Ok(out)
    }

    /// Renders the figure as an SVG document.
    pub fn render_svg(&self) -> Result<String, PlotError> {
        self.validate()?;
        render::svg_string(self.size(), |root| self.draw(root).map(|_| ()))
    }

    /// Renders the figure into a packed 8-bit RGB buffer of [`Figure::size`].
    pub fn render_rgb(&self) -> Result<Vec<u8>, PlotError> {
        self.validate()?;
        render::rgb_buffer(self.size(), |root| self.draw(root).map(|_| ()))
    }

    /// Writes the figure as SVG to `path`.
    pub fn save_svg(&self, path: &Path) -> Result<(), PlotError> {
        let svg = self.render_svg()?;
        render::write_text(path, &svg)
    }

    /// Writes the figure as PNG to `path`.
    pub fn save_png(&self, path: &Path) -> Result<(), PlotError> {
        let rgb = self.render_rgb()?;
        render::write_png(path, self.size(), &rgb)
    }

    /// Creates `dir` if needed and writes `dir/stem.svg` and `dir/stem.png`;
    /// returns both paths (SVG first).
    pub fn save(&self, dir: &Path, stem: &str) -> Result<Vec<PathBuf>, PlotError> {
        self.validate()?;
        let (svg, png) = render::output_paths(dir, stem)?;
        self.save_svg(&svg)?;
        self.save_png(&png)?;
        Ok(vec![svg, png])
    }
}

fn draw_chart_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let style = render::title_style(28.0).pos(plotters::style::text_anchor::Pos::new(
        plotters::style::text_anchor::HPos::Center,
        plotters::style::text_anchor::VPos::Center,
    ));
    area.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, h as i32 / 2),
        style,
    ))
    .map_err(|e| PlotError::Backend(e.to_string()))
}

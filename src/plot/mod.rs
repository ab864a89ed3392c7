//! Pictures: publication-style 2-D line charts and colour maps
//! ([`Heatmap`]: values on a grid, a colour bar, overlaid boundary lines)
//! written as SVG and PNG.
//!
//! This layer knows **nothing of physics**. It does not import any other
//! module of the crate; the physics modules (branches, continuation,
//! simulation) turn their results into plain data — [`Series`] of `(x, y)`
//! points, special [`Marker`]s (bifurcation points), shaded [`Band`]s
//! (regimes) — put them in a [`Chart`] (or several charts in a [`Figure`])
//! and call [`Chart::save`]. Data in, files out.
//!
//! Rendering uses [`plotters`] with an **embedded font** (DejaVu Sans,
//! `assets/fonts/`), rasterised with `ab_glyph` (and registered with
//! plotters for text layout), so PNG text renders on machines without any
//! system fonts; the glyph set
//! covers Greek and other symbols common in axis captions (ω, δ, μ, ₀, ²,
//! °, ±, ×). SVG output refers to the font by family name
//! (`"DejaVu Sans, Verdana, sans-serif"`). PNGs are encoded with the `png`
//! crate; no other image codec is linked.
//!
//! Conventions:
//!
//! * Non-finite points (and `x <= 0` on a log-x chart) are gaps: a series is
//!   split there into separate polylines. A series with points but none
//!   drawable is [`PlotError::NonFinite`].
//! * Missing ranges are the data extent plus a small margin (3 % in x, 6 %
//!   in y); everything is clipped to the plot window.
//! * Colours default to the colour-blind-friendly Okabe–Ito [`PALETTE`].
//! * Marker labels never collide and the legend covers no data: the
//!   renderer places both first ([`layout`]) and [`Chart::layout`] returns
//!   the pixel boxes it drew, for tests.
//! * Dashed and dotted lines are dashed along their arc length in pixels,
//!   so densely sampled curves are dashed too.
//!
//! ```no_run
//! use nanoswim::plot::{Chart, Series, Marker, MarkerShape, Band};
//! let chart = Chart::new("Tail deflection", "ω / ω₀", "δ (rad)")
//!     .with_series(Series::new("stable", vec![(0.0, 0.0), (1.0, 0.4)]))
//!     .with_series(Series::new("unstable", vec![(1.0, 0.4), (2.0, 0.1)]).dashed())
//!     .with_marker(Marker::new(1.0, 0.4).shape(MarkerShape::Square).label("LP").legend("fold"))
//!     .with_band(Band::new(1.0, 2.0).label("tumbling"));
//! let files = chart.save(std::path::Path::new("out"), "deflection")?;
//! # Ok::<(), nanoswim::plot::PlotError>(())
//! ```

mod chart;
mod figure;
mod heatmap;
pub mod layout;
mod raster;
mod render;
mod style;

pub use chart::{Band, Chart, Marker, Series, DEFAULT_SIZE};
pub use figure::Figure;
pub use heatmap::{color_at, Heatmap, HeatmapLayout, EMPTY_GREY};
pub use layout::{LabelBox, Layout, Rect};
pub use style::{Color, LegendPosition, LineStyle, MarkerShape, PALETTE};

use std::path::PathBuf;

/// Everything that can go wrong while plotting. Rendering never panics on
/// bad data; it returns one of these.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Creating a directory or writing a file failed.
    #[error("I/O error at {path}: {source}")]
    Io {
        /// The file or directory concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The drawing backend (plotters) or the PNG encoder failed.
    #[error("plot backend error: {0}")]
    Backend(String),
    /// Nothing to draw: no series with points and no markers.
    #[error("chart has no data to draw")]
    EmptyChart,
    /// A series has points but none drawable (all non-finite, or all
    /// `x <= 0` on a log-x axis), or a marker/band coordinate is NaN.
    #[error("series {series:?} has no finite points to draw")]
    NonFinite {
        /// The series label (or `#index`), or `marker #i`/`band #i`.
        series: String,
    },
    /// A fixed range is not finite, empty (`min >= max`) or non-positive on
    /// a log axis, or an automatic range could not be formed.
    #[error("invalid {axis} range [{min}, {max}]")]
    InvalidRange {
        /// `'x'` or `'y'`.
        axis: char,
        /// Lower bound (NaN if automatic).
        min: f64,
        /// Upper bound (NaN if automatic).
        max: f64,
    },
    /// The requested picture size is outside 50..=10000 px per side
    /// (for a [`Figure`]: its total size).
    #[error("invalid picture size {width}x{height}")]
    InvalidSize {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
}

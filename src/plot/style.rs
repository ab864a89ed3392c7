//! Visual vocabulary: colours, the palette, line styles, marker shapes and
//! legend placement.

/// The Okabe–Ito colour-blind-friendly palette, in the order used for
/// automatically coloured series.
///
/// Order: blue, vermillion, bluish green, reddish purple, orange, sky blue,
/// black, yellow (yellow last: it is weak on a white background).
pub const PALETTE: [(u8, u8, u8); 8] = [
    (0, 114, 178),   // blue
    (213, 94, 0),    // vermillion
    (0, 158, 115),   // bluish green
    (204, 121, 167), // reddish purple
    (230, 159, 0),   // orange
    (86, 180, 233),  // sky blue
    (0, 0, 0),       // black
    (240, 228, 66),  // yellow
];

/// Palette order used for automatically coloured [`Band`](super::Band)s
/// (light, well separated hues; drawn translucent).
const BAND_PALETTE: [usize; 6] = [5, 4, 2, 7, 3, 1];

/// A colour for a series, marker or band.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Color {
    /// Chosen by the chart: series get palette entry `i` for the `i`-th
    /// series, markers are black, bands cycle through light palette hues.
    #[default]
    Auto,
    /// Entry of [`PALETTE`] (wraps around modulo its length).
    Palette(usize),
    /// An explicit 8-bit RGB colour.
    Rgb(u8, u8, u8),
}

impl Color {
    /// Resolves to RGB; `auto` is the colour used for [`Color::Auto`].
    pub(crate) fn resolve(self, auto: (u8, u8, u8)) -> (u8, u8, u8) {
        match self {
            Color::Auto => auto,
            Color::Palette(i) => PALETTE[i % PALETTE.len()],
            Color::Rgb(r, g, b) => (r, g, b),
        }
    }

    /// RGB for the `i`-th series.
    pub(crate) fn for_series(self, i: usize) -> (u8, u8, u8) {
        self.resolve(PALETTE[i % PALETTE.len()])
    }

    /// RGB for the `i`-th band.
    pub(crate) fn for_band(self, i: usize) -> (u8, u8, u8) {
        self.resolve(PALETTE[BAND_PALETTE[i % BAND_PALETTE.len()]])
    }

    /// RGB for a marker.
    pub(crate) fn for_marker(self) -> (u8, u8, u8) {
        self.resolve((0, 0, 0))
    }
}

/// How a series' polyline is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Continuous line (e.g. stable branch).
    #[default]
    Solid,
    /// Long dashes (e.g. unstable branch).
    Dashed,
    /// Short dots.
    Dotted,
}

/// Shape of a [`Marker`](super::Marker) (and of per-point series markers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MarkerShape {
    /// Filled circle.
    #[default]
    Circle,
    /// Filled square.
    Square,
    /// Diagonal cross (×).
    Cross,
    /// Filled upward triangle.
    Triangle,
}

/// Where the legend box goes inside the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// No legend, even when series have labels.
    None,
    /// Top-left corner.
    UpperLeft,
    /// Top-right corner.
    #[default]
    UpperRight,
    /// Bottom-left corner.
    LowerLeft,
    /// Bottom-right corner.
    LowerRight,
    /// Top, centred horizontally.
    UpperMiddle,
    /// Bottom, centred horizontally.
    LowerMiddle,
}

//! Where things land on the picture: the pixel boxes of markers, their text
//! labels and the legend, as the renderer places them.
//!
//! The renderer does not let text fall where it may. For every chart it
//! computes a [`Layout`] first, then draws exactly that layout:
//!
//! * the **legend** goes to the first of the six inside positions (the
//!   chart's own [`LegendPosition`](super::LegendPosition) first) whose box
//!   touches no curve and no marker; if none is free, the y axis is extended
//!   upwards (in steps, up to twice its span) until one is;
//! * each marker **label** goes to the first of a ring of candidate places
//!   around its marker (right, above, below, left, diagonals, then further
//!   out with a thin leader line) whose box overlaps no other label, no
//!   marker and not the legend, preferring places that cross no curve;
//! * markers are drawn largest first, so a small glyph on top of a large one
//!   stays visible.
//!
//! [`Layout::collisions`] lists whatever could not be kept apart, so a test
//! can assert that a chart is clean (see [`Chart::layout`](super::Chart::layout)).
//! All coordinates are pixels relative to the top-left corner of the plotting
//! area (x to the right, y downwards).

/// An axis-aligned pixel box `[x0, x1] × [y0, y1]` (y downwards).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl Rect {
    /// The box of width `w` and height `h` with top-left corner `(x, y)`.
    pub fn at(x: f64, y: f64, w: f64, h: f64) -> Rect {
        Rect { x0: x, y0: y, x1: x + w, y1: y + h }
    }

    /// The square of half-side `r` centred on `(x, y)`.
    pub fn around(x: f64, y: f64, r: f64) -> Rect {
        Rect { x0: x - r, y0: y - r, x1: x + r, y1: y + r }
    }

    /// Width.
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }

    /// Height.
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }

    /// Whether the interiors of the two boxes intersect (touching edges do not count).
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `o` lies inside this box (edges included).
    pub fn contains(&self, o: &Rect) -> bool {
        o.x0 >= self.x0 && o.x1 <= self.x1 && o.y0 >= self.y0 && o.y1 <= self.y1
    }

    /// The box grown by `d` on every side.
    pub fn inflate(&self, d: f64) -> Rect {
        Rect { x0: self.x0 - d, y0: self.y0 - d, x1: self.x1 + d, y1: self.y1 + d }
    }

    /// Whether the segment `p`–`q` passes through the interior of the box
    /// (Liang–Barsky).
    pub fn hits_segment(&self, p: (f64, f64), q: (f64, f64)) -> bool {
        super::chart::liang_barsky(p, q, (self.x0, self.x1, self.y0, self.y1), true).is_some()
    }

    /// Whether any segment of the polyline passes through the box.
    pub fn hits_polyline(&self, pts: &[(f64, f64)]) -> bool {
        match pts {
            [] => false,
            [p] => self.x0 < p.0 && p.0 < self.x1 && self.y0 < p.1 && p.1 < self.y1,
            _ => pts.windows(2).any(|w| self.hits_segment(w[0], w[1])),
        }
    }
}

/// One placed marker label.
#[derive(Debug, Clone, PartialEq)]
pub struct LabelBox {
    /// Index of the marker in [`Chart::markers`](super::Chart::markers).
    pub marker: usize,
    /// The text.
    pub text: String,
    /// Its box.
    pub rect: Rect,
    /// Drawn away from its marker, with a leader line.
    pub leader: bool,
}

/// The resolved layout of one chart (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The plotting area: `(0, 0)` to its width and height in pixels.
    pub plot: Rect,
    /// The x range drawn (data units).
    pub x_range: (f64, f64),
    /// The y range drawn (data units; may extend the chart's own range
    /// upwards to make room for the legend).
    pub y_range: (f64, f64),
    /// Per series: its drawn polylines in pixels.
    pub series: Vec<Vec<Vec<(f64, f64)>>>,
    /// Per marker: its glyph box, `None` if outside the window.
    pub markers: Vec<Option<Rect>>,
    /// The marker labels drawn.
    pub labels: Vec<LabelBox>,
    /// The legend box, if a legend is drawn.
    pub legend: Option<Rect>,
    /// The legend's entries, in order.
    pub legend_entries: Vec<String>,
    /// The boxes of the band captions.
    pub band_labels: Vec<Rect>,
}

impl Layout {
    /// Every clash in the layout, described in words: two labels
    /// overlapping, a label over a marker or outside the plot, the legend
    /// over a curve or a marker. Empty when the chart is clean.
    pub fn collisions(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (i, a) in self.labels.iter().enumerate() {
            if !self.plot.contains(&a.rect) {
                out.push(format!("label {:?} leaves the plot", a.text));
            }
            for b in &self.labels[i + 1..] {
                if a.rect.overlaps(&b.rect) {
                    out.push(format!("labels {:?} and {:?} overlap", a.text, b.text));
                }
            }
            for (j, m) in self.markers.iter().enumerate() {
                if let Some(m) = m {
                    if a.rect.overlaps(m) {
                        out.push(format!("label {:?} covers marker #{j}", a.text));
                    }
                }
            }
            if let Some(l) = &self.legend {
                if a.rect.overlaps(l) {
                    out.push(format!("label {:?} under the legend", a.text));
                }
            }
            if self.band_labels.iter().any(|b| b.overlaps(&a.rect)) {
                out.push(format!("label {:?} over a band caption", a.text));
            }
        }
        if let Some(l) = &self.legend {
            for (i, s) in self.series.iter().enumerate() {
                if s.iter().any(|seg| l.hits_polyline(seg)) {
                    out.push(format!("legend covers series #{i}"));
                }
            }
            for (j, m) in self.markers.iter().enumerate() {
                if let Some(m) = m {
                    if l.overlaps(m) {
                        out.push(format!("legend covers marker #{j}"));
                    }
                }
            }
            if self.band_labels.iter().any(|b| b.overlaps(l)) {
                out.push("legend covers a band caption".to_string());
            }
        }
        out
    }

    /// The label drawn for marker `i`, if any.
    pub fn label_of(&self, i: usize) -> Option<&LabelBox> {
        self.labels.iter().find(|l| l.marker == i)
    }
}

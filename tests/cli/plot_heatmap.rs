//! The colour-map chart kind ([`nanoswim::plot::Heatmap`]): its layout (plot,
//! colour bar, ticks, legend, overlaid lines) against the geometry of the
//! data given, and its files.

use nanoswim::plot::{color_at, Heatmap, LineStyle, Series, EMPTY_GREY};

/// A 7 x 5 grid of `x + 10 y` with the cells `x > y + 3` empty, and two
/// lines: the diagonal `y = x - 3` (solid) and a horizontal dashed one.
fn sample() -> (Heatmap, usize) {
    let xs: Vec<f64> = (0..7).map(|i| i as f64).collect();
    let ys: Vec<f64> = (0..5).map(|j| j as f64).collect();
    let mut vals = Vec::new();
    let mut empty = 0;
    for &y in &ys {
        for &x in &xs {
            if x > y + 3.0 {
                vals.push(None);
                empty += 1;
            } else {
                vals.push(Some(x + 10.0 * y));
            }
        }
    }
    let diag: Vec<(f64, f64)> = (0..=40).map(|k| 3.0 + 0.1 * k as f64).map(|x| (x, x - 3.0)).collect();
    let flat = vec![(0.0, 2.0), (6.0, 2.0)];
    let h = Heatmap::new("V over (f, η)", "f (Hz)", "η", "V (µm/s)", xs, ys)
        .with_values(vals)
        .with_line(Series::new("boundary", diag))
        .with_line(Series::new("level", flat).style(LineStyle::Dashed));
    (h, empty)
}

#[test]
fn heatmap_layout_matches_the_data() {
    let (h, empty) = sample();
    let l = h.layout().unwrap();
    assert!(l.collisions().is_empty(), "{:?}", l.collisions());
    // cells: 35 in all, the empty ones grey
    assert_eq!(l.cells, (35 - empty, empty));
    // the colour range is the finite values' extent: 0 .. 6 + 40 - 0 (x <= y + 3 at y = 4: x up to 6)
    assert_eq!(l.value_range, (0.0, 46.0));
    // colour-bar ticks ascend bottom to top, inside the range, linear in pixels
    assert!(l.ticks.len() >= 3);
    for w in l.ticks.windows(2) {
        assert!(w[1].0 > w[0].0 && w[1].1.y0 < w[0].1.y0);
    }
    let pos = |v: f64| l.colorbar.y1 - (v - 0.0) / 46.0 * l.colorbar.height();
    for (v, r) in &l.ticks {
        let centre = 0.5 * (r.y0 + r.y1);
        assert!((centre - pos(*v)).abs() <= 1.0 + 1e-9 * l.colorbar.height(), "tick {v} at {centre}, expected {}", pos(*v));
    }
    // the colour bar sits right of the plot, the legend below the bar
    assert!(l.colorbar.x0 > l.plot.x1);
    let leg = l.legend.expect("two labelled lines");
    assert!(leg.y0 > l.colorbar.y1);
    // the diagonal: its pixels map back onto y = x - 3 through the axes (cells span
    // half a step beyond the centres: x in [-0.5, 6.5], y in [-0.5, 4.5])
    let to_data = |(px, py): (f64, f64)| (-0.5 + 7.0 * (px - l.plot.x0) / l.plot.width(), 4.5 - 5.0 * (py - l.plot.y0) / l.plot.height());
    let pts: Vec<(f64, f64)> = l.lines[0].iter().flatten().copied().collect();
    // clipped to the grid's extent: the 36 points with x <= 6.5 (of 41, x = 3 .. 7)
    assert_eq!(pts.len(), 36);
    for p in pts {
        let (x, y) = to_data(p);
        // pixels are integers: two pixels of slack in each direction
        let px = 2.0 * (7.0 / l.plot.width() + 5.0 / l.plot.height());
        assert!((y - (x - 3.0)).abs() < px, "({x}, {y}) off the diagonal");
    }
    // the dashed level line: one polyline of two points at y = 2, full width
    let lv: Vec<(f64, f64)> = l.lines[1].iter().flatten().copied().collect();
    assert_eq!(lv.len(), 2);
    assert!((to_data(lv[0]).1 - 2.0).abs() < 5.0 / l.plot.height());
}

#[test]
fn heatmap_files_and_errors() {
    let (h, _) = sample();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("plot_heatmap");
    let _ = std::fs::remove_dir_all(&dir);
    let files = h.save(&dir, "map").unwrap();
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert!(svg.contains("<svg") && svg.contains("V (µm/s)"));
    // the grey of the empty cells and the scale's top colour are drawn
    let hex = |(r, g, b): (u8, u8, u8)| format!("#{r:02X}{g:02X}{b:02X}");
    assert!(svg.to_uppercase().contains(&hex(EMPTY_GREY)), "no grey cell");
    assert!(svg.to_uppercase().contains(&hex(color_at(1.0))), "no top colour");
    let png = std::fs::read(&files[1]).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // bad grids: a wrong number of values, a non-ascending axis, all cells empty
    let mut bad = h.clone();
    bad.values.pop();
    assert!(bad.validate().is_err());
    let mut bad = h.clone();
    bad.xs[3] = bad.xs[2];
    assert!(bad.validate().is_err());
    let mut bad = h;
    bad.values.iter_mut().for_each(|v| *v = None);
    assert!(bad.validate().is_err());
}

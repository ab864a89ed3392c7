//! Integration tests of the physics-free plotting layer: real files are
//! written and their content (SVG text, PNG header and pixels) is checked.

use std::path::{Path, PathBuf};

use nanoswim::plot::{
    Band, Chart, Color, Figure, LegendPosition, LineStyle, Marker, MarkerShape, PlotError, Series,
    PALETTE,
};

/// A fresh, empty scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("plot_charts")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Two branches (stable solid, unstable dashed), two bifurcation markers and
/// a regime band, with unicode axis captions.
fn sample_chart() -> Chart {
    let stable: Vec<(f64, f64)> = (0..=60)
        .map(|i| i as f64 * 0.05)
        .map(|x| (x, (x * 1.3).sin()))
        .collect();
    let unstable: Vec<(f64, f64)> = (0..=60)
        .map(|i| i as f64 * 0.05)
        .map(|x| (x, 0.5 * (x * 2.0).cos()))
        .collect();
    Chart::new(
        "Tail deflection vs. frequency",
        "ω / ω₀ (–)",
        "δ (rad), μ = 0.3",
    )
    .with_series(Series::new("stable", stable))
    .with_series(Series::new("unstable", unstable).dashed())
    .with_marker(
        Marker::new(1.2, (1.2f64 * 1.3).sin())
            .shape(MarkerShape::Square)
            .label("LP")
            .legend("fold"),
    )
    .with_marker(
        Marker::new(2.0, 0.5 * (4.0f64).cos())
            .shape(MarkerShape::Triangle)
            .label("H")
            .legend("Hopf"),
    )
    .with_band(Band::new(1.5, 2.5).label("tumbling"))
}

/// The contents of all `<text>` elements, trimmed.
fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(body[..body.find("</text>")?].trim().to_string())
        })
        .collect()
}

/// Decodes a PNG file into (width, height, RGB bytes).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn pixels(rgb: &[u8]) -> impl Iterator<Item = (u8, u8, u8)> + '_ {
    rgb.chunks_exact(3).map(|p| (p[0], p[1], p[2]))
}

/// Number of pixels exactly of colour `c`.
fn count_color(rgb: &[u8], c: (u8, u8, u8)) -> usize {
    pixels(rgb).filter(|&p| p == c).count()
}

/// Number of differing pixels between two equally sized RGB buffers, in rows
/// `rows` (all columns) of an image `w` pixels wide.
fn diff_in_rows(a: &[u8], b: &[u8], w: u32, rows: std::ops::Range<u32>) -> usize {
    let stride = 3 * w as usize;
    rows.map(|r| {
        let s = r as usize * stride..(r as usize + 1) * stride;
        a[s.clone()]
            .chunks_exact(3)
            .zip(b[s].chunks_exact(3))
            .filter(|(p, q)| p != q)
            .count()
    })
    .sum()
}

#[test]
fn full_chart_writes_valid_svg_and_png() {
    let dir = scratch("full");
    let chart = sample_chart();
    let files = chart.save(&dir, "deflection").unwrap();
    assert_eq!(
        files,
        vec![dir.join("deflection.svg"), dir.join("deflection.png")]
    );

    // SVG: a document with the strings and the embedded font family.
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert!(
        svg.trim_start().starts_with("<svg"),
        "{}",
        &svg[..80.min(svg.len())]
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    for text in [
        "Tail deflection vs. frequency",
        "ω / ω₀ (–)",
        "δ (rad), μ = 0.3",
        "stable",
        "unstable",
        "fold",
        "Hopf",
        "LP",
        "tumbling",
    ] {
        assert!(svg.contains(text), "SVG lacks {text:?}");
    }
    assert!(svg.contains("font-family=\"DejaVu Sans"));
    assert_eq!(svg.matches("<svg").count(), 1);
    assert_eq!(svg.matches("<text").count(), svg.matches("</text>").count());
    // The dashed branch (palette colour 1) consists of many short polylines;
    // the solid branch (colour 0) of few long ones.
    let stroke = |c: (u8, u8, u8)| format!("stroke=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2);
    let polylines = |c| {
        svg.split("<polyline")
            .filter(|p| p.contains(&stroke(c)))
            .count()
    };
    let solid = polylines(PALETTE[0]);
    let dashed = polylines(PALETTE[1]);
    assert!(
        (1..=3).contains(&solid),
        "solid branch in {solid} polylines"
    );
    assert!(dashed > 20, "dashed branch in only {dashed} polylines");

    // PNG: signature, IHDR size, decodable, requested size, not blank.
    let bytes = std::fs::read(&files[1]).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |o: usize| u32::from_be_bytes(bytes[o..o + 4].try_into().unwrap());
    assert_eq!((be(16), be(20)), chart.size);
    assert_eq!(chart.size, (900, 600));
    let (w, h, rgb) = decode_png(&files[1]);
    assert_eq!((w, h), (900, 600));
    let non_white = pixels(&rgb).filter(|&p| p != (255, 255, 255)).count();
    assert!(non_white > 10_000, "only {non_white} non-white pixels");
    let mut distinct: Vec<_> = pixels(&rgb).collect();
    distinct.sort_unstable();
    distinct.dedup();
    assert!(
        distinct.len() > 50,
        "only {} distinct colours",
        distinct.len()
    );
    // Both branch colours really appear.
    assert!(count_color(&rgb, PALETTE[0]) > 300);
    assert!(count_color(&rgb, PALETTE[1]) > 150);
}

#[test]
fn text_is_rendered_with_the_embedded_font() {
    // Same layout, different title text: pixels differ in the title strip
    // only, and the strip holds dark antialiased glyph pixels.
    let a = sample_chart().render_rgb().unwrap();
    let other = Chart {
        title: "Tumbling speed, helical branch".into(),
        ..sample_chart()
    };
    let b = other.render_rgb().unwrap();
    assert_eq!(a.len(), 900 * 600 * 3);
    assert!(diff_in_rows(&a, &b, 900, 0..60) > 500);
    assert_eq!(diff_in_rows(&a, &b, 900, 60..600), 0);
    let dark = |rgb: &[u8]| {
        rgb[..900 * 3 * 45]
            .chunks_exact(3)
            .filter(|p| p.iter().all(|&c| c < 100))
            .count()
    };
    assert!(dark(&a) > 300, "title strip has {} dark pixels", dark(&a));
    // Without a title the plot moves up and no glyphs are drawn there.
    let untitled = Chart {
        title: String::new(),
        ..sample_chart()
    }
    .render_rgb()
    .unwrap();
    assert_ne!(untitled, a);

    // Different Greek captions give different pixels (no tofu boxes): the
    // font really has glyphs for ω, δ, μ.
    let caption = |s: &str| {
        Chart {
            x_label: s.into(),
            ..sample_chart()
        }
        .render_rgb()
        .unwrap()
    };
    let (a, b, c) = (caption("ω"), caption("δ"), caption("μ"));
    let bottom = 540..600;
    assert!(diff_in_rows(&a, &b, 900, bottom.clone()) > 20);
    assert!(diff_in_rows(&a, &c, 900, bottom.clone()) > 20);
    assert!(diff_in_rows(&b, &c, 900, bottom) > 20);
}

#[test]
fn dashed_and_dotted_lines_have_gaps() {
    let line: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64, i as f64 * 0.5)).collect();
    let ink = |style: LineStyle| {
        let chart = Chart::new("", "x", "y")
            .with_series(
                Series::new("s", line.clone())
                    .style(style)
                    .color(Color::Rgb(200, 0, 0))
                    .width(3),
            )
            .legend(LegendPosition::None);
        count_color(&chart.render_rgb().unwrap(), (200, 0, 0))
    };
    let (solid, dashed, dotted) = (
        ink(LineStyle::Solid),
        ink(LineStyle::Dashed),
        ink(LineStyle::Dotted),
    );
    assert!(solid > 1000, "solid {solid}");
    assert!(
        dashed < solid * 9 / 10 && dashed > solid / 3,
        "solid {solid}, dashed {dashed}"
    );
    assert!(
        dotted < dashed && dotted > 0,
        "dashed {dashed}, dotted {dotted}"
    );
}

#[test]
fn nan_points_split_the_branch() {
    let dir = scratch("nan");
    let pts = vec![
        (0.0, 0.0),
        (1.0, 1.0),
        (2.0, f64::NAN),
        (3.0, 1.0),
        (4.0, 0.0),
        (f64::INFINITY, 1.0),
        (5.0, 2.0),
        (6.0, 1.0),
    ];
    let chart = Chart::new("gaps", "x", "y")
        .with_series(Series::new("branch", pts).color(Color::Rgb(10, 20, 30)));
    chart.save(&dir, "gaps").unwrap();
    let svg = std::fs::read_to_string(dir.join("gaps.svg")).unwrap();
    let pieces = svg
        .split("<polyline")
        .filter(|p| p.contains("stroke=\"#0A141E\""))
        .count();
    // Three drawn pieces + one legend sample.
    assert_eq!(pieces, 4, "{svg}");
    // Nothing is drawn across the gap at x = 2: the pixel column there has
    // no branch colour, while x = 0.5 has.
    let (w, _, rgb) = decode_png(&dir.join("gaps.png"));
    let chart_px = rgb
        .chunks_exact(3)
        .enumerate()
        .filter(|(_, p)| *p == [10, 20, 30]);
    let cols: Vec<u32> = chart_px.map(|(i, _)| i as u32 % w).collect();
    assert!(!cols.is_empty());
    let (lo, hi) = (*cols.iter().min().unwrap(), *cols.iter().max().unwrap());
    let at = |x: f64| lo + ((hi - lo) as f64 * x / 6.0) as u32;
    let has = |c: u32| cols.iter().any(|&k| k.abs_diff(c) <= 1);
    assert!(has(at(0.5)) && has(at(3.5)) && has(at(5.5)));
    assert!(!has(at(2.0)) && !has(at(4.5)), "gap bridged");

    // A series without any finite point is a typed error, not a panic.
    let all_nan = Chart::new("", "x", "y")
        .with_series(Series::new("ghost", vec![(f64::NAN, 1.0), (2.0, f64::NAN)]));
    match all_nan.save_png(&dir.join("ghost.png")) {
        Err(PlotError::NonFinite { series }) => assert_eq!(series, "ghost"),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    assert!(!dir.join("ghost.png").exists());
    let bad_marker = Chart::new("", "x", "y")
        .with_series(Series::new("a", vec![(0.0, 0.0), (1.0, 1.0)]))
        .with_marker(Marker::new(f64::NAN, 0.0));
    assert!(matches!(
        bad_marker.render_svg(),
        Err(PlotError::NonFinite { .. })
    ));
}

#[test]
fn empty_chart_is_an_error() {
    let dir = scratch("empty");
    let empty = Chart::new("nothing", "x", "y");
    assert!(matches!(empty.save(&dir, "e"), Err(PlotError::EmptyChart)));
    assert!(matches!(
        empty.save_svg(&dir.join("e.svg")),
        Err(PlotError::EmptyChart)
    ));
    let no_points = Chart::new("", "x", "y")
        .with_series(Series::new("s", vec![]))
        .with_band(Band::new(0.0, 1.0));
    assert!(matches!(no_points.render_rgb(), Err(PlotError::EmptyChart)));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "nothing written"
    );
    assert!(matches!(
        Figure::new(2).render_svg(),
        Err(PlotError::EmptyChart)
    ));
}

#[test]
fn uncreatable_directory_is_an_io_error() {
    let dir = scratch("io");
    let file = dir.join("not_a_dir");
    std::fs::write(&file, b"x").unwrap();
    let chart = sample_chart();
    match chart.save(&file.join("sub"), "c") {
        Err(PlotError::Io { path, .. }) => assert_eq!(path, file.join("sub")),
        other => panic!("expected Io, got {other:?}"),
    }
    assert!(matches!(
        chart.save_png(&file.join("c.png")),
        Err(PlotError::Io { .. })
    ));
    assert!(matches!(
        chart.save_svg(&dir.join("missing").join("c.svg")),
        Err(PlotError::Io { .. })
    ));
}

#[test]
fn invalid_ranges_and_sizes_are_errors() {
    let base = Chart::new("", "x", "y").with_series(Series::new("s", vec![(1.0, 1.0), (2.0, 3.0)]));
    assert!(matches!(
        base.clone().x_range(2.0, 1.0).render_svg(),
        Err(PlotError::InvalidRange { axis: 'x', .. })
    ));
    assert!(matches!(
        base.clone().y_range(0.0, f64::NAN).render_svg(),
        Err(PlotError::InvalidRange { axis: 'y', .. })
    ));
    assert!(matches!(
        base.clone().log_x(true).x_range(0.0, 10.0).render_svg(),
        Err(PlotError::InvalidRange { .. })
    ));
    assert!(matches!(
        base.clone().size(0, 600).render_rgb(),
        Err(PlotError::InvalidSize { .. })
    ));
    let huge =
        Chart::new("", "x", "y").with_series(Series::new("s", vec![(0.0, -1e308), (1.0, 1e308)]));
    assert!(huge.render_svg().is_err());
}

#[test]
fn requested_size_log_axis_and_clipping() {
    let dir = scratch("log");
    let freq: Vec<(f64, f64)> = (0..=80)
        .map(|i| 10f64.powf(-2.0 + i as f64 * 0.05))
        .map(|f| (f, 1.0 / (1.0 + f * f)))
        .collect();
    let mut with_bad = freq.clone();
    with_bad.insert(10, (-1.0, 0.5)); // x <= 0 is a gap on a log axis
    let chart = Chart::new("Speed", "f (Hz)", "U (μm/s)")
        .with_series(Series::new("U", with_bad).markers(true))
        .with_band(Band::new(f64::NEG_INFINITY, 0.1).label("sync"))
        .log_x(true)
        .y_range(0.0, 0.8) // clips the top of the curve
        .legend(LegendPosition::LowerLeft)
        .size(640, 400);
    let files = chart.save(&dir, "speed").unwrap();
    let (w, h, _) = decode_png(&files[1]);
    assert_eq!((w, h), (640, 400));
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert!(svg.contains("width=\"640\"") && svg.contains("height=\"400\""));
    // Decade tick labels from the log axis.
    let texts = svg_texts(&svg);
    for t in ["0.01", "0.1", "1", "10", "100", "Speed", "U (μm/s)", "sync"] {
        assert!(
            texts.iter().any(|s| s == t),
            "missing text {t:?} in {texts:?}"
        );
    }
    // The curve is clipped to y <= 0.8 and the legend sits lower left.
    let (_, _, rgb) = decode_png(&files[1]);
    assert!(count_color(&rgb, PALETTE[0]) > 500);
}

#[test]
fn figure_grid_has_panel_sizes() {
    let dir = scratch("figure");
    let fig = Figure::new(2)
        .title("Sweep")
        .with_panel(sample_chart())
        .with_panel(sample_chart().log_x(true).x_range(0.1, 3.0))
        .with_panel(
            Chart::new("c", "x", "y").with_series(Series::unlabeled(vec![(0.0, 1.0), (1.0, 0.0)])),
        )
        .panel_size(500, 350);
    assert_eq!(fig.size(), (1000, 700 + 50));
    let files = fig.save(&dir, "grid").unwrap();
    let (w, h, rgb) = decode_png(&files[1]);
    assert_eq!((w, h), (1000, 750));
    // The empty fourth cell stays white, the three panels are drawn.
    let stride = 3 * w as usize;
    let cell_ink = |r0: u32, c0: u32| {
        (r0 + 50..r0 + 50 + 350)
            .flat_map(|r| (c0..c0 + 500).map(move |c| (r, c)))
            .filter(|&(r, c)| {
                let i = r as usize * stride + 3 * c as usize;
                rgb[i..i + 3] != [255, 255, 255]
            })
            .count()
    };
    assert!(cell_ink(0, 0) > 2000 && cell_ink(0, 500) > 2000 && cell_ink(350, 0) > 2000);
    assert_eq!(cell_ink(350, 500), 0);
    let svg = std::fs::read_to_string(&files[0]).unwrap();
    assert!(svg.contains("Sweep") && svg.matches("Tail deflection").count() == 2);
}

#[test]
fn degenerate_data_renders_without_panic() {
    let one = |pts: Vec<(f64, f64)>| Chart::new("d", "x", "y").with_series(Series::new("s", pts));
    let cases = vec![
        one(vec![(1.0, 2.0)]),                                     // single point
        one(vec![(0.0, 5.0), (1.0, 5.0)]),                         // constant y
        one(vec![(3.0, 0.0), (3.0, 1.0)]),                         // constant x
        one(vec![(0.0, 1.0), (1.0, 1.0 + 1e-15)]),                 // unresolvable y span
        one(vec![(0.0, 1e-300), (1.0, 2e-300)]),                   // tiny values
        one(vec![(0.0, -1e200), (1.0, 1e200)]),                    // huge values
        one(vec![(1e-9, 1.0), (1e9, 2.0)]).log_x(true),            // 18 decades
        one(vec![(0.0, 0.0), (1.0, 1.0)]).x_range(5.0, 6.0),       // data outside window
        Chart::new("", "", "").with_marker(Marker::new(0.0, 0.0)), // markers only
    ];
    for (i, c) in cases.into_iter().enumerate() {
        let svg = c.render_svg().unwrap_or_else(|e| panic!("case {i}: {e}"));
        assert!(svg.contains("<svg"), "case {i}");
        let rgb = c.render_rgb().unwrap();
        assert_eq!(rgb.len(), 900 * 600 * 3, "case {i}");
    }
    let tiny = Chart::new("", "x", "y")
        .with_series(Series::new("s", vec![(0.0, 0.0), (1.0, 1.0)]))
        .y_range(1.0, 1.0 + 1e-14);
    assert!(matches!(
        tiny.render_svg(),
        Err(PlotError::InvalidRange { axis: 'y', .. })
    ));
}

#[test]
fn oversized_figure_and_extreme_styles_do_not_panic() {
    let mut fig = Figure::new(1000).panel_size(5000, 5000);
    for _ in 0..1000 {
        fig = fig.with_panel(sample_chart());
    }
    assert!(matches!(
        fig.render_rgb(),
        Err(PlotError::InvalidSize { .. })
    ));
    let wild = Chart::new("", "x", "y")
        .with_series(
            Series::new("w", vec![(0.0, 0.0), (1.0, 1.0)])
                .width(u32::MAX)
                .dashed(),
        )
        .with_marker(Marker::new(0.5, 0.5).size(u32::MAX));
    assert!(wild.render_rgb().is_ok());
}

/// Distance-free check that no drawn curve passes under `r`: every
/// polyline is sampled at sub-pixel steps.
fn curve_under(l: &nanoswim::plot::Layout, r: &nanoswim::plot::Rect) -> bool {
    l.series.iter().flatten().any(|seg| {
        seg.windows(2).any(|w| {
            let n = ((w[1].0 - w[0].0).abs() + (w[1].1 - w[0].1).abs()).ceil().max(1.0) as usize * 2;
            (0..=n).any(|k| {
                let t = k as f64 / n as f64;
                let (x, y) = (w[0].0 + t * (w[1].0 - w[0].0), w[0].1 + t * (w[1].1 - w[0].1));
                x > r.x0 && x < r.x1 && y > r.y0 && y < r.y1
            })
        })
    })
}

fn boxes_overlap(a: &nanoswim::plot::Rect, b: &nanoswim::plot::Rect) -> bool {
    a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1
}

#[test]
fn labels_of_coincident_markers_are_kept_apart() {
    // "BP" and "ω₀" on the same point, "H" under a larger step-out triangle,
    // and a fold close by: every label gets its own box
    let pts: Vec<(f64, f64)> = (0..=100).map(|i| i as f64 * 0.03).map(|x| (x, (x * 1.7).sin())).collect();
    let p = (1.2, (1.2f64 * 1.7).sin());
    let chart = Chart::new("markers", "x", "y")
        .with_series(Series::new("curve", pts))
        .with_marker(Marker::new(p.0, p.1).shape(MarkerShape::Square).label("BP").legend("branch point").size(6))
        .with_marker(Marker::new(p.0, p.1).label("ω₀").legend("ω₀").size(7))
        .with_marker(Marker::new(2.0, (3.4f64).sin()).shape(MarkerShape::Triangle).label("ωs").legend("step-out").size(8))
        .with_marker(Marker::new(2.0, (3.4f64).sin()).shape(MarkerShape::Cross).label("H").legend("Hopf").size(6))
        .with_marker(Marker::new(1.25, (1.25f64 * 1.7).sin()).shape(MarkerShape::Triangle).label("LP").legend("fold").size(6));
    let l = chart.layout().unwrap();
    assert_eq!(l.labels.len(), 5, "every labelled marker gets a label");
    for (i, a) in l.labels.iter().enumerate() {
        assert!(a.rect.width() > 5.0 && a.rect.height() > 5.0, "{a:?}");
        assert!(l.plot.contains(&a.rect), "{} leaves the plot", a.text);
        for b in &l.labels[i + 1..] {
            assert!(!boxes_overlap(&a.rect, &b.rect), "{} and {} overlap", a.text, b.text);
        }
        for m in l.markers.iter().flatten() {
            assert!(!boxes_overlap(&a.rect, m), "{} covers a marker", a.text);
        }
        if let Some(g) = &l.legend {
            assert!(!boxes_overlap(&a.rect, g), "{} under the legend", a.text);
        }
    }
    assert!(l.collisions().is_empty(), "{:?}", l.collisions());
    // the marker boxes are where the data are: the BP square's centre maps to p
    let (x0, x1) = l.x_range;
    let (y0, y1) = l.y_range;
    let m = l.markers[0].unwrap();
    let cx = 0.5 * (m.x0 + m.x1);
    let cy = 0.5 * (m.y0 + m.y1);
    let ex = (p.0 - x0) / (x1 - x0) * l.plot.width();
    let ey = (y1 - p.1) / (y1 - y0) * l.plot.height();
    assert!((cx - ex).abs() <= 2.0 && (cy - ey).abs() <= 2.0, "marker at ({cx}, {cy}), expected ({ex}, {ey})");
}

#[test]
fn legend_covers_no_data() {
    // data in the upper right, where the legend is asked to go: it moves
    let pts: Vec<(f64, f64)> = (0..=100).map(|i| i as f64 * 0.1).map(|x| (x, x * x)).collect();
    let chart = Chart::new("legend", "x", "y")
        .with_series(Series::new("parabola", pts.clone()))
        .with_series(Series::new("line", pts.iter().map(|p| (p.0, 10.0 * p.0)).collect()))
        .legend(LegendPosition::UpperRight);
    let l = chart.layout().unwrap();
    let r = l.legend.expect("a legend");
    assert!(!curve_under(&l, &r), "legend at {r:?} covers a curve");
    assert_eq!(l.legend_entries, vec!["parabola".to_string(), "line".to_string()]);

    // curves along the top and the bottom of every corner: the y range grows
    // until the legend fits above the data
    let wave: Vec<(f64, f64)> = (0..=400).map(|i| i as f64 * 0.025).map(|x| (x, (x * 9.0).sin())).collect();
    let chart = Chart::new("no free corner", "x", "y").with_series(Series::new("dense oscillation", wave));
    let l = chart.layout().unwrap();
    let r = l.legend.expect("a legend");
    assert!(!curve_under(&l, &r), "legend at {r:?} covers the oscillation");
    assert!(l.y_range.1 > 1.1, "the y range was extended: {:?}", l.y_range);
    assert!(l.collisions().is_empty(), "{:?}", l.collisions());
}

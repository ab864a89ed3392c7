//! Renders one chart using every line style, marker shape and legend
//! position, so that a human can inspect `target/tmp/plot_gallery/` and
//! every combination is at least exercised end to end.

use std::path::Path;

use nanoswim::plot::{Band, Chart, Color, LegendPosition, LineStyle, Marker, MarkerShape, Series};

#[test]
fn gallery_of_styles_and_shapes() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("plot_gallery");
    let styles = [LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted];
    let shapes = [
        MarkerShape::Circle,
        MarkerShape::Square,
        MarkerShape::Cross,
        MarkerShape::Triangle,
    ];
    let legends = [
        LegendPosition::UpperLeft,
        LegendPosition::UpperRight,
        LegendPosition::LowerLeft,
        LegendPosition::LowerRight,
        LegendPosition::UpperMiddle,
        LegendPosition::LowerMiddle,
        LegendPosition::None,
    ];
    for (k, legend) in legends.into_iter().enumerate() {
        let mut chart =
            Chart::new("Gallery: ω, δ, μ, Ω₁, θ², ±∞", "Γ (μN·m)", "Δφ / π").legend(legend);
        for (i, style) in styles.into_iter().enumerate() {
            for w in [1u32, 3] {
                let off = i as f64 + if w == 3 { 0.4 } else { 0.0 };
                let pts = (0..=40)
                    .map(|j| j as f64 / 4.0)
                    .map(|x| (x, off + 0.3 * (x + off).sin()))
                    .collect();
                chart = chart.with_series(
                    Series::new(format!("{style:?} w={w}"), pts)
                        .style(style)
                        .width(w),
                );
            }
        }
        chart = chart.with_series(
            Series::new(
                "markers only",
                (0..10)
                    .map(|j| (j as f64, -0.8 + 0.05 * j as f64))
                    .collect(),
            )
            .width(0)
            .markers(true)
            .color(Color::Palette(6)),
        );
        for (j, shape) in shapes.into_iter().enumerate() {
            chart = chart.with_marker(
                Marker::new(1.0 + 2.0 * j as f64, 3.2)
                    .shape(shape)
                    .label(format!("{shape:?}"))
                    .legend(format!("{shape:?}"))
                    .color(Color::Palette(j + 1)),
            );
        }
        chart = chart
            .with_band(Band::new(f64::NEG_INFINITY, 2.0).label("synchronous"))
            .with_band(Band::new(6.0, 8.0).label("tumbling"));
        let files = chart.save(&dir, &format!("gallery_{k}")).unwrap();
        for f in files {
            assert!(
                std::fs::metadata(&f).unwrap().len() > 1000,
                "{f:?} too small"
            );
        }
    }
}

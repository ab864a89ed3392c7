//! `nanoswim paper --out DIR` writes every picture (valid, non-empty SVG and
//! PNG) and prints the comparison with the paper's claims.

use std::process::Command;

#[test]
fn paper_writes_every_picture() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_paper_out");
    let _ = std::fs::remove_dir_all(&dir);
    let t = std::time::Instant::now();
    let out = Command::new(env!("CARGO_BIN_EXE_nanoswim"))
        .args(["paper", "--out", dir.to_str().unwrap(), "--samples", "60"])
        .output()
        .expect("binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "paper failed: {stderr}");
    assert!(t.elapsed().as_secs() < 60, "paper took {:?}", t.elapsed());
    // the table sits beside the paper's claims
    for claim in [
        "6.5",
        "210",
        "21.2",
        "26.8",
        "1.63",
        "9.27",
        "first-principles",
        "paper-printed",
        "f_0 (Hz)",
        "step-out (Hz)",
    ] {
        assert!(stdout.contains(claim), "missing {claim:?} in:\n{stdout}");
    }
    assert!(stderr.contains("[paper]"), "no progress on stderr");
    let stems = nanoswim::report::figures::figure_stems();
    assert_eq!(stems.len(), 1 + 2 * nanoswim::report::figures::VARIANT_STEMS.len());
    for stem in stems.iter().chain(&nanoswim::report::maps::map_stems()) {
        let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg")))
            .unwrap_or_else(|e| panic!("{stem}.svg: {e}"));
        assert!(svg.len() > 1000, "{stem}.svg is tiny");
        assert!(
            svg.contains("<svg") && svg.trim_end().ends_with("</svg>"),
            "{stem}.svg is not an SVG document"
        );
        assert!(
            svg.contains("<polyline") || svg.contains("<path"),
            "{stem}.svg draws no line"
        );
        let png = std::fs::read(dir.join(format!("{stem}.png")))
            .unwrap_or_else(|e| panic!("{stem}.png: {e}"));
        assert!(png.len() > 5000, "{stem}.png is tiny");
        assert_eq!(
            &png[..8],
            b"\x89PNG\r\n\x1a\n",
            "{stem}.png has no PNG signature"
        );
        let decoder = png::Decoder::new(std::io::Cursor::new(&png));
        let reader = decoder
            .read_info()
            .unwrap_or_else(|e| panic!("{stem}.png does not decode: {e}"));
        let info = reader.info();
        assert!(
            info.width >= 600 && info.height >= 400,
            "{stem}.png is {}x{}",
            info.width,
            info.height
        );
    }
    // the tables: text as printed, JSON records, continued points
    let txt = std::fs::read_to_string(dir.join("paper.txt")).unwrap();
    assert!(
        stdout.starts_with(&txt),
        "paper.txt is not what was printed"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("paper.json")).unwrap()).unwrap();
    // f_0 of the nominal swimmer against the closed-form omega_0 and t_m
    // computed here from the physical parameters
    {
        use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};
        let pp = PhysicalParams::paper_nominal();
        let t_m = pp.units().unwrap().t_m;
        for (model, variant) in [("first-principles", ModelVariant::FirstPrinciples), ("paper-printed", ModelVariant::PaperPrinted)] {
            let sw = Swimmer::new(pp.to_params(1.0).unwrap(), variant).unwrap();
            let w0 = nanoswim::branches::omega_0(&sw).unwrap().omega;
            let f0 = w0 / (2.0 * std::f64::consts::PI * t_m);
            let got = v["nominal_physical"][model]["physical"]["f_0_hz"].as_f64().unwrap();
            assert!((got - f0).abs() < 1e-6 * f0, "{model}: f_0 {got} Hz vs closed form {f0} Hz");
            let tm = v["nominal_physical"][model]["physical"]["t_m_s"].as_f64().unwrap();
            assert!((tm - t_m).abs() < 1e-12 * t_m);
        }
    }
    for block in ["nominal_physical", "simplified"] {
        for model in ["first-principles", "paper-printed"] {
            let r = &v[block][model];
            assert!(
                r["physical"]["t_m_s"].as_f64().unwrap() > 0.0,
                "{block}/{model}"
            );
            assert_eq!(r["summary"]["model"], model);
        }
    }
    for name in nanoswim::report::paper::TABLE_FILES
        .iter()
        .filter(|n| n.ends_with(".csv"))
    {
        let csv = std::fs::read_to_string(dir.join(name)).unwrap();
        assert!(csv.starts_with("branch,omega,"), "{name}");
        assert!(csv.lines().count() > 10, "{name} has few rows");
    }
    let n = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(
        n,
        2 * (stems.len() + nanoswim::report::maps::map_stems().len()) + nanoswim::report::paper::TABLE_FILES.len(),
        "unexpected files in {}",
        dir.display()
    );
}

/// Every figure's data, checked before rendering: what is plotted, the twin
/// labels against the sign of the data, where curves start, and a layout in
/// which no label collides and no legend covers data.
#[test]
fn figure_data() {
    use nanoswim::branches::omega_0;
    use nanoswim::model::{ModelVariant, Params, Swimmer};
    use nanoswim::report::figures::{build_all, ETA_FAMILY};
    use nanoswim::report::paper::headline;
    use nanoswim::report::Resolution;
    let res = Resolution::default();
    let (physical, simplified) = headline(&res, &mut |_| {}).unwrap();
    let all = build_all(&physical, &simplified, &res, &mut |_| {}).unwrap();
    let stems: Vec<&str> = all.iter().map(|(s, _)| s.as_str()).collect();
    assert_eq!(stems, nanoswim::report::figures::figure_stems().iter().map(|s| s.as_str()).collect::<Vec<_>>());
    let get = |stem: &str| &all.iter().find(|(s, _)| s == stem).unwrap().1;
    let alpha = simplified[0].summary.alpha;

    // no label collides, no legend covers data, in any panel of any figure
    for (stem, d) in &all {
        for (i, l) in d.layouts().unwrap().iter().enumerate() {
            let c = l.collisions();
            assert!(c.is_empty(), "{stem} panel {i}: {c:?}");
            // independent check of the legend: no drawn point inside it
            if let Some(r) = l.legend {
                for seg in l.series.iter().flatten() {
                    for w in seg.windows(2) {
                        for k in 0..=20 {
                            let t = k as f64 / 20.0;
                            let (x, y) = (w[0].0 + t * (w[1].0 - w[0].0), w[0].1 + t * (w[1].1 - w[0].1));
                            assert!(!(x > r.x0 && x < r.x1 && y > r.y0 && y < r.y1), "{stem} panel {i}: a curve passes under the legend at ({x}, {y})");
                        }
                    }
                }
            }
        }
    }

    for v in ModelVariant::ALL {
        let name = v.name();
        // DZ01 / DZ00: signed speed, every family; `+` families above zero, `-` below
        for stem in ["dz01", "dz00"] {
            let d = get(&format!("{stem}_{name}"));
            let c = d.charts()[0];
            assert!(c.y_label.contains("V_z"), "{stem}: {}", c.y_label);
            let (mut plus, mut minus) = (0, 0);
            for s in &c.series {
                let Some(label) = &s.label else { continue };
                let ys: Vec<f64> = s.points.iter().map(|p| p.1).filter(|y| y.is_finite()).collect();
                if label.starts_with('{') && label.contains("+}") {
                    plus += 1;
                    assert!(ys.iter().all(|y| *y > 0.0), "{stem} {label}: V_z <= 0");
                }
                if label.starts_with('{') && label.contains("-}") {
                    minus += 1;
                    assert!(ys.iter().all(|y| *y < 0.0), "{stem} {label}: V_z >= 0");
                }
            }
            assert!(plus >= 1 && minus >= 1, "{stem}_{name}: families of both signs");
        }
        // Cone: continued and closed-form curves are the same twin (gamma_1 agrees),
        // decreasing from 90 deg above omega_0; tumbling's 90 deg below it
        let c = get(&format!("cone_{name}")).charts()[0].clone();
        let w0 = omega_0(&Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), v).unwrap()).unwrap().omega;
        let series = |prefix: &str| c.series.iter().find(|s| s.label.as_deref().is_some_and(|l| l.starts_with(prefix))).unwrap();
        let cont = series("γ₁ head, stable");
        let closed = series("γ₁ head, closed form");
        let interp = |pts: &[(f64, f64)], x: f64| -> Option<f64> {
            let mut v: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v.windows(2).find(|w| w[0].0 <= x && x <= w[1].0 && w[1].0 > w[0].0).map(|w| w[0].1 + (x - w[0].0) * (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
        };
        let mut compared = 0;
        for &(x, y) in cont.points.iter().filter(|p| p.0.is_finite() && p.0 > 1.5 * w0 && p.0 < 8.0) {
            if let Some(yc) = interp(&closed.points, x) {
                assert!((y - yc).abs() < 0.5, "cone_{name}: continued {y} vs closed form {yc} deg at omega {x}");
                assert!(y < 90.0, "cone_{name}: gamma_1 = {y} above 90 deg at omega {x}");
                compared += 1;
            }
        }
        assert!(compared > 10, "cone_{name}: only {compared} points compared");
        let tumbling = series("tumbling");
        assert!(tumbling.points.iter().all(|p| p.0 <= w0 * (1.0 + 1e-9) && (p.1 - 90.0).abs() < 1e-6), "cone_{name}: tumbling at 90 deg below omega_0");
        assert!(tumbling.points.iter().any(|p| p.0 > 0.9 * w0));
        // SolEta: six panels; in each the helical curve starts at that eta's omega_0
        let d = get(&format!("sol_eta_{name}"));
        let panels = d.charts();
        assert_eq!(panels.len(), ETA_FAMILY.len());
        for (c, &eta) in panels.iter().zip(&ETA_FAMILY) {
            let sw = Swimmer::new(Params::slender(alpha, 1.0, eta, 0.0).unwrap(), v).unwrap();
            let w0 = omega_0(&sw).unwrap().omega;
            let helical = c.series.iter().filter(|s| s.label.as_deref().is_some_and(|l| l.starts_with("helical")));
            let x_start = helical.flat_map(|s| s.points.iter().map(|p| p.0)).filter(|x| x.is_finite()).fold(f64::INFINITY, f64::min);
            assert!((x_start - w0).abs() < 0.02 * w0, "SolEta eta {eta}: helical starts at {x_start}, omega_0 = {w0}");
            assert!(c.series.iter().any(|s| s.style == nanoswim::plot::LineStyle::Dashed), "SolEta eta {eta}: no unstable branch drawn");
        }
        // BetaEEigl: state A's largest real part changes sign at omega_0
        let c = get(&format!("tumbling_eigen_{name}")).charts()[0].clone();
        let a = &c.series[0].points;
        let cross = a.windows(2).find(|w| w[0].1 < 0.0 && w[1].1 >= 0.0).map(|w| w[0].0).unwrap();
        let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), v).unwrap();
        let w0 = omega_0(&sw).unwrap().omega;
        assert!((cross - w0).abs() < 0.02 * w0, "BetaEEigl: crossing {cross} vs omega_0 {w0}");
        // Vz / Dz: the axis says |V_z|, |Δz|
        assert!(get(&format!("vz_{name}")).charts().iter().all(|c| c.y_label.contains("V_z|") && c.y_label.contains('|')));
        assert!(get(&format!("dz_{name}")).charts().iter().all(|c| c.y_label.contains("|Δz|")));
        // Vz physical panel: the continued helical branch is drawn once round its loop
        // (fold, delta = 0, mirror); its unstable part runs from the fold down in f and
        // does not come back over itself (x turns back by at most 5 % of its span)
        let phys = get(&format!("vz_{name}")).charts().into_iter().find(|c| c.x_label.contains("Hz")).unwrap().clone();
        let unstable: Vec<&nanoswim::plot::Series> = phys.series.iter().filter(|s| s.label.as_deref().is_some_and(|l| l.starts_with("helical") && l.ends_with("unstable"))).collect();
        assert!(!unstable.is_empty(), "vz_{name}: no unstable helical series");
        for s in unstable {
            let xs: Vec<f64> = s.points.iter().map(|p| p.0).filter(|x| x.is_finite()).collect();
            let span = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max) - xs.iter().copied().fold(f64::INFINITY, f64::min);
            let (mut lo, mut hi, mut turns) = (xs[0], xs[0], 0);
            for &x in &xs {
                hi = hi.max(x);
                lo = lo.min(x);
                if hi - x > 0.05 * span && x - lo > 0.05 * span {
                    turns += 1;
                    (lo, hi) = (x, x);
                }
            }
            assert_eq!(turns, 0, "vz_{name}: the unstable helical series ({} points, f span {span} Hz) is traversed more than once", xs.len());
        }
    }
}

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
    // w_to_del_planar, a3_homotopy and cycle_fold, the per-variant figures, the asynchronous ones
    assert_eq!(stems.len(), 3 + 2 * nanoswim::report::figures::VARIANT_STEMS.len() + nanoswim::report::asynchronous::STEMS.len());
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
    let mut all = build_all(&physical, &simplified, &res, &mut |_| {}).unwrap();
    all.extend(asynchronous().drawings());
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

    // a3_homotopy: every one-parameter Hopf point lies on the continued curve
    // (ln omega interpolated linearly in ln t between the curve's points)
    let c = get("a3_homotopy").charts()[0].clone();
    let mut curve: Vec<(f64, f64)> = c.series[0].points.iter().map(|p| (p.0.ln(), p.1.ln())).collect();
    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    assert_eq!(c.markers.len(), nanoswim::report::figures::A3_CHECKS.len());
    for m in &c.markers {
        let x = m.x.ln();
        let w = curve.windows(2).find(|w| w[0].0 <= x && x <= w[1].0).unwrap_or_else(|| panic!("t = {} off the curve", m.x));
        let y = w[0].1 + (x - w[0].0) * (w[1].1 - w[0].1) / (w[1].0 - w[0].0);
        assert!((y.exp() - m.y).abs() <= 1e-3 * m.y, "a3_homotopy t = {}: curve {} vs one-parameter {}", m.x, y.exp(), m.y);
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

/// The asynchronous regime's figure data, computed once for this binary.
fn asynchronous() -> &'static nanoswim::report::asynchronous::AsynchronousFigures {
    static A: std::sync::OnceLock<nanoswim::report::asynchronous::AsynchronousFigures> = std::sync::OnceLock::new();
    A.get_or_init(|| {
        let (physical, _) = nanoswim::report::paper::headline(&nanoswim::report::Resolution::default(), &mut |_| {}).unwrap();
        let ps = physical.iter().find(|p| p.summary.model == nanoswim::model::ModelVariant::FirstPrinciples).unwrap();
        nanoswim::report::asynchronous::asynchronous_figures(ps).unwrap()
    })
}

/// `y` of the polyline `pts` at `x` by linear interpolation (finite points only).
fn interp(pts: &[(f64, f64)], x: f64) -> Option<f64> {
    pts.windows(2)
        .filter(|w| w.iter().all(|p| p.0.is_finite() && p.1.is_finite()))
        .find(|w| w[0].0.min(w[1].0) <= x && x <= w[0].0.max(w[1].0) && w[1].0 != w[0].0)
        .map(|w| w[0].1 + (x - w[0].0) * (w[1].1 - w[0].1) / (w[1].0 - w[0].0))
}

/// The asynchronous regime's pictures plot the right numbers:
///
/// * average speed: the orbit family's curve at 20 Hz is the mean `V_z`
///   of a direct lab-frame integration over one period from the orbit;
///   every asynchronous dot agrees with the orbit corrected by Newton at
///   exactly its frequency within three of its estimated errors; the
///   helical dots lie on the continued helical branch, the tumbling dots
///   at `V_z = 0`; the band spans the Neimark–Sacker point to the helical fold;
/// * time series: the regime in the title is `simulate`'s, and the series
///   ends where `simulate` says (4 Hz: `delta` and `V_z` of the helical
///   state; 20 and 40 Hz: one turn of `beta` per slip at `simulate`'s slip rate);
/// * the orbit figure: the simulation after its transient lies on the orbit.
#[test]
fn asynchronous_figure_data() {
    use nanoswim::analysis::orbit::{orbit_start, summarize, OrbitChart};
    use nanoswim::analysis::SlipProblem;
    use nanoswim::continuation::periodic::{OrbitContinuation, OrbitSettings};
    use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};
    use nanoswim::simulate::{integrate, Frame, IntegratorSettings, Regime, State};
    let a = asynchronous();
    let u = a.units;
    let pp = PhysicalParams::paper_nominal();
    let sw_at = |f: f64| Swimmer::new(pp.to_params(f).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let drawings = a.drawings();
    let stems: Vec<&str> = drawings.iter().map(|(s, _)| s.as_str()).collect();
    assert_eq!(stems, nanoswim::report::asynchronous::STEMS);
    let speed = drawings[0].1.charts()[0].clone();
    let series = |label: &str| speed.series.iter().find(|s| s.label.as_deref() == Some(label)).unwrap_or_else(|| panic!("no series {label}")).points.clone();

    // the family at 20 Hz: the mean of a direct lab-frame integration over one period
    let o = &a.start;
    assert_eq!(o.slips, 1);
    let x0 = orbit_start(o);
    let q0 = o.chart.rotation(x0.as_slice());
    let sw20 = sw_at(20.0);
    let tight = IntegratorSettings::default().with_tolerances(1e-12, 1e-13);
    let tr = integrate(&sw20, Frame::Lab, &State::from_relative(0.0, o.omega, nalgebra::Vector3::zeros(), q0, x0[3]), o.period, o.period, &tight).unwrap();
    let vz_direct = u.um_per_s(tr.last().unwrap().position[2] / o.period);
    let fam = series("asynchronous, one slip per period (orbit mean)");
    let at20 = fam.iter().find(|p| (p.0 - 20.0).abs() < 1e-9 * 20.0).expect("the family's curve passes through its start at 20 Hz");
    assert!((at20.1 - vz_direct).abs() < 1e-6 * vz_direct.abs(), "family at 20 Hz {} vs lab integration {vz_direct} um/s", at20.1);
    assert!(fam.iter().any(|p| p.0 >= 299.0), "the family reaches 300 Hz");

    // the dots are simulate's means; each against an independent value
    let dots = series("simulate (whole-slip averages)");
    assert_eq!(dots.len(), nanoswim::report::asynchronous::DOT_FREQUENCIES_HZ.len());
    let helical = series("helical − (V_z < 0)");
    let vmax = helical.iter().map(|p| p.1.abs()).filter(|v| v.is_finite()).fold(0.0, f64::max);
    for (d, &(f, v)) in a.dots.iter().zip(&dots) {
        assert_eq!((d.f_hz, d.vz_um_s), (f, v));
        match d.regime {
            Regime::Tumbling => assert!(v.abs() < 1e-6 * vmax, "{f} Hz: tumbling V_z {v}"),
            Regime::Helical => {
                let c = interp(&helical, f).unwrap_or_else(|| panic!("{f} Hz: no helical curve"));
                assert!((v - c).abs() < 1e-2 * vmax, "{f} Hz: helical dot {v} vs branch {c} um/s");
            }
            Regime::Asynchronous => {
                // the orbit at exactly f by Newton from the nearest orbit of the family
                let w = u.omega(f);
                let near = a.family.iter().filter(|o| o.stable).min_by(|x, y| (x.omega - w).abs().total_cmp(&(y.omega - w).abs())).unwrap();
                let OrbitChart::Slip(chart) = near.chart else { panic!("slip chart") };
                let sw = sw_at(f);
                let problem = SlipProblem::new(sw, chart);
                let mut guess = near.orbit.clone();
                guess.p = w;
                let s = OrbitSettings { ntst: guess.ntst, ncol: guess.ncol, rotation: guess.rotation.clone(), p_min: 0.0, ..OrbitSettings::default() };
                let corrected = OrbitContinuation::from_orbit(&problem, &guess, s).unwrap().next_point().unwrap().unwrap().orbit;
                assert!((corrected.p - w).abs() < 1e-12 * w);
                let exact = u.um_per_s(summarize(&sw, &near.chart, &corrected).unwrap().mean_vz);
                let tol = 3.0 * d.vz_uncertainty_um_s + 1e-4 * exact.abs();
                assert!((v - exact).abs() <= tol, "{f} Hz: simulate {v} +- {} vs orbit {exact} um/s", d.vz_uncertainty_um_s);
                // and the drawn curve passes near it (linear between continued orbits)
                if let Some(c) = interp(&fam, f) {
                    assert!((c - exact).abs() < 0.05 * exact.abs(), "{f} Hz: curve {c} vs orbit {exact}");
                }
            }
        }
    }
    let band = &speed.bands[0];
    assert_eq!((Some(band.x0), Some(band.x1)), (a.neimark_sacker_hz, a.helical_fold_hz));
    assert!(band.x0 < band.x1 && band.x1 - band.x0 < 0.5, "window {} .. {} Hz", band.x0, band.x1);

    // docs/periodic.md quotes the family's bifurcations above the window
    let above: Vec<&(nanoswim::continuation::periodic::CycleBifurcationKind, f64)> = a.bifurcations.iter().filter(|b| b.1 > 15.0).collect();
    let of = |k| above.iter().filter(|b| b.0 == k).map(|b| format!("{:.3} Hz", b.1)).collect::<Vec<_>>().join(" and ");
    use nanoswim::continuation::periodic::CycleBifurcationKind as K;
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/periodic.md")).unwrap().replace("\n  ", " ");
    for q in [format!("two Neimark–Sacker points at {}", of(K::NeimarkSacker)), format!("two folds of cycles at {}", of(K::Fold))] {
        assert!(text.contains(&q), "docs/periodic.md quotes: {q}");
    }

    // time series: regime in the title, and how each one ends
    for (k, f) in nanoswim::report::asynchronous::SERIES_FREQUENCIES_HZ.iter().enumerate() {
        let d = a.dots.iter().find(|d| d.f_hz == *f).unwrap();
        let ts = &a.series[k];
        assert_eq!(ts.regime, d.regime.name());
        let title = match &drawings[1 + k].1 {
            nanoswim::report::figures::Drawing::Figure(fig) => fig.title.clone(),
            _ => panic!("a figure"),
        };
        assert!(title.starts_with(&format!("{f} Hz: {} (the paper: {})", d.regime.name(), nanoswim::report::asynchronous::PAPER_REGIMES[k])), "{title}");
        let last = ts.rows.last().unwrap();
        let back = ts.rows.iter().rev().find(|r| r[0] <= last[0] - 0.3).unwrap();
        match d.regime {
            Regime::Helical => {
                assert!((last[6] - d.delta).abs() < 2e-2 * d.delta.abs(), "{f} Hz: delta {} vs simulate {}", last[6], d.delta);
                let vz = (last[3] - back[3]) / (last[0] - back[0]);
                assert!((vz - d.vz_um_s).abs() < 0.1 * d.vz_um_s.abs(), "{f} Hz: V_z {vz} vs simulate {}", d.vz_um_s);
            }
            Regime::Asynchronous => {
                // beta falls by one turn per slip: count its net wraps over the last second
                let rows: Vec<&[f64; 8]> = ts.rows.iter().filter(|r| r[0] >= last[0] - 1.0).collect();
                let jumps = |sign: f64| rows.windows(2).filter(|w| sign * (w[1][7] - w[0][7]) > std::f64::consts::PI).count() as f64;
                let wraps = jumps(1.0) - jumps(-1.0);
                // (1.5 s from the start is still transient at 40 Hz, whose
                // leading multiplier is close to 1: 10 %)
                assert!((wraps - d.slip_hz.abs()).abs() <= 1.0 + 0.1 * d.slip_hz.abs(), "{f} Hz: {wraps} turns of beta in 1 s vs slip {} Hz", d.slip_hz);
            }
            Regime::Tumbling => panic!("{f} Hz: the first-principles model does not tumble here"),
        }
    }
    assert_eq!(a.series.iter().map(|s| s.regime.as_str()).collect::<Vec<_>>(), ["helical", "asynchronous", "asynchronous"]);

    // the orbit figure: the simulation after its transient lies on the orbit
    assert_eq!(a.phased.points.len(), 64);
    for &(phase, delta, theta) in &a.phased.points {
        let x = o.orbit.eval(phase);
        let th = nanoswim::model::chart::EulerAngles::from_rotation(&o.chart.rotation(&x)).theta;
        assert!((x[3] - delta).abs() < 5e-3 && (th - theta).abs() < 5e-3, "phase {phase}: simulation ({delta}, {theta}) vs orbit ({}, {th})", x[3]);
    }
}

//! The numbers quoted in README.md and docs/*.md are recomputed here and
//! must appear in the text exactly as the code produces them now: a change
//! in the code that moves a quoted number, or an edit of the text that
//! mistypes one, fails this test. On failure the expected text is printed,
//! ready to paste.
//!
//! The computations are the library's own (the quoted numbers are its
//! results); the independent checks of those results live in the other
//! test files (closed forms, direct linearisation, time integration). Two
//! cross-checks between independent routes are asserted here too: the
//! tumbling eigenvalue crossing against the closed-form `omega_0`, and the
//! optimum against a dense sampling of the closed-form branch.

use nanoswim::analysis::{conic_diagram, ConicSettings};
use nanoswim::branches::{helical_optimum, helical_point, omega_0, Quantity, TumblingState, Twin};
use nanoswim::model::{ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::report::figures::family_labels;
use nanoswim::report::paper::headline;
use nanoswim::report::planar::tumbling_samples;
use nanoswim::report::{PhysicalSummary, Resolution};

fn doc(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Every line of `expected` must be a line (or part of a line) of `file`.
fn quotes(file: &str, expected: &str) {
    let text = doc(file);
    let missing: Vec<&str> = expected.lines().filter(|l| !l.trim().is_empty() && !text.contains(l.trim())).collect();
    assert!(
        missing.is_empty(),
        "{file} does not quote what the code computes now.\nmissing:\n{}\n\nexpected block:\n{expected}",
        missing.join("\n")
    );
}

fn step_out_cell(p: &PhysicalSummary) -> String {
    match p.step_out_hz() {
        Some(f) => format!("{f:.2} Hz ({})", p.step_out_kind()),
        None => format!("none up to {:.0} Hz", p.search_limit_hz()),
    }
}

fn row(name: &str, claim: &str, cols: &[&PhysicalSummary], cell: impl Fn(&PhysicalSummary) -> String) -> String {
    let mut r = format!("| {name} | {claim} |");
    for p in cols {
        r.push_str(&format!(" {} |", cell(p)));
    }
    r
}

/// The headline table of docs/paper-comparison.md and the README's summary.
#[test]
fn headline_numbers() {
    let (physical, simplified) = headline(&Resolution::default(), &mut |_| {}).unwrap();
    let cols: Vec<&PhysicalSummary> = physical.iter().chain(&simplified).collect();
    let opt = |x: Option<f64>, prec: usize| x.map_or("-".to_string(), |v| format!("{v:.prec$}"));
    let table = [
        row("`f_0` (tumbling -> helical)", "6.5 Hz", &cols, |p| format!("{} Hz", opt(p.f_0_hz(), 3))),
        row("step-out", "210 Hz (Hopf)", &cols, step_out_cell),
        row("`V_max`", "21.2 um/s at 26.8 Hz", &cols, |p| format!("{} um/s at {} Hz", opt(p.v_max_um_s(), 2), opt(p.f_v_hz(), 2))),
        row("`pitch_max`", "1.63 um/cycle at 9.27 Hz", &cols, |p| format!("{} um/cycle at {} Hz", opt(p.pitch_max_um(), 2), opt(p.f_z_hz(), 2))),
    ]
    .join("\n");
    let nominal = &physical[0];
    let pp = PhysicalParams::paper_nominal();
    let params = format!(
        "`alpha = {:.4}` and `t_m = {:.4} s`",
        pp.alpha(),
        nominal.t_m_s()
    );
    quotes("docs/paper-comparison.md", &format!("{table}\n{params}"));
    quotes("docs/model.md", &params);

    // the README's one-paragraph summary
    let fp = &physical[0];
    let readme = format!(
        "f_0 = {} Hz\nfold at {} Hz\n{} um/s at {} Hz\nHopf at {} Hz",
        opt(fp.f_0_hz(), 3),
        opt(fp.step_out_hz(), 2),
        opt(fp.v_max_um_s(), 2),
        opt(fp.f_v_hz(), 2),
        opt(simplified[1].step_out_hz(), 1),
    );
    assert_eq!(fp.step_out_kind(), "fold");
    assert_eq!(simplified[0].step_out_kind(), "none");
    assert_eq!(simplified[1].step_out_kind(), "hopf");
    quotes("README.md", &readme);
    // the sweep paragraph of docs/simulation.md brackets these two numbers
    quotes("docs/simulation.md", &format!("{} Hz\n{} Hz", opt(fp.f_0_hz(), 3), opt(fp.step_out_hz(), 2)));

    // cross-check of two independent routes: omega_0 of the continued
    // diagram (branch point located by the engine) against the closed form
    let sw = Swimmer::new(pp.to_params(1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let w0 = omega_0(&sw).unwrap().omega;
    let wc = fp.summary.omega_0.unwrap();
    assert!((wc - w0).abs() < 1e-6 * w0, "continued omega_0 {wc} vs closed form {w0}");
}

/// The optimum table of docs/branches.md, and each optimum against a dense
/// sampling of the closed-form branch.
#[test]
fn optimum_table() {
    let mut table = String::new();
    for v in ModelVariant::ALL {
        for alpha in [0.266, 0.4, 1.0, 2.0] {
            let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), v).unwrap();
            let w0 = omega_0(&sw).unwrap().omega;
            let ov = helical_optimum(&sw, 1, Twin::Plus, Quantity::Speed).unwrap();
            let oz = helical_optimum(&sw, 1, Twin::Plus, Quantity::Pitch).unwrap();
            table.push_str(&format!(
                "| {} | {alpha} | {w0:.5} | {:.5} | {:.5} | {:.5} | {:.5} |\n",
                v.name(),
                ov.omega,
                ov.value,
                oz.omega,
                oz.value
            ));
            // dense sampling in omega around the optimum: nothing larger
            for (o, speed) in [(&ov, true), (&oz, false)] {
                let mut best: f64 = 0.0;
                for k in 0..=400 {
                    let w = o.omega * (0.8 + 0.4 * k as f64 / 400.0);
                    if let Ok(p) = helical_point(&sw, w, 1, Twin::Plus) {
                        best = best.max(if speed { p.vz.abs() } else { p.pitch.abs() });
                    }
                }
                assert!(best <= o.value * (1.0 + 1e-9), "{} alpha {alpha}: sampled {best} > optimum {}", v.name(), o.value);
                assert!(best >= o.value * (1.0 - 1e-5), "{} alpha {alpha}: sampling misses the optimum", v.name());
            }
        }
    }
    quotes("docs/branches.md", &table);

    // "{2 s} exists only for small alpha, e.g. alpha = 0.1, not 0.266"
    let comps = |alpha: f64| {
        let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        nanoswim::branches::helical_components(&sw).unwrap().iter().map(|c| c.index).max().unwrap_or(0)
    };
    assert!(comps(0.1) >= 2, "a second helical component at alpha = 0.1");
    assert_eq!(comps(0.266), 1, "only one helical component at alpha = 0.266");
    quotes("docs/branches.md", "e.g. alpha = 0.1, not 0.266");
}

/// The conic statements of docs/branches.md, at the alpha and frequency
/// range of the figures DeltaCOnic02/DeltaCOnic1/DZ01/DZ00 (nominal alpha,
/// simplified model, `omega` up to 5 omega_v).
#[test]
fn conic_statements() {
    let alpha = PhysicalParams::paper_nominal().alpha();
    let sw0 = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let omega_max = 5.0 * helical_optimum(&sw0, 1, Twin::Plus, Quantity::Speed).unwrap().omega;
    let mut lines = format!("alpha = {alpha:.4}, omega up to {omega_max:.2}\n");
    for h in [0.2, 1.0] {
        let sw = Swimmer::new(Params::slender(alpha, 1.0, 1.0, h).unwrap(), ModelVariant::FirstPrinciples).unwrap();
        let settings = ConicSettings { omega_start: (0.25 * omega_max).min(2.0), omega_min: 0.05, omega_max, ..Default::default() };
        let d = conic_diagram(&sw, &settings).unwrap();
        let senses: Vec<i8> = d.families.iter().map(|f| f.sense).collect();
        let labels = family_labels(&senses);
        for (f, label) in d.families.iter().zip(&labels) {
            // every point swims the way its label says
            assert!(f.branch.points.iter().all(|p| p.vz * f.sense as f64 > 0.0), "h = {h} {label}: mixed sense");
            let stable: Vec<f64> = f.branch.points.iter().filter(|p| p.stable()).map(|p| p.omega).collect();
            let (lo, hi) = f.omega_range();
            let st = if stable.is_empty() {
                "unstable throughout".to_string()
            } else {
                let (a, b) = (stable.iter().cloned().fold(f64::INFINITY, f64::min), stable.iter().cloned().fold(0.0, f64::max));
                format!("stable for {a:.2} <= omega <= {b:.2}")
            };
            let vmax = f.branch.points.iter().map(|p| p.vz.abs()).fold(0.0, f64::max);
            lines.push_str(&format!(
                "h = {h}, `{label}`: omega in [{lo:.2}, {hi:.2}], {st}, max |V_z| = {vmax:.4}\n"
            ));
        }
    }
    quotes("docs/branches.md", &lines);
}

/// docs/branches.md quotes where tumbling loses stability; the largest real
/// part of the eigenvalues of tumbling state A (Fig. BetaEEigl) crosses zero
/// at the closed-form omega_0 (two independent routes), and state B is
/// unstable throughout.
#[test]
fn tumbling_stability_crossing() {
    let alpha = PhysicalParams::paper_nominal().alpha();
    let sw = Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let w0 = omega_0(&sw).unwrap().omega;
    let samples = tumbling_samples(&sw, 400).unwrap();
    let (_, a) = samples.iter().find(|(s, _)| *s == TumblingState::A).unwrap();
    let cross = a
        .windows(2)
        .find(|w| w[0].max_re < 0.0 && w[1].max_re >= 0.0)
        .map(|w| {
            let (x0, y0, x1, y1) = (w[0].point.omega, w[0].max_re, w[1].point.omega, w[1].max_re);
            x0 - y0 * (x1 - x0) / (y1 - y0)
        })
        .expect("state A loses stability");
    let dw = a[1].point.omega - a[0].point.omega;
    assert!((cross - w0).abs() < dw, "crossing {cross} vs omega_0 {w0} (grid {dw})");
    let (_, b) = samples.iter().find(|(s, _)| *s == TumblingState::B).unwrap();
    assert!(b.iter().all(|s| s.max_re > 0.0), "state B is unstable");
    quotes("docs/branches.md", &format!("omega_0 = {w0:.4}"));
}

/// docs/branches.md: the second tumbling state's branch point and the
/// family `summary` reads at h = 0.2.
#[test]
fn second_tumbling_state_and_h_family() {
    let sum = |alpha: f64, h: f64, v: ModelVariant| {
        let sw = Swimmer::new(Params::slender(alpha, 1.0, 1.0, h).unwrap(), v).unwrap();
        nanoswim::report::summarize(&sw, &Resolution::default()).unwrap()
    };
    let t2 = |v| sum(0.05, 0.0, v).branch_points.iter().find(|b| b.tumbling == 2).map(|b| b.omega).unwrap();
    quotes(
        "docs/branches.md",
        &format!(
            "at `omega = {:.5}` (first principles; printed model `{:.5}`), where `{{2 +/-}}`",
            t2(ModelVariant::FirstPrinciples),
            t2(ModelVariant::PaperPrinted)
        ),
    );
    let s = sum(0.05, 0.2, ModelVariant::PaperPrinted);
    quotes("docs/branches.md", &format!("family `{}`, stable over the whole range, with `pitch_max = {:.5}` at", s.family.as_deref().unwrap(), s.pitch_max.unwrap()));
    quotes("docs/branches.md", &format!("`omega_z = {:.5}`; a second stable family", s.omega_z.unwrap()));
    let cd = s.conic.as_ref().unwrap();
    let other = cd.stable_families().find(|f| f.sense > 0).unwrap();
    let lo = other.branch.points.iter().filter(|p| p.stable()).map(|p| p.omega).fold(f64::INFINITY, f64::min);
    let so = other.step_out.as_ref().and_then(|s| s.omega()).unwrap();
    quotes("docs/branches.md", &format!("`omega = {lo:.2}` to its Hopf point near `{so:.2}`."));
}

/// The design optima quoted in docs/codim2.md ("Design maps"), first-principles
/// model at the nominal parameters over the `map` command's default ranges.
/// (Their independent check, a dense maximisation, is tests/swimmer/design_optimum.rs.)
#[test]
fn design_optimum_numbers() {
    use nanoswim::analysis::{design_optimum, MapAxis, MapSettings};
    let pp = PhysicalParams::paper_nominal();
    let v = ModelVariant::FirstPrinciples;
    let mut block = String::new();
    for (axis, q, what) in [
        (MapAxis::Eta, Quantity::Speed, "fastest, over (f, eta)"),
        (MapAxis::Eta, Quantity::Pitch, "longest pitch, over (f, eta)"),
        (MapAxis::K, Quantity::Speed, "fastest, over (f, k)"),
        (MapAxis::K, Quantity::Pitch, "longest pitch, over (f, k)"),
    ] {
        let s = MapSettings::paper(axis, 40, v);
        let o = design_optimum(&pp, v, axis, q, s.y, 25).unwrap();
        let y = match axis {
            MapAxis::K => format!("k = {:.4e} N m", o.best.y),
            _ => format!("eta = {:.4}", o.best.y),
        };
        let unit = if q == Quantity::Speed { "um/s" } else { "um" };
        let whr = if o.interior { "interior" } else { "end of the range" };
        block.push_str(&format!("| {what} | {y} | {:.3} Hz | {:.3} {unit} | {whr} |\n", o.best.f_hz, o.best.value));
    }
    quotes("docs/codim2.md", &block);
}

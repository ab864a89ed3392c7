//! The printed model's fold-of-cycles curve from its lower generalised Hopf
//! point, against the one-parameter orbit family's located fold of cycles.

use nanoswim::analysis::{cycle_fold_curve, first_cycle_fold, generalized_hopf_points, step_out_curve, CurveParam, CycleFoldSettings, SwimmerCurveSettings};
use nanoswim::model::{ModelVariant, Params, Swimmer};

fn printed(alpha: f64) -> Swimmer {
    Swimmer::new(Params::paper_simplified(alpha, 1.0).unwrap(), ModelVariant::PaperPrinted).unwrap()
}

/// docs/codim2.md quotes `q` (line breaks read as spaces).
fn quoted(q: &str) {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/codim2.md")).unwrap().replace('\n', " ");
    assert!(text.contains(q), "docs/codim2.md quotes: {q}");
}

#[test]
fn printed_model_cycle_fold_curve_from_the_lower_generalized_hopf_point() {
    let step_out = step_out_curve(&printed(0.4), 0.4, &SwimmerCurveSettings::new(0.03, 1.5)).unwrap();
    let gh = *generalized_hopf_points(&step_out).iter().find(|g| g.value < 0.4).expect("the generalised Hopf point below alpha = 0.4");
    // l1 > 0 (hard step-out) below it: start there, check a point further down
    let start = gh.value / 1.01;
    let check = gh.value / 1.03;
    let mut s = CycleFoldSettings::new(0.03, gh.value);
    s.continuation.max_steps = 20;
    s.at = vec![check];
    let curve = cycle_fold_curve(&printed(0.4), start, &s).unwrap();
    // the start: the family's first fold of cycles, just below omega_s (hard side)
    assert!(curve.start_omega < curve.omega_s && curve.start_omega > 0.99 * curve.omega_s, "{} vs {}", curve.start_omega, curve.omega_s);
    let at = curve.at.iter().find(|p| (p.alpha - check).abs() <= 1e-9 * check).expect("point at the requested alpha");
    // the one-parameter family at that alpha: its own Hopf start, steps and adapted mesh
    let sw = CurveParam::Alpha.swimmer_at(&printed(0.4), check).unwrap();
    let (orbit, omega_s, _) = first_cycle_fold(&sw, &s).unwrap();
    assert!((at.omega - orbit.p).abs() <= 1e-7 * orbit.p, "alpha {check}: {} vs {}", at.omega, orbit.p);
    assert!((at.period - orbit.period).abs() <= 1e-7 * orbit.period, "T {} vs {}", at.period, orbit.period);
    // hysteresis: the unstable orbits, and the fold bounding them, lie below omega_s
    assert!(at.omega < omega_s);
    // the curve emanates from the generalised Hopf point: its end towards it
    let near = curve.points.iter().max_by(|a, b| a.alpha.total_cmp(&b.alpha)).unwrap();
    assert!((near.alpha - gh.value).abs() <= 1e-2 * gh.value && (near.omega - gh.omega).abs() <= 1e-2 * gh.omega, "{near:?} vs {gh:?}");
    let line = format!(
        "generalised Hopf point at alpha = {:.4}, omega = {:.3}; fold of cycles at alpha = {:.4}: omega = {:.4}, period {:.5}, below omega_s = {:.4}",
        gh.value, gh.omega, check, at.omega, at.period, omega_s
    );
    eprintln!("{line}");
    quoted(&line);
}

use crate::common::cli;

#[test]
fn cli_curve_cycle_fold_json() {
    let args = ["curve", "cycle-fold", "--param", "alpha", "--from", "0.22", "--to", "0.2341", "--alpha", "0.2318", "--at", "0.2273", "--model", "paper-printed", "--json"];
    let (code, out, err) = cli::run(&args);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["kind"], "cycle-fold");
    assert_eq!(v["param"], "alpha");
    let at = &v["at"][0];
    assert!((at["value"].as_f64().unwrap() - 0.2273).abs() < 1e-12, "{at}");
    // against the one-parameter orbit family at that alpha
    let sw = CurveParam::Alpha.swimmer_at(&printed(0.4), 0.2273).unwrap();
    let (orbit, _, _) = first_cycle_fold(&sw, &CycleFoldSettings::new(0.22, 0.2341)).unwrap();
    let w = at["omega"].as_f64().unwrap();
    assert!((w - orbit.p).abs() <= 1e-7 * orbit.p, "{w} vs {}", orbit.p);
    // --param other than alpha: a one-line error
    let (code, _, err) = cli::run(&["curve", "cycle-fold", "--param", "eta", "--from", "0.5", "--to", "2", "--json"]);
    assert_ne!(code, 0);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// Figure `cycle_fold` of `nanoswim paper`: its Hopf curve, generalised Hopf
/// points and fold-of-cycles segment against independent computations.
#[test]
fn paper_cycle_fold_figure_data() {
    use nanoswim::report::cycle_fold::cycle_fold_figure;
    let t = std::time::Instant::now();
    let f = cycle_fold_figure().unwrap();
    eprintln!("cycle_fold_figure: {:?}, {} fold points", t.elapsed(), f.cycle_fold.points.len());
    // the figure draws what it computed
    let overview = &f.figure.panels[0];
    assert_eq!(overview.series[1].points.len(), f.cycle_fold.points.len());
    assert_eq!(overview.markers.len(), f.generalized_hopf.len());
    // the lower generalised Hopf point: l1 changes sign across it on the Hopf curve
    let gh = f.generalized_hopf.iter().rev().find(|g| g.value < 0.4).unwrap();
    let l1_near = |a: f64| {
        let p = f.step_out.points.iter().min_by(|p, q| (p.value - a).abs().total_cmp(&(q.value - a).abs())).unwrap();
        p.l1.unwrap()
    };
    assert!(l1_near(0.9 * gh.value) > 0.0 && l1_near(1.1 * gh.value) < 0.0);
    // the segment's upper end lies at the generalised Hopf point
    let end = f.cycle_fold.points.last().unwrap();
    assert!((end.alpha - gh.value).abs() <= 2e-3 * gh.value && (end.omega - gh.omega).abs() <= 2e-3 * gh.omega, "{end:?} vs {gh:?}");
    // every fold lies below the Hopf curve at its alpha (the hysteresis region)
    // and the gap closes towards the generalised Hopf point (tangency)
    let gap: Vec<f64> = f.cycle_fold.points.iter().zip(&f.omega_s_at_folds).map(|(p, w)| 1.0 - p.omega / w).collect();
    assert!(gap.iter().all(|g| *g > 0.0), "{gap:?}");
    // the check point against the one-parameter orbit family's fold at that alpha
    // (the segment's lowest point)
    let at = &f.cycle_fold.points[0];
    let sw = CurveParam::Alpha.swimmer_at(&printed(0.4), at.alpha).unwrap();
    let (orbit, omega_s, _) = first_cycle_fold(&sw, &CycleFoldSettings::new(0.2, 0.24)).unwrap();
    assert!((at.omega - orbit.p).abs() <= 1e-7 * orbit.p, "{} vs {}", at.omega, orbit.p);
    let i = 0;
    assert!((f.omega_s_at_folds[i] - omega_s).abs() <= 1e-7 * omega_s, "omega_s {} vs one-parameter {}", f.omega_s_at_folds[i], omega_s);
    let (g_end, g_chk) = (gap[gap.len() - 1], gap[i]);
    let (d_end, d_chk) = (gh.value - end.alpha, gh.value - at.alpha);
    eprintln!("gap end {g_end:e} at d {d_end:e}; check {g_chk:e} at d {d_chk:e}; ratio {} vs quadratic {}", g_end / g_chk, (d_end / d_chk).powi(2));
    // Bautin normal form: the fold of cycles at mu = -l^2/4 against the Hopf curve mu = 0,
    // the gap grows like the square of the distance from the generalised Hopf point
    let law = (d_end / d_chk).powi(2);
    assert!((g_end / g_chk - law).abs() <= 0.2 * law, "gap ratio {} vs quadratic {law}", g_end / g_chk);
}

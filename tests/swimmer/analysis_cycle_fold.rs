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

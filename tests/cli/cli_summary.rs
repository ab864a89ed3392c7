//! `nanoswim summary/physical --json` against the library, and `branch --csv`.

use nanoswim::branches::{self, Quantity, Twin};
use nanoswim::model::{ModelVariant, Params, PhysicalParams, Swimmer};
use nanoswim::report::{self, Resolution};
use serde_json::Value;

use crate::common;
use common::cli::run;

fn json(args: &[&str]) -> Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?} failed: {err}");
    serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("not JSON ({e}): {out}"))
}

fn keys(v: &Value) -> Vec<String> {
    let mut k: Vec<String> = v.as_object().expect("object").keys().cloned().collect();
    k.sort();
    k
}

fn f(v: &Value, k: &str) -> Option<f64> {
    v.get(k).and_then(Value::as_f64)
}

const SUMMARY_KEYS: [&str; 15] = [
    "alpha",
    "branch_points",
    "delta_at_omega_0",
    "eta",
    "family",
    "h",
    "model",
    "omega_0",
    "omega_v",
    "omega_z",
    "pitch_max",
    "search_limit",
    "search_reason",
    "step_out",
    "v_max",
];

#[test]
fn summary_json_equals_library() {
    for model in ModelVariant::ALL {
        let v = json(&[
            "summary",
            "--alpha",
            "0.4",
            "--model",
            model.name(),
            "--json",
        ]);
        assert_eq!(keys(&v), SUMMARY_KEYS.to_vec());
        assert_eq!(v["model"], model.name());
        assert_eq!(f(&v, "alpha"), Some(0.4));
        assert_eq!(f(&v, "eta"), Some(1.0));
        assert_eq!(f(&v, "h"), Some(0.0));

        let sw = Swimmer::new(Params::paper_simplified(0.4, 1.0).unwrap(), model).unwrap();
        // the report layer, number for number
        let s = report::summarize(&sw, &Resolution::default()).unwrap();
        assert_eq!(v, report::json::summary_json(&s));
        // and the layers below it
        let speed = branches::helical_optimum(&sw, 1, Twin::Plus, Quantity::Speed).unwrap();
        let pitch = branches::helical_optimum(&sw, 1, Twin::Plus, Quantity::Pitch).unwrap();
        assert_eq!(f(&v, "omega_v"), Some(speed.omega));
        assert_eq!(f(&v, "v_max"), Some(speed.value));
        assert_eq!(f(&v, "omega_z"), Some(pitch.omega));
        assert_eq!(f(&v, "pitch_max"), Some(pitch.value));
        assert!(f(&v, "v_max").unwrap() > 0.0);
        let j = branches::omega_0(&sw).unwrap();
        let w0 = f(&v, "omega_0").expect("omega_0 for h = 0");
        assert!(
            (w0 - j.omega).abs() <= 1e-6 * j.omega,
            "omega_0 {w0} vs closed form {}",
            j.omega
        );
        let d0 = f(&v, "delta_at_omega_0").unwrap();
        assert!((d0 - j.delta).abs() <= 1e-5, "delta_0 {d0} vs {}", j.delta);
        let so = &v["step_out"];
        if !so.is_null() {
            assert_eq!(keys(so), vec!["accuracy", "delta", "imag", "kind", "located", "omega"]);
            let kind = so["kind"].as_str().unwrap();
            assert!(kind == "hopf" || kind == "fold");
            assert!(f(so, "omega").unwrap() > w0);
            assert!(f(&v, "search_limit").unwrap() >= f(so, "omega").unwrap());
        } else {
            assert!(f(&v, "search_limit").unwrap() > w0);
        }
    }
}

#[test]
fn summary_json_axial_field_has_no_tumbling_but_a_step_out() {
    let v = json(&["summary", "--alpha", "0.4", "--h", "0.2", "--json"]);
    assert_eq!(keys(&v), SUMMARY_KEYS.to_vec());
    assert!(v["omega_0"].is_null());
    assert!(v["delta_at_omega_0"].is_null());
    assert_eq!(f(&v, "h"), Some(0.2));
    // the step-out of the stable family of analysis::conic_diagram
    let sw0 = Swimmer::new(
        Params::slender(0.4, 1.0, 1.0, 0.2).unwrap(),
        ModelVariant::FirstPrinciples,
    )
    .unwrap();
    let s = report::summarize(&sw0, &Resolution::default()).unwrap();
    assert_eq!(v, report::json::summary_json(&s));
    if !v["step_out"].is_null() {
        let kind = v["step_out"]["kind"].as_str().unwrap();
        assert!(kind == "hopf" || kind == "fold");
        assert!(f(&v["step_out"], "omega").unwrap() <= f(&v, "search_limit").unwrap());
    }
    // the optima: on the closed-form branch of the stable family's twin
    let cd = nanoswim::analysis::conic_diagram(
        &sw0,
        &nanoswim::analysis::ConicSettings {
            omega_max: 100.0,
            ..Default::default()
        },
    )
    .unwrap();
    // the family stable from the lowest frequency on (the state reached by
    // raising the frequency from rest)
    let lowest = |f: &nanoswim::analysis::ConicFamily| f.branch.points.iter().filter(|p| p.stable()).map(|p| p.omega).fold(f64::INFINITY, f64::min);
    let fam = cd
        .stable_families()
        .min_by(|a, b| lowest(a).total_cmp(&lowest(b)))
        .expect("a stable family");
    assert_eq!(fam.twin, s.twin);
    // the optima are those of the same stable family: at least its best
    // continued point, refined by less than the sampling gap
    let best = fam.branch.points.iter().map(|p| p.vz.abs()).fold(0.0, f64::max);
    let v_max = f(&v, "v_max").expect("v_max on the stable family");
    assert!(v_max >= best * (1.0 - 1e-9) && v_max <= best * (1.0 + 1e-3), "v_max {v_max} vs family best {best}");
    let (lo, hi) = fam.omega_range();
    let w_v = f(&v, "omega_v").unwrap();
    assert!(w_v > lo && w_v < hi, "omega_v {w_v} outside the family [{lo}, {hi}]");
    let label = v["family"].as_str().expect("family");
    assert!(label.ends_with(if fam.sense > 0 { "+}" } else { "-}" }), "{label} vs sense {}", fam.sense);
}

#[test]
fn physical_json_defaults_are_the_nominal_set() {
    let v = json(&["physical", "--json"]);
    assert_eq!(
        keys(&v),
        vec![
            "alpha",
            "f_0_hz",
            "f_v_hz",
            "f_z_hz",
            "pitch_max_um",
            "step_out_hz",
            "step_out_kind",
            "t_m_s",
            "v_max_um_s"
        ]
    );
    let pp = PhysicalParams::paper_nominal();
    let units = pp.units().unwrap();
    assert_eq!(f(&v, "alpha"), Some(pp.alpha()));
    assert_eq!(f(&v, "t_m_s"), Some(units.t_m));
    let s = report::summarize_physical(&pp, ModelVariant::FirstPrinciples, &Resolution::default())
        .unwrap();
    assert_eq!(v, report::json::physical_json(&s));
    let sw = Swimmer::new(pp.to_params(1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let speed = branches::helical_optimum(&sw, 1, Twin::Plus, Quantity::Speed).unwrap();
    assert_eq!(f(&v, "v_max_um_s"), Some(units.um_per_s(speed.value)));
    assert_eq!(f(&v, "f_v_hz"), Some(units.hz(speed.omega)));
    let kind = v["step_out_kind"].as_str().unwrap();
    assert!(["hopf", "fold", "none"].contains(&kind));
    assert_eq!(v["step_out_hz"].is_null(), kind == "none");
    // a flag changes the physics: twice the stiffness, twice alpha, another omega_0
    let stiff = json(&["physical", "--k", "6.5e-17", "--json"]);
    assert!((f(&stiff, "alpha").unwrap() - 2.0 * pp.alpha()).abs() < 1e-12);
    assert_eq!(f(&stiff, "t_m_s"), Some(units.t_m));
    assert_ne!(f(&stiff, "f_0_hz"), f(&v, "f_0_hz"));
}

#[test]
fn branch_csv_has_every_point() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_branch");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("b.csv");
    let (code, _, err) = run(&["branch", "--alpha", "0.4", "--csv", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 9 + 8 + 4);
    assert_eq!(
        &header[..9],
        &[
            "branch",
            "omega",
            "beta",
            "theta",
            "psi",
            "delta",
            "gimbal_locked",
            "stable",
            "n_unstable"
        ]
    );
    assert_eq!(&header[17..], &["vz", "pitch", "gamma1", "gamma2"]);
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 20);
    assert!(rows.iter().all(|r| r.len() == header.len()));
    assert!(rows.iter().any(|r| r[0] == "tumbling"));
    assert!(rows.iter().any(|r| r[0].starts_with("helical")));
    for r in &rows {
        let omega: f64 = r[1].parse().unwrap();
        assert!(omega > 0.0);
        assert!(r[7] == "true" || r[7] == "false");
        let n: usize = r[8].parse().unwrap();
        assert_eq!(r[7] == "true", n == 0);
    }
    // the number of rows is the number of continued points
    let sw = Swimmer::new(
        Params::paper_simplified(0.4, 1.0).unwrap(),
        ModelVariant::FirstPrinciples,
    )
    .unwrap();
    let s = report::summarize(&sw, &Resolution::default()).unwrap();
    let n: usize = report::figures::continued_branches(&s)
        .iter()
        .map(|(_, b)| b.points.len())
        .sum();
    assert_eq!(rows.len(), n);
}

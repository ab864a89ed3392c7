//! `nanoswim simulate --json` and `nanoswim sweep --csv` against `nanoswim::simulate`.

use nanoswim::model::{ModelVariant, PhysicalParams};
use nanoswim::simulate::{self, RunSettings};
use serde_json::Value;

use crate::common;
use common::cli::run;

#[test]
fn simulate_json_equals_library() {
    let (code, out, err) = run(&["simulate", "--f-hz", "4", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    let mut keys: Vec<&String> = v.as_object().unwrap().keys().collect();
    keys.sort();
    assert_eq!(
        keys,
        ["beta", "delta", "regime", "settled", "slip_hz", "slip_uncertainty_hz", "theta", "vz_um_s", "vz_uncertainty_um_s"]
    );
    let r = simulate::simulate(
        &PhysicalParams::paper_nominal(),
        4.0,
        ModelVariant::FirstPrinciples,
        &RunSettings::default(),
    )
    .unwrap();
    assert_eq!(v["regime"], r.regime.name());
    assert_eq!(v["vz_um_s"].as_f64(), Some(r.vz_um_s));
    assert_eq!(v["delta"].as_f64(), Some(r.delta));
    assert_eq!(v["theta"].as_f64(), Some(r.theta));
    assert_eq!(v["beta"].as_f64(), r.beta);
    assert_eq!(v["settled"].as_bool(), Some(r.settled));
}

#[test]
fn sweep_csv_has_one_row_per_frequency() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_sweep");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.csv");
    let (code, out, err) = run(&[
        "sweep",
        "--f-min",
        "1",
        "--f-max",
        "20",
        "--n",
        "4",
        "--tol-hz",
        "1",
        "--csv",
        path.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("regime"));
    let text = std::fs::read_to_string(&path).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(
        rows[0],
        "f_hz,omega,regime,vz_um_s,slip_hz,delta,theta,beta,settled"
    );
    assert_eq!(rows.len(), 5);
    for r in &rows[1..] {
        let c: Vec<&str> = r.split(',').collect();
        assert_eq!(c.len(), 9);
        assert!(
            ["tumbling", "helical", "asynchronous"].contains(&c[2]),
            "{r}"
        );
    }
    let (code, _, err) = run(&["sweep", "--f-min", "5", "--f-max", "2", "--n", "3"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error:") && err.lines().count() == 1,
        "{err}"
    );
}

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
        "f_hz,omega,regime,vz_um_s,slip_hz,delta,theta,beta,settled,vz_uncertainty_um_s,slip_uncertainty_hz"
    );
    assert_eq!(rows.len(), 5);
    for r in &rows[1..] {
        let c: Vec<&str> = r.split(',').collect();
        assert_eq!(c.len(), 11);
        assert!(
            ["tumbling", "helical", "asynchronous"].contains(&c[2]),
            "{r}"
        );
        let (vz, slip): (f64, f64) = (c[3].parse().unwrap(), c[4].parse().unwrap());
        let (dvz, dslip): (f64, f64) = (c[9].parse().unwrap(), c[10].parse().unwrap());
        if c[2] == "asynchronous" {
            // 20 Hz: the collocated one-slip orbit (docs/periodic.md: -0.76143 um/s,
            // slip -10.8327 Hz) lies within three estimated errors of the means
            assert_eq!(c[0], "20");
            assert!(dvz > 0.0 && dslip > 0.0, "{r}");
            assert!((vz - -0.76143).abs() <= 3.0 * dvz + 1e-5 * 0.76143, "{r}");
            assert!((slip - -10.8327).abs() <= 3.0 * dslip + 1e-5 * 10.8327, "{r}");
        } else {
            // a synchronous window is steady: no error estimate
            assert!(dvz == 0.0 && dslip == 0.0, "{r}");
        }
    }
    // the table shows the same errors, and they equal simulate's
    let r20 = simulate::simulate(&PhysicalParams::paper_nominal(), 20.0, ModelVariant::FirstPrinciples, &RunSettings::default()).unwrap();
    let header = out.lines().next().unwrap();
    assert!(header.contains("±V_z (um/s)") && header.contains("±slip (Hz)"), "{header}");
    let row20: Vec<&str> = out.lines().find(|l| l.split_whitespace().next().and_then(|f| f.parse::<f64>().ok()) == Some(20.0)).unwrap().split_whitespace().collect();
    let (dvz, dslip): (f64, f64) = (row20[3].parse().unwrap(), row20[5].parse().unwrap());
    assert!((dvz - r20.vz_uncertainty_um_s).abs() <= 0.05 * r20.vz_uncertainty_um_s, "{row20:?}");
    assert!((dslip - r20.slip_uncertainty_hz).abs() <= 0.05 * r20.slip_uncertainty_hz, "{row20:?}");
    let (code, _, err) = run(&["sweep", "--f-min", "5", "--f-max", "2", "--n", "3"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error:") && err.lines().count() == 1,
        "{err}"
    );
}

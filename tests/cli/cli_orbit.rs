//! `nanoswim orbit` and `orbits`: the records against the library and the
//! physical units, and the errors.

use crate::common;
use common::cli::run;
use nanoswim::model::PhysicalParams;
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?} failed: {err}");
    serde_json::from_str(out.trim()).unwrap_or_else(|e| panic!("not JSON ({e}): {out}"))
}

fn f(v: &Value, k: &str) -> f64 {
    v.get(k).and_then(Value::as_f64).unwrap_or_else(|| panic!("no number {k} in {v}"))
}

#[test]
fn physical_orbit_at_20_hz_in_physical_units() {
    let v = json(&["orbit", "--f-hz", "20", "--json"]);
    assert_eq!(v["kind"], "periodic");
    assert_eq!(v["slips"], 1);
    assert_eq!(v["stable"], true);
    let u = PhysicalParams::paper_nominal().units().unwrap();
    // omega = 2 pi f t_m, and one slip per period: slip_hz = -1/period_s
    assert!((f(&v, "omega") - u.omega(20.0)).abs() < 1e-12 * f(&v, "omega"));
    assert!((f(&v, "t_m_s") - u.t_m).abs() < 1e-15);
    assert!((f(&v, "slip_hz") * f(&v, "period_s") + 1.0).abs() < 1e-12);
    // the orbit's mean speed is within the simulated stretch's error bars of its long-time mean
    let (vz, s, e) = (f(&v, "mean_vz_um_s"), f(&v, "sampled_vz_um_s"), f(&v, "sampled_vz_error_um_s"));
    assert!((vz - s).abs() <= 4.0 * e, "orbit {vz} vs sampled {s} +- {e}");
    let fl = v["floquet"].as_array().unwrap();
    assert_eq!(fl.len(), 3, "4-dimensional field: three nontrivial multipliers");
    assert!(fl.iter().all(|m| m["re"].as_f64().unwrap().hypot(m["im"].as_f64().unwrap()) < 1.0));
    for k in ["delta_range", "theta_range"] {
        let r = v[k].as_array().unwrap();
        assert!(r[0].as_f64().unwrap() <= r[1].as_f64().unwrap());
    }
}

#[test]
fn synchronous_frequency_answers_none() {
    let v = json(&["orbit", "--f-hz", "4", "--json"]);
    assert_eq!(v["kind"], "none");
    assert!(v["period_s"].is_null() && v["floquet"].is_null());
    assert!(v["reason"].as_str().unwrap().contains("equilibrium"));
}

#[test]
fn orbits_csv_rows_are_the_family() {
    let (code, out, err) = run(&["orbits", "--f-hz", "20", "--from", "19.5", "--to", "20.5", "--max-steps", "4", "--csv", "-"]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<Vec<&str>> = out.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert!(out.starts_with("f_hz,period_s,slips,mean_vz_um_s,stable"));
    assert!(rows.len() >= 5, "{out}");
    let fs: Vec<f64> = rows.iter().map(|r| r[0].parse().unwrap()).collect();
    assert!(fs.windows(2).all(|w| w[1] > w[0]), "rows ordered in frequency: {fs:?}");
    assert!(fs.iter().all(|f| (19.5..=20.5).contains(f)));
    // the start row is the orbit at 20 Hz
    assert!(fs.iter().any(|f| (f - 20.0).abs() < 1e-12));
}

#[test]
fn orbit_errors() {
    for args in [
        vec!["orbit", "--omega", "3", "--json"],
        vec!["orbit", "--json"],
        vec!["orbit", "--f-hz", "20", "--omega", "3", "--alpha", "1"],
        vec!["orbit", "--f-hz", "-2"],
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
    }
    let (code, _, err) = run(&["orbits", "--f-hz", "20", "--from", "30", "--to", "10", "--csv", "-"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--from"));
    let (code, _, err) = run(&["orbits", "--f-hz", "20", "--from", "25", "--to", "30", "--csv", "-"]);
    assert_eq!(code, 1, "{err}");
    let (code, _, err) = run(&["orbits", "--f-hz", "4", "--from", "3", "--to", "5", "--csv", "-"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no orbit"), "{err}");
}

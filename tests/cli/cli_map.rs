//! `nanoswim map`: the CSV's header and rows, grid values against the
//! closed-form helical branch and its linearisation, and bad ranges.

use crate::common;
use common::cli::run;
use nanoswim::analysis::{HelicalLinearization, MapAxis};
use nanoswim::branches::{helical_point_at_delta, HelicalClosedForm, Twin};
use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli_map").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Rows `(row, f_hz, y, value, branch, delta)` of a map CSV.
fn rows(csv: &str) -> Vec<Vec<String>> {
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("row,f_hz,y,value,branch,delta"));
    lines.map(|l| l.split(',').map(str::to_string).collect()).collect()
}

/// Each filled grid cell is a closed-form helical state: `omega(delta)` of the
/// closed form is the cell's `2 pi f t_m`, its `|V_z|` (or pitch) in physical
/// units is the cell's value (both to 1e-9 relative), and the closed-form
/// linearisation has no unstable eigenvalue.
fn check_grid(axis: MapAxis, quantity: &str, y_name: &str, variant: ModelVariant) {
    let dir = scratch(&format!("{y_name}_{quantity}"));
    let csv = dir.join("m.csv");
    let (code, stdout, stderr) = run(&["map", "--y", y_name, "--quantity", quantity, "--n", "7", "--model", variant.name(), "--csv", csv.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    assert!(stdout.contains("map of") && stdout.contains("optimum"), "{stdout}");
    assert!(dir.join(format!("map_{quantity}_{y_name}.png")).exists());
    let rows = rows(&std::fs::read_to_string(&csv).unwrap());
    let grid: Vec<&Vec<String>> = rows.iter().filter(|r| r[0] == "grid").collect();
    assert_eq!(grid.len(), 49);
    assert!(rows.iter().any(|r| r[0] == "boundary"), "no boundary rows");
    let pp = PhysicalParams::paper_nominal();
    let mut checked = 0;
    for r in grid.iter().filter(|r| !r[3].is_empty()) {
        let (f, y, value, delta): (f64, f64, f64, f64) = (r[1].parse().unwrap(), r[2].parse().unwrap(), r[3].parse().unwrap(), r[5].parse().unwrap());
        assert!(r[4].starts_with('{') && r[4].ends_with("+}"), "branch {:?}", r[4]);
        let q = axis.set(&pp, y);
        let units = q.units().unwrap();
        let sw = Swimmer::new(q.to_params(f).unwrap(), variant).unwrap();
        // s_psi = -1 swims towards +z at h = 0 (docs/conventions.md)
        let cf = HelicalClosedForm::<f64>::new(&sw, delta, Twin::Minus).unwrap();
        assert!(cf.exists());
        let w = units.omega(f);
        assert!((cf.omega() - w).abs() <= 1e-9 * w, "omega(delta) = {} vs {w}", cf.omega());
        let p = helical_point_at_delta(&sw, delta, Twin::Minus).unwrap();
        assert!(p.vz > 0.0);
        let expect = if quantity == "speed" { units.um_per_s(p.vz) } else { units.um(p.pitch) };
        assert!((value - expect).abs() <= 1e-9 * expect, "{value} vs closed form {expect} at f = {f}, y = {y}");
        assert_eq!(HelicalLinearization::new(&sw, delta, Twin::Minus).unwrap().n_unstable(), 0);
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} filled cells");
}

#[test]
fn map_grid_is_the_closed_form_stable_branch() {
    check_grid(MapAxis::Eta, "speed", "eta", ModelVariant::FirstPrinciples);
    check_grid(MapAxis::K, "pitch", "k", ModelVariant::PaperPrinted);
}

#[test]
fn map_rejects_bad_ranges() {
    let dir = scratch("bad");
    let csv = dir.join("x.csv");
    let c = csv.to_str().unwrap();
    for (args, expect) in [
        (vec!["map", "--y", "eta", "--f-min", "5", "--f-max", "2", "--csv", c], "f-min < f-max"),
        (vec!["map", "--y", "eta", "--f-min", "3", "--f-max", "3", "--csv", c], "f-min < f-max"),
        (vec!["map", "--y", "k", "--n", "1", "--csv", c], "n"),
        (vec!["map", "--y", "eta", "--y-min", "-1", "--csv", c], "outside its domain"),
        (vec!["map", "--y", "h", "--y-min", "0.5", "--y-max", "0.2", "--csv", c], "y-min < y-max"),
        (vec!["map", "--y", "h", "--y-min", "-0.5", "--csv", c], "outside its domain"),
    ] {
        let (code, stdout, stderr) = run(&args);
        assert!(code == 1 || code == 2, "{args:?}: exit {code}, {stdout}");
        let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(lines.len(), 1, "{args:?}: {stderr}");
        assert!(lines[0].starts_with("error:") && lines[0].contains(expect), "{args:?}: {stderr}");
    }
    assert!(!csv.exists(), "a CSV was written for a bad range");
}

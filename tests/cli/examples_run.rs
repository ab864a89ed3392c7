//! Run the built examples (cargo builds them before the integration tests)
//! and check their key output lines.
//!
//! The test binary lives in `target/<profile>/deps/`, the examples in
//! `target/<profile>/examples/`. If an example binary is missing (e.g. only
//! this test target was built), the test fails with a hint.

use nanoswim::model::{ModelVariant, PhysicalParams, Swimmer};
use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

fn example_path(name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("current_exe");
    let profile_dir = exe.parent().and_then(|deps| deps.parent()).expect("target/<profile>/deps/<test>");
    profile_dir.join("examples").join(format!("{name}{}", std::env::consts::EXE_SUFFIX))
}

/// Run an example, assert success, return its stdout.
fn run(name: &str) -> String {
    let path = example_path(name);
    assert!(path.exists(), "{} not built: run `cargo test --release` (which builds the examples) or `cargo build --release --examples`", path.display());
    let t = Instant::now();
    let out = Command::new(&path).output().unwrap_or_else(|e| panic!("running {}: {e}", path.display()));
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    println!("== {name} ({:.2?})\n{stdout}{}", t.elapsed(), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{name} exited with {}", out.status);
    stdout
}

/// The line starting with `prefix` (after leading blanks).
fn line<'a>(out: &'a str, prefix: &str) -> &'a str {
    out.lines().map(str::trim_start).find(|l| l.starts_with(prefix)).unwrap_or_else(|| panic!("no line starting with {prefix:?} in\n{out}"))
}

/// The number following `key` in `text` (up to the next blank or comma).
fn number_after(text: &str, key: &str) -> f64 {
    let i = text.find(key).unwrap_or_else(|| panic!("{key:?} not in {text:?}")) + key.len();
    let tok = text[i..].split([' ', ',']).find(|s| !s.is_empty()).expect("a number");
    tok.parse().unwrap_or_else(|e| panic!("{tok:?} after {key:?}: {e}"))
}

#[test]
fn embed_swimmer() {
    let out = run("embed_swimmer");
    let p = PhysicalParams::paper_nominal();
    let units = p.units().unwrap();
    let sw = Swimmer::new(p.to_params(1.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let exact = units.hz(nanoswim::branches::omega_0(&sw).unwrap().omega);
    let f0 = number_after(line(&out, "omega_0 ="), "omega_0 =");
    assert!((f0 - exact).abs() < 1e-5, "omega_0 = {f0} Hz, closed form {exact} Hz");
    let so = line(&out, "step-out:");
    assert!(so.contains("none up to") || so.contains(" at "), "{so}");
    assert!(line(&out, "V_max").contains("um/s") || line(&out, "V_max").contains("no stable"));
    let conic = line(&out, "h = 0.2:");
    assert!(number_after(conic, "h = 0.2:") >= 1.0, "{conic}");
}

#[test]
fn custom_problem() {
    let out = run("custom_problem");
    let exact = line(&out, "exact Hopf:");
    let (b_exact, w_exact) = (number_after(exact, "1 + a^2 ="), number_after(exact, "frequency a ="));
    let hopf = line(&out, "Hopf at p =");
    let (b, w) = (number_after(hopf, "Hopf at p ="), number_after(hopf, "frequency"));
    assert!((b - b_exact).abs() < 1e-8, "Hopf at b = {b}, exact {b_exact}");
    assert!((w - w_exact).abs() < 1e-8, "Hopf frequency {w}, exact {w_exact}");
    assert!(number_after(hopf, "l1 =") < 0.0 && hopf.contains("supercritical"), "{hopf}");
    let fold = line(&out, "Fold at p =");
    assert!(number_after(fold, "Fold at p =").abs() < 1e-8, "{fold}");
}

#[test]
fn simulate_regimes() {
    let out = run("simulate_regimes");
    let row = |f: &str| -> Vec<String> { line(&out, f).split_whitespace().map(String::from).collect() };
    let (r1, r4, r20) = (row("1.0 "), row("4.0 "), row("20.0 "));
    assert_eq!((r1[1].as_str(), r4[1].as_str(), r20[1].as_str()), ("tumbling", "helical", "asynchronous"));
    let num = |r: &[String], i: usize| -> f64 { r[i].parse().unwrap() };
    assert!(num(&r1, 2).abs() < 1e-3, "tumbling V_z {}", r1[2]);
    // the helical V_z is the continued equilibrium's at 4 Hz (printed to 4 decimals)
    let p = PhysicalParams::paper_nominal();
    let units = p.units().unwrap();
    let sw = Swimmer::new(p.to_params(4.0).unwrap(), ModelVariant::FirstPrinciples).unwrap();
    let vz4 = num(&r4, 2);
    let omega = units.omega(4.0);
    // a continued point at exactly 4 Hz on every branch (a requested value)
    let mut ds = nanoswim::analysis::DiagramSettings::default();
    ds.continuation.user_values = vec![omega];
    let d = nanoswim::analysis::bifurcation_diagram(&sw, &ds).unwrap();
    let best = d
        .helical
        .iter()
        .flat_map(|h| h.branch.points.iter())
        .filter(|q| (q.omega - omega).abs() <= 1e-12 * omega && q.stable())
        .map(|q| units.um_per_s(q.vz))
        .min_by(|a, b| (a - vz4).abs().total_cmp(&(b - vz4).abs()))
        .expect("a stable helical state at 4 Hz");
    assert!((vz4 - best).abs() <= 1e-3 * best.abs(), "helical V_z {} vs continued {best}", r4[2]);
    assert!(num(&r4, 3).abs() < 1e-3, "helical slip {}", r4[3]);
    // the orbit the 20 Hz motion settles on (collocation); the example's
    // default window misses at most 1/30 turn per t_m
    let sw20 = nanoswim::model::Swimmer::new(nanoswim::model::PhysicalParams::paper_nominal().to_params(20.0).unwrap(), nanoswim::model::ModelVariant::FirstPrinciples).unwrap();
    let o = nanoswim::analysis::asynchronous_motion(&sw20, &Default::default()).unwrap().orbit.unwrap();
    let slip = o.slip_rate / units.t_m;
    assert!((num(&r20, 3) - slip).abs() < 1.0 / 30.0 / units.t_m, "asynchronous slip {} vs the orbit's {slip}", r20[3]);
}

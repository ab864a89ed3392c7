//! Bad arguments: a one-line error on stderr and a non-zero exit, never a panic.


use crate::common;
use common::cli::run;
use std::process::{Command, Stdio};

fn assert_fails(args: &[&str], expect: &str) {
    let (code, stdout, stderr) = run(args);
    assert_ne!(code, 0, "{args:?} succeeded: {stdout}");
    assert!(
        code == 1 || code == 2,
        "{args:?}: exit code {code} (a panic is 101)"
    );
    assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: not one line: {stderr:?}");
    assert!(lines[0].starts_with("error:"), "{args:?}: {stderr:?}");
    assert!(
        lines[0].contains(expect),
        "{args:?}: {stderr:?} lacks {expect:?}"
    );
}

#[test]
fn bad_arguments_fail_with_one_line() {
    assert_fails(&["summary"], "--alpha");
    assert_fails(&["summary", "--alpha", "abc"], "not a number");
    assert_fails(&["summary", "--alpha", "-1"], "must be > 0");
    assert_fails(&["summary", "--alpha", "0"], "must be > 0");
    assert_fails(&["summary", "--alpha", "inf"], "not finite");
    assert_fails(&["summary", "--alpha", "0.4", "--h", "nan"], "not finite");
    assert_fails(&["summary", "--alpha", "0.4", "--eta", "0"], "must be > 0");
    assert_fails(
        &["summary", "--alpha", "0.4", "--model", "foo"],
        "possible values: first-principles, paper-printed",
    );
    assert_fails(
        &["summary", "--alpha", "0.4", "--frobnicate"],
        "--frobnicate",
    );
    assert_fails(&["frobnicate"], "frobnicate");
    assert_fails(&["physical", "--l1", "0"], "must be > 0");
    assert_fails(&["physical", "--k", "-3"], "must be >= 0");
    assert_fails(
        &["physical", "--magnetization", "1", "--moment", "1"],
        "cannot be used",
    );
    // valid syntax, invalid physics: the library's typed error, exit 1
    assert_fails(&["physical", "--radius", "1e-5"], "radius");
    assert_fails(&["branch", "--alpha", "0.4"], "--csv");
    assert_fails(&["paper", "--samples", "3"], "samples");
}

#[test]
fn unwritable_output_is_an_error_not_a_panic() {
    let (code, _, stderr) = run(&[
        "branch",
        "--alpha",
        "0.4",
        "--csv",
        "/nonexistent-dir/x/y.csv",
    ]);
    assert_eq!(code, 1);
    assert!(
        stderr.lines().any(|l| l.starts_with("error: cannot write")),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"));
}

#[test]
fn help_and_version_succeed() {
    let (code, out, _) = run(&["--help"]);
    assert_eq!(code, 0);
    for cmd in ["paper", "summary", "physical", "branch"] {
        assert!(out.contains(cmd));
    }
    let (code, out, _) = run(&["--version"]);
    assert_eq!(code, 0);
    assert!(out.contains("nanoswim"));
}

/// Every numeric flag takes a leading '-' as its value, so a negative or
/// non-finite value is refused as such (not as an unknown '-i' argument).
#[test]
fn hyphen_values_are_values() {
    assert_fails(&["summary", "--alpha", "-inf"], "invalid value '-inf' for '--alpha");
    assert_fails(&["summary", "--alpha", "1", "--eta", "-inf"], "invalid value '-inf' for '--eta");
    assert_fails(&["physical", "--mu", "-inf"], "invalid value '-inf' for '--mu");
    assert_fails(&["simulate", "--f-hz", "-inf"], "invalid value '-inf' for '--f-hz");
    assert_fails(&["sweep", "--f-min", "1", "--f-max", "2", "--n", "-1"], "invalid value '-1' for '--n");
    assert_fails(&["paper", "--samples", "-1"], "invalid value '-1' for '--samples");
}

/// The reproducers of extreme magnitudes: each message names the input and why.
#[test]
fn extreme_inputs_name_the_input() {
    assert_fails(&["physical", "--l1", "1e308"], "l1 = 1e308 m");
    assert_fails(&["physical", "--radius", "1e-308"], "radii = 1e-308");
    assert_fails(&["physical", "--magnetization", "1e308"], "M = 1e308 A/m");
    assert_fails(&["simulate", "--f-hz", "1e-308"], "f = 1e-308 Hz");
    assert_fails(&["simulate", "--f-hz", "5", "--h", "1e308"], "h = 1e308");
    // a failed analysis names the parameters it failed at
    assert_fails(&["summary", "--alpha", "1e-14"], "at alpha = 1e-14, eta = 1, h = 0: ");
    assert_fails(&["physical", "--k", "1e-40"], "at alpha = 1.228");
}

/// Runs that cannot finish are refused up front with their cause (each of
/// these integrated for 36-114 s before failing at the step limit).
#[test]
fn hopeless_integrations_are_refused_with_a_cause() {
    assert_fails(&["simulate", "--f-hz", "1e-6"], "too slow to integrate");
    assert_fails(&["sweep", "--f-min", "1e-6", "--f-max", "1e-5", "--n", "3"], "too slow to integrate");
    assert_fails(&["simulate", "--f-hz", "1e4"], "too fast to integrate");
    assert_fails(&["simulate", "--f-hz", "5", "--mu", "1e6"], "too fast to integrate");
    assert_fails(&["simulate", "--f-hz", "5", "--radius", "1e-12"], "too fast to integrate");
    assert_fails(&["simulate", "--f-hz", "5", "--h", "1e6"], "too stiff to integrate");
}

/// Nearly spherical links (radius just below l/2 = 3.6 um) fold the joint
/// through delta = pi: the model's domain ends there, as in the continuation.
#[test]
fn links_overlap_is_a_domain_error() {
    assert_fails(&["simulate", "--f-hz", "20", "--radius", "3.5999e-6", "--json"], "links overlap");
}

/// h != 0 starts the helical families at omega = 2: a search limit below it
/// is an error naming both numbers, not an exit 0 with `step_out: null`.
#[test]
fn omega_max_below_the_conic_start_is_refused() {
    assert_fails(&["summary", "--alpha", "1", "--h", "1", "--omega-max", "1.5", "--json"], "omega_max = 1.5 must exceed omega = 2");
    assert_fails(&["physical", "--h", "1", "--omega-max", "1.5"], "omega_max = 1.5 must exceed omega = 2");
}

/// Writing to a full device is an I/O error (exit 1), for every command
/// that prints to standard output.
#[test]
fn stdout_write_errors_exit_1() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(_) = full else { return }; // no /dev/full on this system
    for args in [
        &["summary", "--alpha", "1", "--json"][..],
        &["branch", "--alpha", "1", "--model", "paper-printed", "--eta", "20", "--csv", "-"],
        &["simulate", "--f-hz", "5", "--json"],
        &["sweep", "--f-min", "1", "--f-max", "2", "--n", "2", "--tol-hz", "2"],
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_nanoswim"))
            .args(args)
            .stdout(std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap())
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(stderr.contains("error: I/O error writing to standard output"), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// A reader that closes the pipe early (`| head -1`) ends the command quietly:
/// exit 0, no message.
#[test]
fn closed_pipe_ends_quietly() {
    for args in [
        &["summary", "--alpha", "1"][..],
        &["branch", "--alpha", "1", "--model", "paper-printed", "--eta", "20", "--csv", "-"],
        &["simulate", "--f-hz", "5"],
        &["sweep", "--f-min", "1", "--f-max", "2", "--n", "2", "--tol-hz", "2"],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_nanoswim"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take()); // the reader is gone before anything is written
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
        assert!(!stderr.contains("error") && !stderr.contains("panicked"), "{args:?}: {stderr}");
    }
}

/// `settled` is in the simulate JSON (beside every documented key) and a
/// column of the sweep table. At f = 1e-3 Hz the field period is ~8.7e3 t_m:
/// one window of 20 periods already passes max_time = 2000 t_m while the
/// motion still drifts, so the run is not settled.
#[test]
fn settled_is_reported() {
    let (code, out, err) = run(&["simulate", "--f-hz", "1e-3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["regime", "vz_um_s", "slip_hz", "delta", "theta", "beta"] {
        assert!(v.get(key).is_some(), "{key} missing: {out}");
    }
    assert_eq!(v["settled"], serde_json::Value::Bool(false), "{out}");
    let (code, out, err) = run(&["sweep", "--f-min", "4", "--f-max", "5", "--n", "2", "--tol-hz", "2"]);
    assert_eq!(code, 0, "{err}");
    let header = out.lines().next().unwrap();
    assert!(header.split_whitespace().last() == Some("settled"), "{out}");
    // nominal swimmer at 4 and 5 Hz: synchronous helical swimming, settled
    for row in out.lines().skip(1).take(2) {
        assert!(row.contains("helical") && row.trim_end().ends_with("yes"), "{out}");
    }
}

/// `physical --h 1 --csv`: the rows of the helical families (h != 0 has no
/// tumbling), not a bare header; `branch --h` the same.
#[test]
fn conic_csv_has_rows() {
    let path = std::env::temp_dir().join(format!("nanoswim-conic-{}.csv", std::process::id()));
    let p = path.to_str().unwrap();
    let (code, _, err) = run(&["physical", "--h", "1", "--csv", p, "--json"]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert!(rows.len() > 10, "{text}");
    assert!(rows.iter().all(|r| r.starts_with("helical+#") || r.starts_with("helical-#")), "{text}");
    // every row is a helical state: theta off the plane, omega inside the search
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for r in &rows {
        let f: Vec<&str> = r.split(',').collect();
        let omega: f64 = f[col("omega")].parse().unwrap();
        let theta: f64 = f[col("theta")].parse().unwrap();
        assert!(omega > 0.0 && omega <= 100.0 * (1.0 + 1e-12), "{r}");
        assert!(theta.sin().abs() > 1e-6, "{r}");
    }
    let (code, out, err) = run(&["branch", "--alpha", "1", "--h", "0.2", "--csv", "-"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().skip(1).any(|r| r.starts_with("helical")), "{out}");
}

/// The help shows every default; the physical defaults are the paper's
/// nominal set of the library, `--model` lists its values, and the
/// top-level help names `--out`.
#[test]
fn help_shows_defaults_and_values() {
    let (code, out, _) = run(&["physical", "--help"]);
    assert_eq!(code, 0);
    let nominal = nanoswim::model::PhysicalParams::paper_nominal();
    let default_of = |flag: &str| -> f64 {
        let line = out.lines().skip_while(|l| !l.trim_start().starts_with(&format!("--{flag} "))).take(3).collect::<Vec<_>>().join(" ");
        let i = line.find("[default: ").unwrap_or_else(|| panic!("--{flag}: no default in {out}"));
        line[i + 10..].split(']').next().unwrap().parse().unwrap()
    };
    let magnetization = match nominal.magnetism {
        nanoswim::model::physical::Magnetism::Magnetization(m) => m,
        nanoswim::model::physical::Magnetism::Moment(_) => unreachable!(),
    };
    for (flag, v) in [
        ("k", nominal.k),
        ("b", nominal.b),
        ("magnetization", magnetization),
        ("l1", nominal.l1),
        ("l2", nominal.l2),
        ("radius", nominal.radius1),
        ("mu", nominal.mu),
        ("h", nominal.h),
        ("omega-max", nanoswim::analysis::DiagramSettings::default().omega_max),
    ] {
        assert_eq!(default_of(flag), v, "--{flag}");
    }
    assert!(out.contains("[possible values: first-principles, paper-printed]"), "{out}");
    let (_, top, _) = run(&["--help"]);
    assert!(top.contains("--out"), "{top}");
}

/// Small and large numbers keep their digits (`{:e}`) and no value prints as `-0.0000`.
#[test]
fn numbers_are_readable() {
    let (code, out, err) = run(&["physical", "--k", "3.25e-27"]);
    assert_eq!(code, 0, "{err}");
    // alpha = k / (b m): 1e-10 times the nominal one, printed with its digits
    let pp = nanoswim::model::PhysicalParams { k: 3.25e-27, ..nanoswim::model::PhysicalParams::paper_nominal() };
    let field = |key: &str| -> String {
        let line = out.lines().find(|l| l.contains(key)).unwrap_or_else(|| panic!("{key}: {out}"));
        line[line.find(key).unwrap() + key.len()..].split_whitespace().next().unwrap().to_string()
    };
    let alpha = field("alpha = ");
    assert!(alpha.contains('e'), "{out}");
    assert!((alpha.parse::<f64>().unwrap() / pp.alpha() - 1.0).abs() < 1e-12, "{out}");
    // f_0 ~ 5e-10 Hz, not "0.000 Hz"
    let f0: f64 = field("f_0 = ").parse().unwrap();
    assert!(f0 > 0.0 && f0 < 1e-6, "{out}");
    // tumbling at 1 Hz: V_z vanishes to rounding and is printed as such
    let (code, out, err) = run(&["simulate", "--f-hz", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("tumbling"), "{out}");
    let vz = out.split("V_z = ").nth(1).unwrap().split_whitespace().next().unwrap();
    assert!(vz == "0.0000" || vz.contains('e'), "{out}");
    assert!(vz.parse::<f64>().unwrap().abs() < 1e-9, "{out}");
    for o in [&out] {
        assert!(!o.contains("-0.0000") && !o.contains("-0.00000 "), "{o}");
    }
}

/// A long sweep reports its progress on stderr (about every 5 %), the table stays on stdout.
#[test]
fn sweep_shows_progress() {
    let (code, out, err) = run(&["sweep", "--f-min", "0.5", "--f-max", "1", "--n", "40", "--tol-hz", "1"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("[sweep] simulating 40 frequencies"), "{err}");
    let counts: Vec<usize> = err
        .lines()
        .filter_map(|l| l.strip_prefix("[sweep] ")?.split('/').next()?.parse().ok())
        .collect();
    assert_eq!(counts.len(), 20, "{err}");
    assert_eq!(counts.last(), Some(&40), "{err}");
    assert_eq!(out.lines().count(), 41, "{out}");
}

//! Bad arguments: a one-line error on stderr and a non-zero exit, never a panic.


mod common;
use common::cli::run;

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
        "unknown model",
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
    assert_fails(
        &["branch", "--alpha", "0.4", "--h", "0.2", "--csv", "-"],
        "h = 0",
    );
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

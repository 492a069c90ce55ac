//! The binary's exit codes and messages as a user meets them: 0 on success, 2 for an argument
//! clap refuses (naming it and what it takes), 1 for a failure of the work, with one `Error:`
//! line naming the path or argument and never a panic.

use assert_cmd::Command;

fn lisa_acq(args: &[&str]) -> (i32, String, String) {
    let out = Command::cargo_bin("lisa-acq").expect("the binary is built").args(args).output().expect("runs");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code().expect("exits, not killed"), text(&out.stdout), text(&out.stderr))
}

#[test]
fn help_lists_the_commands() {
    let (code, out, _) = lisa_acq(&["--help"]);
    assert_eq!(code, 0);
    for command in ["package", "simulate", "run", "mc", "design", "reproduce", "bench"] {
        assert!(out.contains(command), "--help does not list {command}:\n{out}");
    }
}

#[test]
fn a_choice_not_offered_is_refused_with_the_choices() {
    let (code, _, err) = lisa_acq(&["mc", "sphere"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("'sphere'") && err.contains("<MODEL>"), "{err}");
    assert!(err.contains("hsm, hsm-camera, exact"), "{err}");
    let (code, _, err) = lisa_acq(&["mc", "hsm", "--controller", "high"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--controller") && err.contains("low, mid"), "{err}");
}

#[test]
fn a_number_out_of_range_names_its_argument() {
    let (code, _, err) = lisa_acq(&["mc", "hsm", "--runs", "0"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("'--runs <RUNS>'") && err.contains("1..=100000000"), "{err}");
}

#[test]
fn a_missing_file_is_an_error_naming_it() {
    let trace = std::env::temp_dir().join(format!("lisa-acq-cli-test-{}.csv", std::process::id()));
    let (code, _, err) = lisa_acq(&["simulate", "/nonexistent/system.fmu", "--trace", trace.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.starts_with("Error: /nonexistent/system.fmu"), "{err}");
    assert!(!err.contains("panicked") && !err.contains("internal error"), "{err}");
    assert!(!trace.exists(), "a failed run left its trace");
}

#[test]
fn a_combination_the_model_cannot_run_is_refused_before_any_work() {
    let (code, out, err) = lisa_acq(&["design", "--jitter", "frozen", "--quick"]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(err.trim(), "Error: --jitter frozen: the exact model runs the platform jitter or none");
    assert!(out.is_empty(), "{out}");
}

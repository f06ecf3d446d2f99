//! What the CLI's tests share: running the built `deforma` binary, and a fresh temporary path
//! for a test's files. Each test file has `mod common;` and uses what it needs.

// Each test file is its own crate and uses only part of this.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output};

/// The built `deforma` binary, as a command to add arguments (or an environment) to. A Slurm
/// array task's variables are removed (a test suite run inside one would otherwise shard every
/// `deforma study` of the tests); a test that wants them sets them itself.
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_deforma"));
    for v in [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_MAX",
        "SLURM_ARRAY_TASK_STEP",
    ] {
        c.env_remove(v);
    }
    c
}

/// Runs `deforma ARGS` to the end.
pub fn deforma(args: &[&str]) -> Output {
    command().args(args).output().expect("deforma runs")
}

/// Runs `deforma ARGS` (ending in `--json`), which must succeed, and reads the one JSON object
/// it prints; a failure shows the arguments and stderr.
pub fn deforma_json(args: &[&str]) -> serde_json::Value {
    let out = deforma(args);
    assert!(
        out.status.success(),
        "deforma {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("--json prints one JSON object")
}

/// Runs `deforma ARGS` to the end: its exit status (-1 when a signal ended it), its stdout and
/// its stderr, each UTF-8.
pub fn deforma_text(args: &[&str]) -> (i32, String, String) {
    let out = deforma(args);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("stdout is UTF-8"),
        String::from_utf8(out.stderr).expect("stderr is UTF-8"),
    )
}

/// A path in the system's temporary directory for one test's files, `deforma-test-PID-NAME`
/// (unique to this test process), with nothing there: whatever an earlier run left is removed.
pub fn temp_path(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("deforma-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    let _ = std::fs::remove_file(&p);
    p
}

/// Whether CI asks every test to run (`CI=true`): a missing tool then fails the test instead of
/// skipping it.
pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// Whether a test (or a part of one) that needs `what` may go on: yes if `present`; if not, it
/// fails under `CI=true` (CI installs every tool, `.ci/run`) and otherwise prints why it skips.
pub fn need(present: bool, what: &str) -> bool {
    if present {
        return true;
    }
    assert!(
        !in_ci(),
        "this test needs {what}, which CI installs (.ci/run), and it is missing"
    );
    eprintln!("NOTICE: skipped: {what} is missing (under CI=true this fails)");
    false
}

/// Whether `program ARG` runs and exits 0 (a tool is installed).
pub fn runs(program: &str, arg: &str) -> bool {
    Command::new(program)
        .arg(arg)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

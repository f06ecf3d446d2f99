//! The progress bar (issue 23), seen through a real pseudo-terminal (util-linux's `script`):
//! `deforma run` longer than a second draws its bar on the terminal's stderr, redrawn a bounded
//! number of times a second, and leaves it in its final state; the same command with stderr
//! piped draws nothing; `--json` is byte-identical either way; `--quiet` and a run under a
//! second draw nothing; a run stopped by SIGINT, or by an error, leaves the bar as it stood,
//! `stopped`, with the message after it; `deforma bench` counts its cells.
//!
//! Without `script` the tests skip with a notice, and fail under CI=true.

mod common;

use std::process::{Command, Stdio};
use std::sync::{Mutex, MutexGuard};
use std::time::{Duration, Instant};

use common::{command, temp_path};

/// The pseudo-terminal's size: `script` gives its child the size of the terminal it runs in,
/// none under a test harness, so each command line sets it first.
const COLS: usize = 100;

/// Whether util-linux's `script` is here (fails under CI=true when it is not).
fn have_script() -> bool {
    let ok = Command::new("script")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !ok {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true and util-linux's `script` is missing (apt-get install bsdutils)"
        );
        eprintln!("NOTICE: skipping the terminal tests: util-linux's `script` is missing");
    }
    ok
}

/// Holds the terminal tests to one at a time: each calibrates or times its run against the
/// machine, and a test running beside another would see a different machine (one run's
/// calibration under load, a later run alone, finished before its bar was due).
fn one_at_a_time() -> MutexGuard<'static, ()> {
    static SERIAL: Mutex<()> = Mutex::new(());
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

/// The `deforma` binary, quoted for a shell.
fn bin() -> String {
    format!("'{}'", env!("CARGO_BIN_EXE_deforma"))
}

/// Runs the shell command line `line` on a pseudo-terminal of 40 × [`COLS`]: its exit status
/// and everything the terminal received.
fn on_terminal(line: &str) -> (i32, String) {
    let out = Command::new("script")
        .args([
            "-qfec",
            &format!("stty rows 40 cols {COLS}; {line}"),
            "/dev/null",
        ])
        .stdin(Stdio::null())
        .output()
        .expect("script runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).expect("the terminal's text is UTF-8"),
    )
}

/// The states a bar was drawn in, in order: the terminal's text cut at each carriage return
/// and line clear (the only controls a one-line bar draws with), empty pieces dropped.
fn states(tty: &str) -> Vec<String> {
    tty.split(['\r', '\n'])
        .flat_map(|s| s.split("\x1b[2K"))
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// The percentage a running bar's state shows (`goal  41% [==>  ] ...`).
fn percent(state: &str) -> Option<u32> {
    let (head, _) = state.split_once("% [")?;
    head.split_whitespace().last()?.parse().ok()
}

/// A `deforma run` of the goal on a 200 × 200 net, `--json`.
fn run_args(steps: u64) -> Vec<String> {
    [
        "run",
        "goal",
        "--set",
        "net.nodes=[200,200]",
        "--steps",
        &steps.to_string(),
        "--json",
    ]
    .map(String::from)
    .to_vec()
}

/// The same with stderr piped (not a terminal): its stdout, stderr, wall time.
fn piped(steps: u64) -> (Vec<u8>, String, Duration) {
    let t0 = Instant::now();
    let out = command()
        .args(run_args(steps))
        .output()
        .expect("deforma runs");
    let took = t0.elapsed();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (out.stdout, String::from_utf8(out.stderr).unwrap(), took)
}

/// A long run: its steps, its `--json`, its stderr and how long it took, piped.
type LongRun = (u64, Vec<u8>, String, Duration);

/// Steps enough that the piped run lasts at least 2.5 s on this machine (doubling from 1000),
/// with that run's output; found once for all the tests.
fn long_run() -> LongRun {
    static FOUND: Mutex<Option<LongRun>> = Mutex::new(None);
    let mut found = FOUND.lock().unwrap_or_else(|e| e.into_inner());
    found
        .get_or_insert_with(|| {
            let mut steps = 1000;
            loop {
                let (json, err, took) = piped(steps);
                if took >= Duration::from_millis(2500) || steps >= 64_000 {
                    return (steps, json, err, took);
                }
                steps *= 2;
            }
        })
        .clone()
}

/// The shell words of `args`, quoted.
fn shell(args: &[String]) -> String {
    args.iter()
        .map(|a| format!("'{a}'"))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn a_long_run_draws_its_bar_on_a_terminal_and_nothing_when_piped() {
    if !have_script() {
        return;
    }
    let _one = one_at_a_time();
    let (steps, json, err, took) = long_run();
    assert_eq!(err, "", "stderr piped: no bar, nothing else ({took:?})");

    let file = temp_path("progress-json");
    let t0 = Instant::now();
    let (code, tty) = on_terminal(&format!(
        "{} {} > '{}'",
        bin(),
        shell(&run_args(steps)),
        file.display()
    ));
    let wall = t0.elapsed();
    assert_eq!(code, 0, "{tty}");
    let on_tty = std::fs::read(&file).unwrap();
    assert_eq!(
        on_tty, json,
        "--json is the same bytes with stderr on a terminal and piped"
    );
    let _ = std::fs::remove_file(&file);

    let drawn = states(&tty);
    let running: Vec<&String> = drawn.iter().filter(|s| percent(s).is_some()).collect();
    assert!(
        running.len() >= 3,
        "a run of {wall:?} redraws its bar: {drawn:#?}"
    );
    // Redrawn at most 15 times a second (and the count only grows).
    assert!(
        running.len() as f64 <= 15.0 * wall.as_secs_f64() + 2.0,
        "{} redraws in {wall:?}",
        running.len()
    );
    let pcts: Vec<u32> = running.iter().filter_map(|s| percent(s)).collect();
    assert!(pcts.windows(2).all(|w| w[0] <= w[1]), "{pcts:?}");
    assert!(pcts[0] < 100, "{pcts:?}");
    let first = running[0];
    for part in ["goal", "/", " steps  t ", " s  ", "× real time", "eta "] {
        assert!(first.contains(part), "{part:?} in {first:?}");
    }
    // The final state: full, the whole run's simulated time, its elapsed time.
    let end = format!(
        "goal 100% {n}/{n} steps  t {t:.2}/{t:.2} s  ",
        n = thousands(steps),
        t = steps as f64 * 0.001
    );
    let last = drawn.last().unwrap();
    assert!(
        last.starts_with(&end) && last.contains("× real time  in "),
        "the last state is the finished bar {end:?}..., not {last:?}"
    );
}

/// `1,500` as indicatif writes counts.
fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (k, c) in s.chars().enumerate() {
        if k > 0 && (s.len() - k).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[test]
fn quiet_a_dumb_terminal_and_a_run_under_a_second_draw_nothing() {
    if !have_script() {
        return;
    }
    let _one = one_at_a_time();
    let (steps, json, _, _) = long_run();
    let file = temp_path("progress-quiet");
    let (code, tty) = on_terminal(&format!(
        "{} --quiet {} > '{}'",
        bin(),
        shell(&run_args(steps)),
        file.display()
    ));
    assert_eq!(code, 0, "{tty}");
    assert_eq!(tty, "", "--quiet: nothing on the terminal");
    assert_eq!(
        std::fs::read(&file).unwrap(),
        json,
        "--quiet: the same JSON"
    );

    // A terminal that cannot redraw a line (an Emacs shell buffer) gets no bar either.
    let (code, tty) = on_terminal(&format!(
        "TERM=dumb {} {} > '{}'",
        bin(),
        shell(&run_args(steps)),
        file.display()
    ));
    assert_eq!(code, 0, "{tty}");
    assert_eq!(tty, "", "TERM=dumb: nothing on the terminal");

    // The built-in goal runs in well under a second: no bar, even on a terminal.
    let t0 = Instant::now();
    let (code, tty) = on_terminal(&format!("{} run goal --json > '{}'", bin(), file.display()));
    assert_eq!(code, 0, "{tty}");
    if t0.elapsed() < Duration::from_millis(900) {
        assert_eq!(tty, "", "a short run draws nothing");
    }
    let _ = std::fs::remove_file(&file);
}

#[test]
fn sigint_leaves_the_bar_as_it_stood_and_the_message_after_it() {
    if !have_script() {
        return;
    }
    let _one = one_at_a_time();
    let (steps, _, _, took) = long_run();
    // Four times as long, stopped halfway through the first run's length.
    let wait = (took.as_secs_f64() * 0.75).max(1.6);
    let (code, tty) = on_terminal(&format!(
        "{} {} > /dev/null & p=$!; sleep {wait:.2}; kill -INT $p; wait $p",
        bin(),
        shell(&run_args(steps * 4)),
    ));
    assert_eq!(code, 130, "stopped by SIGINT: {tty}");
    let drawn = states(&tty);
    let (k, msg) = drawn
        .iter()
        .enumerate()
        .find(|(_, s)| s.contains("deforma: stopped by SIGINT"))
        .unwrap_or_else(|| panic!("the message is shown: {drawn:#?}"));
    assert!(k > 0, "a bar was drawn before it: {drawn:#?}");
    // The bar is left as it stood (not full), drawn to the terminal's width so that the message
    // starts on the next line; nothing is drawn after the message.
    let (left, after) = msg.split_once("deforma: stopped").unwrap();
    assert!(percent(left).is_some_and(|p| p < 100), "{left:?}");
    assert!(left.contains(" real time  stopped after "), "{left:?}");
    assert_eq!(after.trim(), "by SIGINT", "{drawn:#?}");
    assert_eq!(
        k + 1,
        drawn.len(),
        "nothing drawn after the message: {drawn:#?}"
    );
    let line = tty
        .rsplit(['\r', '\n'])
        .find(|l| l.contains("deforma: stopped"))
        .unwrap();
    let line = line.rsplit("\x1b[2K").next().unwrap();
    let width = line
        .split("deforma: stopped")
        .next()
        .unwrap()
        .chars()
        .count();
    assert_eq!(width, COLS, "the bar's line fills the terminal: {line:?}");
}

#[test]
fn bench_counts_its_cells() {
    if !have_script() {
        return;
    }
    let _one = one_at_a_time();
    let (code, tty) = on_terminal(&format!(
        "{} bench --particles 3480,7860,62500 --layouts structural,shear --samples 60 > /dev/null",
        bin()
    ));
    assert_eq!(code, 0, "{tty}");
    let drawn = states(&tty);
    // The bench takes several seconds (60 samples a cell: about 5 s on a quiet 2-core machine,
    // so its bar shows a cell under way past the first second); if it does
    // not, it draws nothing, which is right too.
    if let Some(last) = drawn.last() {
        assert!(last.starts_with("bench 100% 6/6 cells  "), "{drawn:#?}");
        assert!(
            drawn
                .iter()
                // The cell under way (which one depends on how fast the first second went).
                .any(|s| percent(s).is_some()
                    && (s.contains("/6 cells  structural ") || s.contains("/6 cells  shear "))),
            "{drawn:#?}"
        );
    }
}

#[test]
fn the_bar_counts_the_frames_written() {
    if !have_script() {
        return;
    }
    let _one = one_at_a_time();
    let (steps, _, _, _) = long_run();
    let dir = temp_path("progress-frames");
    let mut args = run_args(steps);
    args.retain(|a| a != "--json");
    args.extend(["--out", &dir.display().to_string(), "--fps", "10"].map(String::from));
    let (code, tty) = on_terminal(&format!("{} {} > /dev/null", bin(), shell(&args)));
    assert_eq!(code, 0, "{tty}");
    // series.csv: a header and a row per output frame, one every 100 steps of 1 ms.
    let rows = std::fs::read_to_string(dir.join("series.csv"))
        .unwrap()
        .lines()
        .count() as u64
        - 1;
    assert_eq!(rows, steps / 100 + 1);
    let drawn = states(&tty);
    let last = drawn.last().unwrap();
    assert!(
        last.contains(&format!("× real time  {rows} frames  in ")),
        "the finished bar counts {rows} frames: {last:?}"
    );
    let counts: Vec<u64> = drawn
        .iter()
        .filter(|s| percent(s).is_some())
        .filter_map(|s| s.split(" frames").next()?.rsplit(' ').next()?.parse().ok())
        .collect();
    assert!(
        counts.len() >= 2 && counts.windows(2).all(|w| w[0] <= w[1]) && counts[0] < rows,
        "the frames written so far, growing: {counts:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_error_leaves_the_bar_stopped_and_the_error_after_it() {
    if !have_script() {
        return;
    }
    let _one = one_at_a_time();
    let (mut steps, _, _, _) = long_run();
    // The ball (500 units/s) reaches the net about 80 % of the way through the run, where
    // contact springs far too stiff for one sub-step make it diverge. The bar is due after a
    // second: should the machine run faster now than when the run was sized, so that the run
    // failed before its bar was due, it is tried again twice as long.
    loop {
        let distance = 0.4 * steps as f64;
        let mut args = run_args(steps);
        args.extend([
            "--set".to_string(),
            format!("ball.distance={distance}"),
            "--set".into(),
            "contact.stiffness=1e9".into(),
            "--set".into(),
            "sim.substeps=1".into(),
        ]);
        let t0 = Instant::now();
        let (code, tty) = on_terminal(&format!("{} {} > /dev/null", bin(), shell(&args)));
        let took = t0.elapsed();
        assert_eq!(code, 1, "a failed run: {tty}");
        let drawn = states(&tty);
        let (k, msg) = drawn
            .iter()
            .enumerate()
            .find(|(_, s)| s.contains("error: the simulation diverged"))
            .unwrap_or_else(|| panic!("the error is shown: {drawn:#?}"));
        if k == 0 && took < Duration::from_millis(1500) && steps < 256_000 {
            steps *= 2;
            continue;
        }
        assert!(k > 0, "a bar was drawn before it ({took:?}): {drawn:#?}");
        let (left, _) = msg.split_once("error: ").unwrap();
        assert!(
            percent(left).is_some_and(|p| (50..100).contains(&p)),
            "the bar stopped where the run did: {left:?}"
        );
        assert!(left.contains(" real time  stopped after "), "{left:?}");
        return;
    }
}

#[test]
fn a_study_counts_its_runs_and_quiet_hides_it() {
    if !have_script() {
        return;
    }
    let _one = one_at_a_time();
    let study = "study ball-speed --set net.nodes=[150,150] --duration 2";
    let (code, tty) = on_terminal(&format!("{} {study} > /dev/null", bin()));
    assert_eq!(code, 0, "{tty}");
    let drawn = states(&tty);
    // Nine runs of a 150 × 150 net: about 3 s here; under a second it would draw nothing,
    // which is right too.
    if let Some(last) = drawn.last() {
        assert!(last.starts_with("study 100% "), "{drawn:#?}");
        assert!(last.contains("9/9 runs"), "{drawn:#?}");
    }
    let (code, tty) = on_terminal(&format!("{} --quiet {study} > /dev/null", bin()));
    assert_eq!(code, 0, "{tty}");
    assert!(states(&tty).iter().all(|s| percent(s).is_none()), "{tty}");
}

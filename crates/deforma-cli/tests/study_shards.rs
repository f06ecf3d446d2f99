//! Shards of a study (`deforma study ... --shard I/N --out DIR`) merged with `deforma study merge`
//! give the whole study's files byte for byte, for any number of shards; merge refuses missing,
//! repeated and foreign shards, naming them, with exit 2 and nothing written. A study over two
//! keys runs their cartesian product.

mod common;

use std::path::{Path, PathBuf};

/// The 3 × 4 two-key study every test here runs (short runs: 0.5 s of the seed's goal, long
/// enough for the ball to meet the net, so the rows hold deflections of many digits).
const STUDY: &[&str] = &[
    "study",
    "--key",
    "net.stiffness",
    "--values",
    "50,200,800",
    "--key",
    "ball.mass",
    "--values",
    "0.5,1,2,4",
    "--duration",
    "0.5",
];

fn run_ok(args: &[&str]) -> String {
    let (code, out, err) = common::deforma_text(args);
    assert_eq!(code, 0, "deforma {args:?}: {err}");
    out
}

fn with(extra: &[&str]) -> Vec<String> {
    STUDY.iter().chain(extra).map(|s| s.to_string()).collect()
}

fn strs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

/// Runs shard i of n of STUDY (plus `extra`) into `base/s{i}of{n}`.
fn shard(base: &Path, i: usize, n: usize, extra: &[&str]) -> PathBuf {
    let dir = base.join(format!("s{i}of{n}"));
    let spec = format!("{i}/{n}");
    let mut args = with(extra);
    args.extend([
        "--shard".into(),
        spec,
        "--out".into(),
        dir.display().to_string(),
    ]);
    run_ok(&strs(&args));
    dir
}

fn merge(shards: &[&Path], out: &Path) -> (i32, String, String) {
    let mut args = vec!["study".to_string(), "merge".to_string()];
    args.extend(shards.iter().map(|p| p.display().to_string()));
    args.extend(["--out".into(), out.display().to_string()]);
    common::deforma_text(&strs(&args))
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let e = e.unwrap();
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

#[test]
fn merged_shards_equal_the_whole_study_for_1_2_3_and_7_shards() {
    let base = common::temp_path("shards-equal");
    let whole = base.join("whole");
    let mut args = with(&["--out"]);
    args.push(whole.display().to_string());
    run_ok(&strs(&args));
    let csv = std::fs::read_to_string(whole.join("study.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "net.stiffness,ball.mass,outcome,max_deflection,max_contacts,broken,rest_time,error"
    );
    assert_eq!(lines.len(), 13, "3 × 4 runs: {csv}");
    // The first key outermost, the last fastest.
    assert!(
        lines[1].starts_with("50,0.5,") && lines[4].starts_with("50,4,"),
        "{csv}"
    );
    assert!(lines[12].starts_with("800,4,"), "{csv}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(whole.join("study.json")).unwrap()).unwrap();
    let met = json["rows"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["outcome"] != "not_reached" && r["max_deflection"].as_f64().unwrap() > 1.0)
        .count();
    assert_eq!(met, 12, "every run's ball meets the net: {json}");
    assert_eq!(
        json["keys"],
        serde_json::json!(["net.stiffness", "ball.mass"])
    );
    assert_eq!(json["rows"][5]["value"], serde_json::json!([200.0, 1.0]));
    let want = files(&whole);
    assert_eq!(
        want.len(),
        8,
        "study.json, study.csv, 5 plots, report.md: {:?}",
        want.iter().map(|f| &f.0).collect::<Vec<_>>()
    );
    for n in [1, 2, 3, 7] {
        let dirs: Vec<PathBuf> = (1..=n).map(|i| shard(&base, i, n, &[])).collect();
        // Given in reverse order: the merge puts rows in run order whatever the order of DIRs.
        let given: Vec<&Path> = dirs.iter().rev().map(PathBuf::as_path).collect();
        let out = base.join(format!("merged{n}"));
        let (code, printed, err) = merge(&given, &out);
        assert_eq!(code, 0, "{n} shards: {err}");
        assert!(printed.contains(&format!("merged {n} shard")), "{printed}");
        let got = files(&out);
        for ((wn, wb), (gn, gb)) in want.iter().zip(&got) {
            assert_eq!(wn, gn);
            assert!(wb == gb, "{n} shards: {wn} differs from the whole study's");
        }
        assert_eq!(want.len(), got.len());
    }
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn missing_repeated_and_foreign_shards_are_refused_and_nothing_is_written() {
    let base = common::temp_path("shards-refused");
    let s: Vec<PathBuf> = (1..=3).map(|i| shard(&base, i, 3, &[])).collect();
    let out = base.join("merged");
    let refused = |given: &[&Path], names: &[&str]| {
        let (code, _, err) = merge(given, &out);
        assert_eq!(code, 2, "{err}");
        for n in names {
            assert!(err.contains(n), "{n:?} not in: {err}");
        }
        assert!(err.contains("nothing written"), "{err}");
        assert!(!out.exists(), "nothing written: {err}");
        let left: Vec<String> = std::fs::read_dir(&base)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with(".deforma-tmp-"))
            .collect();
        assert!(left.is_empty(), "no temporary folder left: {left:?}");
    };
    refused(&[&s[0], &s[2]], &["shard 2/3 is missing"]);
    refused(&[&s[2]], &["shards 1/3, 2/3 are missing"]);
    refused(
        &[&s[0], &s[1], &s[2], &s[0]],
        &["shard 1/3 is given 2 times"],
    );
    // Shards of other studies: other values, another override, another number of shards.
    let other = base.join("other-values");
    std::fs::create_dir_all(&other).unwrap();
    let o = shard(
        &other,
        2,
        3,
        &["--key", "contact.stiffness", "--values", "500"],
    );
    refused(
        &[&s[0], &o, &s[2]],
        &[
            "different studies",
            "against `net.stiffness × ball.mass × contact.stiffness`",
        ],
    );
    let other = base.join("other-set");
    std::fs::create_dir_all(&other).unwrap();
    let o = shard(&other, 2, 3, &["--set", "net.layout=shear"]);
    refused(
        &[&s[0], &o, &s[2]],
        &["different studies", "net.layout=shear"],
    );
    let other = base.join("other-n");
    std::fs::create_dir_all(&other).unwrap();
    let o = shard(&other, 2, 4, &[]);
    refused(
        &[&s[0], &o, &s[2]],
        &["different studies", "number of shards: 3 against 4"],
    );
    // Not a shard at all.
    refused(
        &[&s[0], &base.join("nowhere"), &s[2]],
        &["nowhere", "cannot read"],
    );
    // An edited shard (a row moved to another run) and a JSON file that is no shard.
    let edited = base.join("edited");
    std::fs::create_dir_all(&edited).unwrap();
    let text = std::fs::read_to_string(s[1].join("shard.json")).unwrap();
    assert!(text.contains("{\"run\":1,"));
    std::fs::write(
        edited.join("shard.json"),
        text.replace("{\"run\":1,", "{\"run\":2,"),
    )
    .unwrap();
    refused(
        &[&s[0], &edited, &s[2]],
        &[
            "edited",
            "holds runs [2, 4, 7, 10], not its runs [1, 4, 7, 10]",
        ],
    );
    let other = base.join("other.json");
    std::fs::write(&other, "{\"study\": \"x\"}").unwrap();
    refused(&[&s[0], &other, &s[2]], &["other.json: not a shard"]);
    // All three: merged.
    let (code, _, err) = merge(&[&s[0], &s[1], &s[2]], &out);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("study.json").exists());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn a_slurm_array_task_picks_its_shard_and_says_so() {
    let base = common::temp_path("shards-slurm");
    let read = |dir: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join("shard.json")).unwrap()).unwrap()
    };
    for (id, min, shard) in [("2", None, 2), ("0", Some("0"), 1), ("3", Some("1"), 3)] {
        let dir = base.join(format!("task{id}"));
        let mut cmd = common::command();
        cmd.args(STUDY).arg("--out").arg(&dir);
        cmd.env("SLURM_ARRAY_TASK_ID", id)
            .env("SLURM_ARRAY_TASK_COUNT", "3")
            .env_remove("SLURM_ARRAY_TASK_MIN")
            .env_remove("SLURM_ARRAY_TASK_STEP");
        if let Some(m) = min {
            cmd.env("SLURM_ARRAY_TASK_MIN", m);
        }
        let out = cmd.output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{err}");
        assert!(
            err.contains(&format!("shard {shard}/3 from the Slurm array task")),
            "{err}"
        );
        let j = read(&dir);
        assert_eq!(
            (j["shard"].as_u64(), j["shards"].as_u64()),
            (Some(shard), Some(3))
        );
        assert_eq!(
            j["rows"].as_array().unwrap().len(),
            4,
            "12 runs over 3 shards"
        );
    }
    // --shard wins over the variables; a bad variable is named.
    let dir = base.join("flag");
    let out = common::command()
        .args(STUDY)
        .args(["--shard", "1/2", "--out"])
        .arg(&dir)
        .env("SLURM_ARRAY_TASK_ID", "2")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(read(&dir)["shards"].as_u64(), Some(2));
    let out = common::command()
        .args(STUDY)
        .arg("--out")
        .arg(base.join("bad"))
        .env("SLURM_ARRAY_TASK_ID", "5")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .env("SLURM_ARRAY_TASK_MIN", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("SLURM_ARRAY_TASK_ID=5") && err.contains("--array=1-3"),
        "{err}"
    );
    assert!(!base.join("bad").exists());
    let _ = std::fs::remove_dir_all(&base);
}

#[test]
fn bad_shards_and_key_lists_are_named() {
    let base = common::temp_path("shards-bad");
    let out = base.join("o");
    let o = out.display().to_string();
    for (extra, says) in [
        (vec!["--shard", "0/3", "--out", &o], "--shard 0/3: give I/N"),
        (vec!["--shard", "4/3", "--out", &o], "--shard 4/3: give I/N"),
        (vec!["--shard", "two", "--out", &o], "--shard two: give I/N"),
        (vec!["--shard", "1/2"], "give --out DIR"),
        (
            vec!["--values", "1,2"],
            "--key is given 2 times (net.stiffness, ball.mass) and --values 3 times",
        ),
        (
            vec!["--key", "net.stiffness", "--values", "1"],
            "--key net.stiffness is given twice",
        ),
    ] {
        let args: Vec<&str> = STUDY.iter().copied().chain(extra.iter().copied()).collect();
        let (code, _, err) = common::deforma_text(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(says), "{says:?} not in: {err}");
        assert!(!out.exists());
    }
    // A combination the scene refuses names each key's value.
    let (code, _, err) = common::deforma_text(&[
        "study",
        "--key",
        "net.stiffness",
        "--values",
        "100,-1",
        "--key",
        "ball.mass",
        "--values",
        "1,2",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("-1 (for net.stiffness), 1 (for ball.mass)"),
        "{err}"
    );
}

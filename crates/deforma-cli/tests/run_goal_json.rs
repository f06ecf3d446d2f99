//! `deforma run goal --json` prints exactly one JSON object with the documented fields, and
//! `--out DIR` writes summary.json and series.csv.

mod common;

use common::deforma;

#[test]
fn json_has_the_documented_fields() {
    let out = deforma(&["run", "goal", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.trim().lines().count(), 1, "one line of JSON");
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["scene"], "goal");
    assert_eq!(v["steps"], 3000);
    assert_eq!(v["time"], 3.0);
    let net = &v["net"];
    assert_eq!(net["layout"], "structural");
    assert_eq!(net["particles"], 400);
    assert_eq!(net["springs"], 760);
    for k in ["broken", "detached", "max_deflection", "kinetic_energy"] {
        assert!(net[k].is_number(), "net.{k}");
    }
    assert!(net["rest_time"].is_number() || net["rest_time"].is_null());
    let ball = &v["ball"];
    assert!(["passed_through", "bounced", "caught"].contains(&ball["outcome"].as_str().unwrap()));
    assert_eq!(ball["position"].as_array().unwrap().len(), 3);
    assert_eq!(ball["velocity"].as_array().unwrap().len(), 3);
    assert!(ball["max_contacts"].as_u64().unwrap() > 0);
    // The ball starts 200 in front at 500/s, aimed at the centre; the nearest nodes sit at
    // (±20, ±10) in the plane, so contact begins when the centre is √(51² − 20² − 10²) from it.
    let t = ball["first_contact_time"].as_f64().unwrap();
    let z = (51.0f64 * 51.0 - 20.0 * 20.0 - 10.0 * 10.0).sqrt();
    // Contacts are counted at a step's force evaluation and reported at its end: within 2 dt.
    assert!(
        (t - (200.0 - z) / 500.0).abs() <= 0.002 + 1e-9,
        "first contact at {t}"
    );
}

#[test]
fn set_overrides_and_steps() {
    let v = common::deforma_json(&[
        "run",
        "goal",
        "--json",
        "--steps",
        "100",
        "--set",
        "net.layout=shear",
        "--set",
        "net.nodes=[10,12]",
        "--set",
        "net.break_force=inf",
    ]);
    assert_eq!(v["steps"], 100);
    assert_eq!(v["net"]["layout"], "shear");
    assert_eq!(v["net"]["particles"], 120);
    assert_eq!(v["net"]["springs"], 2 * 9 * 11);
    assert_eq!(v["net"]["broken"], 0);
}

#[test]
fn out_dir_gets_summary_and_series() {
    let dir = common::temp_path("out");
    let out = deforma(&[
        "run",
        "goal",
        "--duration",
        "1",
        "--fps",
        "30",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["steps"], 1000);
    let csv = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "time",
        "ball_z",
        "contacts",
        "broken",
        "kinetic_energy",
        "max_deflection",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    // Frames 0..=30 at 30 fps over one second.
    assert_eq!(rows.len(), 31);
    assert_eq!(rows[0][0], 0.0);
    assert!((rows[30][0] - 1.0).abs() < 1e-9);
    // The ball's z at frame 0 is its start distance.
    let z = header.iter().position(|c| *c == "ball_z").unwrap();
    assert_eq!(rows[0][z], 200.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn show_prints_toml_that_runs_the_same() {
    let shown = deforma(&["show", "goal", "--set", "net.layout=bend"]);
    assert!(shown.status.success());
    let path = common::temp_path("show.toml");
    std::fs::write(&path, &shown.stdout).unwrap();
    let a = deforma(&["run", path.to_str().unwrap(), "--json", "--steps", "400"]);
    let b = deforma(&[
        "run",
        "goal",
        "--set",
        "net.layout=bend",
        "--json",
        "--steps",
        "400",
    ]);
    let (a, b): (serde_json::Value, serde_json::Value) = (
        serde_json::from_slice(&a.stdout).unwrap(),
        serde_json::from_slice(&b.stdout).unwrap(),
    );
    assert_eq!(a["net"], b["net"]);
    assert_eq!(a["ball"], b["ball"]);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn scenes_lists_the_builtins() {
    let out = deforma(&["scenes"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    for name in ["goal", "calm-sea", "rough-sea"] {
        assert!(text.lines().any(|l| l.starts_with(name)), "{name} missing");
    }
}

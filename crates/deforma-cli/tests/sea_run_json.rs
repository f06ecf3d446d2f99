//! `deforma run SEA --json` prints one JSON object with the resolved waves, the map's
//! resolution and height range and the ball; `--out DIR` writes summary.json (the same
//! object) and series.csv with a row at every t = k / fps; outputs do not change the run; bad
//! input exits 2 with a message naming the key.

mod common;

use common::{deforma_text as deforma, temp_path as tmp};

fn json(text: &str) -> serde_json::Value {
    serde_json::from_str(text.trim())
        .unwrap_or_else(|e| panic!("not one JSON object ({e}): {text}"))
}

#[test]
fn calm_sea_json_has_the_issue_keys() {
    let (rc, out, err) = deforma(&[
        "run",
        "calm-sea",
        "--json",
        "--steps",
        "40",
        "--set",
        "sea.resolution=[32, 32]",
    ]);
    assert_eq!(rc, 0, "{err}");
    let v = json(&out);
    assert_eq!(v["scene"], "calm-sea");
    assert_eq!(v["steps"], 40);
    assert!((v["time"].as_f64().unwrap() - 0.2).abs() < 1e-12);
    let sea = &v["sea"];
    assert_eq!(sea["resolution"], serde_json::json!([32, 32]));
    let waves = sea["waves"].as_array().unwrap();
    assert_eq!(waves.len(), 8);
    for w in waves {
        assert_eq!(w["kind"], "gerstner");
        let a = w["amplitude"].as_f64().unwrap();
        assert!((50.0..52.0).contains(&a));
        let l = w["wavelength"].as_f64().unwrap();
        assert!((80.0..90.0).contains(&(l / a)));
        assert!(w["speed"].as_f64().is_some());
        assert_eq!(w["direction"].as_array().unwrap().len(), 2);
        assert!(w.get("epicentre").is_none());
        let q = w["steepness"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&q));
    }
    let (lo, hi) = (
        sea["height_min"].as_f64().unwrap(),
        sea["height_max"].as_f64().unwrap(),
    );
    assert!(
        lo < 0.0 && hi > 0.0 && hi < 8.0 * 52.0 && lo > -8.0 * 52.0,
        "{lo} .. {hi}"
    );
    let b = &v["ball"];
    assert_eq!(b["mode"], "kinematic");
    assert_eq!(b["position"].as_array().unwrap().len(), 3);
    assert_eq!(b["velocity"].as_array().unwrap().len(), 3);
    assert!(b["max_surface_gap"].as_f64().unwrap() < 1e-6);
}

#[test]
fn radial_waves_list_their_epicentre() {
    let (rc, out, err) = deforma(&["run", "radial-wave", "--json", "--steps", "3"]);
    assert_eq!(rc, 0, "{err}");
    let v = json(&out);
    let w = &v["sea"]["waves"][0];
    assert_eq!(w["kind"], "radial");
    assert_eq!(w["epicentre"], serde_json::json!([0.0, 0.0]));
    assert!(w.get("direction").is_none());
}

#[test]
fn out_writes_summary_and_series_at_exact_frame_times() {
    let dir = tmp("series");
    let d = dir.to_str().unwrap();
    // dt = 0.005 s and fps = 30: frame times k / 30 fall between steps.
    let (rc, out, err) = deforma(&[
        "run",
        "gerstner-wave",
        "--duration",
        "1",
        "--fps",
        "30",
        "--out",
        d,
        "--json",
    ]);
    assert_eq!(rc, 0, "{err}");
    let summary = std::fs::read_to_string(dir.join("summary.json")).unwrap();
    assert_eq!(json(&summary), json(&out));
    let series = std::fs::read_to_string(dir.join("series.csv")).unwrap();
    let mut lines = series.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time,ball_x,ball_y,ball_z,ball_vx,ball_vy,ball_vz,surface_height,gap"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 31, "frames 0..=30 of 1 s at 30 fps");
    for (k, r) in rows.iter().enumerate() {
        // At t = k / fps, printed to a thousandth of a 5 ms step (series.csv's rule).
        assert!(
            (r[0] - k as f64 / 30.0).abs() <= 5e-7,
            "row {k} is at t = k / fps: {}",
            r[0]
        );
        // a kinematic ball: on the surface (float offset 30.42 above it), gap ~0
        assert!(r[8] < 1e-6, "gap {}", r[8]);
        assert!(
            (r[2] - r[7] - 30.42).abs() < 0.01,
            "row {k}: y {} surface {}",
            r[2],
            r[7]
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn outputs_do_not_change_a_buoyant_run() {
    let dir = tmp("same");
    let d = dir.to_str().unwrap();
    let args = [
        "run",
        "rough-sea",
        "--json",
        "--steps",
        "150",
        "--set",
        "ball.mode=buoyant",
        "--set",
        "sea.resolution=[24, 24]",
    ];
    let (rc, plain, err) = deforma(&args);
    assert_eq!(rc, 0, "{err}");
    let mut with_out = args.to_vec();
    with_out.extend(["--out", d, "--fps", "70", "--frames", "obj"]);
    let (rc, out, err) = deforma(&with_out);
    assert_eq!(rc, 0, "{err}");
    assert_eq!(
        plain, out,
        "the frames between steps are taken without touching the run"
    );
    let ball = &json(&out)["ball"];
    assert_eq!(ball["mode"], "buoyant");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn text_summary_reads_well() {
    let (rc, out, err) = deforma(&[
        "run",
        "rough-sea",
        "--steps",
        "10",
        "--set",
        "sea.resolution=[16, 16]",
    ]);
    assert_eq!(rc, 0, "{err}");
    assert!(
        out.starts_with("rough-sea: 8 gerstner waves (preset rough, seed 11) on a 16 x 16 map"),
        "{out}"
    );
    assert!(out.contains("ball (kinematic"), "{out}");
    assert!(out.contains("max surface gap"), "{out}");
}

#[test]
fn bad_input_exits_2_naming_the_key() {
    let cases: &[(&[&str], &str)] = &[
        (
            &["run", "gerstner-wave", "--set", "sea.waves.0.steepness=1.5"],
            "sea.waves.0.steepness = 1.5: must be in [0, 1]",
        ),
        (
            &["run", "gerstner-wave", "--set", "sea.waves.0.wavelength=0"],
            "sea.waves.0.wavelength = 0: must be a finite number > 0",
        ),
        (
            &[
                "run",
                "directional-wave",
                "--set",
                "sea.waves.0.direction=[0, 0]",
            ],
            "sea.waves.0.direction",
        ),
        (
            &[
                "run",
                "calm-sea",
                "--set",
                "ball.mode=buoyant",
                "--set",
                "gravity=[0, 0, 0]",
            ],
            "a buoyant ball needs gravity",
        ),
        (
            &["run", "calm-sea", "--frames", "obj"],
            "--frames obj: needs --out DIR",
        ),
        (
            &["run", "calm-sea", "--set", "sea.count=0"],
            "sea.count = 0",
        ),
    ];
    for (args, want) in cases {
        let (rc, out, err) = deforma(args);
        assert_eq!(rc, 2, "{args:?}: {out}{err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(out.is_empty());
    }
}

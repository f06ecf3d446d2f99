//! `--screenshot` prints one short JSON line (issue 13: it printed kilobytes of coordinates):
//! the frame, the time as the step resolves it, the picture's size, the panel's width and
//! where the ball is. `--points` adds where the pins and springs (goal) or surface points
//! (sea) are, for the tests that read them. Under Xvfb; skips, with a notice, only when
//! `xvfb-run` is absent (`.ci/run` installs it).

use std::process::Command;

use serde_json::Value;

fn xvfb() -> bool {
    Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Runs the viewer's screenshot mode; returns what it printed on stdout.
fn screenshot(args: &[&str], name: &str) -> String {
    let dir =
        std::env::temp_dir().join(format!("deforma-viewer-line-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_deforma-viewer"))
        .args(args)
        .arg("--screenshot")
        .arg(dir.join("shot.ppm"))
        .output()
        .expect("xvfb-run runs");
    let _ = std::fs::remove_dir_all(&dir);
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "viewer failed: {}\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

#[test]
fn screenshot_prints_one_short_line() {
    if !xvfb() {
        assert!(
            !std::env::var("CI").is_ok_and(|v| v == "true"),
            "CI=true and xvfb-run is not installed (.ci/run installs it)"
        );
        println!("SKIPPED screenshot_prints_one_short_line: xvfb-run is not installed");
        return;
    }
    for (scene, frames) in [("goal", "21"), ("rough-sea", "2")] {
        let args = [scene, "--frames", frames, "--size", "640x360"];
        let out = screenshot(&args, scene);
        assert_eq!(out.lines().count(), 1, "{scene}: {out}");
        assert!(out.len() < 200, "{scene}: {} bytes: {out}", out.len());
        let j: Value = serde_json::from_str(out.trim()).unwrap();
        assert_eq!(j["size"], serde_json::json!([640, 360]));
        assert!(j["ball_radius_px"].as_f64().unwrap() > 5.0, "{j}");
        assert!(j.get("spring_midpoints").is_none() && j.get("surface_points").is_none());
        if scene == "goal" {
            // 21 frames of 1/60 s, as the step (1 ms) resolves it: not 0.35000000000000003.
            assert!(out.contains("\"time\":0.35,"), "{out}");
        }
        // The detail, on request.
        let mut with = args.to_vec();
        with.push("--points");
        let detail: Value = serde_json::from_str(screenshot(&with, scene).trim()).unwrap();
        let key = if scene == "goal" {
            "spring_midpoints"
        } else {
            "surface_points"
        };
        assert!(
            detail[key].as_array().unwrap().len() > 100,
            "{scene}: {key}"
        );
    }
}

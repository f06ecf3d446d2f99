//! Blender opens what `deforma run --export gltf` writes, as the README tells a person to:
//! background Blender (Debian's `blender` with `python3-numpy`, which `.ci/run` installs) runs
//! `scripts/load-gltf-blender.py` on a goal and a sea export. The objects, the shape keys (one
//! per frame), the actions, the scene's camera and the ball's last position must be the run's,
//! and a Workbench render of a goal frame must show the net, not only the ball. Without
//! Blender this fails under `CI=true` and skips with a notice otherwise.

mod common;

use std::path::Path;
use std::process::Command;

use serde_json::Value;

fn blender() -> bool {
    common::runs("blender", "--version")
}

/// Runs `deforma run ARGS --export gltf --out DIR --json`: DIR and the run's summary.
fn export(name: &str, args: &[&str]) -> (std::path::PathBuf, Value) {
    let dir = common::temp_path(name);
    let out = common::command()
        .arg("run")
        .args(args)
        .args(["--export", "gltf", "--json", "--out"])
        .arg(&dir)
        .output()
        .expect("deforma runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    (
        dir,
        serde_json::from_slice(&out.stdout).expect("one JSON object"),
    )
}

/// Blender's report on `file` (`--render PNG --frame F` when `render` is given).
fn import(file: &Path, render: Option<(&Path, u32)>) -> Value {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/load-gltf-blender.py");
    let mut cmd = Command::new("blender");
    cmd.args(["-b", "--factory-startup", "--python"])
        .arg(script)
        .arg("--")
        .arg(file)
        .arg("--json");
    if let Some((png, frame)) = render {
        cmd.arg("--render")
            .arg(png)
            .args(["--frame", &frame.to_string()]);
    }
    let out = cmd.output().expect("blender runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "blender failed:\n{text}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("DEFORMA-BLENDER "))
        .unwrap_or_else(|| panic!("no report from the script:\n{text}"));
    serde_json::from_str(line).expect("the script's JSON")
}

fn object<'a>(r: &'a Value, name: &str) -> &'a Value {
    r["objects"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["name"] == name)
        .unwrap_or_else(|| panic!("no object {name} in {r}"))
}

/// The ball's glTF position at the last frame against the run's end (f32 storage).
fn check_ball_end(r: &Value, summary: &Value) {
    let path = r["ball"].as_array().expect("the ball's path");
    let last = &path.last().unwrap()["gltf"];
    for ax in 0..3 {
        let got = last[ax].as_f64().unwrap();
        let want = summary["ball"]["position"][ax].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-4 * want.abs().max(1.0),
            "ball axis {ax}: Blender {got}, the run {want}"
        );
    }
}

#[test]
fn blender_imports_the_goal_and_renders_its_net() {
    if !common::need(blender(), "blender (with python3-numpy)") {
        return;
    }
    // 0.5 s at 30 frames/s: 16 frames, springs torn by the end.
    let (dir, summary) = export(
        "blender-goal",
        &["goal", "--duration", "0.5", "--fps", "30"],
    );
    let png = dir.join("blender.png");
    let r = import(&dir.join("scene.glb"), Some((&png, 9)));
    let net = object(&r, "net");
    assert_eq!(net["type"], "MESH");
    assert_eq!(net["vertices"], 6 * 760, "a tube of six vertices a spring");
    assert_eq!(net["faces"], 6 * 760, "six triangles a tube");
    assert_eq!(net["shape_keys"], 16, "a basis and one key per later frame");
    assert_eq!(net["colour_attributes"], 1, "the load colours");
    assert_eq!(object(&r, "ball")["type"], "MESH");
    assert_eq!(object(&r, "sun")["type"], "LIGHT");
    assert_eq!(object(&r, "sun")["light"], "SUN");
    assert_eq!(object(&r, "view")["type"], "CAMERA");
    assert_eq!(r["scene_camera"], "view");
    assert_eq!(r["fps"], 30.0);
    let actions = r["actions"].as_array().unwrap();
    assert_eq!(
        actions.len(),
        2,
        "the net's weights and the ball's pose: {actions:?}"
    );
    for a in actions {
        assert_eq!(a["last"], 15.0, "frame 15 is 0.5 s at 30 frames/s: {a}");
    }
    check_ball_end(&r, &summary);
    // The render: the net covers far more of the picture than lines would (none: Blender does
    // not render loose edges), and as much as the ball or more.
    let pixels = &r["render"]["pixels"];
    let (net_px, ball_px) = (
        pixels["net"].as_u64().unwrap(),
        pixels["ball"].as_u64().unwrap(),
    );
    assert!(png.is_file(), "the render is written");
    assert!(ball_px > 500, "the ball is in the picture: {pixels}");
    assert!(net_px > 5_000, "the net is in the picture: {pixels}");
    let _ = std::fs::remove_dir_all(&dir);

    // The same with --gltf-net lines: Blender imports the lines and renders none of them.
    let (dir, _) = export(
        "blender-lines",
        &[
            "goal",
            "--duration",
            "0.1",
            "--fps",
            "30",
            "--gltf-net",
            "lines",
        ],
    );
    let r = import(&dir.join("scene.glb"), Some((&dir.join("lines.png"), 0)));
    assert_eq!(object(&r, "net")["edges"], 760);
    assert_eq!(r["render"]["pixels"]["net"], 0, "lines are not rendered");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn blender_imports_the_sea_with_a_shape_key_a_frame() {
    if !common::need(blender(), "blender (with python3-numpy)") {
        return;
    }
    // 1 s at 20 frames/s: 21 frames, each kept (at most 30 a second).
    let (dir, summary) = export(
        "blender-sea",
        &["calm-sea", "--duration", "1", "--fps", "20"],
    );
    let r = import(&dir.join("scene.glb"), None);
    let sea = object(&r, "sea");
    assert_eq!(sea["type"], "MESH");
    assert_eq!(
        sea["vertices"],
        33 * 33,
        "the map thinned to 32 segments a side"
    );
    assert_eq!(sea["shape_keys"], 21);
    assert_eq!(object(&r, "view")["type"], "CAMERA");
    assert_eq!(r["scene_camera"], "view");
    assert_eq!(r["actions"].as_array().unwrap().len(), 2);
    check_ball_end(&r, &summary);
    let _ = std::fs::remove_dir_all(&dir);
}

//! `deforma run goal --export gltf`: `scene.glb` passes the Khronos glTF-Validator (when node
//! and the npm package `gltf-validator` are installed, as `.ci/run` does), and parsed back, its
//! frame count, vertex count, net shapes and ball track are the run's.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use deforma::goal::GoalSim;
use deforma::scene::Scene;
use serde_json::Value;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A GLB split into its JSON and its binary chunk.
struct Glb {
    json: Value,
    bin: Vec<u8>,
}

impl Glb {
    fn parse(bytes: &[u8]) -> Glb {
        let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as usize;
        assert_eq!(&bytes[0..4], b"glTF");
        assert_eq!(u32_at(4), 2, "version");
        assert_eq!(u32_at(8), bytes.len(), "total length");
        let jlen = u32_at(12);
        assert_eq!(&bytes[16..20], b"JSON");
        assert_eq!(jlen % 4, 0);
        let json: Value = serde_json::from_slice(&bytes[20..20 + jlen]).expect("JSON chunk");
        let b = 20 + jlen;
        let blen = u32_at(b);
        assert_eq!(&bytes[b + 4..b + 8], b"BIN\0");
        assert_eq!(blen % 4, 0);
        Glb {
            json,
            bin: bytes[b + 8..b + 8 + blen].to_vec(),
        }
    }

    /// The floats of a FLOAT accessor, `count × components` of them (sparse ones included:
    /// zeros, or the buffer view's values, with the sparse entries written over them).
    fn floats(&self, accessor: usize) -> Vec<f32> {
        let a = &self.json["accessors"][accessor];
        assert_eq!(a["componentType"], 5126);
        let comps = match a["type"].as_str().unwrap() {
            "SCALAR" => 1,
            "VEC3" => 3,
            "VEC4" => 4,
            t => panic!("type {t}"),
        };
        let n = a["count"].as_u64().unwrap() as usize * comps;
        let f32s = |view: &Value, extra: usize, n: usize| -> Vec<f32> {
            let v = &self.json["bufferViews"][view.as_u64().unwrap() as usize];
            let off = v["byteOffset"].as_u64().unwrap_or(0) as usize + extra;
            (0..n)
                .map(|k| {
                    f32::from_le_bytes(self.bin[off + 4 * k..off + 4 * k + 4].try_into().unwrap())
                })
                .collect()
        };
        let mut out = if a["bufferView"].is_null() {
            vec![0.0; n]
        } else {
            f32s(
                &a["bufferView"],
                a["byteOffset"].as_u64().unwrap_or(0) as usize,
                n,
            )
        };
        if let Some(sp) = a.get("sparse") {
            let count = sp["count"].as_u64().unwrap() as usize;
            assert_eq!(sp["indices"]["componentType"], 5125);
            let iv =
                &self.json["bufferViews"][sp["indices"]["bufferView"].as_u64().unwrap() as usize];
            let ioff = iv["byteOffset"].as_u64().unwrap_or(0) as usize;
            let vals = f32s(&sp["values"]["bufferView"], 0, count * comps);
            for k in 0..count {
                let i = u32::from_le_bytes(
                    self.bin[ioff + 4 * k..ioff + 4 * k + 4].try_into().unwrap(),
                ) as usize;
                out[i * comps..(i + 1) * comps].copy_from_slice(&vals[k * comps..(k + 1) * comps]);
            }
        }
        out
    }

    fn node(&self, name: &str) -> (usize, &Value) {
        let nodes = self.json["nodes"].as_array().unwrap();
        let k = nodes
            .iter()
            .position(|n| n["name"] == name)
            .unwrap_or_else(|| panic!("node {name}"));
        (k, &nodes[k])
    }

    /// The sampler output accessor that animates `path` of node `node`.
    fn channel_output(&self, node: usize, path: &str) -> (usize, usize, String) {
        let anim = &self.json["animations"][0];
        let ch = anim["channels"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["target"]["node"] == node && c["target"]["path"] == path)
            .unwrap_or_else(|| panic!("no {path} channel for node {node}"));
        let s = &anim["samplers"][ch["sampler"].as_u64().unwrap() as usize];
        (
            s["input"].as_u64().unwrap() as usize,
            s["output"].as_u64().unwrap() as usize,
            s["interpolation"].as_str().unwrap().to_string(),
        )
    }
}

/// Runs `deforma run ARGS... --out DIR --export gltf` and returns DIR.
fn export(name: &str, args: &[&str]) -> PathBuf {
    let dir = common::temp_path(name);
    let out = common::command()
        .args(["run"])
        .args(args)
        .args(["--export", "gltf", "--out"])
        .arg(&dir)
        .output()
        .expect("deforma runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    dir
}

/// Runs the Khronos validator on a file; `None` (with a printed notice) when it is not installed.
pub fn validate(file: &Path) -> Option<(bool, String)> {
    let root = repo_root();
    let installed = root
        .join(".ci/node_modules/gltf-validator/package.json")
        .is_file();
    let node = Command::new("node")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !common::need(node, "node (the glTF-Validator runs on it)")
        || !common::need(
            installed,
            "the npm package gltf-validator in .ci/node_modules (npm ci --prefix .ci)",
        )
    {
        return None;
    }
    let out = Command::new("node")
        .arg(root.join("scripts/validate-gltf.mjs"))
        .arg(file)
        .output()
        .expect("node runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    Some((out.status.success(), text))
}

/// The Khronos validator finds nothing in `file`: no error, and not even a warning, an info or
/// a hint (an unused accessor, say). Nothing is checked where the validator is missing and the
/// run is not CI (see [`validate`]).
fn assert_valid(file: &Path) {
    if let Some((ok, report)) = validate(file) {
        assert!(ok, "glTF-Validator found errors:\n{report}");
        assert!(
            report.contains("0 errors, 0 warnings, 0 infos, 0 hints"),
            "{report}"
        );
    }
}

#[test]
fn goal_glb_passes_the_validator_and_matches_the_run() {
    // 0.5 s at 30 frames/s: frame k at step round(k / (30 · 0.001)), k = 0..=15.
    let dir = export(
        "gltf-goal",
        &[
            "goal",
            "--duration",
            "0.5",
            "--fps",
            "30",
            "--gltf-net",
            "lines",
        ],
    );
    let file = dir.join("scene.glb");
    assert_valid(&file);
    let glb = Glb::parse(&std::fs::read(&file).unwrap());
    let frames = 16;
    assert_eq!(glb.json["asset"]["version"], "2.0");
    assert_eq!(glb.json["asset"]["extras"]["frames"], frames);

    // The simulation, stepped by the test itself, at the frames' steps.
    let scene = Scene::builtin("goal").unwrap();
    let mut sim = GoalSim::new(&scene).unwrap();
    let steps: Vec<u64> = (0..frames)
        .map(|k| (k as f64 / (30.0 * 0.001)).round() as u64)
        .collect();
    let mut states = Vec::new();
    for &s in &steps {
        while sim.steps() < s {
            sim.step().unwrap();
        }
        states.push(sim.clone());
    }
    assert!(
        states.last().unwrap().broken() > 0,
        "springs break within 0.5 s"
    );

    // The net (--gltf-net lines): a LINES mesh with two vertices per start spring, one morph
    // target per frame after the first.
    let (net_node, node) = glb.node("net");
    let mesh = &glb.json["meshes"][node["mesh"].as_u64().unwrap() as usize];
    let prim = &mesh["primitives"][0];
    assert_eq!(prim["mode"], 1);
    let springs = states[0].initial_springs();
    assert_eq!(springs, 760);
    let base = glb.floats(prim["attributes"]["POSITION"].as_u64().unwrap() as usize);
    assert_eq!(base.len(), 2 * springs * 3, "vertex count");
    let targets = prim["targets"].as_array().unwrap();
    assert_eq!(targets.len(), frames - 1);
    // Spring ends in the simulator's order (families, then rows, then columns).
    let ends = spring_ends(&states[0]);
    let mut collapsed = 0;
    for (k, st) in states.iter().enumerate() {
        let delta = if k == 0 {
            vec![0.0; base.len()]
        } else {
            glb.floats(targets[k - 1]["POSITION"].as_u64().unwrap() as usize)
        };
        for (s, &(f, i, j, a, b)) in ends.iter().enumerate() {
            let alive = st.net().families[f].is_alive(i, j);
            let want = [
                st.state().position(a),
                if alive {
                    st.state().position(b)
                } else {
                    st.state().position(a)
                },
            ];
            for (e, w) in want.iter().enumerate() {
                for (ax, want) in w.iter().enumerate() {
                    let o = (2 * s + e) * 3 + ax;
                    let got = base[o] + delta[o];
                    // f32 storage of values up to ~400 units: a few ulps of 400.
                    assert!(
                        (got as f64 - want).abs() < 1e-3,
                        "frame {k} spring {s} end {e} axis {ax}: {got} vs {want}"
                    );
                }
            }
            if !alive && k + 1 == frames {
                collapsed += 1;
            }
        }
    }
    assert_eq!(
        collapsed,
        states[frames - 1].broken(),
        "broken springs collapse to a point"
    );

    // Its weights: STEP, target k − 1 on from frame k.
    let (input, output, interp) = glb.channel_output(net_node, "weights");
    assert_eq!(interp, "STEP");
    let times = glb.floats(input);
    assert_eq!(times.len(), frames);
    for (k, t) in times.iter().enumerate() {
        assert!((*t as f64 - states[k].time()).abs() < 1e-6);
    }
    let w = glb.floats(output);
    assert_eq!(w.len(), frames * (frames - 1));
    for k in 0..frames {
        for t in 0..frames - 1 {
            assert_eq!(
                w[k * (frames - 1) + t],
                if k >= 1 && t == k - 1 { 1.0 } else { 0.0 }
            );
        }
    }

    // The ball: a node with a translation track equal to the simulated centre.
    let (ball_node, _) = glb.node("ball");
    let (input, output, _) = glb.channel_output(ball_node, "translation");
    assert_eq!(glb.floats(input).len(), frames);
    let track = glb.floats(output);
    assert_eq!(track.len(), frames * 3);
    for (k, st) in states.iter().enumerate() {
        let c = st.ball_position();
        for ax in 0..3 {
            assert!((track[3 * k + ax] as f64 - c[ax]).abs() < 1e-3, "frame {k}");
        }
    }
    let (_, rot, _) = glb.channel_output(ball_node, "rotation");
    let q = glb.floats(rot);
    assert_eq!(q.len(), frames * 4);
    for k in 0..frames {
        let n: f32 = q[4 * k..4 * k + 4].iter().map(|v| v * v).sum();
        assert!((n - 1.0).abs() < 1e-3, "rotation {k} is a unit quaternion");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn validator_rejects_a_broken_file() {
    // The validator check above could fail: a GLB with a POSITION accessor that runs past its
    // buffer must be reported as an error.
    let dir = export("gltf-bad", &["goal", "--duration", "0.05", "--fps", "20"]);
    let file = dir.join("scene.glb");
    let mut glb = Glb::parse(&std::fs::read(&file).unwrap());
    glb.json["accessors"][0]["count"] = serde_json::json!(1_000_000);
    let mut json = serde_json::to_vec(&glb.json).unwrap();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + glb.bin.len();
    let mut bytes = Vec::new();
    bytes.extend_from_slice(b"glTF");
    bytes.extend_from_slice(&2u32.to_le_bytes());
    bytes.extend_from_slice(&(total as u32).to_le_bytes());
    bytes.extend_from_slice(&(json.len() as u32).to_le_bytes());
    bytes.extend_from_slice(b"JSON");
    bytes.extend_from_slice(&json);
    bytes.extend_from_slice(&(glb.bin.len() as u32).to_le_bytes());
    bytes.extend_from_slice(b"BIN\0");
    bytes.extend_from_slice(&glb.bin);
    let bad = dir.join("bad.glb");
    std::fs::write(&bad, bytes).unwrap();
    if let Some((ok, report)) = validate(&bad) {
        assert!(!ok, "the validator passed a broken file:\n{report}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sea_glb_passes_the_validator_and_matches_the_run() {
    use deforma::sea::SeaSim;
    // 0.5 s at 20 frames/s: frame k at t = k / 20 s = 10 k steps of 5 ms, k = 0..=10.
    let dir = export(
        "gltf-sea",
        &["gerstner-wave", "--duration", "0.5", "--fps", "20"],
    );
    let file = dir.join("scene.glb");
    assert_valid(&file);
    let glb = Glb::parse(&std::fs::read(&file).unwrap());
    let frames = 11;
    assert_eq!(glb.json["asset"]["extras"]["frames"], frames);
    let (sea_node, node) = glb.node("sea");
    let prim = &glb.json["meshes"][node["mesh"].as_u64().unwrap() as usize]["primitives"][0];
    assert_eq!(prim["mode"], 4);
    let base = glb.floats(prim["attributes"]["POSITION"].as_u64().unwrap() as usize);
    // The 151 x 151 map thinned to 32 segments a side: rows and columns round(k · 150 / 32).
    let keep: Vec<usize> = (0..=32)
        .map(|k| ((k * 150) as f64 / 32.0).round() as usize)
        .collect();
    assert_eq!(base.len(), keep.len() * keep.len() * 3, "vertex count");
    let targets = prim["targets"].as_array().unwrap();
    assert_eq!(targets.len(), frames - 1);
    let (input, _, interp) = glb.channel_output(sea_node, "weights");
    assert_eq!(interp, "STEP");
    assert_eq!(
        glb.floats(input).len(),
        frames,
        "20 frames/s: every frame kept"
    );

    let scene = Scene::builtin("gerstner-wave").unwrap();
    let mut sim = SeaSim::new(&scene).unwrap();
    let (ball_node, _) = glb.node("ball");
    let (_, track, _) = glb.channel_output(ball_node, "translation");
    let track = glb.floats(track);
    let (_, rot, _) = glb.channel_output(ball_node, "rotation");
    let rot = glb.floats(rot);
    assert_eq!(track.len(), frames * 3);
    for k in 0..frames {
        while sim.steps < 10 * k as u64 {
            sim.step().unwrap();
        }
        let delta = if k == 0 {
            vec![0.0; base.len()]
        } else {
            glb.floats(targets[k - 1]["POSITION"].as_u64().unwrap() as usize)
        };
        let mut v = 0;
        for &kz in &keep {
            for &ix in &keep {
                let want = sim.map.position(kz * sim.map.nx + ix);
                for ax in 0..3 {
                    let got = base[3 * v + ax] + delta[3 * v + ax];
                    // f32 of values up to 1500 units, and differences of them.
                    assert!(
                        (got as f64 - want[ax]).abs() < 2e-3,
                        "frame {k} point ({ix}, {kz})"
                    );
                }
                v += 1;
            }
        }
        let b = sim.ball.unwrap();
        for ax in 0..3 {
            assert!(
                (track[3 * k + ax] as f64 - b.position[ax]).abs() < 1e-3,
                "ball at frame {k}"
            );
        }
        // glTF (x, y, z, w) against ours [w, x, y, z], up to the sign kept for interpolation.
        let q = [rot[4 * k + 3], rot[4 * k], rot[4 * k + 1], rot[4 * k + 2]];
        let d: f64 = (0..4).map(|i| q[i] as f64 * b.rotation[i]).sum();
        assert!(
            (d.abs() - 1.0).abs() < 1e-5,
            "ball rotation at frame {k}: {q:?} vs {:?}",
            b.rotation
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn three_js_loads_and_plays_the_goal_glb() {
    let root = repo_root();
    let installed = root
        .join(".ci/node_modules/three/build/three.module.js")
        .is_file();
    let node = Command::new("node")
        .arg("--version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !common::need(node, "node (three.js runs on it)")
        || !common::need(
            installed,
            "the npm package three in .ci/node_modules (npm ci --prefix .ci)",
        )
    {
        return;
    }
    let dir = export(
        "gltf-three",
        &[
            "goal",
            "--duration",
            "0.5",
            "--fps",
            "30",
            "--camera",
            "35,18,950",
        ],
    );
    // Points for three.js to project with the file's camera: the ball's start and two corners.
    let points = [
        [0.0, 0.0, 200.0],
        [-380.0, -190.0, 0.0],
        [380.0, 190.0, 0.0],
    ];
    let out = Command::new("node")
        .arg(root.join("scripts/load-gltf-three.mjs"))
        .arg(dir.join("scene.glb"))
        .args(points.iter().map(|p| format!("{},{},{}", p[0], p[1], p[2])))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    let objects = r["objects"].as_array().unwrap();
    let net = objects
        .iter()
        .find(|o| o["name"] == "net")
        .expect("a net object");
    // The default --gltf-net tubes: a mesh of six vertices a spring, with its morphs.
    assert_eq!(net["type"], "Mesh");
    assert_eq!(net["vertices"], 6 * 760);
    assert_eq!(net["morphTargets"], 15);
    assert!(objects
        .iter()
        .any(|o| o["name"] == "ball" && o["type"] == "Mesh"));
    assert!((r["animation"]["duration"].as_f64().unwrap() - 0.5).abs() < 1e-6);
    // The camera node is the pictures' camera: the documented orbit, 40° vertical field of
    // view, 640x360 (the default size).
    assert_eq!(r["cameras"], 1);
    let (a, e, d) = (35f64.to_radians(), 18f64.to_radians(), 950.0);
    let eye = [d * e.cos() * a.sin(), d * e.sin(), d * e.cos() * a.cos()];
    let norm = |v: [f64; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / l, v[1] / l, v[2] / l]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let fwd = norm([-eye[0], -eye[1], -eye[2]]);
    let right = norm([-fwd[2], 0.0, fwd[0]]); // fwd × +y
    let up = [
        right[1] * fwd[2] - right[2] * fwd[1],
        right[2] * fwd[0] - right[0] * fwd[2],
        right[0] * fwd[1] - right[1] * fwd[0],
    ];
    let t = 20f64.to_radians().tan();
    for (k, p) in points.iter().enumerate() {
        let v = [p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]];
        let depth = dot(v, fwd);
        let want = [
            dot(v, right) / depth / (t * 640.0 / 360.0),
            dot(v, up) / depth / t,
        ];
        for ax in 0..2 {
            let got = r["projected"][k][ax].as_f64().unwrap();
            assert!(
                (got - want[ax]).abs() < 1e-4,
                "point {k} axis {ax}: three.js {got}, ours {}",
                want[ax]
            );
        }
    }
    // Played to the end, three.js puts the ball where the run ended.
    let summary: Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    for ax in 0..3 {
        let want = summary["ball"]["position"][ax].as_f64().unwrap();
        let got = r["ballEnd"][ax].as_f64().unwrap();
        assert!(
            (got - want).abs() < 1e-3,
            "axis {ax}: three.js {got}, run {want}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sea_shapes_are_thinned_to_30_per_second() {
    // At 60 frames/s the sea keeps every 2nd frame (≤ 30 a second), the ball every frame.
    let dir = export(
        "gltf-sea-60",
        &["gerstner-wave", "--duration", "0.5", "--fps", "60"],
    );
    let glb = Glb::parse(&std::fs::read(dir.join("scene.glb")).unwrap());
    assert_eq!(glb.json["asset"]["extras"]["frames"], 31);
    let (sea_node, node) = glb.node("sea");
    let prim = &glb.json["meshes"][node["mesh"].as_u64().unwrap() as usize]["primitives"][0];
    assert_eq!(
        prim["targets"].as_array().unwrap().len(),
        15,
        "frames 0, 2, ..., 30: 16 shapes"
    );
    let (input, output, _) = glb.channel_output(sea_node, "weights");
    let times = glb.floats(input);
    assert_eq!(times.len(), 16);
    for (k, t) in times.iter().enumerate() {
        assert!(
            (*t as f64 - 2.0 * k as f64 / 60.0).abs() < 1e-6,
            "shape {k} at {t}"
        );
    }
    assert_eq!(glb.floats(output).len(), 16 * 15);
    let (ball_node, _) = glb.node("ball");
    let (input, _, _) = glb.channel_output(ball_node, "translation");
    assert_eq!(glb.floats(input).len(), 31);
    if let Some((ok, report)) = validate(&dir.join("scene.glb")) {
        assert!(ok, "{report}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The springs of the start in the exporter's order (families, then rows, then columns):
/// (family, i, j, particle a, particle b).
fn spring_ends(sim: &GoalSim) -> Vec<(usize, usize, usize, usize, usize)> {
    let net = sim.net();
    let mut ends = Vec::new();
    for (f, fam) in net.families.iter().enumerate() {
        for j in 0..net.ny {
            for i in 0..net.nx {
                if fam.is_alive(i, j) {
                    let b =
                        (j as isize + fam.dj) as usize * net.nx + (i as isize + fam.di) as usize;
                    ends.push((f, i, j, j * net.nx + i, b));
                }
            }
        }
    }
    ends
}

#[test]
fn goal_glb_draws_each_spring_as_a_tube_coloured_by_its_load() {
    // The default --gltf-net tubes, with a radius given: 0.5 s at 30 frames/s as above.
    let radius = 3.0;
    let dir = export(
        "gltf-tubes",
        &[
            "goal",
            "--duration",
            "0.5",
            "--fps",
            "30",
            "--gltf-tube-radius",
            "3",
        ],
    );
    let file = dir.join("scene.glb");
    assert_valid(&file);
    let glb = Glb::parse(&std::fs::read(&file).unwrap());
    let frames = 16;
    let scene = Scene::builtin("goal").unwrap();
    let mut sim = GoalSim::new(&scene).unwrap();
    let ends = spring_ends(&sim);
    let (_, node) = glb.node("net");
    let prim = &glb.json["meshes"][node["mesh"].as_u64().unwrap() as usize]["primitives"][0];
    assert_eq!(prim["mode"], 4, "TRIANGLES");
    let base = glb.floats(prim["attributes"]["POSITION"].as_u64().unwrap() as usize);
    let base_c = glb.floats(prim["attributes"]["COLOR_0"].as_u64().unwrap() as usize);
    assert_eq!(base.len(), 6 * ends.len() * 3, "six vertices a spring");
    assert_eq!(base_c.len(), base.len(), "a colour a vertex");
    let targets = prim["targets"].as_array().unwrap();
    assert_eq!(targets.len(), frames - 1);
    let law = sim.net().law();
    let (mut loaded, mut collapsed) = (0, 0);
    for k in 0..frames {
        let step = (k as f64 / (30.0 * 0.001)).round() as u64;
        while sim.steps() < step {
            sim.step().unwrap();
        }
        let (dp, dc) = if k == 0 {
            (vec![0.0; base.len()], vec![0.0; base.len()])
        } else {
            let t = &targets[k - 1];
            (
                glb.floats(t["POSITION"].as_u64().unwrap() as usize),
                glb.floats(t["COLOR_0"].as_u64().unwrap() as usize),
            )
        };
        let vert = |s: usize, v: usize| -> [f64; 3] {
            let o = (6 * s + v) * 3;
            [0, 1, 2].map(|ax| (base[o + ax] + dp[o + ax]) as f64)
        };
        for (s, &(f, i, j, a, b)) in ends.iter().enumerate() {
            let fam = &sim.net().families[f];
            let (pa, pb) = (sim.state().position(a), sim.state().position(b));
            if !fam.is_alive(i, j) {
                // A torn spring's six vertices are all at its first particle: nothing drawn.
                for v in 0..6 {
                    let p = vert(s, v);
                    assert!((0..3).all(|ax| (p[ax] - pa[ax]).abs() < 1e-3));
                }
                if k + 1 == frames {
                    collapsed += 1;
                }
                continue;
            }
            let d = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            for (end, centre) in [(0, pa), (3, pb)] {
                // The ring's centre is the particle, each vertex `radius` from it, across the
                // spring.
                let ring: Vec<[f64; 3]> = (0..3).map(|v| vert(s, end + v)).collect();
                for ax in 0..3 {
                    let c = ring.iter().map(|p| p[ax]).sum::<f64>() / 3.0;
                    assert!(
                        (c - centre[ax]).abs() < 2e-3,
                        "frame {k} spring {s}: ring centre {c} vs {}",
                        centre[ax]
                    );
                }
                for p in &ring {
                    let r = [p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]];
                    let rr = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
                    assert!((rr - radius).abs() < 2e-3, "radius {rr}");
                    let along = (r[0] * d[0] + r[1] * d[1] + r[2] * d[2]) / l;
                    assert!(along.abs() < 2e-3, "the ring is across the spring");
                }
            }
            // Its colour is the pictures' colour of its load.
            let load = law.load(l, fam.rest_length, sim.net().break_force);
            let rest_colour = [0.80f64, 0.87, 0.95];
            let o = 6 * s * 3;
            let c = [0, 1, 2].map(|ax| (base_c[o + ax] + dc[o + ax]) as f64);
            if load > 0.25 {
                loaded += 1;
                assert!(
                    (c[2] - rest_colour[2]).abs() > 0.1,
                    "frame {k} spring {s} at load {load:.2} keeps the rest colour {c:?}"
                );
            } else if load <= 0.0 {
                for ax in 0..3 {
                    assert!((c[ax] - rest_colour[ax]).abs() < 1e-5, "slack: rest colour");
                }
            }
        }
    }
    assert!(
        loaded > 0,
        "some springs carry a quarter of the break force"
    );
    assert_eq!(collapsed, sim.broken(), "every torn spring collapses");
    // A sun (KHR_lights_punctual) and the pictures' camera, both named.
    assert_eq!(glb.json["extensionsUsed"][0], "KHR_lights_punctual");
    let lights = &glb.json["extensions"]["KHR_lights_punctual"]["lights"];
    assert_eq!(lights[0]["type"], "directional");
    let (_, sun) = glb.node("sun");
    assert_eq!(sun["extensions"]["KHR_lights_punctual"]["light"], 0);
    let (_, view) = glb.node("view");
    assert_eq!(view["camera"], 0);
    assert_eq!(glb.json["cameras"][0]["name"], "view");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn tube_flags_are_checked() {
    for (args, want) in [
        (
            &["--gltf-tube-radius", "0"][..],
            "--gltf-tube-radius 0: the tubes' radius must be a finite number above 0",
        ),
        (
            &["--gltf-tube-radius", "nan"][..],
            "--gltf-tube-radius NaN: the tubes' radius must be a finite number above 0",
        ),
        (
            &["--gltf-net", "lines", "--gltf-tube-radius", "2"][..],
            "--gltf-tube-radius sets the tubes of --gltf-net tubes, not lines",
        ),
    ] {
        let dir = common::temp_path("gltf-flags");
        let out = common::command()
            .args(["run", "goal", "--steps", "2", "--export", "gltf", "--out"])
            .arg(&dir)
            .args(args)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!dir.exists(), "nothing written");
    }
    let (code, _, err) =
        common::deforma_text(&["run", "goal", "--steps", "2", "--gltf-net", "lines"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--gltf-net sets how --export gltf draws the net"),
        "{err}"
    );
}

//! The viewer's default cameras show what happens (issue 13, "views that show the moment"):
//! for `goal` the ball does not hide the net's load colours at the impact or the springs about
//! to tear first, and the whole net is in view; for the seas the beach ball, followed by the
//! camera, is never behind a crest over the whole run and is at least 40 pixels across in a
//! 640 × 360 window. Camera maths on the library's simulation (no window), and the pictures
//! the viewer draws under Xvfb at 640 × 360 (skipped, with a notice, without `xvfb-run`).

use deforma::scene::Scene;
use deforma::Simulation;
use deforma_viewer::{app, camera, panel};
use three_d::{vec3, InnerSpace, Vec3, Viewport};

/// The scene's part of a `w` × `h` window beside the panel at its default width.
fn scene_viewport(w: u32, h: u32) -> Viewport {
    let panel_px = panel::default_width(w as f32).round() as u32;
    app::scene_viewport(Viewport::new_at_origo(w, h), panel_px)
}

fn v3(p: [f64; 3]) -> Vec3 {
    vec3(p[0] as f32, p[1] as f32, p[2] as f32)
}

/// Whether the segment from `eye` to `p` enters the sphere (`c`, `r`) before reaching `p`.
fn behind_ball(eye: Vec3, p: Vec3, c: Vec3, r: f32) -> bool {
    let d = p - eye;
    let len = d.magnitude();
    let u = d / len;
    let oc = eye - c;
    let b = oc.dot(u);
    let disc = b * b - (oc.dot(oc) - r * r);
    disc >= 0.0 && {
        let t = -b - disc.sqrt();
        t > 0.0 && t < len - 0.5
    }
}

/// Whether a point is inside the viewport seen by `cam`, in front of it.
fn on_screen(cam: &three_d::Camera, p: Vec3) -> bool {
    let v = cam.viewport();
    let px = cam.pixel_at_position(p);
    (p - cam.position()).dot(cam.view_direction()) > 0.0
        && (v.x as f32..=(v.x + v.width as i32) as f32).contains(&px.x)
        && (v.y as f32..=(v.y + v.height as i32) as f32).contains(&px.y)
}

/// The coloured part of the net now (the springs whose load colour is visibly off the rest
/// colour, |load| ≥ 0.1, sampled at 9 points each, less the points inside the ball) and how
/// much of it the ball hides from `eye`: (hidden, total).
fn coloured_net_hidden(sim: &Simulation, eye: Vec3) -> (usize, usize) {
    let frame = sim.frame();
    let (net, ball) = (frame.net.unwrap(), frame.ball.unwrap());
    let (c, r) = (v3(ball.centre), ball.radius as f32);
    let (mut hidden, mut total) = (0, 0);
    net.for_each_spring(|a, b, load| {
        if load.abs() < 0.1 {
            return;
        }
        let (pa, pb) = (v3(net.position(a)), v3(net.position(b)));
        for k in 0..=8 {
            let p = pa + (pb - pa) * (k as f32 / 8.0);
            if (p - c).magnitude() <= r {
                continue;
            }
            total += 1;
            hidden += behind_ball(eye, p, c, r) as usize;
        }
    });
    (hidden, total)
}

#[test]
fn goal_default_camera_shows_the_impact_and_the_first_tears() {
    let scene = Scene::builtin("goal").unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    let (eye, target, far) = camera::home(&scene, &sim);
    // The whole net at rest and the ball at its start are in view, at both window sizes.
    for (w, h) in [(640, 360), (1280, 720)] {
        let cam = camera::camera(scene_viewport(w, h), eye, target, far);
        let frame = sim.frame();
        let net = frame.net.unwrap();
        for p in 0..net.net.len() {
            assert!(
                on_screen(&cam, v3(net.position(p))),
                "{w}x{h}: node {p} off screen"
            );
        }
        assert!(
            on_screen(&cam, v3(frame.ball.unwrap().centre)),
            "{w}x{h}: the ball"
        );
    }
    // At the impact (0.35 s) and just before the first springs tear, the ball hides at most a
    // tenth of the coloured net.
    let mut checked = Vec::new();
    let mut broken = 0;
    while sim.time() < 0.6 {
        let before_step = coloured_net_hidden(&sim, eye);
        let step = sim.steps();
        sim.step().unwrap();
        let now = sim.goal().unwrap().broken();
        if sim.steps() == 350 {
            checked.push(("at 0.35 s", coloured_net_hidden(&sim, eye)));
        }
        if broken == 0 && now > 0 {
            checked.push(("before the first tear", before_step));
            assert!(step > 300, "the first tear at step {step}");
        }
        broken = now;
    }
    assert_eq!(checked.len(), 2, "{checked:?}");
    for (when, (hidden, total)) in checked {
        assert!(
            total >= 20,
            "{when}: only {total} coloured points: the test tells nothing"
        );
        assert!(
            hidden * 10 <= total,
            "{when}: the ball hides {hidden} of {total} points of the coloured net"
        );
    }
}

/// Whether the sea's surface rises above the sight line from `eye` to `p` somewhere between
/// them (the last ball radius before `p` excluded: the ball's own waterline).
fn behind_a_crest(s: &deforma::sea::SeaSim, eye: Vec3, p: Vec3, r: f32) -> bool {
    let len = (p - eye).magnitude();
    let n = 400;
    (1..n).any(|k| {
        let f = k as f32 / n as f32;
        let q = eye + (p - eye) * f;
        len * (1.0 - f) > r && (q.y as f64) < s.surface_height(q.x as f64, q.z as f64)
    })
}

#[test]
fn sea_default_camera_keeps_the_beach_ball_in_view_and_readable() {
    for name in ["rough-sea", "calm-sea"] {
        let scene = Scene::builtin(name).unwrap();
        let mut sim = Simulation::new(&scene).unwrap();
        let (eye, target, far) = camera::home(&scene, &sim);
        // The camera follows the ball: the same offset from it all along.
        let offset = eye - target;
        let mut frames = 0;
        loop {
            let b = sim.frame().ball.unwrap();
            let (c, r) = (v3(b.centre), b.radius as f32);
            let eye = c + offset;
            let s = sim.sea().unwrap();
            assert!(
                !behind_a_crest(s, eye, c, r),
                "{name}: at {:.2} s the ball is behind a crest",
                sim.time()
            );
            for (w, h) in [(640, 360), (1280, 720)] {
                let cam = camera::camera(scene_viewport(w, h), eye, c, far);
                let (_, _, rpx) = camera::ball_on_screen(&cam, c, r);
                assert!(on_screen(&cam, c), "{name} {w}x{h}: the ball off screen");
                assert!(
                    2.0 * rpx >= 40.0 * h as f32 / 360.0,
                    "{name} {w}x{h}: the ball is {:.1} px across at {:.2} s",
                    2.0 * rpx,
                    sim.time()
                );
            }
            frames += 1;
            if sim.time() >= scene.sim.duration - 1e-9 {
                break;
            }
            for _ in 0..6 {
                sim.step().unwrap();
            }
        }
        assert!(frames > 300, "{name}: {frames} frames checked");
    }
}

fn xvfb() -> bool {
    std::process::Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// The viewer's 640 × 360 screenshot of `scene` after `frames` frames, and its JSON line.
fn shoot_640(scene: &str, frames: u32) -> (deforma_viewer::image::Rgb, serde_json::Value) {
    let dir = std::env::temp_dir().join(format!(
        "deforma-viewer-views-{}-{scene}-{frames}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let ppm = dir.join("shot.ppm");
    let out = std::process::Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_deforma-viewer"))
        .args([
            scene,
            "--frames",
            &frames.to_string(),
            "--size",
            "640x360",
            "--points",
        ])
        .arg("--screenshot")
        .arg(&ppm)
        .output()
        .expect("xvfb-run runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line = String::from_utf8_lossy(&out.stdout).into_owned();
    let img = deforma_viewer::image::Rgb::from_ppm(&std::fs::read(&ppm).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (img, serde_json::from_str(line.trim()).unwrap())
}

#[test]
fn the_viewers_pictures_at_640x360_show_the_net_whole_and_the_beach_ball() {
    if !xvfb() {
        assert!(
            !std::env::var("CI").is_ok_and(|v| v == "true"),
            "CI=true and xvfb-run is not installed (.ci/run installs it)"
        );
        println!("SKIPPED the_viewers_pictures_at_640x360_show_the_net_whole_and_the_beach_ball: xvfb-run is not installed");
        return;
    }
    // The goal at the impact: every pinned node (the net's border) is in the scene's part of
    // the window, right of the panel.
    let (_, j) = shoot_640("goal", 21);
    let panel = j["panel_px"].as_f64().unwrap();
    assert!(panel <= 0.35 * 640.0, "panel {panel}");
    for p in j["pins"].as_array().unwrap() {
        let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
        assert!(
            x > panel && x < 640.0 && y > 0.0 && y < 360.0,
            "a pin at ({x}, {y}), the panel {panel} px"
        );
    }
    // The seas' first frames: the beach ball is seen (its stripes, not the sea's blue, on a
    // circle 0.6 of its radius out) and at least 40 pixels across.
    for scene in ["rough-sea", "calm-sea"] {
        let (img, j) = shoot_640(scene, 1);
        let (bx, by) = (
            j["ball"][0].as_f64().unwrap(),
            j["ball"][1].as_f64().unwrap(),
        );
        let r = j["ball_radius_px"].as_f64().unwrap();
        assert!(
            2.0 * r >= 40.0,
            "{scene}: the ball is {} px across",
            2.0 * r
        );
        let sea_blue = |p: [u8; 3]| p[2] as i32 > p[0] as i32 + 30;
        let seen = (0..16)
            .map(|k| k as f64 / 16.0 * std::f64::consts::TAU)
            .filter(|a| {
                let (x, y) = (bx + 0.6 * r * a.cos(), by + 0.6 * r * a.sin());
                x > 0.0 && y > 0.0 && !sea_blue(img.pixel(x as usize, y as usize))
            })
            .count();
        assert!(
            seen >= 10,
            "{scene}: {seen} of 16 points on the ball are not the sea"
        );
    }
}

//! `deforma run gerstner-wave --render png`: the sea fills the picture below the horizon, and
//! the beach ball is drawn where the simulation floats it (projected with the camera that
//! `--camera` documents).

mod common;

use deforma::scene::Scene;
use deforma::sea::SeaSim;

const W: usize = 480;
const H: usize = 270;
// Looking down at 50°: steeper than the wave's steepest slope, so no crest hides the ball.
const CAMERA: [f64; 3] = [30.0, 50.0, 1400.0];

fn load_png(path: &std::path::Path) -> (usize, usize, Vec<u8>) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    (info.width as usize, info.height as usize, buf)
}

fn project(p: [f64; 3]) -> (f64, f64, f64) {
    let (a, e, d) = (CAMERA[0].to_radians(), CAMERA[1].to_radians(), CAMERA[2]);
    let eye = [d * e.cos() * a.sin(), d * e.sin(), d * e.cos() * a.cos()];
    let n = |v: [f64; 3]| {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / l, v[1] / l, v[2] / l]
    };
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let fwd = n([-eye[0], -eye[1], -eye[2]]);
    let right = n(cross(fwd, [0.0, 1.0, 0.0]));
    let up = cross(right, fwd);
    let f = 0.5 * H as f64 / 20f64.to_radians().tan();
    let v = [p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]];
    let depth = dot(v, fwd);
    (
        0.5 * W as f64 + f * dot(v, right) / depth,
        0.5 * H as f64 - f * dot(v, up) / depth,
        f / depth,
    )
}

/// Water: blue over red, not a light sky colour... or a ball segment.
fn sea_like(c: [u8; 3]) -> bool {
    c[2] as f64 > 1.4 * c[0] as f64 && c[2] >= c[1]
}

#[test]
fn the_ball_floats_where_the_simulation_says() {
    let dir = common::temp_path("sea-frame");
    let cam = format!("{},{},{}", CAMERA[0], CAMERA[1], CAMERA[2]);
    let out = common::command()
        .args([
            "run",
            "gerstner-wave",
            "--duration",
            "1",
            "--fps",
            "4",
            "--render",
            "png",
        ])
        .args(["--size", &format!("{W}x{H}"), "--camera", &cam, "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        std::fs::read_dir(dir.join("render")).unwrap().count(),
        5,
        "t = 0, 0.25, ..., 1"
    );

    let scene = Scene::builtin("gerstner-wave").unwrap();
    let mut sim = SeaSim::new(&scene).unwrap();
    let mut moved = Vec::new();
    for k in 0..5u64 {
        // Frame k at t = k / 4 s = 50 k steps of 5 ms.
        while sim.steps < 50 * k {
            sim.step().unwrap();
        }
        let ball = sim.ball.expect("the scene has a ball");
        let (w, h, rgb) = load_png(&dir.join(format!("render/frame_{k:05}.png")));
        assert_eq!((w, h), (W, H));
        let at = |x: f64, y: f64| {
            let o = ((y.floor() as usize) * w + x.floor() as usize) * 3;
            [rgb[o], rgb[o + 1], rgb[o + 2]]
        };
        let (bx, by, scale) = project(ball.position);
        let r = ball.radius * scale;
        assert!(r > 5.0, "ball radius {r} px");
        let ball_px = [
            (0.0, 0.0),
            (0.45, 0.0),
            (-0.45, 0.0),
            (0.0, 0.45),
            (0.0, -0.45),
        ]
        .iter()
        .filter(|(dx, dy)| !sea_like(at(bx + dx * r, by + dy * r)))
        .count();
        assert!(
            ball_px >= 3,
            "frame {k}: the ball is not at ({bx:.1}, {by:.1})"
        );
        // Around it, a ring of water.
        let water = (0..12)
            .map(|q| (q as f64 / 12.0 * std::f64::consts::TAU).sin_cos())
            .filter(|(s, c)| sea_like(at(bx + 2.0 * r * c, by + 2.0 * r * s)))
            .count();
        assert!(
            water >= 10,
            "frame {k}: only {water} of 12 pixels around the ball are water"
        );
        moved.push((bx, by));
    }
    // The ball rides the wave: it moves on the picture.
    let (x0, y0) = moved[0];
    assert!(
        moved
            .iter()
            .any(|&(x, y)| (x - x0).abs() + (y - y0).abs() > 3.0),
        "{moved:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_rough_seas_default_view_keeps_the_ball_in_sight_and_readable() {
    // Without --camera a sea's pictures start on the ball and follow it, looking along the
    // crests from 40° above at 20 radii: at 640x360 the ball is about 50 pixels across at the
    // picture's centre in every frame, crest or trough (it once hid behind a crest at t = 0 and
    // shrank to 12 pixels later).
    let dir = common::temp_path("sea-default-view");
    let out = common::command()
        .args([
            "run",
            "rough-sea",
            "--duration",
            "4",
            "--fps",
            "1",
            "--render",
            "png",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for k in 0..=4 {
        let (w, h, px) = load_png(&dir.join(format!("render/frame_{k:05}.png")));
        // Ball pixels (its segments: red, yellow, orange, green, purple, or its white caps),
        // unlike the water (blue over red): counted in a box of 120 pixels at the centre.
        let mut ball = 0;
        for y in h / 2 - 60..h / 2 + 60 {
            for x in w / 2 - 60..w / 2 + 60 {
                let i = 3 * (y * w + x);
                let c = [px[i], px[i + 1], px[i + 2]];
                if !sea_like(c) && (c[0] > 120 || c[1] > 150) {
                    ball += 1;
                }
            }
        }
        // A 50-pixel disc is about 1 960 pixels; half of it facing away or shaded still counts.
        assert!(ball > 600, "frame {k}: {ball} ball pixels at the centre");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

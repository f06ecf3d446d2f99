//! Opens the native viewer under Xvfb for a few frames, reads back its frame buffer (the
//! binary's `--screenshot` mode), and checks the picture where the viewer says things are. Goal:
//! the ball's colour at the ball, a spring at the springs, pins at the pins, background away
//! from the net, the egui panel on the left. Sea: the beach ball's stripes at the ball, the
//! sea's blue at the surface points. Without `xvfb-run` it fails under `CI=true` (`.ci/run`
//! installs it) and skips with a notice otherwise.

use std::path::Path;
use std::process::Command;

use deforma_viewer::image::Rgb;
use serde_json::Value;

const BACKGROUND: [u8; 3] = [28, 33, 43];
const PANEL: [u8; 3] = [27, 27, 27];

fn xvfb() -> bool {
    Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

/// Runs the viewer under Xvfb; returns the picture and the JSON line it printed.
fn shoot(args: &[&str], name: &str) -> (Rgb, Value) {
    let dir =
        std::env::temp_dir().join(format!("deforma-viewer-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let ppm = dir.join("shot.ppm");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_deforma-viewer"))
        .args(args)
        .arg("--screenshot")
        .arg(&ppm)
        .args(["--size", "1280x720", "--points"])
        .output()
        .expect("xvfb-run runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "viewer failed: {}\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    let line = stdout
        .lines()
        .find(|l| l.starts_with('{'))
        .expect("a JSON line");
    let json: Value = serde_json::from_str(line).unwrap();
    let img = Rgb::from_ppm(&std::fs::read(&ppm).unwrap()).unwrap();
    let _ = std::fs::remove_dir_all(Path::new(&dir));
    (img, json)
}

fn xy(v: &Value) -> (f64, f64) {
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

fn near(a: [u8; 3], b: [u8; 3], tol: i32) -> bool {
    a.iter()
        .zip(&b)
        .all(|(&x, &y)| (x as i32 - y as i32).abs() <= tol)
}

/// Whether any pixel within `r` of (x, y) satisfies `f`.
fn any_near(img: &Rgb, (x, y): (f64, f64), r: i64, f: impl Fn([u8; 3]) -> bool) -> bool {
    for dy in -r..=r {
        for dx in -r..=r {
            let (px, py) = (x.round() as i64 + dx, y.round() as i64 + dy);
            if px >= 0
                && py >= 0
                && (px as usize) < img.width
                && (py as usize) < img.height
                && f(img.pixel(px as usize, py as usize))
            {
                return true;
            }
        }
    }
    false
}

/// Whether an image point lies in the scene's part of the window, 3 px from its edges.
fn in_scene((x, y): (f64, f64), panel: f64) -> bool {
    (panel + 3.0..=1276.0).contains(&x) && (3.0..=716.0).contains(&y)
}

#[test]
fn native_viewer_draws_net_and_ball() {
    if !xvfb() {
        assert!(
            !std::env::var("CI").is_ok_and(|v| v == "true"),
            "CI=true and xvfb-run is not installed (.ci/run installs it)"
        );
        println!("SKIPPED native_viewer_draws_net_and_ball: xvfb-run is not installed (apt-get install xvfb)");
        return;
    }
    let (img, j) = shoot(&["goal", "--frames", "5"], "goal");
    assert_eq!((img.width, img.height), (1280, 720));
    assert_eq!(j["kind"], "goal");
    let panel = j["panel_px"].as_f64().unwrap();
    assert!(panel > 100.0, "panel width {panel}");

    // The ball: its centre and points halfway to its rim are the ball's orange (lit, so not
    // exactly the albedo (230, 90, 30), but red well above green and blue).
    let (bx, by) = xy(&j["ball"]);
    let r = j["ball_radius_px"].as_f64().unwrap();
    assert!(
        bx > panel && bx < 1280.0 && by > 0.0 && by < 720.0,
        "ball on screen at {bx}, {by}"
    );
    assert!(r > 10.0, "ball radius {r} px");
    // The camera looks from behind the goal, so the net's springs cross the ball: most points
    // on a circle halfway to its rim are the ball's, the rest springs.
    let orange = |p: [u8; 3]| p[0] as i32 > p[1] as i32 + 40 && p[0] as i32 > p[2] as i32 + 80;
    let on_ball = (0..16)
        .map(|k| k as f64 / 16.0 * std::f64::consts::TAU)
        .filter(|a| {
            orange(img.pixel(
                (bx + 0.5 * r * a.cos()) as usize,
                (by + 0.5 * r * a.sin()) as usize,
            ))
        })
        .count();
    assert!(
        on_ball >= 11,
        "{on_ball} of 16 points on the ball are its orange"
    );
    // Outside the ball's silhouette, on the side away from the net's springs, it is not orange.
    let beside = img.pixel((bx + 1.6 * r) as usize, by as usize);
    assert!(!orange(beside), "beside the ball: {beside:?}");

    // The net: nearly every spring's midpoint that is on screen, right of the panel and not
    // behind the ball, has a spring pixel (much brighter than the background) within 2 px.
    let mids = j["spring_midpoints"].as_array().unwrap();
    assert_eq!(mids.len(), 760, "a 20 × 20 structural net, none broken yet");
    let (mut seen, mut hit) = (0, 0);
    for m in mids {
        let (x, y) = xy(m);
        let covered = ((x - bx).powi(2) + (y - by).powi(2)).sqrt() < r + 4.0;
        if covered || !in_scene((x, y), panel) {
            continue;
        }
        seen += 1;
        if any_near(&img, (x, y), 2, |p| {
            p.iter().map(|&c| c as i32).sum::<i32>() > 250
        }) {
            hit += 1;
        }
    }
    assert!(seen > 600, "only {seen} spring midpoints on screen");
    assert!(
        hit as f64 >= 0.95 * seen as f64,
        "springs drawn at {hit} of {seen} midpoints"
    );

    // The pinned nodes' markers are drawn: at a pin, not the background.
    let pins = j["pins"].as_array().unwrap();
    assert_eq!(pins.len(), 76, "the border of a 20 × 20 net");
    let drawn = pins
        .iter()
        .map(xy)
        .filter(|&p| in_scene(p, panel))
        .filter(|&p| !near(img.pixel(p.0 as usize, p.1 as usize), BACKGROUND, 6))
        .count();
    assert!(drawn >= 60, "{drawn} of 76 pins drawn");

    // Background far from everything: the top-right corner.
    assert!(
        near(img.pixel(1270, 10), BACKGROUND, 3),
        "top-right {:?}",
        img.pixel(1270, 10)
    );
    // The panel: its fill colour fills most of a strip on its left edge.
    let fill = (0..720)
        .filter(|&y| near(img.pixel(4, y), PANEL, 2))
        .count();
    assert!(fill > 500, "panel fill in {fill} of 720 rows");
}

/// Whether a pixel is the sea's blue (troughs deep blue to crests pale blue-green, lit).
fn sea_blue(p: [u8; 3]) -> bool {
    p[2] as i32 > p[0] as i32 + 30 && !near(p, BACKGROUND, 8)
}

#[test]
fn native_viewer_draws_the_sea_and_beach_ball() {
    if !xvfb() {
        assert!(
            !std::env::var("CI").is_ok_and(|v| v == "true"),
            "CI=true and xvfb-run is not installed (.ci/run installs it)"
        );
        println!("SKIPPED native_viewer_draws_the_sea_and_beach_ball: xvfb-run is not installed");
        return;
    }
    let (img, j) = shoot(&["rough-sea", "--frames", "60"], "sea");
    assert_eq!(j["kind"], "sea");
    let panel = j["panel_px"].as_f64().unwrap();
    // The beach ball: on screen, and its pixels are its stripes' colours, not the sea's.
    let (bx, by) = xy(&j["ball"]);
    let r = j["ball_radius_px"].as_f64().unwrap();
    assert!(
        in_scene((bx, by), panel) && r > 10.0,
        "ball at {bx}, {by}, r {r}"
    );
    let mut striped = 0;
    for k in 0..16 {
        let a = k as f64 / 16.0 * std::f64::consts::TAU;
        let p = img.pixel(
            (bx + 0.6 * r * a.cos()) as usize,
            (by + 0.6 * r * a.sin()) as usize,
        );
        if !sea_blue(p) && !near(p, BACKGROUND, 8) {
            striped += 1;
        }
    }
    assert!(
        striped >= 12,
        "{striped} of 16 points on the ball are not the ball"
    );
    // The sea: the surface points the viewer projected (those on screen, off the ball) are
    // sea-blue where they are not hidden behind a nearer crest, which is blue too.
    let pts = j["surface_points"].as_array().unwrap();
    let (mut seen, mut blue) = (0, 0);
    for p in pts {
        let (x, y) = xy(p);
        if !in_scene((x, y), panel) || ((x - bx).powi(2) + (y - by).powi(2)).sqrt() < r + 4.0 {
            continue;
        }
        seen += 1;
        if sea_blue(img.pixel(x as usize, y as usize)) {
            blue += 1;
        }
    }
    assert!(seen > 100, "only {seen} surface points on screen");
    assert!(
        blue as f64 >= 0.95 * seen as f64,
        "sea-blue at {blue} of {seen} surface points"
    );
}

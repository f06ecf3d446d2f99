//! `deforma run --render gif|mp4` and the flags' checks: an animated GIF on the run's clock,
//! MP4 through ffmpeg (or a clear message naming it when it is missing), and bad `--render`,
//! `--size`, `--camera` values refused with exit status 2 before anything runs.

mod common;

use std::path::PathBuf;
use std::process::{Command, Output};

use common::temp_path as out_dir;

fn deforma(args: &[&str], dir: Option<&PathBuf>) -> Output {
    let mut c = common::command();
    c.args(args);
    if let Some(d) = dir {
        c.arg("--out").arg(d);
    }
    c.output().expect("deforma runs")
}

#[test]
fn gif_keeps_the_runs_clock() {
    let dir = out_dir("gif");
    let out = deforma(
        &[
            "run",
            "goal",
            "--duration",
            "0.5",
            "--render",
            "gif",
            "--size",
            "320x180",
        ],
        Some(&dir),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let file = std::fs::File::open(dir.join("run.gif")).expect("run.gif");
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut dec = opts.read_info(file).expect("a GIF");
    assert_eq!((dec.width(), dec.height()), (320, 180));
    let (mut frames, mut total) = (0, 0u32);
    while let Some(f) = dec.read_next_frame().expect("frames decode") {
        assert!(
            f.delay >= 2,
            "delay {} cs would be slowed down by viewers",
            f.delay
        );
        frames += 1;
        total += f.delay as u32;
    }
    // 60 frames/s over 0.5 s is 31 frames; a GIF keeps every 2nd (≤ 50 frames/s), each shown
    // until the next: 16 kept frames end at frame 32, 32 / 60 s = 53 cs.
    assert!((2..=16).contains(&frames), "{frames} frames");
    assert_eq!(total, 53);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn mp4_needs_ffmpeg_and_says_so() {
    // With no ffmpeg on PATH: exit 1, a message naming it and how to install it, nothing written.
    let dir = out_dir("mp4-missing");
    let empty = out_dir("empty-path");
    std::fs::create_dir_all(&empty).unwrap();
    let out = common::command()
        .args([
            "run",
            "goal",
            "--duration",
            "0.1",
            "--render",
            "mp4",
            "--out",
        ])
        .arg(&dir)
        .env("PATH", &empty)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("ffmpeg") && err.contains("apt-get install ffmpeg"),
        "{err}"
    );
    assert!(
        !dir.exists() || std::fs::read_dir(&dir).unwrap().next().is_none(),
        "nothing is written"
    );
    let _ = std::fs::remove_dir_all(&empty);

    // With ffmpeg: a real MP4.
    let have = Command::new("ffmpeg")
        .arg("-version")
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    if !common::need(have, "ffmpeg (to encode a real MP4)") {
        return;
    }
    let out = deforma(
        &[
            "run",
            "goal",
            "--duration",
            "0.2",
            "--render",
            "mp4",
            "--size",
            "321x181",
        ],
        Some(&dir),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mp4 = std::fs::read(dir.join("run.mp4")).expect("run.mp4");
    assert_eq!(&mp4[4..8], b"ftyp", "an MP4 file");
    let probe = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-count_frames",
            "-select_streams",
            "v:0",
            "-show_entries",
        ])
        .args(["stream=nb_read_frames,width,height", "-of", "csv=p=0"])
        .arg(dir.join("run.mp4"))
        .output();
    if let Ok(p) = probe {
        if p.status.success() {
            // Odd sizes are padded to even ones for H.264; 0.2 s at 60 frames/s is 13 frames.
            assert_eq!(String::from_utf8_lossy(&p.stdout).trim(), "322,182,13");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_picture_flags_exit_2_with_a_clear_message() {
    let dir = out_dir("bad-flags");
    let cases: &[(&[&str], &str)] = &[
        (&["run", "goal", "--render", "jpeg"], "jpeg"),
        (
            &["run", "goal", "--render", "png", "--size", "640"],
            "--size 640",
        ),
        (
            &["run", "goal", "--render", "png", "--size", "0x360"],
            "16..=4096",
        ),
        (
            &["run", "goal", "--render", "png", "--camera", "30,20"],
            "AZIMUTH,ELEVATION,DISTANCE",
        ),
        (
            &["run", "goal", "--render", "png", "--camera", "30,20,-5"],
            "distance must be > 0",
        ),
        (
            &["run", "goal", "--render", "png", "--camera", "30,95,100"],
            "elevation",
        ),
        (&["run", "goal", "--export", "obj"], "obj"),
    ];
    for (args, want) in cases {
        let out = deforma(args, Some(&dir));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    // Pictures need somewhere to go.
    for (args, want) in [
        (
            &["run", "goal", "--render", "gif"][..],
            "--render gif needs --out",
        ),
        (
            &["run", "goal", "--export", "gltf"][..],
            "--export gltf needs --out",
        ),
    ] {
        let out = deforma(args, None);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    assert!(!dir.exists(), "nothing is written");
}

/// A PNG's RGB pixels.
fn png_rgb(path: &std::path::Path) -> Vec<u8> {
    let bytes = std::fs::read(path).unwrap();
    let mut r = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; r.output_buffer_size().unwrap()];
    let info = r.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    buf
}

#[test]
fn gif_frames_are_the_png_frames_in_256_colours() {
    // The same run as PNG frames and as a GIF (20 frames/s: every frame kept). Each GIF frame
    // after the first holds only what changed, unchanged pixels transparent: composed in turn
    // they must give back the PNG frames, up to the palette's rounding.
    let (png_dir, gif_dir) = (out_dir("gif-vs-png-p"), out_dir("gif-vs-png-g"));
    for (fmt, dir) in [("png", &png_dir), ("gif", &gif_dir)] {
        let out = deforma(
            &[
                "run",
                "goal",
                "--duration",
                "1",
                "--fps",
                "20",
                "--size",
                "320x180",
                "--render",
                fmt,
            ],
            Some(dir),
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts
        .read_info(std::fs::File::open(gif_dir.join("run.gif")).unwrap())
        .unwrap();
    let (w, h) = (320usize, 180usize);
    let mut canvas = vec![0u8; w * h * 3];
    let mut k = 0;
    while let Some(f) = dec.read_next_frame().unwrap() {
        let (fw, fh) = (f.width as usize, f.height as usize);
        if k > 0 {
            assert!(
                fw * fh < w * h,
                "frame {k} is not a delta frame ({fw}x{fh})"
            );
        }
        for y in 0..fh {
            for x in 0..fw {
                let s = (y * fw + x) * 4;
                if f.buffer[s + 3] > 0 {
                    let d = ((f.top as usize + y) * w + f.left as usize + x) * 3;
                    canvas[d..d + 3].copy_from_slice(&f.buffer[s..s + 3]);
                }
            }
        }
        let want = png_rgb(&png_dir.join(format!("render/frame_{k:05}.png")));
        let err: f64 = canvas
            .iter()
            .zip(&want)
            .map(|(a, b)| (*a as f64 - *b as f64).abs())
            .sum::<f64>()
            / want.len() as f64;
        // 255 colours for a picture of a few hundred: mean error of a few levels per channel.
        assert!(err < 4.0, "frame {k}: mean error {err:.2} levels");
        k += 1;
    }
    assert_eq!(k, 21, "t = 0, 0.05, ..., 1 s");
    let _ = std::fs::remove_dir_all(&png_dir);
    let _ = std::fs::remove_dir_all(&gif_dir);
}

//! Headless pictures of a run: a small CPU rasterizer (no GPU, no window, no GL) draws each
//! output frame, which goes to PNG files, an animated GIF, or an MP4 through `ffmpeg`.
//!
//! What is drawn ([`scene`], from a [`Frame`]): the net's live springs as lines coloured by their
//! load (the library's `SpringLaw::load`: pale blue-grey at rest, yellow at half the break
//! force, red about to break; broken springs are gone), pinned
//! particles as orange dots, the ball as a shaded beach ball whose segments turn with its body
//! frame, the sea as water (a sky gradient, its Fresnel reflection, the sun's highlight and foam where
//! the surface gathers: [`water`]), and a caption with the time and the key figures.
//! Pictures are drawn at twice the size and averaged down (2 × 2 supersampling), which
//! anti-aliases lines and edges alike (pictures over 2560 × 1440 are drawn at their size).
//! [`FrameSink`] is the `--render` output: it draws each output frame and encodes it.

pub mod camera;
pub mod encode;
pub mod font;
pub mod paint;
pub mod raster;
pub mod scene;
pub mod water;

use std::io::{BufWriter, Write as _};
use std::path::PathBuf;

use clap::ValueEnum;
use deforma::scene::{Scene, SceneKind};
use deforma::Frame;

use camera::{Camera, Orbit};
use encode::{GifBuilder, Mp4Pipe};
use paint::Painter;
use raster::{Canvas, Image};

use crate::error::Failure;
use crate::output::{Entry, FrameInput, FrameOutput, OutputSet, Wrote};

/// Supersampling factor per axis, for pictures up to [`SUPERSAMPLE_MAX_PIXELS`].
pub const SUPERSAMPLE: usize = 2;

/// Bigger pictures than this (2560 × 1440) are drawn at their own size, without
/// supersampling, to bound memory (16 bytes a canvas pixel).
pub const SUPERSAMPLE_MAX_PIXELS: usize = 2560 * 1440;

/// The fastest frame rate a GIF is shown at: most viewers slow delays under 2 centiseconds
/// down to 10, so at higher `--fps` a GIF keeps every k-th frame.
pub const GIF_MAX_FPS: f64 = 50.0;

/// `--render`: what pictures to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// `DIR/render/frame_00000.png`, one per output frame.
    Png,
    /// `DIR/run.gif`, an animated GIF.
    Gif,
    /// `DIR/run.mp4`, H.264 through the system's `ffmpeg`.
    Mp4,
}

/// Parses `--size WxH`.
pub fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let bad = || {
        format!("--size {s}: expected WIDTHxHEIGHT in pixels, each 16..=4096, e.g. --size 640x360")
    };
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: usize = w.trim().parse().map_err(|_| bad())?;
    let h: usize = h.trim().parse().map_err(|_| bad())?;
    if !(16..=4096).contains(&w) || !(16..=4096).contains(&h) {
        return Err(bad());
    }
    Ok((w, h))
}

/// The camera used when `--camera` is not given.
pub fn default_orbit(scene: &Scene, aspect: f64) -> Orbit {
    match scene.kind() {
        SceneKind::Goal => goal_orbit(scene, aspect),
        SceneKind::Sea => match deforma::sea::SeaSim::new(scene) {
            // The viewer's rule: along the crests at the ball, 40° above it, 20 radii away
            // (a spectrum sea lower and farther); the pictures then follow the ball.
            Ok(sim) => {
                let o = deforma::view::sea_orbit(&sim);
                Orbit {
                    azimuth: o.azimuth,
                    elevation: o.elevation,
                    distance: o.distance,
                    target: o.target,
                }
            }
            // A scene the run will refuse anyway: any view.
            Err(_) => Orbit {
                azimuth: 30.0,
                elevation: 30.0,
                distance: 0.6 * sea_size(scene)[0].max(sea_size(scene)[1]),
                target: [0.0; 3],
            },
        },
    }
}

use deforma::view::{GOAL_AZIMUTH, GOAL_ELEVATION};

/// A goal net's camera for pictures of `aspect` = width / height: from behind the goal (the
/// net between the camera and the ball, so the ball never hides the springs' load colours or
/// the first tears; `ball.distance` > 0 puts the ball on the +z side), at the nearest distance
/// where the net at rest and the ball's start fit with an 8 % margin. The viewer's rule
/// (`crates/deforma-viewer/src/camera.rs`).
fn goal_orbit(scene: &Scene, aspect: f64) -> Orbit {
    let points = deforma::view::goal_points(scene);
    let (h, margin) = (360usize, 0.08);
    let w = ((h as f64 * aspect).round() as usize).max(1);
    let orbit = |distance| Orbit {
        azimuth: GOAL_AZIMUTH,
        elevation: GOAL_ELEVATION,
        distance,
        target: [0.0; 3],
    };
    let fits = |distance| {
        let cam = camera::Camera::new(&orbit(distance), w, h);
        points.iter().all(|&p| {
            cam.project(p).is_some_and(|q| {
                (q.x - 0.5 * w as f64).abs() <= (1.0 - margin) * 0.5 * w as f64
                    && (q.y - 0.5 * h as f64).abs() <= (1.0 - margin) * 0.5 * h as f64
            })
        })
    };
    orbit(deforma::view::framing_distance(&points, fits))
}

/// The size of a sea scene's height map.
fn sea_size(scene: &Scene) -> [f64; 2] {
    let s = scene.sea.as_ref().map(|s| s.size).unwrap_or([0.0; 2]);
    if s[0] > 0.0 && s[1] > 0.0 {
        s
    } else {
        [1000.0, 1000.0]
    }
}

/// Everything `deforma run` needs to draw frames.
#[derive(Debug, Clone)]
pub struct RenderOptions {
    /// Output format.
    pub format: Format,
    /// Image size, pixels.
    pub size: (usize, usize),
    /// The camera.
    pub orbit: Orbit,
    /// Output frames per second of the run.
    pub fps: f64,
    /// Whether the camera's target follows the ball from frame to frame (a sea's default view,
    /// which starts on the ball).
    pub follow_ball: bool,
}

enum Encoder {
    /// PNG files into the staged `render/` (`dir`; `shown` for messages).
    Png {
        dir: PathBuf,
        shown: PathBuf,
    },
    Gif {
        gif: GifBuilder,
        stride: u64,
        shown_cs: u64,
    },
    Mp4(Box<Mp4Pipe>),
}

impl Format {
    /// The entry of the output folder the pictures make.
    pub fn entry(self) -> Entry {
        match self {
            Format::Png => Entry::Frames {
                name: "render",
                ext: "png",
            },
            Format::Gif => Entry::file("run.gif"),
            Format::Mp4 => Entry::file("run.mp4"),
        }
    }
}

/// Receives the simulation at each output frame and turns it into pictures, written into the
/// run's staged output folder as they come.
pub struct FrameSink {
    opts: RenderOptions,
    scene_name: String,
    painter: Painter,
    encoder: Encoder,
    frame: u64,
    /// Supersampling factor of this sink's canvas.
    ss: usize,
}

impl FrameSink {
    /// Ready to draw a run of `scene` into `out`; for MP4 this starts `ffmpeg` (and fails if it
    /// is missing).
    pub fn new(opts: RenderOptions, scene: &Scene, out: &OutputSet) -> Result<FrameSink, Failure> {
        let (w, h) = opts.size;
        let encoder = match opts.format {
            Format::Png => Encoder::Png {
                dir: out.path("render"),
                shown: out.shown("render"),
            },
            Format::Gif => Encoder::Gif {
                gif: GifBuilder::new(w, h, out.scratch("gif-frames"), out.shown("run.gif"))?,
                stride: (opts.fps / GIF_MAX_FPS).ceil().max(1.0) as u64,
                shown_cs: 0,
            },
            Format::Mp4 => Encoder::Mp4(Box::new(Mp4Pipe::start(
                w,
                h,
                opts.fps,
                out.path("run.mp4"),
                out.shown("run.mp4"),
            )?)),
        };
        let ss = if w * h <= SUPERSAMPLE_MAX_PIXELS {
            SUPERSAMPLE
        } else {
            1
        };
        let (cw, ch) = (w * ss, h * ss);
        Ok(FrameSink {
            painter: Painter {
                cam: Camera::new(&opts.orbit, cw, ch),
                canvas: Canvas::new(cw, ch),
                ambient: 0.32,
            },
            scene_name: scene.name.clone(),
            opts,
            encoder,
            frame: 0,
            ss,
        })
    }

    /// Line width on the canvas, pixels: about 1.2 output pixels at 360 rows, more for bigger
    /// pictures.
    fn line_width(&self) -> f32 {
        (self.opts.size.1 as f32 / 300.0).max(1.0) * self.ss as f32
    }

    /// The picture of `frame`, with `caption_lines` in its top-left corner.
    pub fn draw(&mut self, frame: &Frame<'_>, caption_lines: &[String]) -> Image {
        if let (true, Some(b)) = (self.opts.follow_ball, &frame.ball) {
            let orbit = Orbit {
                target: b.centre,
                ..self.opts.orbit
            };
            let (cw, ch) = (self.opts.size.0 * self.ss, self.opts.size.1 * self.ss);
            self.painter.cam = Camera::new(&orbit, cw, ch);
        }
        let lw = self.line_width();
        scene::draw(&mut self.painter, frame, lw);
        let mut img = self.painter.canvas.downsample(self.ss);
        caption(&mut img, caption_lines);
        img
    }

    fn emit(&mut self, img: Image) -> Result<(), Failure> {
        let k = self.frame;
        self.frame += 1;
        match &mut self.encoder {
            Encoder::Png { dir, shown } => {
                let name = format!("frame_{k:05}.png");
                let write = || -> Result<(), String> {
                    let file = std::fs::File::create(dir.join(&name)).map_err(|e| e.to_string())?;
                    let mut w = BufWriter::with_capacity(64 * 1024, file);
                    encode::write_png(&img, &mut w).map_err(|e| match e {
                        png::EncodingError::IoError(e) => e.to_string(),
                        e => format!("PNG encoding failed: {e}"),
                    })?;
                    w.flush().map_err(|e| e.to_string())
                };
                write().map_err(|e| {
                    Failure::Runtime(format!("cannot write {}: {e}", shown.join(&name).display()))
                })?;
            }
            Encoder::Gif {
                gif,
                stride,
                shown_cs,
            } => {
                if k.is_multiple_of(*stride) {
                    // Each kept frame lasts until the next kept one, rounded so that the total
                    // stays on the run's clock.
                    let end = ((k + *stride) as f64 / self.opts.fps * 100.0).round() as u64;
                    let delay = end.saturating_sub(*shown_cs).clamp(1, u16::MAX as u64);
                    *shown_cs += delay;
                    gif.push(&img, delay as u16)?;
                }
            }
            Encoder::Mp4(pipe) => pipe.push(&img)?,
        }
        Ok(())
    }

    /// Completes the pictures in the run's outputs; returns a line saying what they are.
    pub fn add_to(self, out: &mut OutputSet) -> Result<String, Failure> {
        let (w, h) = self.opts.size;
        Ok(match self.encoder {
            Encoder::Png { .. } => {
                let n = self.frame;
                format!(
                    "render/frame_00000.png .. frame_{:05}.png ({n} frames, {w}x{h})",
                    n.saturating_sub(1)
                )
            }
            Encoder::Gif { gif, .. } => {
                let n = gif.len();
                gif.finish(out.create("run.gif")?)?;
                let size = std::fs::metadata(out.path("run.gif"))
                    .map_err(|e| out.write_error("run.gif", e))?
                    .len();
                format!("run.gif ({n} frames, {w}x{h}, {} KiB)", size.div_ceil(1024))
            }
            Encoder::Mp4(pipe) => {
                let size = pipe.finish()?;
                format!(
                    "run.mp4 ({} frames, {w}x{h}, {} KiB)",
                    self.frame,
                    size.div_ceil(1024)
                )
            }
        })
    }
}

impl FrameOutput for FrameSink {
    fn frame(&mut self, input: &FrameInput<'_>) -> Result<(), Failure> {
        let lines = scene::caption_lines(&self.scene_name, input.frame, input.sim);
        let img = self.draw(input.frame, &lines);
        self.emit(img)
    }

    fn finish(self: Box<Self>, out: &mut OutputSet) -> Result<Option<Wrote>, Failure> {
        self.add_to(out).map(|line| Some(Wrote::Line(line)))
    }
}

/// Draws caption lines in the top-left corner on a translucent dark band.
pub fn caption(img: &mut Image, lines: &[String]) {
    let scale = (img.height / 300).max(1);
    let pad = 3 * scale;
    let line_h = (font::GLYPH_H + 3) * scale;
    let width = lines
        .iter()
        .map(|l| font::text_width(l, scale))
        .max()
        .unwrap_or(0);
    img.shade_rect(
        0,
        0,
        width + 2 * pad,
        lines.len() * line_h + 2 * pad - 3 * scale,
        [8, 10, 16],
        0.6,
    );
    for (k, l) in lines.iter().enumerate() {
        font::draw_text(img, pad, pad + k * line_h, scale, l, [235, 238, 245]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_bad_ones_are_refused() {
        assert_eq!(parse_size("640x360"), Ok((640, 360)));
        for s in ["640", "0x10", "10x5000", "axb", "640x"] {
            assert!(parse_size(s).is_err(), "{s}");
        }
    }
}

#[cfg(test)]
mod camera_tests {
    use super::*;

    #[test]
    fn the_default_goal_camera_shows_the_impact_through_the_net() {
        // From behind the goal, the net stands between the eye and the ball's start (so the
        // ball does not hide the load colours and the first tears), and the whole net at rest
        // and the ball's start are in the picture, at 16:9 and at 4:3.
        let scene = Scene::builtin("goal").unwrap();
        for aspect in [16.0 / 9.0, 4.0 / 3.0] {
            let o = default_orbit(&scene, aspect);
            let eye = o.eye();
            let d = scene.ball_or_default().distance;
            assert!(eye[2] < 0.0 && d > 0.0, "the eye behind the net: {eye:?}");
            let (w, h) = (((360.0 * aspect) as usize), 360);
            let cam = camera::Camera::new(&o, w, h);
            let n = scene.net_or_default();
            let (hx, hy) = (
                (n.nodes[0] - 1) as f64 * n.spacing[0] / 2.0,
                (n.nodes[1] - 1) as f64 * n.spacing[1] / 2.0,
            );
            for p in [
                [-hx, -hy, 0.0],
                [hx, hy, 0.0],
                [hx, -hy, 0.0],
                [0.0, 0.0, d],
            ] {
                let q = cam.project(p).expect("in front of the camera");
                assert!(
                    q.x > 0.0 && q.x < w as f64 && q.y > 0.0 && q.y < h as f64,
                    "{p:?}"
                );
            }
            // Near enough to fill the picture: the net spans over half its width.
            let l = cam.project([-hx, 0.0, 0.0]).unwrap().x;
            let r = cam.project([hx, 0.0, 0.0]).unwrap().x;
            assert!((r - l).abs() > 0.5 * w as f64, "{l} .. {r} of {w}");
        }
    }
}

//! The output formats of `deforma run --out`: their flags ([`OutputArgs`]) and their
//! registration ([`outputs`]), the one list the run loop feeds every output frame to. Each
//! format is a [`FrameOutput`] in a file of its own: `series.csv` ([`series`]), OBJ frames
//! ([`obj`]), the glTF scene ([`gltf`]) and the pictures (`crate::render`).
//!
//! Adding a format: write it as a [`FrameOutput`] in its own file (under `export/`, with its
//! `pub mod` line here), add its flag to [`OutputArgs`] (with its `--out` check in
//! [`OutputArgs::check`]) and push it in [`outputs`].

pub mod gltf;
pub mod obj;
pub mod series;

use clap::Args;
use deforma::scene::Scene;
use deforma::Simulation;

use crate::error::Failure;
use crate::output::{Entry, FrameOutput, OutputSet};
use crate::render::camera::Orbit;
use crate::render::{self, FrameSink, RenderOptions};

use gltf::{GltfRecorder, NetLook, NetStyle};
use obj::{FrameFormat, ObjFrames};
use series::Series;

/// The flags of `deforma run` that ask for output formats (each needs `--out DIR`).
#[derive(Args, Debug, Clone)]
pub struct OutputArgs {
    /// With --out: also write one file per output frame, DIR/frames/frame_00000.obj ...
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub frames: Option<FrameFormat>,
    /// Draw the run into --out, headless: PNG frames (render/frame_00000.png ...), an animated
    /// GIF (run.gif), or an MP4 (run.mp4, needs the ffmpeg program).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub render: Option<render::Format>,
    /// Picture size for --render, WIDTHxHEIGHT pixels.
    #[arg(long, value_name = "WxH", value_parser = render::parse_size, default_value = "640x360")]
    pub size: (usize, usize),
    /// Camera for --render: `AZIMUTH,ELEVATION,DISTANCE[,TX,TY,TZ]` (degrees around +y from +z,
    /// degrees above the ground, units from the target; the target defaults to the origin).
    /// Without it each scene kind has its own view.
    #[arg(long, value_name = "A,E,D", value_parser = Orbit::parse, allow_hyphen_values = true)]
    pub camera: Option<Orbit>,
    /// Write the whole run as an animated binary glTF 2.0 file into --out (scene.glb). Each
    /// output frame holds the net's shape (tubes or lines, see --gltf-net) with its springs'
    /// load colours, torn springs gone, and the ball's position and rotation; the sea's shape
    /// and normals come at most 30 times a second (every k-th frame). The file also holds the
    /// pictures' camera, named `view`, and a sun light (KHR_lights_punctual).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub export: Option<Export>,
    /// With --export gltf: how the net's springs are drawn. `tubes` (the default): each spring
    /// a thin three-sided tube, which every glTF client renders (Blender included); `lines`:
    /// each spring a line, a third of the file, which Blender does not render.
    #[arg(long = "gltf-net", value_enum, value_name = "STYLE")]
    pub gltf_net: Option<NetStyle>,
    /// With --export gltf: the net's tubes' radius, units (default: a tenth of the net's
    /// smaller rest spacing: 2 for the report's net).
    #[arg(
        long = "gltf-tube-radius",
        value_name = "R",
        allow_hyphen_values = true
    )]
    pub gltf_tube_radius: Option<f64>,
}

/// `--export`: animated scene files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Export {
    /// `DIR/scene.glb`: binary glTF 2.0 with the run as an animation.
    Gltf,
}

impl OutputArgs {
    /// Checks that every format asked for has a directory to go to (`out`: whether `--out` was
    /// given).
    pub fn check(&self, out: bool) -> Result<(), Failure> {
        if !out {
            if let Some(f) = self.render {
                let f = format!("{f:?}").to_lowercase();
                return Err(Failure::Input(format!(
                    "--render {f} needs --out DIR to write the pictures into"
                )));
            }
            if self.export.is_some() {
                return Err(Failure::Input(
                    "--export gltf needs --out DIR to write scene.glb into".into(),
                ));
            }
            if self.frames.is_some() {
                return Err(Failure::Input(
                    "--frames obj: needs --out DIR (the frames go to DIR/frames/frame_00000.obj ...)"
                        .to_string(),
                ));
            }
        }
        if self.export != Some(Export::Gltf) {
            for (given, flag) in [
                (self.gltf_net.is_some(), "--gltf-net"),
                (self.gltf_tube_radius.is_some(), "--gltf-tube-radius"),
            ] {
                if given {
                    return Err(Failure::Input(format!(
                        "{flag} sets how --export gltf draws the net: give it with --export gltf"
                    )));
                }
            }
        }
        if let Some(r) = self.gltf_tube_radius {
            if self.gltf_net == Some(NetStyle::Lines) {
                return Err(Failure::Input(
                    "--gltf-tube-radius sets the tubes of --gltf-net tubes, not lines".into(),
                ));
            }
            if !(r.is_finite() && r > 0.0) {
                return Err(Failure::Input(format!(
                    "--gltf-tube-radius {r}: the tubes' radius must be a finite number above 0 (units)"
                )));
            }
        }
        Ok(())
    }

    /// The camera of the pictures (and of the glTF's camera node).
    pub fn orbit(&self, scene: &Scene) -> Orbit {
        self.camera
            .unwrap_or_else(|| render::default_orbit(scene, self.aspect()))
    }

    /// How --export gltf draws the net.
    pub fn net_look(&self) -> NetLook {
        NetLook {
            style: self.gltf_net.unwrap_or_default(),
            radius: self.gltf_tube_radius,
        }
    }

    /// The width / height of the pictures.
    pub fn aspect(&self) -> f64 {
        self.size.0 as f64 / self.size.1 as f64
    }
}

/// The entries of the output folder a run with these flags writes: `summary.json` and
/// `series.csv` always, then each format's.
pub fn entries(args: &OutputArgs) -> Vec<Entry> {
    let mut e = vec![Entry::file("summary.json"), Entry::file("series.csv")];
    if let Some(format) = args.render {
        e.push(format.entry());
    }
    if args.export == Some(Export::Gltf) {
        e.push(GltfRecorder::entry());
    }
    if let Some(FrameFormat::Obj) = args.frames {
        e.push(ObjFrames::ENTRY);
    }
    e
}

/// Refuses, before the run, what an output cannot represent: a `scene.glb` of `frames` frames
/// past the format's 4 GiB.
pub fn check(args: &OutputArgs, sim: &Simulation, fps: f64, frames: u64) -> Result<(), Failure> {
    if args.export == Some(Export::Gltf) {
        gltf::check_size(&sim.frame(), fps, frames, args.net_look())?;
    }
    Ok(())
}

/// The outputs of a run of `scene` into `out` at `fps` frames a second, from `sim` at its
/// start: `series.csv` always, then each format asked for (for MP4 this starts ffmpeg). The run
/// feeds them every output frame in this order, and they finish their files in this order.
pub fn outputs(
    args: &OutputArgs,
    out: &OutputSet,
    scene: &Scene,
    sim: &Simulation,
    fps: f64,
) -> Result<Vec<Box<dyn FrameOutput>>, Failure> {
    let mut outputs: Vec<Box<dyn FrameOutput>> = vec![Box::new(Series::new(sim, out)?)];
    if let Some(format) = args.render {
        let opts = RenderOptions {
            format,
            size: args.size,
            orbit: args.orbit(scene),
            fps,
            // A sea's default view starts on the ball and keeps it in view; a given camera
            // (and a goal net's) stays put.
            follow_ball: args.camera.is_none() && scene.kind() == deforma::scene::SceneKind::Sea,
        };
        outputs.push(Box::new(FrameSink::new(opts, scene, out)?));
    }
    if args.export == Some(Export::Gltf) {
        let mut g = GltfRecorder::new(&sim.frame(), &scene.name, fps, args.net_look(), out)?;
        g.set_camera(&args.orbit(scene), args.aspect());
        outputs.push(Box::new(g));
    }
    if let Some(FrameFormat::Obj) = args.frames {
        outputs.push(Box::new(ObjFrames::new(out)));
    }
    Ok(outputs)
}

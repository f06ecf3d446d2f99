//! `--export gltf`: the whole run as one binary glTF 2.0 file (`scene.glb`), written by hand:
//! a 12-byte header, a JSON chunk and a BIN chunk, each padded to 4 bytes.
//!
//! How the animation is stored:
//! - The net is, by default (`--gltf-net tubes`), a `TRIANGLES` mesh with a thin three-sided
//!   tube per spring of the start ([`tube_vertices`]: six vertices, six triangles; radius
//!   `--gltf-tube-radius`, default [`default_tube_radius`]), which every client renders; or
//!   (`--gltf-net lines`) a `LINES` mesh with two vertices per spring, which Blender does not
//!   render. A spring has its own copy of each end, so a broken one can vanish: from the frame
//!   it breaks all its vertices sit at its first particle (zero area or length, drawn as
//!   nothing). `COLOR_0` holds each spring's load colour (the pictures' ramp) and moves with
//!   the shape. Its moving vertices are morph targets: the base shape is frame 0, target
//!   `k − 1` holds frame k's positions and colours minus frame 0's, and a `weights` animation
//!   with `STEP` interpolation sets target `k − 1` to 1 (all others 0) from time k / fps on.
//! - The sea is a `TRIANGLES` mesh animated the same way (positions and normals as morph
//!   targets, a still `COLOR_0` of water). To keep files small its grid is thinned to at most
//!   [`SEA_MAX_SEGMENTS`] segments a side (rows and columns spread evenly over the height map,
//!   the edges kept), and its shapes are kept at most [`SEA_MAX_FPS`] times a second (every
//!   k-th output frame, with their own times); the ball keeps every frame.
//! - The weights tracks are sparse accessors (zeros but for the ones), so a file grows linearly
//!   with the frame count.
//! - The ball is a node holding a beach-ball sphere mesh (segment colours as `COLOR_0`), with a
//!   `translation` and a `rotation` animation, `LINEAR` between frames.
//! - A camera node `view` (its camera named `view` too) holds the pictures' camera (`--camera`
//!   or the scene kind's default), and a node `sun` a directional light
//!   (`KHR_lights_punctual`) from the pictures' sun.
//!
//! `asset.extras` records the scene name, the frame count and the frame rate.
//!
//! Memory does not grow with the run: each frame's shapes (as morph-target deltas, with their
//! bounds), times and ball poses go to working files of the run's temporary folder as they come
//! ([`Spool`]); [`glb`] assembles the file from them at the end, the JSON streamed too. A run
//! whose file would pass the format's 4 GiB (its lengths are 32-bit) is refused before it starts
//! ([`check_size`]).

mod glb;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

use deforma::sim::NetFrame;
use deforma::waves::HeightMap;
use deforma::Frame;

use crate::error::Failure;
use crate::output::{Entry, FrameInput, FrameOutput, OutputSet, Wrote};
use crate::render::camera::{Camera, Orbit};

/// The sea's exported grid has at most this many segments along each side.
pub const SEA_MAX_SEGMENTS: usize = 32;

/// The sea's exported shapes come at most this many times a second (every k-th output frame).
pub const SEA_MAX_FPS: f64 = 30.0;

/// The sea's colour (`COLOR_0` of every vertex; the material is white, so the two multiply to it).
pub const SEA_COLOUR: [f32; 3] = [0.05, 0.30, 0.45];

/// The largest GLB file: its header's total length is a 32-bit number.
pub const MAX_GLB_BYTES: u64 = u32::MAX as u64;

/// A working file that grows as the run goes and is read back once at the end.
pub struct Spool {
    w: BufWriter<File>,
    path: PathBuf,
    len: u64,
}

impl Spool {
    fn new(path: PathBuf) -> std::io::Result<Spool> {
        Ok(Spool {
            w: BufWriter::with_capacity(64 * 1024, File::create(&path)?),
            path,
            len: 0,
        })
    }

    fn push(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        self.len += bytes.len() as u64;
        self.w.write_all(bytes)
    }

    fn f32s(&mut self, v: &[f32]) -> std::io::Result<()> {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        self.push(&bytes)
    }

    fn vec3s(&mut self, v: &[[f32; 3]]) -> std::io::Result<()> {
        let bytes: Vec<u8> = v
            .iter()
            .flat_map(|p| p.iter().flat_map(|x| x.to_le_bytes()))
            .collect();
        self.push(&bytes)
    }

    /// Flushes it and opens it to read from the start.
    fn reader(&mut self) -> std::io::Result<std::io::BufReader<File>> {
        self.w.flush()?;
        Ok(std::io::BufReader::with_capacity(
            64 * 1024,
            File::open(&self.path)?,
        ))
    }
}

/// What a moving mesh has recorded: its first shape in memory, the rest in working files.
#[derive(Default)]
struct Track {
    /// Frame 0's positions: the base shape.
    base: Vec<[f32; 3]>,
    /// Frame 0's values of each of the mesh's other morphed attributes ([`MovingMesh::morphed`]).
    base_extra: Vec<Vec<[f32; 3]>>,
    /// Frames kept.
    kept: usize,
    /// Frames offered (every `stride`-th is kept).
    offered: usize,
    /// The first and the last kept frame's time.
    first_time: f32,
    last_time: f32,
    /// Each kept frame's time (f32).
    times: Option<Spool>,
    /// Each target (kept frame after the first): its position deltas, then the deltas of each
    /// other morphed attribute in [`MovingMesh::morphed`]'s order.
    targets: Option<Spool>,
    /// Each target's position-delta bounds: min x, y, z, max x, y, z (f32).
    bounds: Option<Spool>,
}

/// A mesh whose vertices move: its index list, its mode, and what it has recorded.
struct MovingMesh {
    name: &'static str,
    /// Where its vertices come from.
    shape: Shape,
    mode: u32,
    indices: Vec<u32>,
    /// The attributes besides `POSITION` that move with it, each a VEC3 per vertex in the base
    /// shape and in every morph target: `NORMAL` (the sea's lit surface), `COLOR_0` (the net's
    /// load colours).
    morphed: &'static [&'static str],
    /// A `COLOR_0` the same in every vertex and frame (the sea's water), for clients that show
    /// vertex colours (Blender's Workbench) as well as those that show the material's.
    still_colour: Option<[f32; 3]>,
    colour: [f32; 4],
    double_sided: bool,
    /// Every `stride`-th frame offered is kept.
    stride: usize,
    track: Track,
}

impl MovingMesh {
    /// Whether the frame being offered is kept (every `stride`-th).
    fn keeps_next(&mut self) -> bool {
        let keep = self.track.offered.is_multiple_of(self.stride);
        self.track.offered += 1;
        keep
    }

    /// Frames this mesh keeps of a run of `frames` output frames.
    fn kept_of(&self, frames: u64) -> u64 {
        frames.div_ceil(self.stride as u64)
    }

    /// Its vertices.
    fn vertices(&self) -> usize {
        match &self.shape {
            Shape::Net(s, style) => style.vertices_per_spring() * s.len(),
            Shape::Sea(p) => p.len(),
        }
    }
}

/// How `--export gltf` draws the net's springs (`--gltf-net`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum NetStyle {
    /// Each spring a thin three-sided tube (`TRIANGLES`): renders in every glTF client
    /// (Blender's Workbench, Eevee and Cycles, three.js, game engines). Six vertices a spring.
    #[default]
    Tubes,
    /// Each spring a line (`LINES`): the smallest file, drawn by three.js and most viewers but
    /// not rendered by Blender (it keeps lines as loose edges). Two vertices a spring.
    Lines,
}

impl NetStyle {
    /// Vertices of one spring.
    pub fn vertices_per_spring(self) -> usize {
        match self {
            NetStyle::Tubes => 2 * TUBE_SIDES,
            NetStyle::Lines => 2,
        }
    }

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            NetStyle::Tubes => "tubes",
            NetStyle::Lines => "lines",
        }
    }
}

/// Sides of a spring's tube (a triangular prism: the fewest that look round from every side).
pub const TUBE_SIDES: usize = 3;

/// How the net is exported: its style and, for tubes, their radius in scene units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NetLook {
    /// Tubes or lines.
    pub style: NetStyle,
    /// The tubes' radius (units); `None`: [`default_tube_radius`] of the net.
    pub radius: Option<f64>,
}

/// The tubes' radius when `--gltf-tube-radius` is not given: a tenth of the net's smaller rest
/// spacing (2 units for the report's 40 × 20 spacing), thin beside the springs' length and a
/// pixel or two wide in a picture that frames the net.
pub fn default_tube_radius(spacing: [f64; 2]) -> f64 {
    0.1 * spacing[0].min(spacing[1])
}

/// The vertices of a [`MovingMesh`].
enum Shape {
    /// The net: each start spring as (family, i, j, particle a, particle b), drawn as `style`
    /// with tubes of `radius`.
    Net(Vec<(usize, usize, usize, usize, usize)>, NetShape),
    /// The sea: the height-map points kept, as indices of the map.
    Sea(Vec<usize>),
}

/// How a net's springs become vertices.
#[derive(Debug, Clone, Copy)]
struct NetShape {
    style: NetStyle,
    radius: f64,
}

impl NetShape {
    fn vertices_per_spring(self) -> usize {
        self.style.vertices_per_spring()
    }
}

/// The ball's track: its first pose in memory, every pose in working files.
struct BallTrack {
    radius: f64,
    first: Option<([f32; 3], [f32; 4])>,
    /// The last rotation, [w, x, y, z] (each is kept in the hemisphere of the one before).
    last_rotation: Option<[f32; 4]>,
    translation: Spool,
    /// glTF order: x, y, z, w.
    rotation: Spool,
}

/// Gathers a run, one frame at a time, into working files, and writes it as GLB at the end.
pub struct GltfRecorder {
    scene_name: String,
    fps: f64,
    /// Frames recorded.
    frames: usize,
    first_time: f32,
    last_time: f32,
    /// Every frame's time (f32).
    times: Spool,
    meshes: Vec<MovingMesh>,
    ball: Option<BallTrack>,
    /// A camera node: the pictures' camera (eye, rotation as glTF x, y, z, w) and aspect ratio.
    camera: Option<([f64; 3], [f64; 4], f64)>,
    /// Where the working files go.
    out: OutSpools,
}

/// Where a recorder's working files go, and how its errors read.
struct OutSpools {
    scratch: PathBuf,
    /// `--out DIR/scene.glb`, for messages.
    shown: PathBuf,
    /// The staged `scene.glb`.
    file: PathBuf,
}

impl OutSpools {
    fn spool(&self, name: &str) -> Result<Spool, Failure> {
        Spool::new(self.scratch.join(format!("gltf-{name}"))).map_err(|e| self.fail(e))
    }

    fn fail(&self, e: impl std::fmt::Display) -> Failure {
        Failure::Runtime(format!(
            "cannot write {} (its data, kept in a temporary folder beside it until the end): {e}",
            self.shown.display()
        ))
    }
}

/// The rotation (glTF order x, y, z, w) of a node whose −z looks along `forward` with `up` up
/// and `right` to the right (a glTF camera's convention).
fn look_rotation(right: [f64; 3], up: [f64; 3], forward: [f64; 3]) -> [f64; 4] {
    // Columns of the rotation matrix: the node's x, y and z axes in the world.
    let (x, y, z) = (right, up, [-forward[0], -forward[1], -forward[2]]);
    let (m00, m11, m22) = (x[0], y[1], z[2]);
    let tr = m00 + m11 + m22;
    let q = if tr > 0.0 {
        let s = 0.5 / (tr + 1.0).sqrt();
        [
            (y[2] - z[1]) * s,
            (z[0] - x[2]) * s,
            (x[1] - y[0]) * s,
            0.25 / s,
        ]
    } else if m00 > m11 && m00 > m22 {
        let s = 2.0 * (1.0 + m00 - m11 - m22).sqrt();
        [
            0.25 * s,
            (y[0] + x[1]) / s,
            (z[0] + x[2]) / s,
            (y[2] - z[1]) / s,
        ]
    } else if m11 > m22 {
        let s = 2.0 * (1.0 + m11 - m00 - m22).sqrt();
        [
            (y[0] + x[1]) / s,
            0.25 * s,
            (z[1] + y[2]) / s,
            (z[0] - x[2]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + m22 - m00 - m11).sqrt();
        [
            (z[0] + x[2]) / s,
            (z[1] + y[2]) / s,
            0.25 * s,
            (x[1] - y[0]) / s,
        ]
    };
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.map(|v| v / n)
}

/// `n` indices spread evenly over `0..len`, both ends included (all of them if `len ≤ n`).
fn thin(len: usize, max_segments: usize) -> Vec<usize> {
    if len <= max_segments + 1 {
        return (0..len).collect();
    }
    (0..=max_segments)
        .map(|k| ((k * (len - 1)) as f64 / max_segments as f64).round() as usize)
        .collect()
}

fn f3(p: [f64; 3]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p[2] as f32]
}

/// The net's mesh: a tube (or a line) for each spring of the start.
fn net_mesh(frame: &NetFrame<'_>, look: NetLook) -> MovingMesh {
    let net = frame.net;
    let mut springs = Vec::new();
    for (f, fam) in net.families.iter().enumerate() {
        for j in 0..net.ny {
            for i in 0..net.nx {
                if fam.is_alive(i, j) {
                    let b =
                        (j as isize + fam.dj) as usize * net.nx + (i as isize + fam.di) as usize;
                    springs.push((f, i, j, j * net.nx + i, b));
                }
            }
        }
    }
    let shape = NetShape {
        style: look.style,
        radius: look
            .radius
            .unwrap_or_else(|| default_tube_radius(net.spacing)),
    };
    let (mode, indices) = match look.style {
        NetStyle::Lines => (1, (0..2 * springs.len() as u32).collect()),
        NetStyle::Tubes => {
            // Vertices 6 s .. 6 s + 2 are the ring at the spring's first end, 6 s + 3 .. 6 s + 5
            // the ring at its second; each side is a quad of two triangles.
            let n = TUBE_SIDES as u32;
            let mut idx = Vec::with_capacity(springs.len() * 6 * TUBE_SIDES);
            for s in 0..springs.len() as u32 {
                let (a, b) = (2 * n * s, 2 * n * s + n);
                for k in 0..n {
                    let k1 = (k + 1) % n;
                    idx.extend_from_slice(&[a + k, a + k1, b + k1, a + k, b + k1, b + k]);
                }
            }
            (4, idx)
        }
    };
    MovingMesh {
        name: "net",
        shape: Shape::Net(springs, shape),
        mode,
        indices,
        morphed: &["COLOR_0"],
        still_colour: None,
        colour: [1.0, 1.0, 1.0, 1.0],
        double_sided: false,
        stride: 1,
        track: Track::default(),
    }
}

/// A unit vector across `d` (not parallel to it): `d × ẑ` for a spring off the z axis (the
/// net's rest plane is z = 0, so its springs start across z), else `d × x̂`.
fn across(d: [f64; 3]) -> [f64; 3] {
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let u = if l > 0.0 && (d[0] * d[0] + d[1] * d[1]) > 1e-6 * l * l {
        [d[1], -d[0], 0.0]
    } else {
        [0.0, d[2], -d[1]]
    };
    let n = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
    if n > 0.0 {
        u.map(|v| v / n)
    } else {
        [1.0, 0.0, 0.0]
    }
}

/// The six vertices of the tube of radius `r` from `a` to `b`: a ring of three about each end,
/// at angles 0, 120° and 240° around the axis. A zero-length spring gives six copies of `a`.
pub fn tube_vertices(a: [f64; 3], b: [f64; 3], r: f64) -> [[f64; 3]; 2 * TUBE_SIDES] {
    let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    if l == 0.0 {
        return [a; 2 * TUBE_SIDES];
    }
    let e = d.map(|v| v / l);
    let u = across(d);
    let w = crate::render::camera::cross(e, u);
    let mut out = [[0.0; 3]; 2 * TUBE_SIDES];
    for k in 0..TUBE_SIDES {
        let t = k as f64 * std::f64::consts::TAU / TUBE_SIDES as f64;
        let (c, s) = (t.cos() * r, t.sin() * r);
        let off = [
            c * u[0] + s * w[0],
            c * u[1] + s * w[1],
            c * u[2] + s * w[2],
        ];
        out[k] = [a[0] + off[0], a[1] + off[1], a[2] + off[2]];
        out[TUBE_SIDES + k] = [b[0] + off[0], b[1] + off[1], b[2] + off[2]];
    }
    out
}

/// The sea's mesh: `map`'s grid thinned to at most [`SEA_MAX_SEGMENTS`] segments a side, its
/// shapes kept at most [`SEA_MAX_FPS`] times a second of a run at `fps`.
fn sea_mesh(map: &HeightMap, fps: f64) -> MovingMesh {
    let (ix, iz) = (
        thin(map.nx, SEA_MAX_SEGMENTS),
        thin(map.nz, SEA_MAX_SEGMENTS),
    );
    let mut sea_points = Vec::with_capacity(ix.len() * iz.len());
    for &k in &iz {
        for &i in &ix {
            sea_points.push(k * map.nx + i);
        }
    }
    let w = ix.len() as u32;
    let mut indices = Vec::new();
    for k in 0..iz.len() as u32 - 1 {
        for i in 0..w - 1 {
            let p = k * w + i;
            // Counter-clockwise seen from above (+y), so the faces point up.
            indices.extend_from_slice(&[p, p + w, p + 1, p + 1, p + w, p + w + 1]);
        }
    }
    MovingMesh {
        name: "sea",
        shape: Shape::Sea(sea_points),
        mode: 4,
        indices,
        morphed: &["NORMAL"],
        still_colour: Some(SEA_COLOUR),
        colour: [1.0, 1.0, 1.0, 1.0],
        double_sided: true,
        stride: (fps / SEA_MAX_FPS).ceil().max(1.0) as usize,
        track: Track::default(),
    }
}

/// The meshes of a run whose first frame is `first`: the net's (drawn as `look` says) and the
/// sea's, whichever it has.
fn meshes(first: &Frame<'_>, fps: f64, look: NetLook) -> Vec<MovingMesh> {
    let mut meshes = Vec::new();
    if let Some(net) = &first.net {
        meshes.push(net_mesh(net, look));
    }
    if let Some(map) = first.sea {
        meshes.push(sea_mesh(map, fps));
    }
    meshes
}

/// Refuses (exit 2, before the run) a run whose `scene.glb` a GLB file cannot hold: `frames`
/// output frames at `fps` from the first frame `first`. The binary chunk's size is exact; the
/// JSON's is bounded above (1 KiB a morph target, 64 KiB besides).
pub fn check_size(first: &Frame<'_>, fps: f64, frames: u64, look: NetLook) -> Result<(), Failure> {
    let meshes = meshes(first, fps, look);
    let mut bin = 0u64;
    let mut json = 64 * 1024u64;
    let mut shared_times = false;
    for m in &meshes {
        let (n, mf) = (m.vertices() as u64, m.kept_of(frames));
        let per = 12 * n * (1 + m.morphed.len() as u64);
        bin += per + 4 * m.indices.len() as u64;
        if m.still_colour.is_some() {
            bin += 12 * n;
        }
        let targets = mf.saturating_sub(1);
        bin = bin.saturating_add(targets.saturating_mul(per));
        json = json.saturating_add(targets.saturating_mul(1024));
        if mf > 1 {
            if mf == frames {
                shared_times = true;
            } else {
                bin += 4 * mf;
            }
            bin += 8 * targets;
        }
    }
    if let Some(b) = &first.ball {
        bin += 3 * 12 * glb::ball_mesh(b.radius).0.len() as u64;
        if frames > 1 {
            bin = bin.saturating_add(28 * frames);
            shared_times = true;
        }
    }
    if shared_times {
        bin = bin.saturating_add(4 * frames);
    }
    let total = 28u64.saturating_add(bin).saturating_add(json);
    if total > MAX_GLB_BYTES {
        let what = meshes
            .iter()
            .map(|m| format!("{} {} vertices", m.name, m.vertices()))
            .collect::<Vec<_>>()
            .join(", ");
        return Err(Failure::Input(format!(
            "--export gltf: this run's scene.glb would take about {:.2} GiB ({frames} frames; {what}), \
             past the {} bytes (4 GiB) a binary glTF file can hold (its lengths are 32-bit numbers); \
             make the run shorter (--duration, --steps), lower --fps, export a smaller net, \
             or draw the net with --gltf-net lines (a third of the tubes' size)",
            total as f64 / (1u64 << 30) as f64,
            MAX_GLB_BYTES
        )));
    }
    Ok(())
}

/// The net's vertices in a frame (each start spring's tube or line; a broken spring's all at its
/// first particle: nothing to draw) and their colours (the pictures' load colours, a broken
/// spring's the rest colour).
fn net_shape(
    net: &NetFrame<'_>,
    springs: &[(usize, usize, usize, usize, usize)],
    shape: NetShape,
) -> (Vec<[f32; 3]>, Vec<Vec<[f32; 3]>>) {
    let per = shape.vertices_per_spring();
    let law = net.net.law();
    let mut verts = Vec::with_capacity(per * springs.len());
    let mut colours = Vec::with_capacity(per * springs.len());
    for &(f, i, j, a, b) in springs {
        let fam = &net.net.families[f];
        let alive = fam.is_alive(i, j);
        let (pa, pb) = (net.position(a), net.position(b));
        let load = if alive {
            let d = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
            law.load(
                deforma::net::spring::length(d),
                fam.rest_length,
                net.net.break_force,
            )
        } else {
            0.0
        };
        let c = crate::render::paint::tension_colour(load);
        match (shape.style, alive) {
            (NetStyle::Lines, _) => {
                verts.push(f3(pa));
                verts.push(f3(if alive { pb } else { pa }));
            }
            (NetStyle::Tubes, true) => {
                verts.extend(tube_vertices(pa, pb, shape.radius).iter().map(|&p| f3(p)));
            }
            (NetStyle::Tubes, false) => verts.extend(std::iter::repeat_n(f3(pa), per)),
        }
        colours.extend(std::iter::repeat_n(c, per));
    }
    (verts, vec![colours])
}

impl GltfRecorder {
    /// A recorder for a run into `out`, from its first frame: a mesh for the net and one for the
    /// sea (thinned to at most [`SEA_MAX_SEGMENTS`] segments a side), whichever the frame has,
    /// and a track for its ball.
    pub fn new(
        first: &Frame<'_>,
        scene_name: &str,
        fps: f64,
        look: NetLook,
        out: &OutputSet,
    ) -> Result<GltfRecorder, Failure> {
        let spools = OutSpools {
            scratch: out.scratch(""),
            shown: out.shown("scene.glb"),
            file: out.path("scene.glb"),
        };
        let mut meshes = meshes(first, fps, look);
        for (k, m) in meshes.iter_mut().enumerate() {
            m.track.times = Some(spools.spool(&format!("{k}-times"))?);
            m.track.targets = Some(spools.spool(&format!("{k}-targets"))?);
            m.track.bounds = Some(spools.spool(&format!("{k}-bounds"))?);
        }
        let ball = match first.ball {
            Some(b) => Some(BallTrack {
                radius: b.radius,
                first: None,
                last_rotation: None,
                translation: spools.spool("ball-translation")?,
                rotation: spools.spool("ball-rotation")?,
            }),
            None => None,
        };
        Ok(GltfRecorder {
            scene_name: scene_name.to_string(),
            fps,
            frames: 0,
            first_time: 0.0,
            last_time: 0.0,
            times: spools.spool("times")?,
            meshes,
            ball,
            camera: None,
            out: spools,
        })
    }

    /// The entry of the output folder it writes.
    pub fn entry() -> Entry {
        Entry::file("scene.glb")
    }

    /// Records a frame: the net, the sea and the ball as they are in it.
    pub fn record(&mut self, frame: &Frame<'_>) -> Result<(), Failure> {
        self.record_frame(frame).map_err(|e| self.out.fail(e))
    }

    fn record_frame(&mut self, frame: &Frame<'_>) -> std::io::Result<()> {
        let t = frame.time as f32;
        if self.frames == 0 {
            self.first_time = t;
        }
        self.last_time = t;
        self.frames += 1;
        self.times.f32s(&[t])?;
        for m in &mut self.meshes {
            if !m.keeps_next() {
                continue;
            }
            let (positions, extra) = match (&m.shape, &frame.net, frame.sea) {
                (Shape::Net(springs, shape), Some(net), _) => net_shape(net, springs, *shape),
                (Shape::Sea(pts), _, Some(map)) => (
                    pts.iter().map(|&p| f3(map.position(p))).collect(),
                    vec![pts
                        .iter()
                        .map(|&p| f3([map.normal[0][p], map.normal[1][p], map.normal[2][p]]))
                        .collect::<Vec<_>>()],
                ),
                _ => continue,
            };
            let tr = &mut m.track;
            if tr.kept == 0 {
                tr.first_time = t;
            }
            tr.last_time = t;
            if let Some(s) = tr.times.as_mut() {
                s.f32s(&[t])?;
            }
            let delta = |now: &[[f32; 3]], base: &[[f32; 3]]| -> Vec<[f32; 3]> {
                now.iter()
                    .zip(base)
                    .map(|(p, q)| [p[0] - q[0], p[1] - q[1], p[2] - q[2]])
                    .collect()
            };
            if tr.kept == 0 {
                tr.base = positions;
                tr.base_extra = extra;
            } else {
                let d = delta(&positions, &tr.base);
                let (lo, hi) = glb::bounds(&d);
                if let Some(s) = tr.bounds.as_mut() {
                    s.f32s(&lo)?;
                    s.f32s(&hi)?;
                }
                if let Some(s) = tr.targets.as_mut() {
                    s.vec3s(&d)?;
                    for (now, base) in extra.iter().zip(&tr.base_extra) {
                        s.vec3s(&delta(now, base))?;
                    }
                }
            }
            tr.kept += 1;
        }
        if let (Some(track), Some(b)) = (&mut self.ball, &frame.ball) {
            let c = f3(b.centre);
            track.translation.vec3s(&[c])?;
            // Keep consecutive quaternions in one hemisphere, so interpolation takes the short way.
            let mut q = b.rotation.map(|v| v as f32);
            if let Some(prev) = &track.last_rotation {
                if q.iter().zip(prev).map(|(a, b)| a * b).sum::<f32>() < 0.0 {
                    q = q.map(|v| -v);
                }
            }
            track.last_rotation = Some(q);
            // glTF quaternions are (x, y, z, w); ours are [w, x, y, z].
            track.rotation.f32s(&[q[1], q[2], q[3], q[0]])?;
            if track.first.is_none() {
                track.first = Some((c, q));
            }
        }
        Ok(())
    }

    /// Adds a camera node with the pictures' camera (the same orbit and field of view) for a
    /// picture of `aspect` = width / height.
    pub fn set_camera(&mut self, orbit: &Orbit, aspect: f64) {
        let cam = Camera::new(orbit, 100, 100);
        self.camera = Some((
            cam.eye,
            look_rotation(cam.right, cam.up, cam.forward),
            aspect,
        ));
    }

    /// Frames recorded.
    pub fn frames(&self) -> usize {
        self.frames
    }
}

impl FrameOutput for GltfRecorder {
    fn frame(&mut self, input: &FrameInput<'_>) -> Result<(), Failure> {
        self.record(input.frame)
    }

    fn finish(mut self: Box<Self>, _: &mut OutputSet) -> Result<Option<Wrote>, Failure> {
        let size = glb::write(&mut self)?;
        let net = self.meshes.iter().find_map(|m| match &m.shape {
            Shape::Net(_, shape) => Some(format!(", the net as {}", shape.style.name())),
            Shape::Sea(_) => None,
        });
        let line = format!(
            "scene.glb ({} frames{}, {} KiB)",
            self.frames(),
            net.unwrap_or_default(),
            size.div_ceil(1024)
        );
        Ok(Some(Wrote::Line(line)))
    }
}

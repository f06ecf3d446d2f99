//! Assembles `scene.glb` from a [`GltfRecorder`]'s working files, by hand: a 12-byte header, a
//! JSON chunk and a BIN chunk, each padded to 4 bytes.
//!
//! The file is laid out as one list of buffer views and accessors ([`Layout`]), in the order
//! the meshes, their morph targets, their weights tracks and the ball's tracks take; the views of
//! the frames (the morph targets, the times, the ball's poses) name regions of the working files
//! rather than hold bytes. The JSON is written with the lists that grow with the run (the
//! accessors, the buffer views, each mesh's targets and weights) streamed into their places,
//! then the BIN chunk is copied from the working files: memory holds the first frame's shapes
//! and the lists' few entries per mesh, whatever the run's length.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};

use serde_json::{json, Value};

use super::{f3, GltfRecorder, MAX_GLB_BYTES};
use crate::error::Failure;
use crate::render::camera::FOV_Y_DEG;
use crate::render::paint::{BALL_CAP, BALL_SEGMENTS};

const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The componentwise bounds of a list of points (zeros for none), as an accessor's min / max.
pub fn bounds(v: &[[f32; 3]]) -> ([f32; 3], [f32; 3]) {
    if v.is_empty() {
        return ([0.0; 3], [0.0; 3]);
    }
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for p in v {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    (lo, hi)
}

fn vec3_bytes(v: &[[f32; 3]]) -> Vec<u8> {
    v.iter()
        .flat_map(|p| p.iter().flat_map(|x| x.to_le_bytes()))
        .collect()
}

/// A working file of the recorder.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum SpoolId {
    Times,
    MeshTimes(usize),
    Targets(usize),
    BallTranslation,
    BallRotation,
}

/// Where a buffer view's bytes come from.
enum Bytes {
    Inline(Vec<u8>),
    /// The next `len` bytes of a working file (each is read front to back, once).
    Spool(SpoolId, u64),
    /// A one-hot weights track's sparse indices, for a mesh of `mf` kept frames.
    SparseIndices(usize),
    /// `n` f32 ones.
    Ones(usize),
}

impl Bytes {
    fn len(&self) -> u64 {
        match self {
            Bytes::Inline(b) => b.len() as u64,
            Bytes::Spool(_, n) => *n,
            Bytes::SparseIndices(mf) => 4 * (*mf as u64 - 1),
            Bytes::Ones(n) => 4 * *n as u64,
        }
    }
}

/// An accessor's min / max.
enum Bounds {
    None,
    Fixed(Vec<f32>, Vec<f32>),
    /// The next 6 floats of a mesh's bounds file.
    FromSpool(usize),
}

/// An accessor, of the buffer view just before it (a sparse one: of the two before it).
enum Acc {
    Float {
        count: usize,
        ty: &'static str,
        bounds: Bounds,
    },
    U32 {
        count: usize,
        max: u32,
    },
    Sparse {
        count: usize,
        nonzero: usize,
    },
}

enum Item {
    View(Bytes, Option<u32>),
    Acc(Acc),
    /// A mesh's `count` morph targets of `n` vertices: for each, a view of its position deltas
    /// and its accessor (bounds from the file), then the same (without bounds) for each of its
    /// other morphed attributes, `morphed`.
    Targets {
        mesh: usize,
        count: usize,
        n: usize,
        morphed: &'static [&'static str],
    },
}

/// The file's buffer views and accessors in order, counted as they are added.
#[derive(Default)]
struct Layout {
    items: Vec<Item>,
    views: usize,
    accessors: usize,
}

impl Layout {
    fn view(&mut self, bytes: Bytes, target: Option<u32>) -> usize {
        self.items.push(Item::View(bytes, target));
        self.views += 1;
        self.views - 1
    }

    fn acc(&mut self, acc: Acc) -> usize {
        self.items.push(Item::Acc(acc));
        self.accessors += 1;
        self.accessors - 1
    }

    fn float(
        &mut self,
        bytes: Bytes,
        target: Option<u32>,
        count: usize,
        ty: &'static str,
        bounds: Bounds,
    ) -> usize {
        self.view(bytes, target);
        self.acc(Acc::Float { count, ty, bounds })
    }

    fn vec3(&mut self, v: &[[f32; 3]], with_bounds: bool, target: Option<u32>) -> usize {
        let b = if with_bounds {
            let (lo, hi) = bounds(v);
            Bounds::Fixed(lo.to_vec(), hi.to_vec())
        } else {
            Bounds::None
        };
        self.float(Bytes::Inline(vec3_bytes(v)), target, v.len(), "VEC3", b)
    }

    /// Adds a mesh's targets; returns the first one's position accessor.
    fn targets(
        &mut self,
        mesh: usize,
        count: usize,
        n: usize,
        morphed: &'static [&'static str],
    ) -> usize {
        let first = self.accessors;
        self.items.push(Item::Targets {
            mesh,
            count,
            n,
            morphed,
        });
        let per = 1 + morphed.len();
        self.views += per * count;
        self.accessors += per * count;
        first
    }

    /// Every view and accessor in order, the targets spelled out.
    fn walk(&self, f: &mut dyn FnMut(Elem<'_>) -> std::io::Result<()>) -> std::io::Result<()> {
        for item in &self.items {
            match item {
                Item::View(b, t) => f(Elem::View(b, *t))?,
                Item::Acc(a) => f(Elem::Acc(a))?,
                &Item::Targets {
                    mesh,
                    count,
                    n,
                    morphed,
                } => {
                    let len = 12 * n as u64;
                    let pos = Acc::Float {
                        count: n,
                        ty: "VEC3",
                        bounds: Bounds::FromSpool(mesh),
                    };
                    let nor = Acc::Float {
                        count: n,
                        ty: "VEC3",
                        bounds: Bounds::None,
                    };
                    let view = Bytes::Spool(SpoolId::Targets(mesh), len);
                    for _ in 0..count {
                        f(Elem::View(&view, Some(ARRAY_BUFFER)))?;
                        f(Elem::Acc(&pos))?;
                        for _ in morphed {
                            f(Elem::View(&view, Some(ARRAY_BUFFER)))?;
                            f(Elem::Acc(&nor))?;
                        }
                    }
                }
            }
        }
        Ok(())
    }

    /// The BIN chunk's length (before its padding).
    fn bin_len(&self) -> u64 {
        let mut len = 0u64;
        let _ = self.walk(&mut |e| {
            if let Elem::View(b, _) = e {
                len = len.next_multiple_of(4) + b.len();
            }
            Ok(())
        });
        len
    }
}

enum Elem<'a> {
    View(&'a Bytes, Option<u32>),
    Acc(&'a Acc),
}

/// Part of the JSON that is streamed into its place.
enum Stream {
    Accessors,
    Views,
    /// A mesh's targets: `count` of them from accessor `first`, each with `POSITION` and the
    /// attributes `morphed`.
    Targets {
        first: usize,
        count: usize,
        morphed: &'static [&'static str],
    },
    /// A mesh's initial weights: `count` zeros.
    Weights(usize),
}

/// The recorder's working files, open to read.
struct Readers {
    times: BufReader<File>,
    mesh_times: Vec<BufReader<File>>,
    targets: Vec<BufReader<File>>,
    bounds: Vec<BufReader<File>>,
    ball: Option<(BufReader<File>, BufReader<File>)>,
}

impl Readers {
    fn of(&mut self, id: SpoolId) -> &mut BufReader<File> {
        match id {
            SpoolId::Times => &mut self.times,
            SpoolId::MeshTimes(m) => &mut self.mesh_times[m],
            SpoolId::Targets(m) => &mut self.targets[m],
            SpoolId::BallTranslation => &mut self.ball.as_mut().expect("a ball track").0,
            SpoolId::BallRotation => &mut self.ball.as_mut().expect("a ball track").1,
        }
    }
}

fn read_f32s(r: &mut impl Read, n: usize) -> std::io::Result<Vec<f32>> {
    let mut b = vec![0u8; 4 * n];
    r.read_exact(&mut b)?;
    Ok(b.chunks_exact(4)
        .map(|c| f32::from_le_bytes(c.try_into().expect("4 bytes")))
        .collect())
}

fn missing(what: &str) -> std::io::Error {
    std::io::Error::other(format!("the recorder's {what} file is missing"))
}

/// Writes the recorder's run as `scene.glb` into the staged output folder; returns its size.
pub fn write(r: &mut GltfRecorder) -> Result<u64, Failure> {
    let frames = r.frames;
    let mut g = Layout::default();
    let mut nodes = Vec::new();
    let mut meshes = Vec::new();
    let mut materials = Vec::new();
    let mut channels = Vec::new();
    let mut samplers = Vec::new();
    let mut streams: Vec<(String, Stream)> = Vec::new();
    let nonce = format!(
        "\u{1}deforma-stream-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    );
    let stream = |s: Stream, streams: &mut Vec<(String, Stream)>| -> Value {
        let key = format!("{nonce}-{}", streams.len());
        streams.push((key.clone(), s));
        Value::String(key)
    };
    // The frames' times, made when a track first uses them (none for a single frame, nor
    // when only the thinned sea is animated).
    let mut time_acc: Option<usize> = None;
    let (t_lo, t_hi) = (r.first_time, r.last_time);
    let mut all_times = |g: &mut Layout| -> usize {
        *time_acc.get_or_insert_with(|| {
            g.float(
                Bytes::Spool(SpoolId::Times, 4 * frames as u64),
                None,
                frames,
                "SCALAR",
                Bounds::Fixed(vec![t_lo], vec![t_hi]),
            )
        })
    };
    for (mi, m) in r.meshes.iter().enumerate() {
        let tr = &m.track;
        if tr.kept == 0 {
            continue;
        }
        let base = &tr.base;
        let n = base.len();
        let mf = tr.kept;
        let mut attributes = serde_json::Map::new();
        attributes.insert(
            "POSITION".into(),
            json!(g.vec3(base, true, Some(ARRAY_BUFFER))),
        );
        for (name, values) in m.morphed.iter().zip(&tr.base_extra) {
            attributes.insert(
                (*name).into(),
                json!(g.vec3(values, false, Some(ARRAY_BUFFER))),
            );
        }
        if let Some(c) = m.still_colour {
            attributes.insert(
                "COLOR_0".into(),
                json!(g.vec3(&vec![c; n], false, Some(ARRAY_BUFFER))),
            );
        }
        let idx_bytes: Vec<u8> = m.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let max_i = m.indices.iter().copied().max().unwrap_or(0);
        g.view(Bytes::Inline(idx_bytes), Some(ELEMENT_ARRAY_BUFFER));
        let indices = g.acc(Acc::U32 {
            count: m.indices.len(),
            max: max_i,
        });
        let first_target = g.targets(mi, mf - 1, n, m.morphed);
        materials.push(json!({
            "name": m.name,
            "pbrMetallicRoughness": {"baseColorFactor": m.colour, "metallicFactor": 0.0, "roughnessFactor": 0.6},
            "doubleSided": m.double_sided,
        }));
        let mut prim = json!({"attributes": attributes, "indices": indices, "mode": m.mode, "material": materials.len() - 1});
        let mut mesh = json!({"name": m.name, "primitives": []});
        if mf > 1 {
            prim["targets"] = stream(
                Stream::Targets {
                    first: first_target,
                    count: mf - 1,
                    morphed: m.morphed,
                },
                &mut streams,
            );
            mesh["weights"] = stream(Stream::Weights(mf - 1), &mut streams);
        }
        mesh["primitives"] = json!([prim]);
        meshes.push(mesh);
        nodes.push(json!({"name": m.name, "mesh": meshes.len() - 1}));
        if mf > 1 {
            let input = if mf == frames {
                all_times(&mut g)
            } else {
                g.float(
                    Bytes::Spool(SpoolId::MeshTimes(mi), 4 * mf as u64),
                    None,
                    mf,
                    "SCALAR",
                    Bounds::Fixed(vec![tr.first_time], vec![tr.last_time]),
                )
            };
            // One-hot weights: at kept frame k, target k − 1 is 1 (frame 0: all 0). Stored
            // sparse (zeros but for the ones), so they grow linearly with the frames.
            g.view(Bytes::SparseIndices(mf), None);
            g.view(Bytes::Ones(mf - 1), None);
            let out = g.acc(Acc::Sparse {
                count: mf * (mf - 1),
                nonzero: mf - 1,
            });
            samplers.push(json!({"input": input, "output": out, "interpolation": "STEP"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": nodes.len() - 1, "path": "weights"}}));
        }
    }
    if let Some(ball) = &r.ball {
        let (pos, nor, col) = ball_mesh(ball.radius);
        let p = g.vec3(&pos, true, Some(ARRAY_BUFFER));
        let nn = g.vec3(&nor, false, Some(ARRAY_BUFFER));
        let c = g.vec3(&col, false, Some(ARRAY_BUFFER));
        materials.push(json!({
            "name": "ball",
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0], "metallicFactor": 0.0, "roughnessFactor": 0.4},
        }));
        meshes.push(json!({"name": "ball", "primitives": [{
            "attributes": {"POSITION": p, "NORMAL": nn, "COLOR_0": c}, "mode": 4, "material": materials.len() - 1}]}));
        let mut node = json!({"name": "ball", "mesh": meshes.len() - 1});
        if let Some((t0, r0)) = ball.first {
            node["translation"] = json!(t0);
            node["rotation"] = json!([r0[1], r0[2], r0[3], r0[0]]);
        }
        nodes.push(node);
        let ball_node = nodes.len() - 1;
        if frames > 1 {
            let t = g.float(
                Bytes::Spool(SpoolId::BallTranslation, 12 * frames as u64),
                None,
                frames,
                "VEC3",
                Bounds::None,
            );
            let rot = g.float(
                Bytes::Spool(SpoolId::BallRotation, 16 * frames as u64),
                None,
                frames,
                "VEC4",
                Bounds::None,
            );
            let input = all_times(&mut g);
            samplers.push(json!({"input": input, "output": t, "interpolation": "LINEAR"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": ball_node, "path": "translation"}}));
            samplers.push(json!({"input": input, "output": rot, "interpolation": "LINEAR"}));
            channels.push(json!({"sampler": samplers.len() - 1, "target": {"node": ball_node, "path": "rotation"}}));
        }
    }
    let mut cameras = Vec::new();
    if let Some((eye, rot, aspect)) = r.camera {
        cameras.push(json!({"name": "view", "type": "perspective", "perspective": {
            "yfov": FOV_Y_DEG.to_radians(), "aspectRatio": aspect, "znear": crate::render::camera::NEAR}}));
        nodes.push(json!({"name": "view", "camera": 0, "translation": eye, "rotation": rot}));
    }
    // The sun of the pictures (`render::paint::SUN`), as a KHR_lights_punctual directional
    // light: it shines along its node's −z.
    nodes.push(json!({"name": "sun", "rotation": sun_rotation(),
        "extensions": {"KHR_lights_punctual": {"light": 0}}}));
    let bin_len = g.bin_len();
    let accessors = stream(Stream::Accessors, &mut streams);
    let views = stream(Stream::Views, &mut streams);
    let mut root = json!({
        "asset": {"version": "2.0", "generator": concat!("deforma ", env!("CARGO_PKG_VERSION")),
                  "extras": {"scene": r.scene_name, "frames": frames, "fps": r.fps}},
        "scene": 0,
        "scenes": [{"name": r.scene_name, "nodes": (0..nodes.len()).collect::<Vec<_>>()}],
        "nodes": nodes,
        "meshes": meshes,
        "materials": materials,
        "buffers": [{"byteLength": bin_len}],
        "bufferViews": views,
        "accessors": accessors,
    });
    if !cameras.is_empty() {
        root["cameras"] = json!(cameras);
    }
    root["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    root["extensions"] = json!({"KHR_lights_punctual": {"lights": [
        {"name": "sun", "type": "directional", "color": [1.0, 1.0, 1.0], "intensity": SUN_INTENSITY}]}});
    if !channels.is_empty() {
        root["animations"] = json!([{"name": "run", "samplers": samplers, "channels": channels}]);
    }
    let skeleton = serde_json::to_string(&root).expect("glTF JSON serialises");
    // Where each streamed part goes, in the order they come.
    let mut places = Vec::new();
    for (key, s) in &streams {
        let quoted = serde_json::to_string(key).expect("a string serialises");
        let at: Vec<usize> = skeleton.match_indices(&quoted).map(|(i, _)| i).collect();
        if at.len() != 1 {
            return Err(Failure::Runtime(format!(
                "cannot write {}: the glTF JSON's placeholders were not found once each",
                r.out.shown.display()
            )));
        }
        places.push((at[0], quoted.len(), s));
    }
    places.sort_by_key(|p| p.0);
    let mut readers = open_readers(r).map_err(|e| r.out.fail(e))?;
    let shown = r.out.shown.clone();
    let out_fail = |e: &dyn std::fmt::Display| {
        Failure::Runtime(format!("cannot write {}: {e}", shown.display()))
    };
    // The JSON, to a working file (its length goes before it).
    let json_path = r.out.scratch.join("gltf-json");
    let json_len = (|| -> std::io::Result<u64> {
        let mut w = BufWriter::with_capacity(64 * 1024, File::create(&json_path)?);
        let mut at = 0;
        for &(pos, len, s) in &places {
            w.write_all(&skeleton.as_bytes()[at..pos])?;
            write_stream(&mut w, &g, s, &mut readers.bounds)?;
            at = pos + len;
        }
        w.write_all(&skeleton.as_bytes()[at..])?;
        w.flush()?;
        Ok(w.get_ref().metadata()?.len())
    })()
    .map_err(|e| r.out.fail(e))?;
    let pad = |n: u64| n.next_multiple_of(4);
    let total = 12 + 8 + pad(json_len) + 8 + pad(bin_len);
    if total > MAX_GLB_BYTES {
        return Err(Failure::Runtime(format!(
            "cannot write {}: it would be {total} bytes, past the {MAX_GLB_BYTES} (4 GiB) a binary \
             glTF file can hold",
            r.out.shown.display()
        )));
    }
    let mut write_file = || -> std::io::Result<()> {
        let file = File::create(&r.out.file)?;
        let mut w = BufWriter::with_capacity(256 * 1024, file);
        w.write_all(b"glTF")?;
        w.write_all(&2u32.to_le_bytes())?;
        w.write_all(&(total as u32).to_le_bytes())?;
        w.write_all(&(pad(json_len) as u32).to_le_bytes())?;
        w.write_all(b"JSON")?;
        let copied = std::io::copy(&mut File::open(&json_path)?, &mut w)?;
        debug_assert_eq!(copied, json_len);
        for _ in json_len..pad(json_len) {
            w.write_all(b" ")?;
        }
        w.write_all(&(pad(bin_len) as u32).to_le_bytes())?;
        w.write_all(b"BIN\0")?;
        let mut at = 0u64;
        g.walk(&mut |e| {
            let Elem::View(b, _) = e else { return Ok(()) };
            while !at.is_multiple_of(4) {
                w.write_all(&[0])?;
                at += 1;
            }
            match b {
                Bytes::Inline(v) => w.write_all(v)?,
                &Bytes::Spool(id, len) => {
                    let n = std::io::copy(&mut readers.of(id).take(len), &mut w)?;
                    if n != len {
                        return Err(std::io::Error::other(
                            "a working file is shorter than recorded",
                        ));
                    }
                }
                &Bytes::SparseIndices(mf) => {
                    for k in 1..mf {
                        w.write_all(&((k * (mf - 1) + (k - 1)) as u32).to_le_bytes())?;
                    }
                }
                &Bytes::Ones(n) => {
                    for _ in 0..n {
                        w.write_all(&1.0f32.to_le_bytes())?;
                    }
                }
            }
            at += b.len();
            Ok(())
        })?;
        for _ in bin_len..pad(bin_len) {
            w.write_all(&[0])?;
        }
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()
    };
    write_file().map_err(|e| out_fail(&e))?;
    let _ = std::fs::remove_file(&json_path);
    Ok(total)
}

/// Flushes the recorder's working files and opens each to read.
fn open_readers(r: &mut GltfRecorder) -> std::io::Result<Readers> {
    let mut mesh_times = Vec::new();
    let mut targets = Vec::new();
    let mut bounds = Vec::new();
    for m in &mut r.meshes {
        let tr = &mut m.track;
        mesh_times.push(
            tr.times
                .as_mut()
                .ok_or_else(|| missing("times"))?
                .reader()?,
        );
        targets.push(
            tr.targets
                .as_mut()
                .ok_or_else(|| missing("targets"))?
                .reader()?,
        );
        bounds.push(
            tr.bounds
                .as_mut()
                .ok_or_else(|| missing("bounds"))?
                .reader()?,
        );
    }
    let ball = match &mut r.ball {
        Some(b) => Some((b.translation.reader()?, b.rotation.reader()?)),
        None => None,
    };
    Ok(Readers {
        times: r.times.reader()?,
        mesh_times,
        targets,
        bounds,
        ball,
    })
}

/// Writes one streamed part of the JSON.
fn write_stream(
    w: &mut impl Write,
    g: &Layout,
    s: &Stream,
    bounds: &mut [BufReader<File>],
) -> std::io::Result<()> {
    let mut first = true;
    let mut item = |w: &mut dyn Write, v: &Value| -> std::io::Result<()> {
        if !first {
            w.write_all(b",")?;
        }
        first = false;
        serde_json::to_writer(w, v).map_err(std::io::Error::other)
    };
    w.write_all(b"[")?;
    match *s {
        Stream::Accessors => {
            let mut views = 0usize;
            g.walk(&mut |e| match e {
                Elem::View(..) => {
                    views += 1;
                    Ok(())
                }
                Elem::Acc(a) => {
                    let v = match a {
                        Acc::Float { count, ty, bounds: b } => {
                            let mut a = json!({"bufferView": views - 1, "componentType": FLOAT, "count": count, "type": ty});
                            let minmax = match b {
                                Bounds::None => None,
                                Bounds::Fixed(lo, hi) => Some((lo.clone(), hi.clone())),
                                &Bounds::FromSpool(m) => {
                                    let v = read_f32s(&mut bounds[m], 6)?;
                                    Some((v[..3].to_vec(), v[3..].to_vec()))
                                }
                            };
                            if let Some((lo, hi)) = minmax {
                                a["min"] = json!(lo);
                                a["max"] = json!(hi);
                            }
                            a
                        }
                        Acc::U32 { count, max } => {
                            json!({"bufferView": views - 1, "componentType": UNSIGNED_INT, "count": count,
                                   "type": "SCALAR", "min": [0], "max": [max]})
                        }
                        Acc::Sparse { count, nonzero } => {
                            json!({"componentType": FLOAT, "count": count, "type": "SCALAR",
                                "sparse": {"count": nonzero, "indices": {"bufferView": views - 2, "componentType": UNSIGNED_INT},
                                           "values": {"bufferView": views - 1}}})
                        }
                    };
                    item(w, &v)
                }
            })?;
        }
        Stream::Views => {
            let mut at = 0u64;
            g.walk(&mut |e| {
                let Elem::View(b, target) = e else {
                    return Ok(());
                };
                at = at.next_multiple_of(4);
                let mut v = json!({"buffer": 0, "byteOffset": at, "byteLength": b.len()});
                if let Some(t) = target {
                    v["target"] = json!(t);
                }
                at += b.len();
                item(w, &v)
            })?;
        }
        Stream::Targets {
            first: a0,
            count,
            morphed,
        } => {
            let per = 1 + morphed.len();
            for k in 0..count {
                let mut v = serde_json::Map::new();
                v.insert("POSITION".into(), json!(a0 + per * k));
                for (e, name) in morphed.iter().enumerate() {
                    v.insert((*name).into(), json!(a0 + per * k + 1 + e));
                }
                item(w, &Value::Object(v))?;
            }
        }
        Stream::Weights(count) => {
            for _ in 0..count {
                item(w, &json!(0.0))?;
            }
        }
    }
    w.write_all(b"]")
}

/// The sun's intensity (lux, as KHR_lights_punctual has it): a glTF viewer's usual daylight.
/// Blender's importer divides it by 683 unless told `convert_lighting_mode = "COMPAT"`, as
/// `scripts/load-gltf-blender.py` does.
pub const SUN_INTENSITY: f64 = 3.0;

/// The rotation (glTF x, y, z, w) of a node whose −z points from the sun (along −`SUN`).
fn sun_rotation() -> [f64; 4] {
    use crate::render::camera::{cross, normalize};
    let s = crate::render::paint::SUN;
    let forward = normalize([-s[0], -s[1], -s[2]]);
    let right = normalize(cross(forward, [0.0, 1.0, 0.0]));
    let up = cross(right, forward);
    super::look_rotation(right, up, forward)
}

/// Positions, normals and colours of a triangle list.
type TriangleSoup = (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[f32; 3]>);

/// The beach ball as flat-coloured segments on smooth normals: positions, normals and colours
/// of a triangle soup (the same pattern the pictures show).
pub fn ball_mesh(radius: f64) -> TriangleSoup {
    let (per, nlat) = (4usize, 12usize);
    let nlon = BALL_SEGMENTS.len() * per;
    let dir = |lon: usize, lat: usize| {
        let phi = lon as f64 / nlon as f64 * std::f64::consts::TAU;
        let theta = -std::f64::consts::FRAC_PI_2 + lat as f64 / nlat as f64 * std::f64::consts::PI;
        [
            theta.cos() * phi.cos(),
            theta.cos() * phi.sin(),
            theta.sin(),
        ]
    };
    let (mut p, mut n, mut c) = (Vec::new(), Vec::new(), Vec::new());
    for lat in 0..nlat {
        let mid = (-90.0 + (lat as f64 + 0.5) * 180.0 / nlat as f64).abs();
        for lon in 0..nlon {
            let col = if mid > 64.0 {
                BALL_CAP
            } else {
                BALL_SEGMENTS[lon / per]
            };
            let q = [
                dir(lon, lat),
                dir(lon + 1, lat),
                dir(lon + 1, lat + 1),
                dir(lon, lat + 1),
            ];
            for k in [0, 1, 2, 0, 2, 3] {
                let d = q[k];
                n.push(f3(d));
                p.push(f3([d[0] * radius, d[1] * radius, d[2] * radius]));
                c.push(col);
            }
        }
    }
    // Drop zero-area triangles (the poles' collapsed quads).
    let mut keep = (Vec::new(), Vec::new(), Vec::new());
    for t in 0..p.len() / 3 {
        let (a, b, d) = (p[3 * t], p[3 * t + 1], p[3 * t + 2]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [d[0] - a[0], d[1] - a[1], d[2] - a[2]];
        let cr = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        if cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2] > 1e-12 * (radius as f32).powi(4) {
            for k in 0..3 {
                keep.0.push(p[3 * t + k]);
                keep.1.push(n[3 * t + k]);
                keep.2.push(c[3 * t + k]);
            }
        }
    }
    keep
}

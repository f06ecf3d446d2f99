//! Turning the parts of a [`deforma::Frame`] into three-d objects: the net's springs coloured
//! by their load (the library's [`deforma::net::spring::SpringLaw::load`]) or the net as a
//! surface, its pinned nodes, the ball, the sea's height map.

use deforma::sim::{BallFrame, NetFrame};
use three_d::*;

/// Radius of a drawn spring, units.
pub const SPRING_RADIUS: f32 = 1.6;
/// Radius of a pinned-node marker, units.
pub const PIN_RADIUS: f32 = 5.0;
/// The ball's albedo.
pub const BALL_COLOUR: Srgba = Srgba::new(230, 90, 30, 255);
/// The pinned-node markers' colour.
pub const PIN_COLOUR: Srgba = Srgba::new(40, 40, 48, 255);
/// The background.
pub const BACKGROUND: [f32; 3] = [0.11, 0.13, 0.17];

/// Colour of a spring by its load ([`deforma::net::spring::SpringLaw::load`]: elastic tension
/// over the break force, 1 breaks it, negative is compression; for an unbreakable net, the
/// strain (l − L) / L over 0.5).
/// Compression is blue, rest pale grey-green, tension goes yellow then red.
pub fn strain_colour(load: f64) -> Srgba {
    let lerp = |a: [f64; 3], b: [f64; 3], t: f64| {
        let t = t.clamp(0.0, 1.0);
        [
            a[0] + (b[0] - a[0]) * t,
            a[1] + (b[1] - a[1]) * t,
            a[2] + (b[2] - a[2]) * t,
        ]
    };
    let rest = [170.0, 215.0, 190.0];
    let c = if load < 0.0 {
        lerp(rest, [60.0, 120.0, 255.0], -load * 2.0)
    } else if load < 0.5 {
        lerp(rest, [255.0, 225.0, 40.0], load * 2.0)
    } else {
        lerp(
            [255.0, 225.0, 40.0],
            [255.0, 30.0, 20.0],
            (load - 0.5) * 2.0,
        )
    };
    Srgba::new(c[0] as u8, c[1] as u8, c[2] as u8, 255)
}

/// A transformation taking the unit cylinder of three-d (x in 0..1, radius 1) onto the segment
/// a–b with radius r.
pub fn segment(a: Vec3, b: Vec3, r: f32) -> Mat4 {
    let d = b - a;
    let len = d.magnitude();
    let x = if len > 0.0 {
        d / len
    } else {
        vec3(1.0, 0.0, 0.0)
    };
    let helper = if x.y.abs() < 0.9 {
        vec3(0.0, 1.0, 0.0)
    } else {
        vec3(1.0, 0.0, 0.0)
    };
    let y = x.cross(helper).normalize();
    let z = x.cross(y);
    Mat4::from_cols(
        (x * len).extend(0.0),
        (y * r).extend(0.0),
        (z * r).extend(0.0),
        a.extend(1.0),
    )
}

fn p3(x: &deforma::Vec3s, p: usize) -> Vec3 {
    vec3(x[0][p] as f32, x[1][p] as f32, x[2][p] as f32)
}

/// The instances of a net's live springs: one cylinder each, coloured by its load (the
/// library's [`deforma::net::spring::SpringLaw::load`], through
/// [`NetFrame::for_each_spring`]).
pub fn spring_instances(net: &NetFrame) -> Instances {
    let x = net.positions;
    let mut transformations = Vec::with_capacity(net.net.live_springs());
    let mut colors = Vec::with_capacity(transformations.capacity());
    net.for_each_spring(|a, b, load| {
        transformations.push(segment(p3(x, a), p3(x, b), SPRING_RADIUS));
        colors.push(strain_colour(load));
    });
    Instances {
        transformations,
        colors: Some(colors),
        ..Default::default()
    }
}

/// The instances of the pinned-node markers.
pub fn pin_instances(net: &NetFrame) -> Instances {
    let x = net.positions;
    let transformations = (0..net.net.len())
        .filter(|&p| net.net.pinned[p])
        .map(|p| Mat4::from_translation(p3(x, p)) * Mat4::from_scale(PIN_RADIUS))
        .collect();
    Instances {
        transformations,
        ..Default::default()
    }
}

/// A ball's transformation: the unit sphere placed, turned by the ball's quaternion
/// `[w, x, y, z]`, and scaled to its radius.
pub fn ball_transform(b: &BallFrame) -> Mat4 {
    let [w, x, y, z] = b.rotation;
    let q = Quat::new(w as f32, x as f32, y as f32, z as f32);
    let c = b.centre;
    Mat4::from_translation(vec3(c[0] as f32, c[1] as f32, c[2] as f32))
        * Mat4::from(q)
        * Mat4::from_scale(b.radius as f32)
}

/// The stripes of the beach ball, around its body y axis.
const STRIPES: [Srgba; 6] = [
    Srgba::new(235, 40, 40, 255),
    Srgba::new(245, 245, 245, 255),
    Srgba::new(40, 90, 230, 255),
    Srgba::new(250, 210, 30, 255),
    Srgba::new(245, 245, 245, 255),
    Srgba::new(40, 180, 70, 255),
];

/// Longitude segments of each of the beach ball's gores.
const GORE_SEGMENTS: usize = 10;
/// The white caps' edge: |y| above this on the unit sphere.
const CAP_Y: f32 = 0.93;

/// The colour of the beach ball at a direction `p` of its body frame: six gores about the
/// body y axis (gore k spans the angles atan2(z, x) + π in [k, k + 1) × 60°), white caps
/// above |y| = `CAP_Y`.
pub fn beach_ball_colour(p: Vec3) -> Srgba {
    if p.y.abs() > CAP_Y {
        return Srgba::new(245, 245, 245, 255);
    }
    let a = p.z.atan2(p.x) + std::f32::consts::PI;
    STRIPES[((a / std::f32::consts::TAU * 6.0) as usize).min(5)]
}

/// A unit sphere painted as a beach ball ([`beach_ball_colour`]), so that its spin shows.
/// Built so that every stripe edge is an edge of the mesh: each gore and each cap is its own
/// patch of a latitude–longitude grid about the body y axis (the gores' edges are meridians,
/// the caps' edges parallels), with its own vertices, so every triangle has one colour and
/// the edges are as smooth as the silhouette (60 segments around), never the zigzag of
/// colours blended across triangles. Normals are the positions: smooth shading.
pub fn beach_ball_mesh() -> CpuMesh {
    use std::f32::consts::{PI, TAU};
    let mut positions = Vec::new();
    let mut colors = Vec::new();
    let mut indices: Vec<u32> = Vec::new();
    let cap = CAP_Y.acos();
    let around = 6 * GORE_SEGMENTS;
    // A patch from polar angle t0 to t1 (from +y) in `rows` rows, from longitude a0 to a1 in
    // `cols` columns, one colour.
    let mut patch = |t0: f32, t1: f32, rows: usize, a0: f32, a1: f32, cols: usize| {
        let base = positions.len() as u32;
        for i in 0..=rows {
            let t = t0 + (t1 - t0) * i as f32 / rows as f32;
            for j in 0..=cols {
                let a = a0 + (a1 - a0) * j as f32 / cols as f32;
                // atan2(z, x) + π = a.
                positions.push(vec3(-t.sin() * a.cos(), t.cos(), -t.sin() * a.sin()));
            }
        }
        let centre = {
            let (t, a) = (0.5 * (t0 + t1), 0.5 * (a0 + a1));
            vec3(-t.sin() * a.cos(), t.cos(), -t.sin() * a.sin())
        };
        let colour = beach_ball_colour(centre);
        colors.extend(std::iter::repeat_n(colour, (rows + 1) * (cols + 1)));
        let id = |i: usize, j: usize| base + (i * (cols + 1) + j) as u32;
        for i in 0..rows {
            for j in 0..cols {
                for tri in [
                    [id(i, j), id(i + 1, j), id(i + 1, j + 1)],
                    [id(i, j), id(i + 1, j + 1), id(i, j + 1)],
                ] {
                    let [a, b, c] = tri.map(|k| positions[k as usize]);
                    let n = (b - a).cross(c - a);
                    // No sliver at a pole, where a row is one point.
                    if n.magnitude() < 1e-9 {
                        continue;
                    }
                    // Wound counter-clockwise seen from outside.
                    if n.dot(a + b + c) > 0.0 {
                        indices.extend(tri);
                    } else {
                        indices.extend([tri[0], tri[2], tri[1]]);
                    }
                }
            }
        }
    };
    patch(0.0, cap, 4, 0.0, TAU, around);
    for k in 0..6 {
        let (a0, a1) = (k as f32 * TAU / 6.0, (k + 1) as f32 * TAU / 6.0);
        patch(cap, PI - cap, 28, a0, a1, GORE_SEGMENTS);
    }
    patch(PI - cap, PI, 4, 0.0, TAU, around);
    CpuMesh {
        normals: Some(positions.clone()),
        positions: Positions::F32(positions),
        colors: Some(colors),
        indices: Indices::U32(indices),
        ..Default::default()
    }
}

/// The sea's height map as a mesh (positions, normals, triangles), coloured as water seen
/// from `eye` ([`water_srgb`]).
pub fn sea_mesh(map: &deforma::waves::HeightMap, lo: f64, hi: f64, eye: Vec3) -> CpuMesh {
    let indices: Vec<u32> = map.triangles().flat_map(|t| t.map(|i| i as u32)).collect();
    CpuMesh {
        positions: Positions::F32(sea_positions(map)),
        normals: Some(sea_normals(map)),
        colors: Some(water_srgb(map, lo, hi, eye)),
        indices: Indices::U32(indices),
        ..Default::default()
    }
}

/// The map's displaced positions.
pub fn sea_positions(map: &deforma::waves::HeightMap) -> Vec<Vec3> {
    let p = &map.pos;
    (0..p[0].len())
        .map(|i| vec3(p[0][i] as f32, p[1][i] as f32, p[2][i] as f32))
        .collect()
}

/// The map's normals.
pub fn sea_normals(map: &deforma::waves::HeightMap) -> Vec<Vec3> {
    let n = &map.normal;
    (0..n[0].len())
        .map(|i| vec3(n[0][i] as f32, n[1][i] as f32, n[2][i] as f32))
        .collect()
}

/// The viewer's look of water, the same model as the CLI's renders
/// (`crates/deforma-cli/src/render/water.rs`): the sky ([`water::sky`]) reflected by Schlick's
/// Fresnel term (water's F₀ = 0.02) over the water's own deep colour, the sun's highlight
/// (the sun's disc in the reflected sky), and foam where the map's Jacobian
/// det ∂(x, z)/∂(x₀, z₀) falls below [`water::FOAM_START`]. Colours are sRGB values in 0..1.
pub mod water {
    use three_d::{vec3, InnerSpace, Vec3};

    /// Towards the sun (unit): the key light's direction, reversed.
    pub fn sun() -> Vec3 {
        vec3(0.4, 0.8, 0.6).normalize()
    }
    /// The sky at the zenith.
    pub const ZENITH: [f32; 3] = [0.20, 0.42, 0.78];
    /// The sky at the horizon.
    pub const HORIZON: [f32; 3] = [0.70, 0.80, 0.92];
    /// Water seen straight down.
    pub const DEEP: [f32; 3] = [0.015, 0.11, 0.20];
    /// Light scattered back near the crests.
    pub const SCATTER: [f32; 3] = [0.05, 0.36, 0.40];
    /// Foam.
    pub const FOAM: [f32; 3] = [0.93, 0.95, 0.97];
    /// Jacobian at which foam starts.
    pub const FOAM_START: f32 = 0.55;
    /// Jacobian at which the foam is whole.
    pub const FOAM_FULL: f32 = 0.15;
    /// Water's reflectance at normal incidence.
    pub const F0: f32 = 0.02;

    fn mix(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
        [
            a[0] + (b[0] - a[0]) * t,
            a[1] + (b[1] - a[1]) * t,
            a[2] + (b[2] - a[2]) * t,
        ]
    }

    /// The sky along unit direction `d` (sRGB-ish 0..1, may exceed 1 at the sun).
    pub fn sky(d: Vec3) -> [f32; 3] {
        let base = if d.y >= 0.0 {
            mix(ZENITH, HORIZON, (1.0 - d.y).powi(3))
        } else {
            mix(mix(DEEP, SCATTER, 0.3), HORIZON, 0.85 * (1.0 + d.y).powi(8))
        };
        let s = d.dot(sun()).max(0.0);
        let glow = 0.25 * s.powi(8) + 2.5 * s.powf(1200.0);
        [base[0] + glow, base[1] + 0.95 * glow, base[2] + 0.8 * glow]
    }

    /// The foam share at Jacobian `j`.
    pub fn foam(j: f32) -> f32 {
        ((FOAM_START - j) / (FOAM_START - FOAM_FULL)).clamp(0.0, 1.0)
    }

    /// Water with unit normal `n`, seen along `to_eye` (unit, towards the eye), `crest` in
    /// [0, 1] its height on the waves, `j` the Jacobian there.
    pub fn shade(n: Vec3, to_eye: Vec3, crest: f32, j: f32) -> [f32; 3] {
        let n = if n.dot(to_eye) < 0.0 { -n } else { n };
        let cos = n.dot(to_eye).clamp(0.0, 1.0);
        let fresnel = F0 + (1.0 - F0) * (1.0 - cos).powi(5);
        let r = (n * (2.0 * cos) - to_eye).normalize();
        let reflected = sky(vec3(r.x, r.y.abs(), r.z));
        let lambert = n.dot(sun()).max(0.0);
        let body = mix(DEEP, SCATTER, crest * crest * (0.4 + 0.6 * lambert));
        let mut c = mix(body, reflected, fresnel);
        let f = foam(j);
        if f > 0.0 {
            let lit = 0.55 + 0.45 * lambert;
            c = mix(c, [FOAM[0] * lit, FOAM[1] * lit, FOAM[2] * lit], f);
        }
        c
    }
}

fn to_srgba(c: [f32; 3]) -> Srgba {
    let b = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
    Srgba::new(b(c[0]), b(c[1]), b(c[2]), 255)
}

/// Vertex colours of the sea as water seen from `eye` ([`water::shade`]), `[lo, hi]` the
/// height range (the crests scatter more light).
pub fn water_srgb(map: &deforma::waves::HeightMap, lo: f64, hi: f64, eye: Vec3) -> Vec<Srgba> {
    let span = (hi - lo).max(1e-9);
    (0..map.pos[0].len())
        .map(|i| {
            let p = vec3(
                map.pos[0][i] as f32,
                map.pos[1][i] as f32,
                map.pos[2][i] as f32,
            );
            let n = vec3(
                map.normal[0][i] as f32,
                map.normal[1][i] as f32,
                map.normal[2][i] as f32,
            );
            let to_eye = (eye - p).normalize();
            let crest = ((map.pos[1][i] - lo) / span).clamp(0.0, 1.0) as f32;
            to_srgba(water::shade(n, to_eye, crest, map.jacobian[i] as f32))
        })
        .collect()
}

/// [`water_srgb`] in linear RGB, as three-d's vertex buffers hold colours.
pub fn water_colours(map: &deforma::waves::HeightMap, lo: f64, hi: f64, eye: Vec3) -> Vec<Vec4> {
    water_srgb(map, lo, hi, eye)
        .iter()
        .map(Srgba::to_linear_srgb)
        .collect()
}

/// A unit sphere coloured as the sky seen from its centre ([`water::sky`]): the dome drawn
/// behind a sea, centred on the eye.
pub fn sky_mesh() -> CpuMesh {
    let mut m = CpuMesh::sphere(48);
    let colours = match &m.positions {
        Positions::F32(p) => p
            .iter()
            .map(|v| to_srgba(water::sky(v.normalize())))
            .collect(),
        Positions::F64(p) => p
            .iter()
            .map(|v| {
                to_srgba(water::sky(
                    vec3(v.x as f32, v.y as f32, v.z as f32).normalize(),
                ))
            })
            .collect(),
    };
    m.colors = Some(colours);
    m
}

/// How the goal net is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum NetStyle {
    /// Springs up to [`AUTO_SURFACE_SPRINGS`] live springs, the surface above.
    #[default]
    Auto,
    /// Every live spring as a cylinder coloured by its load.
    Springs,
    /// The net as a cloth: the grid's cells between whole structural springs, coloured by the
    /// load of the springs at each node.
    Surface,
}

/// Above this many live springs, [`NetStyle::Auto`] draws the surface: a cylinder per spring
/// is a few dozen triangles, and a 200 × 200 net has 240 000 springs.
pub const AUTO_SURFACE_SPRINGS: usize = 20_000;

impl NetStyle {
    /// Whether a net with `live` springs is drawn as a surface.
    pub fn surface(self, live: usize) -> bool {
        match self {
            NetStyle::Auto => live > AUTO_SURFACE_SPRINGS,
            NetStyle::Springs => false,
            NetStyle::Surface => true,
        }
    }
}

/// Whether the structural spring of family `fam` (offset (di, dj) up to sign) from node
/// (i, j) to (i + di, j + dj) is whole; true when the layout has no such family (the cell is
/// then always drawn).
fn edge_whole(
    fam: Option<&deforma::net::SpringFamily>,
    i: usize,
    j: usize,
    di: usize,
    dj: usize,
) -> bool {
    match fam {
        None => true,
        // The family is stored from one end; its bit sits at that end.
        Some(f) if f.di >= 0 && f.dj >= 0 => f.is_alive(i, j),
        Some(f) => f.is_alive(i + di, j + dj),
    }
}

/// The surface's triangles: two per grid cell, each kept while its two structural edges
/// along the grid are whole (so tears open holes).
pub fn surface_indices(net: &deforma::net::Net) -> Vec<u32> {
    use deforma::net::SpringKind;
    let structural = |di: usize, dj: usize| {
        net.families.iter().find(|f| {
            f.kind == SpringKind::Structural
                && f.di.unsigned_abs() == di
                && f.dj.unsigned_abs() == dj
        })
    };
    let (h, v) = (structural(1, 0), structural(0, 1));
    let (nx, ny) = (net.nx, net.ny);
    let id = |i: usize, j: usize| (j * nx + i) as u32;
    let mut out = Vec::with_capacity(6 * nx.saturating_sub(1) * ny.saturating_sub(1));
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            // (i, j) (i+1, j) (i+1, j+1): the bottom edge and the right edge.
            if edge_whole(h, i, j, 1, 0) && edge_whole(v, i + 1, j, 0, 1) {
                out.extend([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            }
            // (i, j) (i+1, j+1) (i, j+1): the left edge and the top edge.
            if edge_whole(v, i, j, 0, 1) && edge_whole(h, i, j + 1, 1, 0) {
                out.extend([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
    }
    out
}

/// The net's positions (particles only, not the ball).
pub fn surface_positions(net: &NetFrame) -> Vec<Vec3> {
    (0..net.net.len()).map(|p| p3(net.positions, p)).collect()
}

/// Node normals from central differences along the grid (rows in parallel).
pub fn surface_normals(net: &NetFrame) -> Vec<Vec3> {
    use rayon::prelude::*;
    let (nx, ny) = (net.net.nx, net.net.ny);
    let x = net.positions;
    let mut out = vec![vec3(0.0, 0.0, 1.0); nx * ny];
    out.par_chunks_mut(nx).enumerate().for_each(|(j, row)| {
        let (j0, j1) = (j.saturating_sub(1), (j + 1).min(ny - 1));
        for (i, o) in row.iter_mut().enumerate() {
            let (i0, i1) = (i.saturating_sub(1), (i + 1).min(nx - 1));
            let du = p3(x, j * nx + i1) - p3(x, j * nx + i0);
            let dv = p3(x, j1 * nx + i) - p3(x, j0 * nx + i);
            let n = du.cross(dv);
            let m = n.magnitude();
            if m > 0.0 {
                *o = n / m;
            }
        }
    });
    out
}

/// Node colours by load: the largest of the loads of the structural springs to the node's
/// right and above it (the library's [`deforma::net::spring::SpringLaw::load`], as in
/// [`spring_instances`]; rows in parallel).
pub fn surface_srgb(net: &NetFrame) -> Vec<Srgba> {
    use rayon::prelude::*;
    let (nx, ny) = (net.net.nx, net.net.ny);
    let (sx, sy) = (net.net.spacing[0], net.net.spacing[1]);
    let (law, limit) = (net.net.law(), net.net.break_force);
    let load = |a: usize, b: usize, rest: f64| {
        let (pa, pb) = (net.position(a), net.position(b));
        let d = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
        law.load(deforma::net::spring::length(d), rest, limit)
    };
    let mut out = vec![strain_colour(0.0); nx * ny];
    out.par_chunks_mut(nx).enumerate().for_each(|(j, row)| {
        for (i, o) in row.iter_mut().enumerate() {
            let p = j * nx + i;
            let mut m: Option<f64> = None;
            if i + 1 < nx {
                m = Some(load(p, p + 1, sx));
            }
            if j + 1 < ny {
                let l = load(p, p + nx, sy);
                m = Some(m.map_or(l, |a| if l.abs() > a.abs() { l } else { a }));
            }
            *o = strain_colour(m.unwrap_or(0.0));
        }
    });
    out
}

/// [`surface_srgb`] in linear RGB, as three-d's vertex buffers hold colours (through a table:
/// three `powf` a node were a third of the frame's geometry time on a 200 × 200 net).
pub fn surface_colours(net: &NetFrame) -> Vec<Vec4> {
    static LINEAR: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    let t = LINEAR
        .get_or_init(|| std::array::from_fn(|c| Srgba::new(c as u8, 0, 0, 255).to_linear_srgb().x));
    surface_srgb(net)
        .iter()
        .map(|c| vec4(t[c.r as usize], t[c.g as usize], t[c.b as usize], 1.0))
        .collect()
}

/// The surface as a mesh.
pub fn surface_mesh(net: &NetFrame) -> CpuMesh {
    CpuMesh {
        positions: Positions::F32(surface_positions(net)),
        normals: Some(surface_normals(net)),
        colors: Some(surface_srgb(net)),
        indices: Indices::U32(surface_indices(net.net)),
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use deforma::goal::GoalSim;
    use deforma::scene::Scene;

    fn sim(nodes: [usize; 2], layout: &str) -> GoalSim {
        let scene = Scene::from_toml_with(
            Scene::builtin_text("goal").unwrap(),
            &[
                format!("net.nodes=[{},{}]", nodes[0], nodes[1]),
                format!("net.layout={layout}"),
            ],
        )
        .unwrap();
        GoalSim::new(&scene).unwrap()
    }

    #[test]
    fn water_reflects_the_sky_at_grazing_views_and_foams_where_it_folds() {
        let up = vec3(0.0, 1.0, 0.0);
        let above = water::shade(up, up, 0.0, 1.0);
        let grazing = water::shade(up, vec3(0.0, 0.02, 1.0).normalize(), 0.0, 1.0);
        assert!(above[2] < 0.25, "{above:?}");
        assert!(grazing[0] > 0.6 && grazing[2] > 0.7, "{grazing:?}");
        assert_eq!(water::foam(1.0), 0.0);
        assert_eq!(water::foam(-1.0), 1.0);
        let folded = water::shade(up, up, 0.5, 0.0);
        assert!(folded[0] > 0.5, "{folded:?}");
    }

    #[test]
    fn a_spectrum_seas_map_is_coloured_per_vertex_and_the_sky_dome_per_vertex() {
        let scene = deforma::scene::Scene::from_toml(
            "gravity = [0.0, -981.0, 0.0]\n[sea]\nresolution = [16, 16]\nspectrum = \"jonswap\"\n",
        )
        .unwrap();
        let sea = deforma::sea::SeaSim::new(&scene).unwrap();
        let c = water_srgb(
            &sea.map,
            sea.height_min,
            sea.height_max,
            vec3(0.0, 500.0, 2000.0),
        );
        assert_eq!(c.len(), 17 * 17, "the closed tile's points");
        assert!(c.iter().all(|p| p.b > p.r), "water is blue");
        let sky = sky_mesh();
        let n = sky.positions.len();
        assert_eq!(sky.colors.as_ref().unwrap().len(), n);
    }

    #[test]
    fn the_beach_balls_stripes_have_smooth_edges() {
        let m = beach_ball_mesh();
        let p = m.positions.to_f32();
        let colours = m.colors.as_ref().unwrap();
        let normals = m.normals.as_ref().unwrap();
        let idx = m.indices.to_u32().expect("an indexed mesh");
        // Every triangle is one colour, the ball's at its centre: no colour is blended across
        // a triangle, which is what drew the stripes' edges ragged.
        let mut stripes = std::collections::HashSet::new();
        for t in idx.chunks(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|k| k as usize);
            assert!(
                colours[a] == colours[b] && colours[b] == colours[c],
                "a triangle blends {:?}, {:?}, {:?}",
                colours[a],
                colours[b],
                colours[c]
            );
            let centre = (p[a] + p[b] + p[c]).normalize();
            assert_eq!(colours[a], beach_ball_colour(centre), "at {centre:?}");
            stripes.insert((colours[a].r, colours[a].g, colours[a].b));
            // Outward-facing, so it is lit and culled as a sphere.
            assert!((p[b] - p[a]).cross(p[c] - p[a]).dot(centre) > 0.0);
        }
        assert_eq!(
            stripes.len(),
            5,
            "five colours: red, blue, yellow, green, white"
        );
        // A round silhouette and smooth shading: 60 segments around, unit normals on the
        // unit sphere.
        let around: std::collections::HashSet<i32> = p
            .iter()
            .filter(|v| v.y.abs() < 0.5)
            .map(|v| (v.z.atan2(v.x).to_degrees() * 10.0).round() as i32)
            .collect();
        assert!(around.len() >= 60, "{} longitudes", around.len());
        for (v, n) in p.iter().zip(normals) {
            assert!((v.magnitude() - 1.0).abs() < 1e-5 && (v - n).magnitude() < 1e-6);
        }
    }

    #[test]
    fn auto_style_switches_to_the_surface_above_the_spring_count() {
        assert!(!NetStyle::Auto.surface(AUTO_SURFACE_SPRINGS));
        assert!(NetStyle::Auto.surface(AUTO_SURFACE_SPRINGS + 1));
        assert!(NetStyle::Surface.surface(1));
        assert!(!NetStyle::Springs.surface(usize::MAX));
    }

    #[test]
    fn the_surface_has_two_triangles_a_cell_and_a_cut_opens_two() {
        let mut g = sim([9, 7], "structural-shear");
        let whole = surface_indices(g.net());
        assert_eq!(whole.len(), 3 * 2 * 8 * 6);
        assert!(whole.iter().all(|&i| (i as usize) < g.net().len()));
        // Cut the horizontal structural spring (3, 2)–(4, 2): the triangle of cell (3, 2)
        // that has it as its bottom edge goes, and the one of cell (3, 1) that has it on top.
        let h = g
            .net()
            .families
            .iter()
            .position(|f| f.kind == deforma::net::SpringKind::Structural && f.dj == 0)
            .unwrap();
        let i = if g.net().families[h].di > 0 { 3 } else { 4 };
        assert!(g.cut(h, i, 2).unwrap());
        let torn = surface_indices(g.net());
        assert_eq!(torn.len(), whole.len() - 6);
        let id = |i: usize, j: usize| (j * 9 + i) as u32;
        let tris: Vec<&[u32]> = torn.chunks(3).collect();
        assert!(!tris.contains(&&[id(3, 2), id(4, 2), id(4, 3)][..]));
        assert!(!tris.contains(&&[id(3, 1), id(4, 2), id(3, 2)][..]));
    }

    #[test]
    fn a_layout_without_structural_springs_draws_every_cell() {
        let g = sim([6, 5], "shear");
        assert_eq!(surface_indices(g.net()).len(), 3 * 2 * 5 * 4);
    }

    #[test]
    fn the_surface_buffers_have_a_node_each_and_unit_normals() {
        let g = sim([12, 10], "structural");
        let frame = deforma::Frame::of_goal(&g);
        let net = frame.net.unwrap();
        assert_eq!(surface_positions(&net).len(), 120);
        assert_eq!(surface_colours(&net).len(), 120);
        let n = surface_normals(&net);
        assert_eq!(n.len(), 120);
        assert!(n.iter().all(|v| (v.magnitude() - 1.0).abs() < 1e-5));
        // The flat net at rest: normals along ±z, colours those of an unloaded spring.
        assert!(n.iter().all(|v| v.z.abs() > 0.999));
        let rest = strain_colour(0.0).to_linear_srgb();
        assert!(surface_colours(&net)
            .iter()
            .all(|c| (c.x - rest.x).abs() < 1e-6 && (c.y - rest.y).abs() < 1e-6));
    }
}

//! The drawn objects of the viewer and how a [`Frame`] of the simulation updates them: the
//! net (its springs as cylinders, or a surface), its pinned nodes, the sea's surface, the ball;
//! the lights they are drawn with.

use deforma::scene::SceneKind;
use deforma::sim::{BallFrame, NetFrame};
use deforma::waves::HeightMap;
use deforma::{Frame, Simulation};
use three_d::*;

use crate::draw::{self, NetStyle};

/// The identity rotation, a unit quaternion `[w, x, y, z]`.
const UNTURNED: [f64; 4] = [1.0, 0.0, 0.0, 0.0];

/// What the viewer draws, on the GPU, kept between frames.
pub struct Geometry {
    ctx: Context,
    springs: Gm<InstancedMesh, PhysicalMaterial>,
    /// The net drawn as a surface, with the (particles, live springs) it was built for.
    surface: Option<(Gm<Mesh, PhysicalMaterial>, (usize, usize))>,
    /// Whether the spring instances are cleared (the surface is drawn instead).
    springs_cleared: bool,
    pins: Gm<InstancedMesh, PhysicalMaterial>,
    /// The sea's surface, with the number of vertices it was built for: unlit, its vertex
    /// colours the water's look from the eye ([`draw::water_srgb`]).
    sea: Option<(Gm<Mesh, ColorMaterial>, usize)>,
    /// The sky dome drawn behind a sea, centred on the eye.
    sky: Gm<Mesh, ColorMaterial>,
    /// Where the camera is (the water's look depends on it).
    eye: Vec3,
    /// The ball as the scene kind it was built for shows it (see [`ball_look`]), and whether
    /// it is drawn turned by the frame's rotation.
    ball: Option<(Gm<Mesh, PhysicalMaterial>, SceneKind, bool)>,
    ambient: AmbientLight,
    sun: DirectionalLight,
    fill: DirectionalLight,
}

/// How the ball of a scene kind looks: its mesh (a unit sphere), albedo and roughness, and
/// whether it is drawn turned.
fn ball_look(kind: SceneKind) -> (CpuMesh, Srgba, f32, bool) {
    match kind {
        // The report's plain orange ball, drawn untilted: the frame's tilt is for a patterned
        // ball, and on a plain one it would only move the facets.
        SceneKind::Goal => (CpuMesh::sphere(32), draw::BALL_COLOUR, 0.45, false),
        // A beach ball, striped so that its spin shows.
        SceneKind::Sea => (draw::beach_ball_mesh(), Srgba::WHITE, 0.5, true),
    }
}

fn unlit(ctx: &Context) -> ColorMaterial {
    let mut m = ColorMaterial::new_opaque(
        ctx,
        &CpuMaterial {
            albedo: Srgba::WHITE,
            ..Default::default()
        },
    );
    m.render_states.cull = Cull::None;
    m
}

fn opaque(ctx: &Context, albedo: Srgba, roughness: f32) -> PhysicalMaterial {
    PhysicalMaterial::new_opaque(
        ctx,
        &CpuMaterial {
            albedo,
            roughness,
            metallic: 0.0,
            ..Default::default()
        },
    )
}

impl Geometry {
    /// The objects, empty until the first [`Geometry::refresh`].
    pub fn new(ctx: &Context) -> Geometry {
        let cylinder = CpuMesh::cylinder(8);
        Geometry {
            ctx: ctx.clone(),
            springs: Gm::new(
                InstancedMesh::new(ctx, &Instances::default(), &cylinder),
                opaque(ctx, Srgba::WHITE, 0.7),
            ),
            surface: None,
            springs_cleared: false,
            pins: Gm::new(
                InstancedMesh::new(ctx, &Instances::default(), &CpuMesh::sphere(10)),
                opaque(ctx, draw::PIN_COLOUR, 0.5),
            ),
            sea: None,
            sky: Gm::new(Mesh::new(ctx, &draw::sky_mesh()), unlit(ctx)),
            eye: vec3(0.0, 1.0, 0.0),
            ball: None,
            ambient: AmbientLight::new(ctx, 0.35, Srgba::WHITE),
            sun: DirectionalLight::new(ctx, 2.2, Srgba::WHITE, vec3(-0.4, -0.8, -0.6)),
            fill: DirectionalLight::new(
                ctx,
                0.6,
                Srgba::new(200, 210, 255, 255),
                vec3(0.6, 0.2, 0.7),
            ),
        }
    }

    /// Where the camera is and its far plane: the water's colours are the view from there, and
    /// the sky dome is centred there (at half the far plane).
    pub fn set_eye(&mut self, eye: Vec3, far: f32) {
        self.eye = eye;
        self.sky
            .geometry
            .set_transformation(Mat4::from_translation(eye) * Mat4::from_scale(0.5 * far));
    }

    /// Whether the net is drawn as a surface now.
    pub fn net_is_surface(&self) -> bool {
        self.surface.is_some()
    }

    /// Uploads the simulation's present frame to the drawn objects.
    pub fn refresh(&mut self, sim: &Simulation, style: NetStyle) {
        let frame = sim.frame();
        match &frame.net {
            Some(net) => self.refresh_net(net, style),
            None => self.surface = None,
        }
        match (frame.sea, sim.sea()) {
            (Some(map), Some(s)) => self.refresh_sea(map, s.height_min, s.height_max),
            _ => self.sea = None,
        }
        match &frame.ball {
            Some(b) => {
                let kind = sim.kind();
                if !matches!(&self.ball, Some((_, k, _)) if *k == kind) {
                    let (mesh, albedo, roughness, turns) = ball_look(kind);
                    let gm = Gm::new(
                        Mesh::new(&self.ctx, &mesh),
                        opaque(&self.ctx, albedo, roughness),
                    );
                    self.ball = Some((gm, kind, turns));
                }
                if let Some((gm, _, turns)) = &mut self.ball {
                    let rotation = if *turns { b.rotation } else { UNTURNED };
                    let t = draw::ball_transform(&BallFrame { rotation, ..*b });
                    gm.geometry.set_transformation(t);
                }
            }
            None => self.ball = None,
        }
    }

    fn refresh_net(&mut self, net: &NetFrame, style: NetStyle) {
        let live = net.net.live_springs();
        let key = (net.net.len(), live);
        if style.surface(live) {
            if !self.springs_cleared {
                self.springs.geometry.set_instances(&Instances::default());
                self.springs_cleared = true;
            }
            match &mut self.surface {
                // Same net, no spring broken since: new positions, normals, colours.
                Some((gm, k)) if *k == key => {
                    #[allow(deprecated)]
                    {
                        let m = &mut gm.geometry;
                        m.positions_mut().fill(&draw::surface_positions(net));
                        if let Some(b) = m.normals_mut() {
                            b.fill(&draw::surface_normals(net));
                        }
                        if let Some(b) = m.colors_mut() {
                            b.fill(&draw::surface_colours(net));
                        }
                    }
                }
                // A new net, or a tear: the triangles change too.
                _ => {
                    let mut m = opaque(&self.ctx, Srgba::WHITE, 0.7);
                    m.render_states.cull = Cull::None;
                    let mesh = Mesh::new(&self.ctx, &draw::surface_mesh(net));
                    self.surface = Some((Gm::new(mesh, m), key));
                }
            }
        } else {
            self.surface = None;
            self.springs_cleared = false;
            self.springs
                .geometry
                .set_instances(&draw::spring_instances(net));
        }
        self.pins.geometry.set_instances(&draw::pin_instances(net));
    }

    fn refresh_sea(&mut self, map: &HeightMap, lo: f64, hi: f64) {
        let n = map.pos[0].len();
        match &mut self.sea {
            Some((gm, len)) if *len == n => {
                // three-d 0.19's `Mesh::set_positions` (and normals, colours) compare the data
                // with the index count, so they refuse an indexed mesh: fill the vertex buffers
                // directly. (The bounding box stays the first frame's, which spans the map; it
                // is only used for culling.)
                #[allow(deprecated)]
                {
                    let g = &mut gm.geometry;
                    g.positions_mut().fill(&draw::sea_positions(map));
                    if let Some(b) = g.normals_mut() {
                        b.fill(&draw::sea_normals(map));
                    }
                    if let Some(b) = g.colors_mut() {
                        b.fill(&draw::water_colours(map, lo, hi, self.eye));
                    }
                }
            }
            _ => {
                let mesh = Mesh::new(&self.ctx, &draw::sea_mesh(map, lo, hi, self.eye));
                self.sea = Some((Gm::new(mesh, unlit(&self.ctx)), n));
            }
        }
    }

    /// Draws what `frame` has (the net, the sea, the ball) as last refreshed.
    pub fn render(&self, screen: &RenderTarget, camera: &Camera, frame: &Frame) {
        let lights: [&dyn Light; 3] = [&self.ambient, &self.sun, &self.fill];
        if frame.sea.is_some() {
            // The sky behind everything: drawn first, then forgotten by the depth test.
            screen.render(camera, &self.sky, &[]);
            screen.clear(ClearState::depth(1.0));
        }
        if frame.net.is_some() {
            match &self.surface {
                Some((gm, _)) => screen.render(camera, gm, &lights),
                None => screen.render(camera, &self.springs, &lights),
            };
            screen.render(camera, &self.pins, &lights);
        }
        if let (Some(_), Some((gm, _))) = (frame.sea, &self.sea) {
            screen.render(camera, gm, &lights);
        }
        if let (Some(_), Some((gm, _, _))) = (frame.ball, &self.ball) {
            screen.render(camera, gm, &lights);
        }
    }
}

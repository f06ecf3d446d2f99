//! Hands on the net: grab and drag, cut with a stroke, pin and unpin, with the mouse, and the
//! same recorded as the scene's `[[events]]` so a run in the viewer replays headless
//! (`deforma run saved.toml`). The forces and the cuts are the library's ([`GoalSim::grab`],
//! [`GoalSim::move_grab`], [`GoalSim::release`], [`GoalSim::cut_along`], [`GoalSim::pin`],
//! [`GoalSim::unpin`]); this module only turns pointer events into those calls.
//!
//! Pointer events (three-d's, the same on the desktop and in the browser) in the scene:
//!
//! - left press on the ball: grab the ball; on the net within [`PICK_PX`] of a particle: grab
//!   that particle; elsewhere on the net: grab the point under the cursor (its triangle's three
//!   corners, weighted barycentrically). The drag pulls what is held to the cursor's point on
//!   the plane through the grab point facing the camera; release lets go. A left drag that
//!   misses both orbits the camera.
//! - Shift + left drag (or the *cut* tool): a cut stroke; on release every spring its segment
//!   crosses, seen along z, is cut: the stroke's two ends are carried onto the net's rest
//!   plane z = 0 and given to [`GoalSim::cut_along`].
//! - Ctrl + left click (or the *pin* tool): toggles the pin of the nearest particle.
//! - right or middle drag: orbit; the wheel: zoom.
//!
//! No GL here (three-d's camera is pure maths), so it is tested headless.

use deforma::events::{Cut, Event as SceneEvent, GrabAt, Hold, Release};
use deforma::goal::GoalSim;
use deforma::net::{Net, NetConfig, Pinned};
use deforma::scene::Scene;
use deforma::Simulation;
use three_d::{vec3, Camera, Event, InnerSpace, MouseButton, PhysicalPoint, Vec3};

/// How near (physical pixels) the cursor must be to a particle's image to pick it.
pub const PICK_PX: f32 = 12.0;

/// What the left button does (without a modifier).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tool {
    /// Grab and drag a particle (a drag off the net orbits).
    #[default]
    Grab,
    /// Cut the springs a stroke crosses.
    Cut,
    /// Toggle the pin of the nearest particle.
    Pin,
}

impl Tool {
    /// Every tool, in the panel's order.
    pub const ALL: [Tool; 3] = [Tool::Grab, Tool::Cut, Tool::Pin];

    /// The tool's name in the panel.
    pub fn name(self) -> &'static str {
        match self {
            Tool::Grab => "grab",
            Tool::Cut => "cut",
            Tool::Pin => "pin",
        }
    }
}

/// What the left button is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Drag {
    /// Holding `hold` (whose first particle is `particle`), dragged in the plane through
    /// `anchor` facing the camera.
    Grab {
        particle: usize,
        hold: Hold,
        anchor: Vec3,
    },
    /// A cut stroke from `from`.
    Cut { from: PhysicalPoint },
    /// Orbiting the camera (a left drag that missed the net).
    Orbit,
}

/// The hands' state: the tool, the drag under way, and what was done, as scene events.
#[derive(Debug, Clone, Default)]
pub struct Hands {
    /// What the left button does without a modifier.
    pub tool: Tool,
    /// What was done since the run started, as scene events (time order).
    pub events: Vec<SceneEvent>,
    /// How many actions the hands took on the net (grow with each; the viewer refreshes its
    /// figures when paused).
    pub acts: u64,
    drag: Option<Drag>,
}

/// The node `[i, j]` of particle `p` of a net `nx` wide.
pub fn node_of(p: usize, nx: usize) -> [usize; 2] {
    [p % nx, p / nx]
}

fn v3(p: [f64; 3]) -> Vec3 {
    vec3(p[0] as f32, p[1] as f32, p[2] as f32)
}

fn f64s(p: Vec3) -> [f64; 3] {
    [p.x as f64, p.y as f64, p.z as f64]
}

fn position(g: &GoalSim, p: usize) -> [f64; 3] {
    let x = &g.state().x;
    [x[0][p], x[1][p], x[2][p]]
}

/// What a grab at `px` (window pixels, y up) holds: the ball where the cursor's ray meets it
/// before the net; else the particle whose image is within [`PICK_PX`] ([`pick`]); else the
/// point of the net's triangle under the cursor, with its barycentric weights.
pub fn pick_hold(camera: &Camera, g: &GoalSim, px: PhysicalPoint) -> Option<Hold> {
    let nx = g.net().nx;
    let eye = camera.position();
    let net_hit = nearest_particle(camera, g, px)
        .map(|p| {
            let d = (v3(position(g, p)) - eye).magnitude();
            (Hold::Node(node_of(p, nx)), d)
        })
        .or_else(|| {
            triangle_under(camera, g, px).map(|(tri, w, d)| {
                // Weights in f64 that sum to 1 exactly (up to rounding), as an event needs.
                let (a, b) = (w[0] as f64, w[1] as f64);
                let weights = [a, b, (1.0 - a - b).max(0.0)];
                let s: f64 = weights.iter().sum();
                (
                    Hold::Point {
                        nodes: tri.map(|p| node_of(p, nx)),
                        weights: weights.map(|x| x / s),
                    },
                    d,
                )
            })
        });
    let ball_hit = ray_sphere(camera, px, v3(g.ball_position()), g.ball().radius as f32);
    match (ball_hit, net_hit) {
        (Some(tb), Some((_, tn))) if tb <= tn => Some(Hold::Ball),
        (Some(_), None) => Some(Hold::Ball),
        (_, Some((h, _))) => Some(h),
        (None, None) => None,
    }
}

/// The distance along the cursor's ray to where it first meets the sphere, if it does.
fn ray_sphere(camera: &Camera, px: PhysicalPoint, centre: Vec3, radius: f32) -> Option<f32> {
    let o = camera.position_at_pixel(px);
    let d = camera.view_direction_at_pixel(px).normalize();
    let oc = o - centre;
    let b = oc.dot(d);
    let c = oc.dot(oc) - radius * radius;
    let disc = b * b - c;
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    let t = if t > 0.0 { t } else { -b + disc.sqrt() };
    (t > 0.0 && t.is_finite()).then(|| t + (o - camera.position()).magnitude())
}

/// The particle whose image is nearest `px` (window pixels, y up), if within [`PICK_PX`] and
/// in front of the camera.
fn nearest_particle(camera: &Camera, g: &GoalSim, px: PhysicalPoint) -> Option<usize> {
    let eye = camera.position();
    let ahead = camera.view_direction();
    let mut best: Option<(usize, f32)> = None;
    for p in 0..g.net().len() {
        let w = v3(position(g, p));
        if (w - eye).dot(ahead) <= 0.0 {
            continue;
        }
        let s = camera.pixel_at_position(w);
        let d = (s.x - px.x).hypot(s.y - px.y);
        if d <= PICK_PX && best.is_none_or(|(_, bd)| d < bd) {
            best = Some((p, d));
        }
    }
    best.map(|(p, _)| p)
}

/// The node a pin at `px` toggles: the particle whose image is within [`PICK_PX`], else the
/// corner nearest `px` (the largest barycentric weight) of the net's triangle under it.
pub fn pick(camera: &Camera, g: &GoalSim, px: PhysicalPoint) -> Option<usize> {
    nearest_particle(camera, g, px).or_else(|| {
        triangle_under(camera, g, px).map(|(tri, b, _)| {
            let k = (0..3).max_by(|&a, &c| b[a].total_cmp(&b[c])).unwrap_or(0);
            tri[k]
        })
    })
}

/// The net's triangle whose image holds `px` (each grid cell is two triangles; the nearest
/// to the camera wins): its corners, the barycentric weights of `px` in its image, and its
/// distance from the eye.
fn triangle_under(
    camera: &Camera,
    g: &GoalSim,
    px: PhysicalPoint,
) -> Option<([usize; 3], [f32; 3], f32)> {
    let (nx, ny) = (g.net().nx, g.net().ny);
    let eye = camera.position();
    let mut best: Option<([usize; 3], [f32; 3], f32)> = None;
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            let c = [
                j * nx + i,
                j * nx + i + 1,
                (j + 1) * nx + i + 1,
                (j + 1) * nx + i,
            ];
            for tri in [[c[0], c[1], c[2]], [c[0], c[2], c[3]]] {
                let w = tri.map(|p| v3(position(g, p)));
                let s = w.map(|p| camera.pixel_at_position(p));
                let Some(b) = barycentric(s, px) else {
                    continue;
                };
                let at = w[0] * b[0] + w[1] * b[1] + w[2] * b[2];
                let d = (at - eye).magnitude();
                if best.is_none_or(|(_, _, bd)| d < bd) {
                    best = Some((tri, b, d));
                }
            }
        }
    }
    best
}

/// The barycentric weights of `p` in the screen triangle `t`, if inside.
fn barycentric(t: [PhysicalPoint; 3], p: PhysicalPoint) -> Option<[f32; 3]> {
    let (x0, y0, x1, y1, x2, y2) = (t[0].x, t[0].y, t[1].x, t[1].y, t[2].x, t[2].y);
    let det = (y1 - y2) * (x0 - x2) + (x2 - x1) * (y0 - y2);
    if det.abs() < 1e-6 || !det.is_finite() {
        return None;
    }
    let a = ((y1 - y2) * (p.x - x2) + (x2 - x1) * (p.y - y2)) / det;
    let b = ((y2 - y0) * (p.x - x2) + (x0 - x2) * (p.y - y2)) / det;
    let c = 1.0 - a - b;
    (a >= 0.0 && b >= 0.0 && c >= 0.0).then_some([a, b, c])
}

/// The cursor's point on the plane through `anchor` facing the camera.
pub fn on_facing_plane(camera: &Camera, px: PhysicalPoint, anchor: Vec3) -> Option<Vec3> {
    let n = camera.view_direction().normalize();
    ray_plane(camera, px, anchor, n)
}

/// The cursor's point on the net's rest plane z = 0.
pub fn on_rest_plane(camera: &Camera, px: PhysicalPoint) -> Option<[f64; 3]> {
    ray_plane(camera, px, vec3(0.0, 0.0, 0.0), vec3(0.0, 0.0, 1.0)).map(|p| {
        let mut q = f64s(p);
        q[2] = 0.0;
        q
    })
}

fn ray_plane(camera: &Camera, px: PhysicalPoint, at: Vec3, n: Vec3) -> Option<Vec3> {
    let o = camera.position_at_pixel(px);
    let d = camera.view_direction_at_pixel(px);
    let den = d.dot(n);
    if den.abs() < 1e-6 {
        return None;
    }
    let t = (at - o).dot(n) / den;
    (t > 0.0 && t.is_finite()).then(|| o + d * t)
}

impl Hands {
    /// Forgets the drag and the recorded events (a reset starts the run over).
    pub fn clear(&mut self) {
        self.events.clear();
        self.drag = None;
    }

    /// Whether something is held: its first particle (the ball's index for the ball).
    pub fn holding(&self) -> Option<usize> {
        match self.drag {
            Some(Drag::Grab { particle, .. }) => Some(particle),
            _ => None,
        }
    }

    /// What is held, if anything.
    pub fn held(&self) -> Option<Hold> {
        match self.drag {
            Some(Drag::Grab { hold, .. }) => Some(hold),
            _ => None,
        }
    }

    fn record(&mut self, e: SceneEvent) {
        self.acts += 1;
        self.events.push(e);
    }

    /// Grabs what is under `px` ([`pick_hold`]: the ball, a particle or a point of the net),
    /// where it is; returns its first particle, or `None` where the cursor misses them all.
    pub fn grab_at(
        &mut self,
        g: &mut GoalSim,
        camera: &Camera,
        px: PhysicalPoint,
    ) -> Option<usize> {
        let hold = pick_hold(camera, g, px)?;
        let particles = g.held("grab", hold).ok()?;
        let mut at = [0.0; 3];
        for &(p, w) in &particles {
            let x = position(g, p);
            for a in 0..3 {
                at[a] += w * x[a];
            }
        }
        let particle = particles[0].0;
        g.grab(particles, at).ok()?;
        self.drag = Some(Drag::Grab {
            particle,
            hold,
            anchor: v3(at),
        });
        self.record(SceneEvent {
            at: g.time(),
            grab: Some(GrabAt::of(hold, at)),
            ..Default::default()
        });
        Some(particle)
    }

    /// Moves the held particle's target to the cursor's point on the plane through the grab
    /// point facing the camera. Recorded as a grab of the node towards the new target (one per
    /// simulated instant: a later move at the same time replaces it).
    pub fn drag_to(&mut self, g: &mut GoalSim, camera: &Camera, px: PhysicalPoint) {
        let Some(Drag::Grab {
            particle,
            hold,
            anchor,
        }) = self.drag
        else {
            return;
        };
        let Some(t) = on_facing_plane(camera, px, anchor) else {
            return;
        };
        let to = f64s(t);
        if !matches!(g.move_grab(particle, to), Ok(true)) {
            return;
        }
        let e = SceneEvent {
            at: g.time(),
            grab: Some(GrabAt::of(hold, to)),
            ..Default::default()
        };
        match self.events.last_mut() {
            Some(last) if last.at == e.at && last.grab.is_some_and(|l| l.hold() == Some(hold)) => {
                *last = e;
            }
            _ => self.record(e),
        }
    }

    /// Lets go of what is held (recorded as a release of its first node, or of the ball).
    pub fn let_go(&mut self, g: &mut GoalSim) {
        if let Some(Drag::Grab { particle, hold, .. }) = self.drag.take() {
            if g.release(particle) {
                let release = match hold {
                    Hold::Ball => Release {
                        ball: true,
                        ..Release::default()
                    },
                    _ => Release {
                        node: Some(node_of(particle, g.net().nx)),
                        ..Release::default()
                    },
                };
                self.record(SceneEvent {
                    at: g.time(),
                    release: Some(release),
                    ..Default::default()
                });
            }
        }
    }

    /// Cuts every spring a stroke from `a` to `b` (window pixels, y up) crosses: its ends on
    /// the rest plane z = 0, seen along z ([`GoalSim::cut_along`]). Recorded as a cut event
    /// with that world segment. Returns how many springs it cut.
    pub fn cut_stroke(
        &mut self,
        g: &mut GoalSim,
        camera: &Camera,
        a: PhysicalPoint,
        b: PhysicalPoint,
    ) -> usize {
        let (Some(from), Some(to)) = (on_rest_plane(camera, a), on_rest_plane(camera, b)) else {
            return 0;
        };
        let k = g.cut_along(from, to).unwrap_or(0);
        self.record(SceneEvent {
            at: g.time(),
            cut: Some(Cut { from, to }),
            ..Default::default()
        });
        k
    }

    /// Toggles the pin of the particle under `px`; returns its node and whether it is pinned
    /// now. Before the first step the pin is the scene's (`net.pinned`, kept in both `scenes`);
    /// later it is recorded as a pin or unpin event at the present time, so a replay pins the
    /// node where it was then.
    pub fn toggle_pin(
        &mut self,
        g: &mut GoalSim,
        camera: &Camera,
        px: PhysicalPoint,
        scenes: &mut [&mut Scene],
    ) -> Option<([usize; 2], bool)> {
        let p = pick(camera, g, px)?;
        let node = node_of(p, g.net().nx);
        let pinned = !g.net().pinned[p];
        if pinned {
            g.release(p);
            g.pin(node).ok()?;
        } else {
            g.unpin(node).ok()?;
        }
        if g.steps() == 0 {
            self.acts += 1;
            let dims = [g.net().nx as u32, g.net().ny as u32];
            for s in scenes.iter_mut() {
                let mut n = s.net_or_default();
                // A scene whose net is another size (an edit waiting for a reset) keeps its
                // own pins.
                if n.nodes == dims {
                    n.pinned = pinned_config(g.net(), &n);
                    s.net = Some(n);
                }
            }
        } else {
            self.record(SceneEvent {
                at: g.time(),
                pin: pinned.then_some(node),
                unpin: (!pinned).then_some(node),
                ..Default::default()
            });
        }
        Some((node, pinned))
    }

    /// The left button's share of the frame's events in the scene (those over the panel
    /// already claimed, see [`crate::app::input`]): grab, cut and pin as the module says.
    /// Right and middle drags become the orbit control's (left) drags, as does a left drag
    /// that missed the net. Call before the orbit control.
    pub fn handle_events(
        &mut self,
        events: &mut [Event],
        sim: &mut Simulation,
        camera: &Camera,
        scenes: &mut [&mut Scene],
    ) {
        let Simulation::Goal(g) = sim else {
            // A sea has no net: every button orbits.
            for e in events.iter_mut() {
                if let Event::MouseMotion { button, .. } = e {
                    if matches!(button, Some(MouseButton::Right | MouseButton::Middle)) {
                        *button = Some(MouseButton::Left);
                    }
                }
            }
            return;
        };
        for e in events.iter_mut() {
            match e {
                Event::MousePress {
                    button: MouseButton::Left,
                    position,
                    modifiers,
                    handled,
                } if !*handled => {
                    let px = *position;
                    let tool = if modifiers.shift {
                        Tool::Cut
                    } else if modifiers.ctrl || modifiers.command {
                        Tool::Pin
                    } else {
                        self.tool
                    };
                    self.drag = match tool {
                        Tool::Grab => {
                            self.let_go(g);
                            Some(match self.grab_at(g, camera, px) {
                                Some(_) => self.drag.unwrap_or(Drag::Orbit),
                                None => Drag::Orbit,
                            })
                        }
                        Tool::Cut => Some(Drag::Cut { from: px }),
                        Tool::Pin => {
                            self.toggle_pin(g, camera, px, scenes);
                            None
                        }
                    };
                    *handled = true;
                }
                Event::MouseMotion {
                    button,
                    position,
                    handled,
                    ..
                } if !*handled => match (*button, self.drag) {
                    (Some(MouseButton::Left), Some(Drag::Grab { .. })) => {
                        self.drag_to(g, camera, *position);
                        *handled = true;
                    }
                    (Some(MouseButton::Left), Some(Drag::Cut { .. }) | None) => *handled = true,
                    (Some(MouseButton::Left), Some(Drag::Orbit)) => {}
                    (Some(MouseButton::Right | MouseButton::Middle), _) => {
                        *button = Some(MouseButton::Left);
                    }
                    _ => {}
                },
                Event::MouseRelease {
                    button: MouseButton::Left,
                    position,
                    handled,
                    ..
                } => {
                    match self.drag.take() {
                        Some(d @ Drag::Grab { .. }) => {
                            self.drag = Some(d);
                            self.let_go(g);
                        }
                        Some(Drag::Cut { from }) => {
                            self.cut_stroke(g, camera, from, *position);
                        }
                        _ => {}
                    }
                    *handled = true;
                }
                _ => {}
            }
        }
    }
}

/// The `net.pinned` of a scene whose net `cfg` builds, for the pins `net` has now: the named
/// set they are, if one, else the list of their nodes.
pub fn pinned_config(net: &Net, cfg: &NetConfig) -> Pinned {
    let named = [
        Pinned::None,
        Pinned::Corners,
        Pinned::Border,
        Pinned::Top,
        Pinned::Goal,
    ];
    for p in named {
        let c = NetConfig {
            pinned: p.clone(),
            ..cfg.clone()
        };
        if Net::new(&c).pinned == net.pinned {
            return p;
        }
    }
    Pinned::List(
        (0..net.len())
            .filter(|&p| net.pinned[p])
            .map(|p| node_of(p, net.nx))
            .collect(),
    )
}

/// The scene Save writes: the edited scene with what the hands did added to its events (after
/// the scene's own, in time order), its duration long enough for the last of them.
pub fn saved_scene(edit: &Scene, hands: &Hands) -> Scene {
    let mut s = edit.clone();
    s.events.extend(hands.events.iter().cloned());
    s.events.sort_by(|a, b| a.at.total_cmp(&b.at));
    if let Some(last) = s.events.last() {
        if last.at > s.sim.duration {
            s.sim.duration = last.at;
        }
    }
    s
}

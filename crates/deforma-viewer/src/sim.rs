//! The viewer's side of the library's [`Simulation`]: the pacing (how many steps a frame
//! takes), the live figures and the edit rules (which scene changes apply at once and which
//! wait for a reset). The simulation itself is the library's, unchanged. No graphics here, so
//! it is tested alone.

use deforma::goal::GoalSim;
use deforma::scene::{Scene, SceneKind};
use deforma::{SceneError, Simulation};

use crate::clock;

/// Builds the simulation of a scene (goal or sea), its error as text for the panel.
pub fn new(scene: &Scene) -> Result<Simulation, String> {
    Simulation::new(scene).map_err(|e| e.to_string())
}

/// How many samples the plots keep.
pub const HISTORY: usize = 600;

/// Live figures, updated every frame.
#[derive(Debug, Clone, Default)]
pub struct Figures {
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Frames per second (smoothed).
    pub fps: f64,
    /// Wall time per simulation step, ms (smoothed over the last frame's steps).
    pub step_ms: f64,
    /// Steps taken during the last frame.
    pub steps_last_frame: u32,
    /// Simulated seconds per wall second over the last frame.
    pub realtime: f64,
    /// Live springs (goal).
    pub springs_live: usize,
    /// Broken springs (goal).
    pub springs_broken: usize,
    /// Springs cut by hand (goal), [`GoalSim::cuts`]: counted apart from the torn ones.
    pub springs_cut: usize,
    /// Pinned nodes now (goal).
    pub pinned: usize,
    /// Contact springs (goal).
    pub contacts: usize,
    /// Waves (sea).
    pub waves: usize,
    /// Lowest and highest surface height so far (sea).
    pub height_range: [f64; 2],
    /// The beach ball's height (sea).
    pub ball_height: f64,
    /// How far the beach ball floats from its waterline (sea).
    pub surface_gap: f64,
    /// Kinetic energy of the net's particles (goal): the CLI's `kinetic_energy`,
    /// [`GoalSim::net_kinetic_energy`]. Energies are in mass · units²/s².
    pub net_kinetic: f64,
    /// Kinetic energy of the ball: the goal's ([`GoalSim::ball_kinetic_energy`]) or the
    /// beach ball's.
    pub ball_kinetic: f64,
    /// Elastic energy of the net's springs (goal), [`GoalSim::spring_energy`].
    pub spring_elastic: f64,
    /// Elastic energy of the contact springs (goal), [`GoalSim::contact_energy`].
    pub contact_elastic: f64,
    /// Total mechanical energy (goal), [`GoalSim::total_energy`]: the net's and the ball's
    /// kinetic energy, the springs', the contacts' and gravity's potential.
    pub total_energy: f64,
    /// (time, net kinetic energy) samples, oldest first.
    pub net_kinetic_history: Vec<(f64, f64)>,
    /// (time, ball kinetic energy) samples, oldest first.
    pub ball_kinetic_history: Vec<(f64, f64)>,
    /// (time, spring elastic energy) samples, oldest first.
    pub spring_elastic_history: Vec<(f64, f64)>,
    /// (time, contacts) samples, oldest first.
    pub contact_history: Vec<(f64, f64)>,
    /// (time, beach-ball height) samples, oldest first.
    pub height_history: Vec<(f64, f64)>,
    /// The error that stopped the simulation, if any.
    pub error: Option<String>,
    /// Observations made ([`Figures::observe`]).
    pub observations: u64,
}

/// Above this many live springs, the energies that sum over every spring (elastic, contact,
/// total) are measured every [`BIG_NET_ENERGY_EVERY`]th observation rather than every frame:
/// on a 200 × 200 structural-shear-bend net they take 3.5 ms, a third of the viewer's own work
/// in a frame.
pub const BIG_NET_SPRINGS: usize = 20_000;
/// See [`BIG_NET_SPRINGS`].
pub const BIG_NET_ENERGY_EVERY: u64 = 10;

impl Figures {
    /// Refreshes the figures that depend on the state (not the timing ones) and adds a sample
    /// to the plots.
    pub fn observe(&mut self, sim: &Simulation) {
        let frame = sim.frame();
        self.time = frame.time;
        self.steps = frame.step;
        if let Some(net) = &frame.net {
            self.springs_live = net.net.live_springs();
            self.springs_broken = net.broken;
            self.contacts = net.contacts;
        }
        // The rest is what each kind of scene shows apart: the energy of the net and its ball,
        // the sea's waves and the beach ball's place on them.
        match sim {
            Simulation::Goal(g) => {
                self.springs_cut = g.cuts();
                self.pinned = g.net().pinned.iter().filter(|&&p| p).count();
                self.net_kinetic = g.net_kinetic_energy();
                self.ball_kinetic = g.ball_kinetic_energy();
                if self.springs_live <= BIG_NET_SPRINGS
                    || self.observations.is_multiple_of(BIG_NET_ENERGY_EVERY)
                {
                    self.spring_elastic = g.spring_energy();
                    self.contact_elastic = g.contact_energy();
                    self.total_energy = g.total_energy();
                }
            }
            Simulation::Sea(s) => {
                self.waves = s.waves.len();
                self.height_range = [s.height_min, s.height_max];
                if let Some(b) = &s.ball {
                    let v = b.velocity;
                    self.ball_kinetic = 0.5 * b.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                    self.ball_height = b.position[1];
                    self.surface_gap = s.surface_gap(b, s.time);
                }
            }
        }
        self.observations += 1;
        self.push();
    }

    fn push(&mut self) {
        for (h, v) in [
            (&mut self.net_kinetic_history, self.net_kinetic),
            (&mut self.ball_kinetic_history, self.ball_kinetic),
            (&mut self.spring_elastic_history, self.spring_elastic),
            (&mut self.contact_history, self.contacts as f64),
            (&mut self.height_history, self.ball_height),
        ] {
            if h.len() == HISTORY {
                h.remove(0);
            }
            h.push((self.time, v));
        }
    }
}

/// Sends the goal ball back to its start (position and velocity of `scene`), the net as it is.
/// A sea has nothing to shoot.
pub fn shoot_again(sim: &mut Simulation, scene: &Scene) {
    if let Simulation::Goal(g) = sim {
        let b = scene.ball_or_default();
        // A validated scene's ball state is finite: the setter cannot refuse it.
        let _ = g.set_ball_state([0.0, 0.0, b.distance], b.velocity);
    }
}

/// Applies the changes of `edit` over `running` that need no rebuild to the live simulation.
/// Returns whether some change is left that only a reset applies.
pub fn apply_live(sim: &mut Simulation, running: &Scene, edit: &Scene) -> bool {
    match sim {
        Simulation::Goal(g) => {
            if apply_goal(g, edit).is_err() {
                return true;
            }
        }
        Simulation::Sea(s) => {
            s.gravity = edit.gravity;
            if let Some(cfg) = &edit.sea {
                if let Ok(w) = cfg.resolve_waves() {
                    s.waves = w;
                    let t = s.time;
                    s.map.update(&s.waves, t);
                }
            }
        }
    }
    needs_rebuild(running, edit)
}

/// The goal keys that apply live, each through the setter of [`GoalSim`] that keeps the
/// divergence watch right, and only where the value changed: a setter that changes the energy
/// the net can hold or the state re-measures the watch's reference from the present state
/// (`GoalSim::rebase`), so an edit of one key rebases through that key's setter alone. A
/// validated scene's values pass every setter's check.
fn apply_goal(g: &mut GoalSim, edit: &Scene) -> Result<(), SceneError> {
    let n = edit.net_or_default();
    let b = edit.ball_or_default();
    let contact = edit.contact_or_default();
    if edit.sim.integrator != g.integrator() {
        g.set_integrator(edit.sim.integrator)?;
    }
    if n.stiffness != g.net().stiffness {
        g.set_stiffness(n.stiffness)?;
    }
    if (n.damping, n.damping_mode) != (g.net().damping, g.net().damping_mode) {
        g.set_damping(n.damping, n.damping_mode)?;
    }
    if n.break_force != g.net().break_force {
        g.set_break_force(n.break_force)?;
    }
    if deforma::contact::Contact::new(&contact) != *g.contact() {
        g.set_contact(&contact)?;
    }
    if edit.gravity != g.gravity() {
        g.set_gravity(edit.gravity)?;
    }
    if edit.sim.substeps != g.substeps() {
        g.set_substeps(edit.sim.substeps)?;
    }
    if (b.radius, b.goal_mass()) != (g.ball().radius, g.ball().mass) {
        g.set_ball(b.radius, b.goal_mass())?;
    }
    if edit.wind != g.wind() {
        g.set_wind(edit.wind.as_ref())?;
    }
    let thickness = n.self_collision.then_some(n.thickness);
    if thickness != g.self_collision() {
        g.set_self_collision(thickness)?;
    }
    Ok(())
}

/// Whether `edit` differs from `running` in a key that only a rebuild (reset) applies.
pub fn needs_rebuild(running: &Scene, edit: &Scene) -> bool {
    normalise(running) != normalise(edit)
}

/// The scene with every live-applicable key set to a fixed value, so that two scenes compare
/// equal exactly when they differ only in live keys.
fn normalise(s: &Scene) -> Scene {
    let mut s = s.clone();
    s.name = String::new();
    s.gravity = [0.0; 3];
    let sim = deforma::scene::SimConfig::default();
    s.sim.integrator = sim.integrator;
    s.sim.substeps = sim.substeps;
    s.sim.duration = sim.duration;
    if s.kind() == SceneKind::Goal {
        let mut n = s.net_or_default();
        let d = deforma::scene::NetConfig::default();
        n.stiffness = d.stiffness;
        n.damping = d.damping;
        n.damping_mode = d.damping_mode;
        n.break_force = d.break_force;
        n.self_collision = d.self_collision;
        n.thickness = d.thickness;
        s.net = Some(n);
        s.wind = None;
        s.contact = Some(deforma::scene::ContactConfig::default());
        let mut b = s.ball_or_default();
        b.radius = 1.0;
        b.mass = None;
        s.ball = Some(b);
    }
    if let Some(sea) = &mut s.sea {
        // The waves (a list, a preset's draws) are replaced live; the map and the ball wait.
        let d = deforma::waves::SeaConfig::default();
        sea.waves = d.waves;
        sea.preset = d.preset;
        sea.count = d.count;
        sea.seed = d.seed;
        sea.kind = d.kind;
        sea.steepness = d.steepness;
        sea.direction = d.direction;
        sea.spread = d.spread;
    }
    s
}

/// Paces the simulation against the wall clock: real time times a speed factor, with a cap on
/// the wall time spent stepping in one frame so the window stays responsive.
#[derive(Debug, Clone)]
pub struct Pacer {
    /// Simulated seconds per wall second (1 = real time, 0.1 = slow motion).
    pub speed: f64,
    /// Most wall milliseconds spent stepping per frame.
    pub budget_ms: f64,
    /// Simulated time owed to the simulation, s.
    owed: f64,
}

impl Default for Pacer {
    fn default() -> Self {
        Pacer {
            speed: 1.0,
            // Stepping takes at most about half a 60 Hz frame; a net too big for real time
            // runs slower than real time (the panel shows by how much) and the window stays
            // at its frame rate.
            budget_ms: 8.0,
            owed: 0.0,
        }
    }
}

impl Pacer {
    /// A pacer with no wall-time budget (every due step is taken).
    pub fn unlimited() -> Pacer {
        Pacer {
            budget_ms: f64::INFINITY,
            ..Pacer::default()
        }
    }

    /// Adds a frame of `elapsed_ms` wall time; returns how many steps of `dt` are due now.
    /// A frame longer than 100 ms counts as 100 ms (a stall is not caught up).
    pub fn due(&mut self, elapsed_ms: f64, dt: f64) -> u64 {
        self.owed += elapsed_ms.clamp(0.0, 100.0) * 1e-3 * self.speed;
        let n = (self.owed / dt).floor();
        self.owed -= n * dt;
        n as u64
    }

    /// Forgets owed time (after a pause, a reset or a budget overrun).
    pub fn forget(&mut self) {
        self.owed = 0.0;
    }
}

/// Runs up to `due` steps within the pacer's budget, updating the timing figures. Returns the
/// steps taken; stops (and records the error) at the first failing step.
pub fn advance(sim: &mut Simulation, pacer: &mut Pacer, due: u64, f: &mut Figures) -> u32 {
    if f.error.is_some() {
        return 0;
    }
    let t0 = clock::now_ms();
    let mut taken = 0u32;
    while (taken as u64) < due {
        if let Err(e) = sim.step() {
            f.error = Some(e.to_string());
            break;
        }
        taken += 1;
        if clock::now_ms() - t0 > pacer.budget_ms {
            pacer.forget();
            break;
        }
    }
    let spent = clock::now_ms() - t0;
    if taken > 0 {
        let per = spent / taken as f64;
        f.step_ms = if f.step_ms == 0.0 {
            per
        } else {
            0.8 * f.step_ms + 0.2 * per
        };
    }
    f.steps_last_frame = taken;
    taken
}

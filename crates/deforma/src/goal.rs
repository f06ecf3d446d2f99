//! The goal-net simulator (Part 1): a net, a ball shot at it, contact springs between them.
//! [`GoalSim::step`] advances it; [`GoalRecorder`] gathers the figures a run reports.

use rayon::prelude::*;
use serde::Serialize;

use crate::body::Ball;
use crate::contact::{Contact, SweepScratch};
use crate::error::{SceneError, SimError};
use crate::implicit::{ImplicitEuler, ImplicitSystem};
use crate::integrate::{self, Dynamics, Scratch, State, StiffnessBounds};
use crate::net::{FusedScratch, Net, PARALLEL_THRESHOLD};
use crate::scene::{ContactMode, DampingMode, Integrator, Scene, SceneKind, Substeps};
use crate::Vec3s;

/// Divergence: the kinetic energy may not exceed this many times the energy the scene ever
/// had (see [`GoalSim::step`]).
pub const ENERGY_FACTOR: f64 = 2.0;

/// Runaway tearing is judged over this much simulated time, s.
pub const TEAR_WINDOW: f64 = 0.1;

/// Runaway tearing: at least this fraction of the initial springs broken within
/// [`TEAR_WINDOW`] …
pub const TEAR_FRACTION: f64 = 0.02;

/// … and at least this many.
pub const TEAR_MIN: usize = 8;

/// Particles per chunk of the monitor pass (fixed: sums in a fixed order).
const MONITOR_CHUNK: usize = 4096;

/// A net hit by a ball. Particles `0..net.len()` of [`GoalSim::state`] are the net's, the last
/// one is the ball's centre.
#[derive(Debug, Clone)]
pub struct GoalSim {
    /// The net's topology and parameters.
    pub net: Net,
    /// The ball.
    pub ball: Ball,
    /// Contact-spring parameters.
    pub contact: Contact,
    /// Uniform gravity, units/s².
    pub gravity: [f64; 3],
    /// Time step, s.
    pub dt: f64,
    /// Sub-steps per step.
    pub substeps: Substeps,
    /// Integrator.
    pub integrator: Integrator,
    /// Positions and velocities: the net's particles, then the ball.
    pub state: State,
    /// Inverse mass of each particle of `state` (0 for pinned ones).
    pub inv_mass: Vec<f64>,
    /// Rest positions of the net's particles.
    pub rest: Vec3s,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// Contact springs that existed at the last force evaluation.
    pub contacts: usize,
    /// Springs broken since the start.
    pub broken: usize,
    /// Springs at the start.
    pub initial_springs: usize,
    /// Which side of the net's plane the ball started on: +1 or −1 (along z).
    pub start_side: f64,
    /// Implicit-integrator CG iterations of the last step, all its sub-steps together (0 for
    /// explicit integrators).
    pub cg_iterations: u32,
    /// The largest relative CG residual of the last step's sub-steps (0 for explicit ones).
    pub cg_residual: f64,
    /// CG stops below this relative residual (`sim.cg_tolerance`).
    pub cg_tolerance: f64,
    /// CG iteration cap per sub-step (`sim.cg_max_iterations`).
    pub cg_max_iterations: u32,
    /// Sub-steps the last step took (the count `sim.substeps = "auto"` chose, or the fixed one).
    pub substeps_taken: u32,
    /// The estimated stability limit of the integrator at the last step, s (a sub-step above it
    /// is unstable; `inf` for implicit Euler): see [`integrate::stable_step`]. It costs a pass
    /// over the state, so it is only taken when needed: with `sim.substeps = "auto"`, when
    /// springs broke within [`TEAR_WINDOW`], or when a check fails; otherwise NaN. Call
    /// [`GoalSim::stiffness_bounds`] and [`integrate::stable_step`] for it at any time.
    pub stability_limit: f64,
    /// Swept-contact impulses of the last step (`contact.mode = "swept"`).
    pub impulses: usize,
    /// The horizon of the explicit-Euler growth budget, s (`sim.duration`; a caller that runs
    /// for another length sets it, see [`GoalSim::set_horizon`]).
    pub horizon: f64,
    scratch: Scratch,
    implicit: ImplicitEuler,
    sweep: SweepScratch,
    /// Positions at the start of the present sub-step (swept contact).
    x_prev: Vec3s,
    /// Σ x of the net's particles and the ball's centre at the last rebase (work of gravity:
    /// pinned particles do not move, so `Σ m g·(x − x_start) = m g·(Σx − Σx_start)` for the
    /// net).
    sx_start: [f64; 3],
    ball_start: [f64; 3],
    /// Kinetic plus elastic energy at the start.
    energy0: f64,
    /// Smallest energy worth telling from rest (see [`GoalSim::step`]).
    energy_floor: f64,
    /// Springs broken in each of the last steps (a ring of [`TEAR_WINDOW`] / dt entries).
    tear_ring: Vec<u32>,
    tear_pos: usize,
    tear_sum: usize,
    /// Most and fewest (≥ 1) live springs at a free particle.
    deg_max: u32,
    deg_min: u32,
    /// Live springs at each particle (scratch of the degree count).
    deg: Vec<u32>,
    /// Upper bound of the largest eigenvalue of the net's graph Laplacian (see
    /// [`laplacian_bound`]).
    lambda_l: f64,
    /// The last monitor pass (at the present state).
    monitor: Monitor,
    /// Partial results of the monitor pass, one per chunk.
    monitor_parts: Vec<MonitorPart>,
    fused: FusedScratch,
    /// Springs over the break force at the start of the (sub-)step, removed at its end.
    pending_tear: Vec<(usize, usize)>,
    /// Whether the last step is known to be finite (the fused step checks as it goes).
    known_finite: bool,
    /// The divergence watch's sums of the state after the last fused sweep (saves a pass).
    fused_sums: Option<MonitorPart>,
}

/// An upper bound of the largest eigenvalue of the graph Laplacian of `net`'s springs (every
/// spring weight 1). On the infinite grid the Laplacian of the offsets `o_f = (di, dj)` acts on
/// the wave `e^{i θ·(i, j)}` as `σ(θ) = Σ_f 2 (1 − cos(θ·o_f))`; a finite grid with its
/// border pinned or free is a restriction of it (a Rayleigh quotient of the restriction is one
/// of the whole), and broken springs only lower it (L_torn ≤ L), so `max σ` bounds every
/// eigenvalue at every step. The maximum is found on a grid of θ in steps of π/180 (σ''s
/// magnitude is at most `Σ 2|o_f|²`, which bounds the grid's miss) and returned with that
/// margin. Structural: 8; structural-shear: 12 (Gershgorin says 16).
pub fn laplacian_bound(net: &Net) -> f64 {
    let offs: Vec<(f64, f64)> = net
        .families
        .iter()
        .map(|f| (f.di as f64, f.dj as f64))
        .collect();
    let curv: f64 = offs.iter().map(|(a, b)| 2.0 * (a * a + b * b)).sum();
    let steps = 180;
    let d = std::f64::consts::PI / steps as f64;
    let mut best = 0.0f64;
    for a in 0..=steps {
        for b in 0..=2 * steps {
            let (tx, ty) = (a as f64 * d, b as f64 * d - std::f64::consts::PI);
            let s: f64 = offs
                .iter()
                .map(|(di, dj)| 2.0 * (1.0 - (tx * di + ty * dj).cos()))
                .sum();
            best = best.max(s);
        }
    }
    // The grid point nearest the maximum is within d/√2 of it; there the gradient is 0, so
    // σ falls short by at most curv × (d/√2)² / 2.
    best + curv * d * d / 4.0
}

/// One pass over the state: what the divergence check and the stability estimate need. It
/// reads positions and velocities once, as sums a compiler can vectorise; which particle is
/// non-finite or fastest is looked up only when a message needs it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Monitor {
    /// Some position or velocity is not finite (a sum went non-finite).
    nonfinite: bool,
    /// Kinetic energy, net and ball.
    kinetic: f64,
    /// Work done by gravity since the last rebase, Σ m g·(x − x_start).
    gravity_work: f64,
}

impl Default for Monitor {
    fn default() -> Self {
        Monitor {
            nonfinite: false,
            kinetic: 0.0,
            gravity_work: 0.0,
        }
    }
}

/// One chunk's share of a [`Monitor`] pass.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MonitorPart {
    /// Σ |v|² over the chunk's net particles.
    v2: f64,
    /// Σ x per axis.
    sx: [f64; 3],
}

impl Default for MonitorPart {
    fn default() -> Self {
        MonitorPart {
            v2: 0.0,
            sx: [0.0; 3],
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// Contact springs active during the step.
    pub contacts: usize,
    /// Springs that broke at the end of the step.
    pub broken: usize,
}

struct GoalDynamics<'a> {
    net: &'a Net,
    contact: &'a Contact,
    inv_mass: &'a [f64],
    gravity: [f64; 3],
    contacts: usize,
}

impl Dynamics for GoalDynamics<'_> {
    fn accelerations(&mut self, s: &State, a: &mut Vec3s) {
        let n = self.net.len();
        for ax in a.iter_mut() {
            ax.fill(0.0);
        }
        self.net.add_spring_forces(&s.x, &s.v, a);
        self.contacts = self.contact.add_forces(&s.x, n, a);
        let g = self.gravity;
        for (axis, arr) in a.iter_mut().enumerate() {
            let gi = g[axis];
            let scale = |(f, &w): (&mut f64, &f64)| {
                *f = if w > 0.0 { *f * w + gi } else { 0.0 };
            };
            if arr.len() < PARALLEL_THRESHOLD {
                arr.iter_mut().zip(self.inv_mass).for_each(scale);
            } else {
                arr.par_iter_mut().zip(self.inv_mass).for_each(scale);
            }
        }
    }
}

impl GoalSim {
    /// Builds the simulator of a validated goal scene.
    pub fn new(scene: &Scene) -> Result<GoalSim, SceneError> {
        if scene.kind() != SceneKind::Goal {
            return Err(SceneError::invalid(
                "sea",
                "present",
                "this is a sea scene, not a goal-net scene",
            ));
        }
        scene.validate()?;
        let net = Net::new(&scene.net_or_default());
        let b = scene.ball_or_default();
        let ball = Ball {
            radius: b.radius,
            mass: b.goal_mass(),
        };
        let n = net.len();
        let rest = net.rest_positions();
        let mut state = State::zeros(n + 1);
        for a in 0..3 {
            state.x[a][..n].copy_from_slice(&rest[a]);
        }
        state.x[2][n] = b.distance;
        for a in 0..3 {
            state.v[a][n] = b.velocity[a];
        }
        let mut inv_mass: Vec<f64> = net
            .pinned
            .iter()
            .map(|&p| if p { 0.0 } else { 1.0 / net.node_mass })
            .collect();
        inv_mass.push(1.0 / ball.mass);
        let initial_springs = net.live_springs();
        let window = ((TEAR_WINDOW / scene.sim.dt).ceil() as usize).clamp(1, 1_000_000);
        let smin = net.spacing[0].min(net.spacing[1]);
        let n_all = n + 1;
        Ok(GoalSim {
            contact: Contact::new(&scene.contact_or_default()),
            gravity: scene.gravity,
            dt: scene.sim.dt,
            substeps: scene.sim.substeps,
            integrator: scene.sim.integrator,
            state,
            inv_mass,
            rest,
            time: 0.0,
            steps: 0,
            contacts: 0,
            broken: 0,
            initial_springs,
            start_side: 1.0,
            cg_iterations: 0,
            cg_residual: 0.0,
            cg_tolerance: scene.sim.cg_tolerance,
            cg_max_iterations: scene.sim.cg_max_iterations,
            substeps_taken: 0,
            stability_limit: f64::INFINITY,
            impulses: 0,
            horizon: scene.sim.duration,
            scratch: Scratch::new(n_all),
            implicit: ImplicitEuler::default(),
            sweep: SweepScratch::default(),
            x_prev: integrate::zeros3(n_all),
            sx_start: [0.0; 3],
            ball_start: [0.0; 3],
            energy0: 0.0,
            // One spring stretched by a thousandth of the spacing: motion below is rest.
            energy_floor: 0.5 * net.stiffness * (1e-3 * smin).powi(2),
            tear_ring: vec![0; window],
            tear_pos: 0,
            tear_sum: 0,
            deg_max: 0,
            deg_min: 0,
            deg: Vec::new(),
            lambda_l: laplacian_bound(&net),
            monitor: Monitor::default(),
            monitor_parts: vec![MonitorPart::default(); n.div_ceil(MONITOR_CHUNK).max(1)],
            fused: FusedScratch::default(),
            pending_tear: Vec::new(),
            known_finite: false,
            fused_sums: None,
            net,
            ball,
        }
        .started())
    }

    /// Finishes construction: degrees, the first monitor pass, the initial energy.
    fn started(mut self) -> GoalSim {
        self.rebase();
        self
    }

    /// Makes the present state the divergence check's reference. The first
    /// [`GoalSim::step`] does it by itself (so a state edited before the run, e.g. a plucked
    /// net, is measured right); call it after editing [`GoalSim::state`] (or the net) by hand
    /// in the middle of a run. The energy bound of [`GoalSim::step`] counts from the kinetic
    /// and elastic energy of the state at the last rebase and the work gravity did since.
    pub fn rebase(&mut self) {
        // The state may have been edited since the last sweep: measure it afresh.
        self.fused_sums = None;
        self.update_degrees();
        let n = self.net.len();
        for a in 0..3 {
            self.sx_start[a] = self.state.x[a][..n].iter().sum();
            self.ball_start[a] = self.state.x[a][n];
        }
        self.monitor = self.scan();
        self.energy0 = self.net_kinetic_energy()
            + self.ball_kinetic_energy()
            + self.spring_energy()
            + self.contact_energy();
    }

    /// The energy the divergence check allows, now: the kinetic and elastic energy at the last
    /// [`GoalSim::rebase`] plus the work gravity has done since (see [`GoalSim::step`]).
    pub fn energy_budget(&self) -> f64 {
        self.energy0 + self.monitor.gravity_work
    }

    /// Recomputes the most and fewest live springs at a free particle.
    fn update_degrees(&mut self) {
        let mut deg = std::mem::take(&mut self.deg);
        self.net.degrees_into(&mut deg);
        let free = deg
            .iter()
            .zip(&self.net.pinned)
            .filter(|(_, &p)| !p)
            .map(|(&d, _)| d);
        self.deg_max = free.clone().max().unwrap_or(0);
        self.deg_min = free.filter(|&d| d > 0).min().unwrap_or(0);
        self.deg = deg;
    }

    /// Bounds on the stiffness and damping at the present state (see [`StiffnessBounds`]).
    /// With λ_L ≥ λ_max of the net's graph Laplacian L ([`laplacian_bound`], or Gershgorin's
    /// 2 × the most springs at a particle if smaller): each spring's stiffness block is ≤ k I
    /// (its definite part; see [`crate::implicit`]) so `K_net ≤ k L ⊗ I`, and each damping
    /// block is ≤ kd I so `D ≤ kd L ⊗ I`; hence `ω² ≤ k λ_L / m + ω_c²` and `γ ≤ kd λ_L / m`,
    /// with ω_c² the contact springs' Gershgorin bound (`k_c/m + k_c/√(mM)` on a particle's
    /// row, `n_c (k_c/M + k_c/√(mM))` on the ball's, n_c the contacts of the last step).
    /// The contact spring counts when the ball can reach a particle within the next step: its
    /// centre is within the activation distance of the net's bounding box, grown by how far
    /// the ball and the fastest particle travel in `dt`.
    pub fn stiffness_bounds(&self) -> StiffnessBounds {
        let m = self.net.node_mass;
        let big_m = self.ball.mass;
        let (k, kd) = (self.net.stiffness, self.net.damping);
        let (lo, hi, vmax2) = self.extent();
        let c = self.ball_position();
        let vb = self.ball_velocity();
        let reach = self.contact.activation_distance
            + self.dt * ((vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]).sqrt() + vmax2.sqrt());
        let gap2: f64 = (0..3)
            .map(|a| {
                let g = (lo[a] - c[a]).max(c[a] - hi[a]).max(0.0);
                g * g
            })
            .sum();
        let near = gap2 <= reach * reach || self.contacts > 0;
        let kc = if near { self.contact.stiffness } else { 0.0 };
        let nc = self.contacts.max(1) as f64;
        let (lam, dmin) = (
            self.lambda_l.min(2.0 * self.deg_max as f64),
            self.deg_min as f64,
        );
        let cross = kc / (m * big_m).sqrt();
        let omega2 = k * lam / m + (kc / m + cross).max(nc * (kc / big_m + cross));
        let gamma = kd * lam / m;
        let min_damping_ratio =
            if kd > 0.0 && self.net.damping_mode == DampingMode::Relative && dmin > 0.0 {
                kd * dmin / (k * dmin + kc)
            } else {
                0.0
            };
        StiffnessBounds {
            omega2,
            gamma,
            min_damping_ratio,
            horizon: self.horizon,
        }
    }

    /// Sets the length of the run, s, that `sim.substeps = "auto"` plans explicit Euler's
    /// energy-growth budget for (the default is `sim.duration`).
    pub fn set_horizon(&mut self, seconds: f64) {
        self.horizon = seconds;
    }

    /// Index of the ball in [`GoalSim::state`].
    pub fn ball_index(&self) -> usize {
        self.net.len()
    }

    /// The ball's centre.
    pub fn ball_position(&self) -> [f64; 3] {
        self.state.position(self.ball_index())
    }

    /// The ball's velocity.
    pub fn ball_velocity(&self) -> [f64; 3] {
        self.state.velocity(self.ball_index())
    }

    /// One step of `dt`:
    /// 1. the sub-step count: the fixed `sim.substeps`, or for `"auto"` the fewest that keep
    ///    the integrator below its stability limit ([`integrate::auto_substeps`] on
    ///    [`GoalSim::stiffness_bounds`]); then, for each sub-step of `h = dt / count`:
    /// 2. forces and integration: springs, damping, contact springs, gravity, with the chosen
    ///    integrator (implicit Euler: [`crate::implicit`]);
    /// 3. with `contact.mode = "swept"`, the swept ball-versus-particle test over the sub-step
    ///    ([`Contact::sweep`]);
    /// 4. tear: springs over the break force are removed in one deferred pass;
    ///
    /// and then
    /// 5. check: the run stops with an error naming the step when
    ///    - a position or velocity is not finite ([`SimError::NonFinite`]);
    ///    - the kinetic energy exceeds [`ENERGY_FACTOR`] × the energy the scene ever had
    ///      ([`SimError::Diverged`]). Springs, contacts and damping cannot add energy and pins
    ///      do no work, so physically `kinetic + elastic ≤ E0 + W_g(t)`, with E0 the kinetic
    ///      and elastic energy at the start and `W_g = Σ m g·(x − x_start)` the work gravity
    ///      has done (exact for uniform gravity). Any particle faster than
    ///      `√(2 · factor · (E0 + W_g) / m)` breaks the same bound, which is what a local
    ///      blow-up shows first; the message names the fastest particle;
    ///    - runaway tearing ([`SimError::Diverged`]): at least [`TEAR_FRACTION`] of the
    ///      springs (and [`TEAR_MIN`]) broke within the last [`TEAR_WINDOW`] while the
    ///      sub-step is above the integrator's estimated stability limit
    ///      ([`GoalSim::stability_limit`]). An unstable mode of a tearable net does not reach
    ///      NaN: it grows until its springs snap, which removes it. So many springs broke,
    ///      with the integrator past its limit, is the instability's signature; below the
    ///      limit the same tearing is the physics (a hard hit), and is let be.
    pub fn step(&mut self) -> Result<StepInfo, SimError> {
        if self.steps == 0 {
            // The state may have been edited since construction (a plucked net): measure the
            // energy budget from the state the run really starts from.
            self.rebase();
        }
        // The bounds cost a pass over the state: taken when "auto" needs them or springs broke
        // lately (the tearing check's gate), else only if a check asks (see `limit`).
        self.stability_limit = f64::NAN;
        let mut subs = match self.substeps {
            Substeps::Fixed(k) => k.max(1),
            Substeps::Auto => 1,
        };
        if self.substeps == Substeps::Auto || self.tear_sum > 0 {
            let bounds = self.stiffness_bounds();
            self.stability_limit = integrate::stable_step(self.integrator, &bounds);
            if self.substeps == Substeps::Auto {
                subs = integrate::auto_substeps(self.integrator, self.dt, &bounds);
            }
        }
        self.substeps_taken = subs;
        let h = self.dt / subs as f64;
        let mut info = StepInfo::default();
        self.cg_iterations = 0;
        self.cg_residual = 0.0;
        self.impulses = 0;
        for _ in 0..subs {
            let swept = self.contact.mode == ContactMode::Swept;
            if swept {
                for (d, s) in self.x_prev.iter_mut().zip(&self.state.x) {
                    d.copy_from_slice(s);
                }
            }
            self.integrate(h);
            if swept {
                self.fused_sums = None;
                self.impulses += self.contact.sweep(
                    self.ball.radius,
                    &self.x_prev,
                    &mut self.state,
                    &self.inv_mass,
                    h,
                    &mut self.sweep,
                );
            }
            info.contacts = info.contacts.max(self.contacts);
            let broke = self.tear();
            if broke > 0 {
                self.update_degrees();
            }
            info.broken += broke;
        }
        // What the step reports: the most contact springs of any of its sub-steps.
        self.contacts = info.contacts;
        self.steps += 1;
        self.time = self.steps as f64 * self.dt;
        self.tear_sum -= self.tear_ring[self.tear_pos] as usize;
        self.tear_ring[self.tear_pos] = info.broken.min(u32::MAX as usize) as u32;
        self.tear_sum += info.broken;
        self.tear_pos = (self.tear_pos + 1) % self.tear_ring.len();
        self.monitor = self.scan();
        self.check(h)?;
        Ok(info)
    }

    /// Stages 1 and 2: forces and integration over `h`. The springs over the break force at
    /// the start of the sub-step (the positions the forces came from) are marked for stage 3.
    fn integrate(&mut self, h: f64) {
        self.known_finite = false;
        self.fused_sums = None;
        if self.integrator == Integrator::ImplicitEuler {
            self.pending_tear = self.net.over_limit(&self.state.x);
            let sys = ImplicitSystem {
                net: &self.net,
                contact: &self.contact,
                inv_mass: &self.inv_mass,
                gravity: self.gravity,
                tolerance: self.cg_tolerance,
                max_iterations: self.cg_max_iterations,
            };
            let r = self.implicit.step(&sys, &mut self.state, h);
            self.cg_iterations += r.iterations;
            self.cg_residual = self.cg_residual.max(r.relative_residual);
            self.contacts = r.contacts;
            return;
        }
        if self.integrator == Integrator::SymplecticEuler
            && self.contact.mode == ContactMode::Springs
        {
            self.fused_symplectic(h);
            return;
        }
        self.known_finite = false;
        self.pending_tear = self.net.over_limit(&self.state.x);
        let mut d = GoalDynamics {
            net: &self.net,
            contact: &self.contact,
            inv_mass: &self.inv_mass,
            gravity: self.gravity,
            contacts: 0,
        };
        integrate::step(
            self.integrator,
            &mut self.state,
            h,
            &mut self.scratch,
            &mut d,
        );
        self.contacts = d.contacts;
    }

    /// Symplectic Euler through the net's fused sweep (each spring evaluated once, one pass
    /// over memory); the ball is updated here from the summed contact force.
    fn fused_symplectic(&mut self, h: f64) {
        let n = self.net.len();
        let ball = self.ball_position();
        let rep = self.net.fused_symplectic_step(
            &mut self.state.x,
            &mut self.state.v,
            &self.inv_mass,
            self.gravity,
            &self.contact,
            ball,
            h,
            &mut self.fused,
        );
        let w = self.inv_mass[n];
        for a in 0..3 {
            let vn = self.state.v[a][n] + h * (rep.ball_force[a] * w + self.gravity[a]);
            self.state.v[a][n] = vn;
            self.state.x[a][n] += h * vn;
        }
        self.contacts = rep.contacts;
        self.fused_sums = Some(MonitorPart {
            v2: rep.v2,
            sx: rep.sx,
        });
        self.pending_tear = rep.over_limit;
        self.known_finite = rep.finite
            && self
                .state
                .x
                .iter()
                .chain(&self.state.v)
                .all(|a| a[n].is_finite());
    }

    /// Stage 3: tearing — the springs marked in stage 1 are removed in one pass.
    fn tear(&mut self) -> usize {
        let marks = std::mem::take(&mut self.pending_tear);
        let k = self.net.cut_marked(&marks);
        self.pending_tear = marks;
        self.pending_tear.clear();
        self.broken += k;
        k
    }

    /// One pass over the state (see [`Monitor`]), in fixed chunks summed in order.
    fn scan(&mut self) -> Monitor {
        if let Some(p) = self.fused_sums.take() {
            return self.monitor_from(p.v2, p.sx);
        }
        let n = self.net.len();
        let (x, v) = (&self.state.x, &self.state.v);
        let chunk = |c: usize, out: &mut MonitorPart| {
            let r = c * MONITOR_CHUNK..((c + 1) * MONITOR_CHUNK).min(n);
            let mut m = MonitorPart::default();
            for a in 0..3 {
                m.sx[a] = x[a][r.clone()].iter().sum();
            }
            let (vx, vy, vz) = (&v[0][r.clone()], &v[1][r.clone()], &v[2][r]);
            m.v2 = vx
                .iter()
                .zip(vy)
                .zip(vz)
                .map(|((a, b), c)| a * a + b * b + c * c)
                .sum();
            *out = m;
        };
        let parts = &mut self.monitor_parts;
        if n >= PARALLEL_THRESHOLD {
            parts
                .par_iter_mut()
                .enumerate()
                .for_each(|(c, o)| chunk(c, o));
        } else {
            parts.iter_mut().enumerate().for_each(|(c, o)| chunk(c, o));
        }
        let (mut v2, mut sx) = (0.0, [0.0; 3]);
        for p in parts.iter() {
            v2 += p.v2;
            for a in 0..3 {
                sx[a] += p.sx[a];
            }
        }
        self.monitor_from(v2, sx)
    }

    /// The monitor from the net's Σ|v|² and Σx (a pass of [`GoalSim::scan`], or the fused
    /// sweep's own sums) and the ball.
    fn monitor_from(&self, v2: f64, sx: [f64; 3]) -> Monitor {
        let mut total = Monitor::default();
        let (c, vb) = (self.ball_position(), self.ball_velocity());
        let (m, big_m, g) = (self.net.node_mass, self.ball.mass, self.gravity);
        total.kinetic =
            0.5 * m * v2 + 0.5 * big_m * (vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]);
        total.gravity_work = (0..3)
            .map(|a| g[a] * (m * (sx[a] - self.sx_start[a]) + big_m * (c[a] - self.ball_start[a])))
            .sum();
        // A NaN or infinity anywhere makes its sum non-finite (0 × inf included).
        total.nonfinite = !(v2.is_finite()
            && sx.iter().all(|u| u.is_finite())
            && c.iter().chain(&vb).all(|u| u.is_finite()));
        total
    }

    /// The net's bounding box and its particles' largest speed² (min and max are exact in
    /// any order: the same bits whatever the thread count).
    fn extent(&self) -> ([f64; 3], [f64; 3], f64) {
        let n = self.net.len();
        let (x, v) = (&self.state.x, &self.state.v);
        let part = |r: std::ops::Range<usize>| {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for a in 0..3 {
                for &u in &x[a][r.clone()] {
                    lo[a] = lo[a].min(u);
                    hi[a] = hi[a].max(u);
                }
            }
            let top = r
                .map(|p| v[0][p] * v[0][p] + v[1][p] * v[1][p] + v[2][p] * v[2][p])
                .fold(0.0, f64::max);
            (lo, hi, top)
        };
        let merge = |a: ([f64; 3], [f64; 3], f64), b: ([f64; 3], [f64; 3], f64)| {
            (
                [a.0[0].min(b.0[0]), a.0[1].min(b.0[1]), a.0[2].min(b.0[2])],
                [a.1[0].max(b.1[0]), a.1[1].max(b.1[1]), a.1[2].max(b.1[2])],
                a.2.max(b.2),
            )
        };
        if n >= PARALLEL_THRESHOLD {
            (0..n.div_ceil(MONITOR_CHUNK))
                .into_par_iter()
                .map(|c| part(c * MONITOR_CHUNK..((c + 1) * MONITOR_CHUNK).min(n)))
                .reduce(|| part(0..0), merge)
        } else {
            part(0..n)
        }
    }

    /// The estimated stability limit of the present state, computed if this step has not yet.
    fn limit(&mut self) -> f64 {
        if self.stability_limit.is_nan() {
            self.stability_limit =
                integrate::stable_step(self.integrator, &self.stiffness_bounds());
        }
        self.stability_limit
    }

    /// The first particle (the ball last) with a non-finite position or velocity.
    fn first_nonfinite(&self) -> Option<usize> {
        (0..self.state.len()).find(|&p| {
            let (x, v) = (self.state.position(p), self.state.velocity(p));
            !x.iter().chain(&v).all(|u| u.is_finite())
        })
    }

    /// The fastest net particle.
    fn fastest(&self) -> usize {
        let v = &self.state.v;
        (0..self.net.len())
            .max_by(|&a, &b| {
                let s = |p: usize| v[0][p] * v[0][p] + v[1][p] * v[1][p] + v[2][p] * v[2][p];
                s(a).total_cmp(&s(b))
            })
            .unwrap_or(0)
    }

    fn who(&self, p: usize) -> String {
        if p == self.net.len() {
            "the ball".to_string()
        } else {
            format!(
                "particle {p} (i {}, j {})",
                p % self.net.nx,
                p / self.net.nx
            )
        }
    }

    fn diverged(&self, what: String) -> SimError {
        SimError::Diverged {
            step: self.steps,
            time: self.time,
            what,
            dt: self.dt,
            integrator: self.integrator.name().to_string(),
        }
    }

    /// How the (sub-)step compares with the integrator's stability limit, for messages.
    fn limit_note(&self, h: f64) -> String {
        if h > self.stability_limit {
            format!(
                "; the (sub-)step {h:e} s is above the estimated stability limit {:.3e} s of {} for this net",
                self.stability_limit,
                self.integrator.name()
            )
        } else {
            String::new()
        }
    }

    /// Stage 5: the checks of [`GoalSim::step`].
    fn check(&mut self, h: f64) -> Result<(), SimError> {
        let mon = self.monitor;
        // The fused step's own finiteness check must agree with the monitor's.
        debug_assert!(!self.known_finite || !mon.nonfinite);
        if let Some(p) = mon.nonfinite.then(|| self.first_nonfinite()).flatten() {
            let (x, v) = (self.state.position(p), self.state.velocity(p));
            let (what, value) = if x.iter().all(|u| u.is_finite()) {
                ("velocity", v)
            } else {
                ("position", x)
            };
            return Err(SimError::NonFinite {
                step: self.steps,
                time: self.time,
                what: format!("{} {what}", self.who(p)),
                value: format!("{value:?}"),
                dt: self.dt,
                integrator: self.integrator.name().to_string(),
            });
        }
        let avail = (self.energy0 + mon.gravity_work).max(0.0);
        let bound = ENERGY_FACTOR * avail + self.energy_floor;
        if mon.kinetic > bound {
            self.limit();
            let fastest = self.fastest();
            let vmax = self
                .state
                .velocity(fastest)
                .iter()
                .map(|u| u * u)
                .sum::<f64>()
                .sqrt();
            let vlim = (2.0 * bound / self.net.node_mass).sqrt();
            return Err(self.diverged(format!(
                "the kinetic energy {:.4e} exceeds {ENERGY_FACTOR} x the energy the scene ever had \
                 ({:.4e}: {:.4e} at the start plus {:.4e} of work by gravity), which springs, \
                 damping and contacts cannot create; the fastest, {}, moves at {vmax:.4e} units/s \
                 (energy allows at most {vlim:.4e}){}",
                mon.kinetic,
                avail,
                self.energy0,
                mon.gravity_work,
                self.who(fastest),
                self.limit_note(h)
            )));
        }
        let tear_limit =
            ((TEAR_FRACTION * self.initial_springs as f64).ceil() as usize).max(TEAR_MIN);
        if self.tear_sum >= tear_limit && h > self.limit() {
            let window = self.tear_ring.len().min(self.steps as usize) as f64 * self.dt;
            return Err(self.diverged(format!(
                "runaway tearing: {} springs broke in the last {window:.3} s (of {} at the start) \
                 while the (sub-)step {h:e} s is above the estimated stability limit {:.3e} s of \
                 {} for this net, so the tearing is the integrator's instability, not the \
                 physics",
                self.tear_sum,
                self.initial_springs,
                self.stability_limit,
                self.integrator.name()
            )));
        }
        Ok(())
    }

    /// Kinetic energy of the net's particles.
    pub fn net_kinetic_energy(&self) -> f64 {
        let n = self.net.len();
        let v = &self.state.v;
        let m = self.net.node_mass;
        let sum = |p: usize| v[0][p] * v[0][p] + v[1][p] * v[1][p] + v[2][p] * v[2][p];
        let total: f64 = if n < PARALLEL_THRESHOLD {
            (0..n).map(sum).sum()
        } else {
            // Fixed chunks summed in order: the same bits whatever the thread count.
            let parts: Vec<f64> = (0..n.div_ceil(4096))
                .into_par_iter()
                .map(|c| (c * 4096..((c + 1) * 4096).min(n)).map(sum).sum::<f64>())
                .collect();
            parts.iter().sum()
        };
        0.5 * m * total
    }

    /// Kinetic energy of the ball.
    pub fn ball_kinetic_energy(&self) -> f64 {
        let v = self.ball_velocity();
        0.5 * self.ball.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    }

    /// Elastic energy stored in the live springs, ½ k (l − L)².
    pub fn spring_energy(&self) -> f64 {
        let x = &self.state.x;
        let k = self.net.stiffness;
        let mut e = 0.0;
        self.net.for_each_spring(|a, b, fam| {
            let d = [x[0][b] - x[0][a], x[1][b] - x[1][a], x[2][b] - x[2][a]];
            let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            e += 0.5 * k * (l - fam.rest_length).powi(2);
        });
        e
    }

    /// Elastic energy stored in the contact springs.
    pub fn contact_energy(&self) -> f64 {
        let n = self.net.len();
        let c = self.ball_position();
        let (k, r) = (self.contact.stiffness, self.contact.rest_length);
        (0..n)
            .map(|p| {
                let d = [
                    self.state.x[0][p] - c[0],
                    self.state.x[1][p] - c[1],
                    self.state.x[2][p] - c[2],
                ];
                let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if l < self.contact.activation_distance && l < r {
                    0.5 * k * (r - l).powi(2)
                } else {
                    0.0
                }
            })
            .sum()
    }

    /// Total mechanical energy: kinetic (net and ball), springs, contacts, and the potential
    /// of gravity.
    pub fn total_energy(&self) -> f64 {
        let n = self.net.len();
        let g = self.gravity;
        let mut pot = 0.0;
        for p in 0..=n {
            let m = if p == n {
                self.ball.mass
            } else if self.inv_mass[p] > 0.0 {
                self.net.node_mass
            } else {
                0.0
            };
            let x = self.state.position(p);
            pot -= m * (g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
        }
        self.net_kinetic_energy()
            + self.ball_kinetic_energy()
            + self.spring_energy()
            + self.contact_energy()
            + pot
    }

    /// Total linear momentum of net and ball.
    pub fn momentum(&self) -> [f64; 3] {
        let n = self.net.len();
        let mut p = [0.0; 3];
        for i in 0..=n {
            let m = if i == n {
                self.ball.mass
            } else {
                self.net.node_mass
            };
            for a in 0..3 {
                p[a] += m * self.state.v[a][i];
            }
        }
        p
    }

    /// The largest distance of any net particle from its rest position, now.
    pub fn deflection(&self) -> f64 {
        let n = self.net.len();
        let (x, r) = (&self.state.x, &self.rest);
        let d = |p: usize| {
            let a = x[0][p] - r[0][p];
            let b = x[1][p] - r[1][p];
            let c = x[2][p] - r[2][p];
            a * a + b * b + c * c
        };
        let m = if n < PARALLEL_THRESHOLD {
            (0..n).map(d).fold(0.0, f64::max)
        } else {
            (0..n).into_par_iter().map(d).reduce(|| 0.0, f64::max)
        };
        m.sqrt()
    }

    /// Where the ball is relative to the net: see [`Outcome`].
    pub fn outcome(&self) -> Outcome {
        let side = self.ball_position()[2] * self.start_side;
        let toward = self.ball_velocity()[2] * self.start_side;
        if side < 0.0 && toward < 0.0 {
            Outcome::PassedThrough
        } else if side > 0.0 && toward > 0.0 {
            Outcome::Bounced
        } else {
            Outcome::Caught
        }
    }

    /// Runs `steps` steps, recording the figures of a run.
    pub fn run(&mut self, steps: u64) -> Result<GoalSummary, SimError> {
        let mut rec = GoalRecorder::new(self);
        for _ in 0..steps {
            self.step()?;
            rec.observe(self);
        }
        Ok(rec.summary(self, "scene"))
    }
}

/// Where the ball ended up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Beyond the net's rest plane, still moving away from its start side.
    PassedThrough,
    /// On its start side, moving back.
    Bounced,
    /// Anything else: held by the net, or at rest in it.
    Caught,
}

impl Outcome {
    /// The snake_case name used in outputs.
    pub fn name(self) -> &'static str {
        match self {
            Outcome::PassedThrough => "passed_through",
            Outcome::Bounced => "bounced",
            Outcome::Caught => "caught",
        }
    }
}

/// Figures of the net at the end of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NetSummary {
    /// Layout name.
    pub layout: String,
    /// Particles.
    pub particles: usize,
    /// Springs at the start.
    pub springs: usize,
    /// Springs broken during the run.
    pub broken: usize,
    /// Free particles that lost every spring.
    pub detached: usize,
    /// Largest distance of any particle from its rest position over the run.
    pub max_deflection: f64,
    /// The net's kinetic energy at the end.
    pub kinetic_energy: f64,
    /// Earliest time after which the net's kinetic energy stays at or below 1/1000 of its
    /// peak, to the end; `None` if it never does.
    pub rest_time: Option<f64>,
}

/// Figures of the ball at the end of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BallSummary {
    /// Where it ended up.
    pub outcome: Outcome,
    /// Centre at the end.
    pub position: [f64; 3],
    /// Velocity at the end.
    pub velocity: [f64; 3],
    /// Most contact springs active at once.
    pub max_contacts: usize,
    /// Time of the first step with a contact spring.
    pub first_contact_time: Option<f64>,
}

/// The summary of a goal run, as `deforma run --json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoalSummary {
    /// Scene name.
    pub scene: String,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time, s.
    pub time: f64,
    /// The net.
    pub net: NetSummary,
    /// The ball.
    pub ball: BallSummary,
}

/// Gathers the figures of a run, one observation per step.
#[derive(Debug, Clone)]
pub struct GoalRecorder {
    /// (time, net kinetic energy) after each step, the start included.
    pub energy: Vec<(f64, f64)>,
    /// Largest deflection so far.
    pub max_deflection: f64,
    /// Most contacts so far.
    pub max_contacts: usize,
    /// First time with a contact.
    pub first_contact_time: Option<f64>,
}

impl GoalRecorder {
    /// Starts recording from the simulator's present state.
    pub fn new(sim: &GoalSim) -> GoalRecorder {
        GoalRecorder {
            energy: vec![(sim.time, sim.net_kinetic_energy())],
            max_deflection: sim.deflection(),
            max_contacts: 0,
            first_contact_time: None,
        }
    }

    /// Records the state after a step.
    pub fn observe(&mut self, sim: &GoalSim) {
        self.energy.push((sim.time, sim.net_kinetic_energy()));
        self.max_deflection = self.max_deflection.max(sim.deflection());
        self.max_contacts = self.max_contacts.max(sim.contacts);
        if sim.contacts > 0 && self.first_contact_time.is_none() {
            self.first_contact_time = Some(sim.time);
        }
    }

    /// The rest time of the energy history so far (see [`NetSummary::rest_time`]).
    pub fn rest_time(&self) -> Option<f64> {
        let peak = self.energy.iter().map(|e| e.1).fold(0.0, f64::max);
        let limit = peak / 1000.0;
        let mut t = None;
        for &(time, e) in self.energy.iter().rev() {
            if e <= limit {
                t = Some(time);
            } else {
                break;
            }
        }
        t
    }

    /// The summary of the run so far.
    pub fn summary(&self, sim: &GoalSim, scene: &str) -> GoalSummary {
        GoalSummary {
            scene: scene.to_string(),
            steps: sim.steps,
            time: sim.time,
            net: NetSummary {
                layout: sim.net.layout.name().to_string(),
                particles: sim.net.len(),
                springs: sim.initial_springs,
                broken: sim.broken,
                detached: sim.net.detached(),
                max_deflection: self.max_deflection,
                kinetic_energy: sim.net_kinetic_energy(),
                rest_time: self.rest_time(),
            },
            ball: BallSummary {
                outcome: sim.outcome(),
                position: sim.ball_position(),
                velocity: sim.ball_velocity(),
                max_contacts: self.max_contacts,
                first_contact_time: self.first_contact_time,
            },
        }
    }
}

//! The goal-net simulator (Part 1): a net, a ball shot at it, contact springs between them.
//! [`GoalSim::step`] advances it; [`GoalRecorder`] gathers the figures a run reports.

use crate::body::Ball;
use crate::collide::SelfCollision;
use crate::contact::{Contact, ContactMode, SweepScratch};
use crate::error::{SceneError, SimError};
use crate::forces::{Extra, ForceList, ForceTerm, Gravity};
use crate::implicit::{ImplicitEuler, ImplicitSystem};
use crate::integrate::{self, Dynamics, Scratch, State, StiffnessBounds};
use crate::integrate::{Integrator, Precision, Substeps};
use crate::net::DampingMode;
use crate::net::{FusedScratch, Net};
use crate::par::parallel;
use crate::scene::{Scene, SceneKind};
use crate::wind::Wind;
use crate::Vec3s;
use rayon::prelude::*;

mod access;
mod bounds;
mod energy;
mod hands;
mod monitor;
mod record;

pub use bounds::laplacian_bound;
use monitor::{Monitor, MonitorPart, MONITOR_CHUNK};
pub use record::{BallSummary, GoalRecorder, GoalSummary, NetSummary, Outcome};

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

/// A net hit by a ball. Particles `0..net.len()` of [`GoalSim::state`] are the net's, the last
/// one is the ball's centre.
#[derive(Debug, Clone)]
pub struct GoalSim {
    /// The net's topology and parameters.
    net: Net,
    /// The ball.
    ball: Ball,
    /// Every force besides the net's springs: gravity, the contact springs, extras.
    forces: ForceList,
    /// Time step, s.
    dt: f64,
    /// Sub-steps per step.
    substeps: Substeps,
    /// Integrator.
    integrator: Integrator,
    /// Positions and velocities: the net's particles, then the ball.
    state: State,
    /// Inverse mass of each particle of `state` (0 for pinned ones).
    inv_mass: Vec<f64>,
    /// Rest positions of the net's particles.
    rest: Vec3s,
    /// Simulated time, s.
    time: f64,
    /// Steps taken.
    steps: u64,
    /// Contact springs that existed at the last force evaluation.
    contacts: usize,
    /// Springs broken since the start.
    broken: usize,
    /// Springs cut by hand ([`GoalSim::cut`]), counted apart from the torn ones.
    cuts: usize,
    /// Whether the ball has touched the net (a contact spring or a swept impulse) since it
    /// was shot.
    touched: bool,
    /// The scene's events, in time order, and the next one due.
    events: Vec<crate::events::Event>,
    next_event: usize,
    /// Springs at the start.
    initial_springs: usize,
    /// Which side of the net's plane the ball started on: +1 or −1 (along z).
    start_side: f64,
    /// Implicit-integrator CG iterations of the last step, all its sub-steps together (0 for
    /// explicit integrators).
    cg_iterations: u32,
    /// The largest relative CG residual of the last step's sub-steps (0 for explicit ones).
    cg_residual: f64,
    /// CG stops below this relative residual (`sim.cg_tolerance`).
    cg_tolerance: f64,
    /// CG iteration cap per sub-step (`sim.cg_max_iterations`).
    cg_max_iterations: u32,
    /// Sub-steps the last step took (the count `sim.substeps = "auto"` chose, or the fixed one).
    substeps_taken: u32,
    /// The estimated stability limit of the integrator at the last step, s (a sub-step above it
    /// is unstable; `inf` for implicit Euler): see [`integrate::stable_step`]. It costs a pass
    /// over the state, so it is only taken when needed: with `sim.substeps = "auto"`, when
    /// springs broke within [`TEAR_WINDOW`], or when a check fails; otherwise NaN. Call
    /// [`GoalSim::stiffness_bounds`] and [`integrate::stable_step`] for it at any time.
    stability_limit: f64,
    /// Swept-contact impulses of the last step (`contact.mode = "swept"`).
    impulses: usize,
    /// The horizon of the explicit-Euler growth budget, s (`sim.duration`; a caller that runs
    /// for another length sets it, see [`GoalSim::set_horizon`]).
    horizon: f64,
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
    /// The f32 sweep's state and scratch (`sim.precision = "f32"`), or `None` in f64.
    single: Option<Box<Single>>,
    /// Springs over the break force at the start of the (sub-)step, removed at its end.
    pending_tear: Vec<(usize, usize)>,
    /// The divergence watch's sums of the state after the last fused sweep (saves a pass).
    fused_sums: Option<MonitorPart>,
    /// Whether the ball is held where it is (`ball.fixed`).
    ball_fixed: bool,
    /// Work the non-conservative terms (the wind) have done on the net since the last rebase,
    /// its positive part, sub-step by sub-step (see [`GoalSim::step`]'s check).
    extra_work: f64,
    /// Net pairs the last step's self-collision projection separated (0 without it).
    self_contacts: usize,
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepInfo {
    /// Contact springs active during the step.
    pub contacts: usize,
    /// Springs that broke at the end of the step.
    pub broken: usize,
}

/// The net's springs and the force list, as accelerations for the explicit integrators.
struct GoalDynamics<'a> {
    net: &'a Net,
    forces: &'a ForceList,
    inv_mass: &'a [f64],
    contacts: usize,
}

impl Dynamics for GoalDynamics<'_> {
    fn accelerations(&mut self, s: &State, a: &mut Vec3s) {
        let n = self.net.len();
        for ax in a.iter_mut() {
            ax.fill(0.0);
        }
        self.net.add_spring_forces(&s.x, &s.v, a);
        self.contacts = self.forces.add_forces(&s.x, &s.v, n, a);
        let g = self.forces.acceleration();
        for (axis, arr) in a.iter_mut().enumerate() {
            let gi = g[axis];
            let scale = |(f, &w): (&mut f64, &f64)| {
                *f = if w > 0.0 { *f * w + gi } else { 0.0 };
            };
            if parallel(arr.len()) {
                arr.par_iter_mut().zip(self.inv_mass).for_each(scale);
            } else {
                arr.iter_mut().zip(self.inv_mass).for_each(scale);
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
        let net_cfg = scene.net_or_default();
        let mut extra = Vec::new();
        if let Some(w) = &scene.wind {
            extra.push(Extra::Wind(Wind::new(w, net.nx, net.ny, net.spacing)));
        }
        if net_cfg.self_collision {
            extra.push(Extra::SelfCollision(SelfCollision::new(
                net_cfg.thickness,
                net_cfg.stiffness,
                net.nx,
                n,
            )));
        }
        let rest = net.rest_positions();
        let mut state = State::zeros(n + 1);
        for a in 0..3 {
            state.x[a][..n].copy_from_slice(&rest[a]);
        }
        state.x[2][n] = b.distance;
        for a in 0..3 {
            // A fixed ball has no velocity (the scene's check refuses one).
            state.v[a][n] = if b.fixed { 0.0 } else { b.velocity[a] };
        }
        let mut inv_mass: Vec<f64> = net
            .pinned
            .iter()
            .map(|&p| if p { 0.0 } else { 1.0 / net.node_mass })
            .collect();
        inv_mass.push(if b.fixed { 0.0 } else { 1.0 / ball.mass });
        let initial_springs = net.live_springs();
        let window = ((TEAR_WINDOW / scene.sim.dt).ceil() as usize).clamp(1, 1_000_000);
        let n_all = n + 1;
        Ok(GoalSim {
            forces: ForceList {
                gravity: Gravity {
                    acceleration: scene.gravity,
                },
                contact: Contact::new(&scene.contact_or_default()),
                extra,
            },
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
            cuts: 0,
            touched: false,
            events: {
                let mut e = scene.events.clone();
                e.sort_by(|a, b| a.at.total_cmp(&b.at));
                e
            },
            next_event: 0,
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
            energy_floor: Self::floor_of(&net),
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
            single: (scene.sim.precision == Precision::F32).then(|| Box::new(Single::new(n))),
            pending_tear: Vec::new(),
            fused_sums: None,
            ball_fixed: b.fixed,
            extra_work: 0.0,
            self_contacts: 0,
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
        // The state may have been edited since the last sweep: measure it afresh (and the f32
        // sweep takes it afresh from the f64 state).
        self.fused_sums = None;
        self.state_edited();
        self.update_degrees();
        let n = self.net.len();
        for a in 0..3 {
            self.sx_start[a] = self.state.x[a][..n].iter().sum();
            self.ball_start[a] = self.state.x[a][n];
        }
        self.monitor = self.scan();
        self.extra_work = 0.0;
        self.energy0 = self.net_kinetic_energy()
            + self.ball_kinetic_energy()
            + self.spring_energy()
            + self.forces_energy();
    }

    /// The energy the divergence check allows, now: the kinetic and elastic energy at the last
    /// [`GoalSim::rebase`] plus the work gravity has done since (see [`GoalSim::step`]).
    pub fn energy_budget(&self) -> f64 {
        self.energy0 + self.monitor.gravity_work + self.extra_work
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
    /// 0. the scene's events due at the step's start ([`crate::events`]: cut, grab, release,
    ///    pin, unpin);
    /// 1. the sub-step count: the fixed `sim.substeps`, or for `"auto"` the fewest that keep
    ///    the integrator below its stability limit ([`integrate::auto_substeps`] on
    ///    [`GoalSim::stiffness_bounds`]); then, for each sub-step of `h = dt / count`:
    /// 2. forces and integration: the net's springs (with damping; [`crate::net::spring`]) and
    ///    the force list (gravity, the contact springs, extras; [`crate::forces`]), with the
    ///    chosen integrator: symplectic Euler through the fused sweep
    ///    ([`Net::fused_symplectic_step`]), explicit Euler and RK4 through the gather
    ///    ([`integrate::step`]), implicit Euler through [`crate::implicit`] — each reads every
    ///    term of the list;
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
        // Stage 0: the scene's events due now (cut, grab, release, pin, unpin).
        self.apply_due_events()
            .map_err(|e| self.diverged(format!("an event failed: {e}")))?;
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
        self.self_contacts = 0;
        for k in 0..subs {
            // (Both extras stages do nothing without extra terms.)
            self.prepare_extras(self.steps as f64 * self.dt + k as f64 * h);
            let swept = self.forces.contact.mode == ContactMode::Swept;
            if swept {
                for (d, s) in self.x_prev.iter_mut().zip(&self.state.x) {
                    d.copy_from_slice(s);
                }
            }
            self.integrate(h);
            if swept {
                // The sweep's bound (see `check_swept_travel`), checked as the run goes: the
                // ball may have been sped up since the scene was read.
                let b = self.ball_index();
                let travel = (0..3)
                    .map(|a| (self.state.x[a][b] - self.x_prev[a][b]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                if travel > self.ball.radius {
                    self.steps += 1;
                    self.time = self.steps as f64 * self.dt;
                    return Err(self.diverged(format!(
                        "swept contact holds the net while the ball travels at most its radius \
                         ({}) per (sub-)step, and it travelled {travel:e}",
                        crate::check::num(self.ball.radius)
                    )));
                }
                self.fused_sums = None;
                self.state_edited();
                self.impulses += self.forces.contact.sweep(
                    self.ball.radius,
                    &self.x_prev,
                    &mut self.state,
                    &self.inv_mass,
                    h,
                    &mut self.sweep,
                );
            }
            self.finish_extras(h);
            info.contacts = info.contacts.max(self.contacts);
            info.broken += self.tear();
        }
        // What the step reports: the most contact springs of any of its sub-steps.
        self.contacts = info.contacts;
        self.touched |= self.contacts > 0 || self.impulses > 0;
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

    /// Stage 2: forces and integration over `h`. The springs over the break force at the start
    /// of the sub-step (the positions the forces came from) are marked for stage 4.
    fn integrate(&mut self, h: f64) {
        self.fused_sums = None;
        if self.integrator == Integrator::ImplicitEuler {
            // Every path but the fused sweep changes the f64 state under the f32 copy.
            self.state_edited();
            self.pending_tear = self.net.over_limit(&self.state.x);
            let sys = ImplicitSystem {
                net: &self.net,
                forces: &self.forces,
                inv_mass: &self.inv_mass,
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
            && self.forces.contact.mode == ContactMode::Springs
        {
            self.fused_symplectic(h);
            return;
        }
        self.state_edited();
        self.pending_tear = self.net.over_limit(&self.state.x);
        let mut d = GoalDynamics {
            net: &self.net,
            forces: &self.forces,
            inv_mass: &self.inv_mass,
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
        self.forces.prepare(&self.state.x, &self.state.v);
        // Forces of the list on the ball itself (a hand holding it), from the step's start. Only
        // the extra terms can have one: without them it is +0, which leaves the contact
        // springs' reactions as they are.
        let mut on_ball = [0.0; 3];
        self.forces
            .add_ball(&self.state.x, &self.state.v, n, &mut on_ball);
        let rep = match &mut self.single {
            None => self.net.fused_symplectic_step(
                &mut self.state.x,
                &mut self.state.v,
                &self.inv_mass,
                &self.forces,
                ball,
                h,
                &mut self.fused,
            ),
            Some(single) => single.step(
                &self.net,
                &mut self.state,
                &self.inv_mass,
                &self.forces,
                ball,
                h,
            ),
        };
        let w = self.inv_mass[n];
        let g = self.forces.acceleration();
        // A fixed ball (inverse mass 0) stays where it is; a free one always has w > 0.
        if w > 0.0 {
            for a in 0..3 {
                let f = rep.ball_force[a] + on_ball[a];
                let vn = self.state.v[a][n] + h * (f * w + g[a]);
                self.state.v[a][n] = vn;
                self.state.x[a][n] += h * vn;
            }
        }
        self.contacts = rep.contacts;
        self.fused_sums = Some(MonitorPart {
            v2: rep.v2,
            sx: rep.sx,
            sv: [0.0; 3],
        });
        self.pending_tear = rep.over_limit;
    }

    /// The net's f64 state or its inverse masses were changed other than by the f32 sweep (an
    /// edit, a pin, a projection, another path): the f32 sweep must take them afresh.
    fn state_edited(&mut self) {
        if let Some(single) = &mut self.single {
            single.fresh = false;
        }
    }

    /// Whether stage 2 takes the fused sweep (which calls the list's `prepare` itself).
    fn fused_path(&self) -> bool {
        self.integrator == Integrator::SymplecticEuler
            && self.forces.contact.mode == ContactMode::Springs
    }

    /// Before stage 2, with extra terms: the time the wind's gust is taken at, the
    /// self-collision's pair list made valid for the present positions, and (off the fused
    /// sweep, which does it itself) the wind's forces at the sub-step's start, for the
    /// watch's account of its work.
    fn prepare_extras(&mut self, t: f64) {
        self.forces.set_time(t);
        if let Some(c) = self.forces.self_collision_mut() {
            c.refresh(&self.state.x);
        }
        if !self.fused_path() {
            // Implicit Euler applies the wind on a net at rest less its damping block,
            // `F(x, 0) − D v1`, whose power is at most `F(x, 0) · v1`: the watch counts that.
            let implicit = self.integrator == Integrator::ImplicitEuler;
            let (x, v) = (&self.state.x, &self.state.v);
            if let Some(w) = self.forces.wind_mut() {
                w.prepare_at(x, (!implicit).then_some(v));
            }
        }
    }

    /// Stage 3b, with extra terms: the wind's work over the sub-step (the positive part of
    /// its power at the new velocities, h · max(0, Σ f · v)) is added to what the watch
    /// allows, and self-collision's projection separates the pairs closer than the thickness
    /// ([`SelfCollision::project`]).
    fn finish_extras(&mut self, h: f64) {
        self.extra_work += h * self.forces.extra_power(&self.state.v).max(0.0);
        if let Some(c) = self.forces.self_collision_mut() {
            self.self_contacts += c.project(&mut self.state.x, &mut self.state.v, &self.inv_mass);
            self.state_edited();
            // The state moved after the sweep measured it.
            self.fused_sums = None;
        }
    }

    /// Stage 4: tearing — the springs marked in stage 2 are removed in one pass (and the
    /// particles' spring counts taken afresh if any were).
    fn tear(&mut self) -> usize {
        let marks = std::mem::take(&mut self.pending_tear);
        let k = self.net.cut_marked(&marks);
        self.pending_tear = marks;
        self.pending_tear.clear();
        self.broken += k;
        if k != 0 {
            self.update_degrees();
        }
        k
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

/// The f32 sweep's copy of the net's particles (`sim.precision = "f32"`). The f64 state stays
/// the one every reader, setter and front end sees; each sub-step sweeps the f32 copy, whose
/// update writes each new row back into the f64 state while it is in cache (exactly: an f32
/// is an f64), so between steps the
/// f64 state holds f32 values and the run is the f32 sweep's. The copy is taken afresh from
/// the f64 state (rounded) whenever anything else changed that (`fresh` false: set by
/// [`GoalSim::rebase`], which every change of positions, velocities, inverse masses or pins
/// calls, by self-collision's projection and by any other stepping path); otherwise it is the
/// state already. The write-back still moves the f64 state through memory every sub-step
/// (see the README's "Precision" and "Speed" sections for what that costs at a million
/// particles).
#[derive(Debug, Clone, Default)]
struct Single {
    /// Whether `x`, `v` and `inv_mass` are the f64 state's (what the last sweep wrote back).
    fresh: bool,
    x: Vec3s<f32>,
    v: Vec3s<f32>,
    inv_mass: Vec<f32>,
    scratch: FusedScratch<f32>,
}

impl Single {
    fn new(n: usize) -> Single {
        Single {
            fresh: false,
            x: Vec3s::zeroed(n),
            v: Vec3s::zeroed(n),
            inv_mass: vec![0.0; n],
            scratch: FusedScratch::default(),
        }
    }

    /// One fused sub-step of the net's particles in f32 (the ball's entries of `state` are
    /// left alone, as in f64).
    fn step<T: ForceTerm + Sync>(
        &mut self,
        net: &Net,
        state: &mut State,
        inv_mass: &[f64],
        terms: &T,
        ball: [f64; 3],
        h: f64,
    ) -> crate::net::FusedReport {
        let n = self.inv_mass.len();
        if !self.fresh {
            for (d, &s) in self.inv_mass.iter_mut().zip(&inv_mass[..n]) {
                *d = s as f32;
            }
            for (dst, src) in [(&mut self.x, &state.x), (&mut self.v, &state.v)] {
                for (d, s) in dst.iter_mut().zip(src.iter()) {
                    for (d, &s) in d.iter_mut().zip(&s[..n]) {
                        *d = s as f32;
                    }
                }
            }
        }
        // The new state is written back into the f64 one by the sweep, row by row.
        let rep = net.fused_symplectic_step_f32(
            &mut self.x,
            &mut self.v,
            &self.inv_mass,
            terms,
            ball,
            h,
            &mut self.scratch,
            Some((&mut state.x, &mut state.v)),
        );
        self.fresh = true;
        rep
    }
}

#[cfg(test)]
mod tests;

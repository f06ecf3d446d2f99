//! The goal-net simulator (Part 1): a net, a ball shot at it, contact springs between them.
//! [`GoalSim::step`] advances it; [`GoalRecorder`] gathers the figures a run reports.

use rayon::prelude::*;
use serde::Serialize;

use crate::body::Ball;
use crate::contact::Contact;
use crate::error::{SceneError, SimError};
use crate::integrate::{self, Dynamics, Scratch, State};
use crate::net::{FusedScratch, Net, PARALLEL_THRESHOLD};
use crate::scene::{ContactMode, Integrator, Scene, SceneKind, Substeps};
use crate::Vec3s;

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
    /// Implicit-integrator CG iterations of the last step (0 for explicit integrators).
    pub cg_iterations: u32,
    scratch: Scratch,
    fused: FusedScratch,
    next: State,
    /// Springs over the break force at the start of the (sub-)step, removed at its end.
    pending_tear: Vec<(usize, usize)>,
    /// Whether the last step is known to be finite (the fused step checks as it goes).
    known_finite: bool,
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
            scratch: Scratch::new(n + 1),
            fused: FusedScratch::default(),
            next: State::zeros(n + 1),
            pending_tear: Vec::new(),
            known_finite: false,
            net,
            ball,
        })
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
    /// 1. gather forces: springs, damping, contact springs, gravity;
    /// 2. integrate with the chosen integrator (over the sub-steps);
    /// 3. tear: springs over the break force are removed in one deferred pass;
    /// 4. check: a non-finite position or velocity stops the run with an error.
    pub fn step(&mut self) -> Result<StepInfo, SimError> {
        let subs = match self.substeps {
            Substeps::Fixed(k) => k.max(1),
            Substeps::Auto => 1,
        };
        let h = self.dt / subs as f64;
        let mut info = StepInfo::default();
        for _ in 0..subs {
            self.integrate(h);
            info.contacts = info.contacts.max(self.contacts);
            info.broken += self.tear();
        }
        self.steps += 1;
        self.time = self.steps as f64 * self.dt;
        self.check()?;
        Ok(info)
    }

    /// Stages 1 and 2: forces and integration over `h`. The springs over the break force at
    /// the start of the sub-step (the positions the forces came from) are marked for stage 3.
    fn integrate(&mut self, h: f64) {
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
            &self.state.x,
            &self.state.v,
            &mut self.next.x,
            &mut self.next.v,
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
            self.next.v[a][n] = vn;
            self.next.x[a][n] = self.state.x[a][n] + h * vn;
        }
        std::mem::swap(&mut self.state, &mut self.next);
        self.contacts = rep.contacts;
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

    /// Stage 4: the state must stay finite.
    fn check(&self) -> Result<(), SimError> {
        if self.known_finite {
            return Ok(());
        }
        let n = self.net.len();
        for (what, arrays) in [("position", &self.state.x), ("velocity", &self.state.v)] {
            for arr in arrays.iter() {
                if let Some(p) = arr.iter().position(|v| !v.is_finite()) {
                    let who = if p == n {
                        "the ball's".to_string()
                    } else {
                        format!(
                            "particle {p} (i {}, j {})",
                            p % self.net.nx,
                            p / self.net.nx
                        )
                    };
                    return Err(SimError::NonFinite {
                        step: self.steps,
                        time: self.time,
                        what: format!("{who} {what}"),
                        value: format!("{:?}", arrays.iter().map(|a| a[p]).collect::<Vec<_>>()),
                        dt: self.dt,
                        integrator: self.integrator.name().to_string(),
                    });
                }
            }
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

//! One simulation for every front end: [`Simulation`] steps a goal net or a sea, and
//! [`Frame`] is what a front end draws or writes of its present state (the viewer, every
//! renderer, every exporter read a `Frame`, never the simulators' insides).

use crate::error::{SceneError, SimError};
use crate::goal::GoalSim;
use crate::net::Net;
use crate::progress::{Flow, ProgressInfo, ProgressMeter, Ran};
use crate::scene::{Scene, SceneKind};
use crate::sea::SeaSim;
use crate::waves::HeightMap;
use crate::Vec3s;

/// The goal ball does not rotate in the simulation; its frames show it at this fixed tilt
/// (a unit quaternion `[w, x, y, z]`), so its pattern reads as a sphere.
pub const GOAL_BALL_TILT: [f64; 4] = [0.800, -0.560, 0.0, 0.215];

/// A goal net or a sea, stepped the same way.
#[derive(Debug, Clone)]
pub enum Simulation {
    /// A goal net and its ball (Part 1).
    Goal(Box<GoalSim>),
    /// A sea and its beach ball (Part 2).
    Sea(Box<SeaSim>),
}

impl Simulation {
    /// Builds the simulator of a (validated) scene, goal or sea.
    pub fn new(scene: &Scene) -> Result<Simulation, SceneError> {
        Ok(match scene.kind() {
            SceneKind::Goal => Simulation::Goal(Box::new(GoalSim::new(scene)?)),
            SceneKind::Sea => Simulation::Sea(Box::new(SeaSim::new(scene)?)),
        })
    }

    /// Which kind of scene this is.
    #[must_use]
    pub fn kind(&self) -> SceneKind {
        match self {
            Simulation::Goal(_) => SceneKind::Goal,
            Simulation::Sea(_) => SceneKind::Sea,
        }
    }

    /// One step of [`Simulation::dt`].
    pub fn step(&mut self) -> Result<(), SimError> {
        match self {
            Simulation::Goal(g) => g.step().map(|_| ()),
            Simulation::Sea(s) => s.step(),
        }
    }

    /// Takes `steps` steps, calling `progress` a few times a second and once at the end (see
    /// [`crate::progress`]); `progress` returning [`Flow::Stop`] ends the run early.
    pub fn run(
        &mut self,
        steps: u64,
        progress: impl FnMut(&ProgressInfo) -> Flow,
    ) -> Result<Ran, SimError> {
        let end = self.time() + steps as f64 * self.dt();
        let meter = ProgressMeter::new(steps, self.time(), end);
        self.run_with(steps, meter, progress)
    }

    /// [`Simulation::run`] with a meter of the caller's (another interval, another clock).
    pub fn run_with(
        &mut self,
        steps: u64,
        mut meter: ProgressMeter,
        mut progress: impl FnMut(&ProgressInfo) -> Flow,
    ) -> Result<Ran, SimError> {
        for step in 1..=steps {
            self.step()?;
            if meter.tick(step, self.time(), &mut progress) == Flow::Stop {
                return Ok(Ran {
                    steps: step,
                    stopped: true,
                });
            }
        }
        meter.finish(steps, self.time(), &mut progress);
        Ok(Ran {
            steps,
            stopped: false,
        })
    }

    /// The time step, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        match self {
            Simulation::Goal(g) => g.dt(),
            Simulation::Sea(s) => s.dt,
        }
    }

    /// Simulated time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        match self {
            Simulation::Goal(g) => g.time(),
            Simulation::Sea(s) => s.time,
        }
    }

    /// Steps taken.
    #[must_use]
    pub fn steps(&self) -> u64 {
        match self {
            Simulation::Goal(g) => g.steps(),
            Simulation::Sea(s) => s.steps,
        }
    }

    /// The goal simulator, if this is one.
    #[must_use]
    pub fn goal(&self) -> Option<&GoalSim> {
        match self {
            Simulation::Goal(g) => Some(g),
            Simulation::Sea(_) => None,
        }
    }

    /// The sea simulator, if this is one.
    #[must_use]
    pub fn sea(&self) -> Option<&SeaSim> {
        match self {
            Simulation::Sea(s) => Some(s),
            Simulation::Goal(_) => None,
        }
    }

    /// What a front end draws or writes of the present state.
    #[must_use]
    pub fn frame(&self) -> Frame<'_> {
        match self {
            Simulation::Goal(g) => Frame::of_goal(g),
            Simulation::Sea(s) => Frame::of_sea(s),
        }
    }
}

/// The present state as a front end sees it: the net (its particles and live springs), the
/// ball, the sea surface. Borrowed from the simulator: no copies.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The net, in a goal scene.
    pub net: Option<NetFrame<'a>>,
    /// The ball (goal) or the beach ball (sea, when the scene has one).
    pub ball: Option<BallFrame>,
    /// The sea surface, in a sea scene.
    pub sea: Option<&'a HeightMap>,
}

/// A net in a [`Frame`].
#[derive(Debug, Clone, Copy)]
pub struct NetFrame<'a> {
    /// The net: topology, parameters, which springs are whole, which particles are pinned.
    pub net: &'a Net,
    /// Positions of the net's particles (entries `0..net.len()`; a longer array's tail is not
    /// the net's).
    pub positions: &'a Vec3s,
    /// Velocities, likewise.
    pub velocities: &'a Vec3s,
    /// Rest positions of the net's particles.
    pub rest: &'a Vec3s,
    /// Springs broken since the start.
    pub broken: usize,
    /// Contact springs during the last step.
    pub contacts: usize,
}

impl NetFrame<'_> {
    /// Position of particle `p`.
    #[must_use]
    pub fn position(&self, p: usize) -> [f64; 3] {
        [
            self.positions[0][p],
            self.positions[1][p],
            self.positions[2][p],
        ]
    }

    /// Calls `f(a, b, load)` for every live spring between particles a and b, with its load
    /// ([`crate::net::spring::SpringLaw::load`]: elastic tension over the break force, or strain
    /// over 0.5 for an unbreakable net), the value front ends colour springs by.
    pub fn for_each_spring(&self, mut f: impl FnMut(usize, usize, f64)) {
        let law = self.net.law();
        let limit = self.net.break_force;
        self.net.for_each_spring(|a, b, fam| {
            let (pa, pb) = (self.position(a), self.position(b));
            let l = crate::net::spring::length([pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]]);
            f(a, b, law.load(l, fam.rest_length, limit));
        });
    }
}

/// A ball in a [`Frame`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallFrame {
    /// Centre.
    pub centre: [f64; 3],
    /// Velocity.
    pub velocity: [f64; 3],
    /// Radius, units.
    pub radius: f64,
    /// Orientation, a unit quaternion `[w, x, y, z]` ([`GOAL_BALL_TILT`] for the goal ball).
    pub rotation: [f64; 4],
}

impl<'a> Frame<'a> {
    /// The frame of a goal simulation.
    #[must_use]
    pub fn of_goal(g: &'a GoalSim) -> Frame<'a> {
        Frame {
            time: g.time(),
            step: g.steps(),
            net: Some(NetFrame {
                net: g.net(),
                positions: &g.state().x,
                velocities: &g.state().v,
                rest: g.rest(),
                broken: g.broken(),
                contacts: g.contacts(),
            }),
            ball: Some(BallFrame {
                centre: g.ball_position(),
                velocity: g.ball_velocity(),
                radius: g.ball().radius,
                rotation: GOAL_BALL_TILT,
            }),
            sea: None,
        }
    }

    /// The frame of a sea simulation.
    #[must_use]
    pub fn of_sea(s: &'a SeaSim) -> Frame<'a> {
        Frame {
            time: s.time,
            step: s.steps,
            net: None,
            ball: s.ball.as_ref().map(|b| BallFrame {
                centre: b.position,
                velocity: b.velocity,
                radius: b.radius,
                rotation: b.rotation,
            }),
            sea: Some(&s.map),
        }
    }
}

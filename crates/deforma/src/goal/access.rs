//! What a front end reads of a [`GoalSim`], and the edits it may make while the simulation runs.
//! Every setter that changes the energy the net can hold, or the state, re-measures the
//! divergence watch's reference ([`GoalSim::rebase`]), so a live edit never raises a false
//! divergence nor leaves the energy check measuring against a stale budget.

use super::GoalSim;
use crate::body::Ball;
use crate::contact::{Contact, ContactConfig};
use crate::error::SceneError;
use crate::forces::{Extra, ForceList};
use crate::integrate::{Integrator, Precision, State, Substeps};
use crate::net::{DampingMode, Net};
use crate::Vec3s;

impl GoalSim {
    /// The net: topology, parameters, which springs are whole.
    #[must_use]
    pub fn net(&self) -> &Net {
        &self.net
    }

    /// The ball.
    #[must_use]
    pub fn ball(&self) -> &Ball {
        &self.ball
    }

    /// The contact springs' parameters.
    #[must_use]
    pub fn contact(&self) -> &Contact {
        &self.forces.contact
    }

    /// Every force besides the net's springs: gravity, the contact springs, extras.
    #[must_use]
    pub fn forces(&self) -> &ForceList {
        &self.forces
    }

    /// Adds a term to the force list (after gravity, the contact springs and the extras
    /// already there). Every integrator path sees it from the next step; the divergence
    /// watch's reference is re-measured with the term's energy in it. A term that is driven
    /// from outside (a grab that moves its target) does work the watch does not count: call
    /// [`GoalSim::rebase`] after moving it.
    pub fn add_term(&mut self, term: Extra) {
        self.forces.extra.push(term);
        self.rebase();
    }

    /// Net pairs the last step's self-collision projection separated (in contact; 0 without
    /// `net.self_collision`).
    #[must_use]
    pub fn self_contacts(&self) -> usize {
        self.self_contacts
    }

    /// The wind (`[wind]`), if the net has one.
    #[must_use]
    pub fn wind(&self) -> Option<crate::wind::WindConfig> {
        self.forces.wind().map(crate::wind::Wind::config)
    }

    /// Sets the wind (`[wind]`, checked as a scene's), or takes it away with `None`: a live
    /// edit, from the next step.
    pub fn set_wind(&mut self, wind: Option<&crate::wind::WindConfig>) -> Result<(), SceneError> {
        if let Some(w) = wind {
            w.validate()?;
        }
        match (wind, self.forces.wind_mut()) {
            (Some(cfg), Some(w)) => w.set_config(cfg),
            (Some(cfg), None) => {
                let w = crate::wind::Wind::new(cfg, self.net.nx, self.net.ny, self.net.spacing);
                self.forces.extra.push(Extra::Wind(w));
            }
            (None, _) => self.forces.extra.retain(|e| !matches!(e, Extra::Wind(_))),
        }
        self.rebase();
        Ok(())
    }

    /// Self-collision's thickness, if it is on (`net.self_collision`, `net.thickness`).
    #[must_use]
    pub fn self_collision(&self) -> Option<f64> {
        self.forces.self_collision().map(|c| c.thickness)
    }

    /// Turns self-collision on with `thickness` (checked as `net.thickness` is: > 0 and below
    /// the smallest rest distance of two particles not joined by a spring), or off with `None`.
    pub fn set_self_collision(&mut self, thickness: Option<f64>) -> Result<(), SceneError> {
        match thickness {
            Some(t) => {
                let mut cfg = crate::net::NetConfig {
                    spacing: self.net.spacing,
                    self_collision: true,
                    thickness: t,
                    ..Default::default()
                };
                cfg.nodes = [self.net.nx as u32, self.net.ny as u32];
                cfg.validate()?;
                if let Some(c) = self.forces.self_collision_mut() {
                    c.set_thickness(t);
                } else {
                    let c = crate::collide::SelfCollision::new(
                        t,
                        self.net.stiffness,
                        self.net.nx,
                        self.net.len(),
                    );
                    self.forces.extra.push(Extra::SelfCollision(c));
                }
            }
            None => self
                .forces
                .extra
                .retain(|e| !matches!(e, Extra::SelfCollision(_))),
        }
        self.rebase();
        Ok(())
    }

    /// Removes every extra term.
    pub fn clear_terms(&mut self) {
        self.forces.extra.clear();
        self.rebase();
    }

    /// Uniform gravity, units/s².
    #[must_use]
    pub fn gravity(&self) -> [f64; 3] {
        self.forces.gravity.acceleration
    }

    /// Time step, s.
    #[must_use]
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Sub-steps per step, as the scene asks (`sim.substeps`).
    #[must_use]
    pub fn substeps(&self) -> Substeps {
        self.substeps
    }

    /// The integrator.
    #[must_use]
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// Positions and velocities: the net's particles `0..net().len()`, then the ball.
    #[must_use]
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Inverse mass of each particle of [`GoalSim::state`] (0 for pinned ones), the ball last.
    #[must_use]
    pub fn inv_mass(&self) -> &[f64] {
        &self.inv_mass
    }

    /// Rest positions of the net's particles.
    #[must_use]
    pub fn rest(&self) -> &Vec3s {
        &self.rest
    }

    /// Simulated time, s.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Contact springs that existed during the last step (the most of its sub-steps).
    #[must_use]
    pub fn contacts(&self) -> usize {
        self.contacts
    }

    /// Springs broken since the start (torn).
    #[must_use]
    pub fn broken(&self) -> usize {
        self.broken
    }

    /// Springs cut by hand ([`GoalSim::cut`]) since the start.
    #[must_use]
    pub fn cuts(&self) -> usize {
        self.cuts
    }

    /// Cuts the spring of family `family` (an index into `net().families`) from node (i, j),
    /// as a tear removes it but counted apart ([`GoalSim::cuts`]). Returns whether it was
    /// whole; an index off the net is an error naming what is allowed.
    pub fn cut(&mut self, family: usize, i: usize, j: usize) -> Result<bool, SceneError> {
        let (nx, ny, nf) = (self.net.nx, self.net.ny, self.net.families.len());
        if family >= nf || i >= nx || j >= ny {
            return Err(SceneError::invalid(
                "cut",
                format!("family {family}, node ({i}, {j})"),
                &format!("the net has families 0..{nf} and nodes i < {nx}, j < {ny}"),
            ));
        }
        let f = &mut self.net.families[family];
        let whole = f.is_alive(i, j);
        if whole {
            f.cut(i, j);
            self.cuts += 1;
            self.update_degrees();
        }
        Ok(whole)
    }

    /// Whether the ball has touched the net since it was shot (see [`super::Outcome`]).
    #[must_use]
    pub fn touched(&self) -> bool {
        self.touched
    }

    /// Springs at the start.
    #[must_use]
    pub fn initial_springs(&self) -> usize {
        self.initial_springs
    }

    /// Which side of the net's plane the ball started on: +1 or −1 (along z).
    #[must_use]
    pub fn start_side(&self) -> f64 {
        self.start_side
    }

    /// Implicit-integrator CG iterations of the last step, all its sub-steps together (0 for
    /// explicit integrators).
    #[must_use]
    pub fn cg_iterations(&self) -> u32 {
        self.cg_iterations
    }

    /// The largest relative CG residual of the last step's sub-steps (0 for explicit ones).
    #[must_use]
    pub fn cg_residual(&self) -> f64 {
        self.cg_residual
    }

    /// CG stops below this relative residual (`sim.cg_tolerance`).
    #[must_use]
    pub fn cg_tolerance(&self) -> f64 {
        self.cg_tolerance
    }

    /// CG iteration cap per sub-step (`sim.cg_max_iterations`).
    #[must_use]
    pub fn cg_max_iterations(&self) -> u32 {
        self.cg_max_iterations
    }

    /// Sub-steps the last step took (the count `sim.substeps = "auto"` chose, or the fixed one).
    #[must_use]
    pub fn substeps_taken(&self) -> u32 {
        self.substeps_taken
    }

    /// The estimated stability limit of the integrator at the last step, s (`inf` for implicit
    /// Euler). It costs a pass over the state, so it is only taken when needed: with
    /// `sim.substeps = "auto"`, when springs broke within [`super::TEAR_WINDOW`], or when a
    /// check fails; otherwise NaN. [`GoalSim::stiffness_bounds`] and
    /// [`crate::integrate::stable_step`] give it at any time.
    #[must_use]
    pub fn stability_limit(&self) -> f64 {
        self.stability_limit
    }

    /// Swept-contact impulses of the last step (`contact.mode = "swept"`).
    #[must_use]
    pub fn impulses(&self) -> usize {
        self.impulses
    }

    /// The horizon of explicit Euler's growth budget, s (see [`GoalSim::set_horizon`]).
    #[must_use]
    pub fn horizon(&self) -> f64 {
        self.horizon
    }

    /// Sets the spring stiffness k (`net.stiffness`, finite and ≥ 0).
    pub fn set_stiffness(&mut self, k: f64) -> Result<(), SceneError> {
        crate::check::non_negative("net.stiffness", k)?;
        self.net.stiffness = k;
        if let Some(c) = self.forces.self_collision_mut() {
            // The penalty springs are as stiff as the net's.
            c.stiffness = k;
        }
        self.energy_floor = Self::floor_of(&self.net);
        self.rebase();
        Ok(())
    }

    /// Sets the spring damping kd and how it acts (`net.damping`, `net.damping_mode`).
    pub fn set_damping(&mut self, kd: f64, mode: DampingMode) -> Result<(), SceneError> {
        crate::check::non_negative("net.damping", kd)?;
        self.net.damping = kd;
        self.net.damping_mode = mode;
        Ok(())
    }

    /// Sets the elastic tension past which a spring breaks (`net.break_force`: > 0, or inf).
    pub fn set_break_force(&mut self, limit: f64) -> Result<(), SceneError> {
        crate::net::check_break_force(limit)?;
        self.net.break_force = limit;
        Ok(())
    }

    /// Sets the contact springs' parameters (a `[contact]` section).
    pub fn set_contact(&mut self, c: &ContactConfig) -> Result<(), SceneError> {
        c.validate()?;
        if self.precision() == Precision::F32 && c.mode == crate::contact::ContactMode::Swept {
            return Err(SceneError::invalid(
                "contact.mode",
                "\"swept\"",
                "sim.precision = \"f32\" is the fused sweep's, which takes contact springs: \
                 use \"springs\"",
            ));
        }
        self.forces.contact = Contact::new(c);
        self.rebase();
        Ok(())
    }

    /// Sets uniform gravity, units/s².
    pub fn set_gravity(&mut self, g: [f64; 3]) -> Result<(), SceneError> {
        crate::check::finite_vec("gravity", &g)?;
        self.forces.gravity.acceleration = g;
        self.rebase();
        Ok(())
    }

    /// Sets the integrator. With `sim.precision = "f32"` only symplectic Euler is allowed (the
    /// f32 sweep is its fused one): another is refused, naming `sim.precision`.
    pub fn set_integrator(&mut self, integrator: Integrator) -> Result<(), SceneError> {
        if self.precision() == Precision::F32 {
            crate::integrate::SimConfig {
                integrator,
                precision: Precision::F32,
                ..crate::integrate::SimConfig::default()
            }
            .validate()?;
        }
        self.integrator = integrator;
        Ok(())
    }

    /// The float type the net is stepped in (`sim.precision`).
    #[must_use]
    pub fn precision(&self) -> Precision {
        if self.single.is_some() {
            Precision::F32
        } else {
            Precision::F64
        }
    }

    /// Sets the sub-steps per step (`sim.substeps`).
    pub fn set_substeps(&mut self, substeps: Substeps) -> Result<(), SceneError> {
        substeps.validate()?;
        self.substeps = substeps;
        Ok(())
    }

    /// Sets the ball's radius and mass (`ball.radius`, `ball.mass`, both finite and > 0).
    pub fn set_ball(&mut self, radius: f64, mass: f64) -> Result<(), SceneError> {
        crate::check::positive("ball.radius", radius)?;
        crate::check::positive("ball.mass", mass)?;
        self.ball = Ball { radius, mass };
        let b = self.ball_index();
        self.inv_mass[b] = if self.ball_fixed { 0.0 } else { 1.0 / mass };
        self.rebase();
        Ok(())
    }

    /// Puts the ball's centre at `position` moving with `velocity` (shoot again).
    pub fn set_ball_state(
        &mut self,
        position: [f64; 3],
        velocity: [f64; 3],
    ) -> Result<(), SceneError> {
        crate::check::finite_vec("ball position", &position)?;
        crate::check::finite_vec("ball velocity", &velocity)?;
        let b = self.ball_index();
        for a in 0..3 {
            self.state.x[a][b] = position[a];
            self.state.v[a][b] = velocity[a];
        }
        self.start_side = if position[2] < 0.0 { -1.0 } else { 1.0 };
        self.touched = false;
        self.rebase();
        Ok(())
    }

    /// Edits the state by hand (pluck the net, move particles) and re-measures the divergence
    /// watch's reference from the edited state. Pinned particles keep their velocity at 0 only
    /// if the edit leaves it so; their positions are where they are held.
    pub fn edit_state(&mut self, edit: impl FnOnce(&mut State)) {
        edit(&mut self.state);
        self.rebase();
    }

    /// The smallest energy worth telling from rest: one spring stretched by a thousandth of the
    /// spacing, ½ k (10⁻³ s_min)². Below it the divergence watch lets kinetic energy be, and a
    /// net is at rest ([`super::NetSummary::rest_time`]).
    #[must_use]
    pub fn rest_floor(&self) -> f64 {
        self.energy_floor
    }

    /// [`GoalSim::rest_floor`] of a net.
    pub(super) fn floor_of(net: &Net) -> f64 {
        let smin = net.spacing[0].min(net.spacing[1]);
        0.5 * net.stiffness * (1e-3 * smin).powi(2)
    }
}

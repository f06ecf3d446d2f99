//! What a goal run gathers beside its outputs (the recorder's figures, sub-step and CG
//! statistics), and its summary: one JSON object or the human text.

use std::fmt::Write as _;

use deforma::goal::{GoalRecorder, GoalSim, GoalSummary};
use deforma::scene::Scene;

use super::report::{triple, Report};

/// A goal run's figures, one observation per step.
pub struct GoalRun {
    rec: GoalRecorder,
    stats: StepStats,
}

impl GoalRun {
    /// Starts a run of `steps` steps of `sim` (which learns its horizon, for its energy check).
    pub fn new(sim: &mut GoalSim, steps: u64) -> GoalRun {
        sim.set_horizon(steps as f64 * sim.dt());
        GoalRun {
            rec: GoalRecorder::new(sim),
            stats: StepStats::default(),
        }
    }

    /// Records the state after a step.
    pub fn observe(&mut self, sim: &GoalSim) {
        self.stats.observe(sim);
        self.rec.observe(sim);
    }

    /// The recorder's figures so far.
    pub fn record(&self) -> &GoalRecorder {
        &self.rec
    }

    /// The run's summary.
    pub fn report(&self, scene: &Scene, sim: &GoalSim) -> Report {
        let summary = self.rec.summary(sim, &scene.name);
        let mut text = String::new();
        goal_text(&mut text, scene, sim, &summary);
        self.stats.text(&mut text, scene, sim);
        Report {
            json: serde_json::to_string(&summary).expect("summary serialises"),
            text,
        }
    }
}

fn goal_text(out: &mut String, scene: &Scene, sim: &GoalSim, s: &GoalSummary) {
    let n = &s.net;
    let b = &s.ball;
    let _ = writeln!(
        out,
        "{}: {} net {}x{} ({} particles, {} springs), {} steps of {} s = {:.3} s, {}{}",
        deforma::error::printable(&s.scene),
        n.layout,
        sim.net().nx,
        sim.net().ny,
        n.particles,
        n.springs,
        s.steps,
        deforma::scene::num(scene.sim.dt),
        s.time,
        sim.integrator().name(),
        match sim.precision() {
            deforma::scene::Precision::F64 => "",
            deforma::scene::Precision::F32 => " in f32",
        }
    );
    let contact = match b.first_contact_time {
        Some(t) => format!(
            "first contact at {t:.3} s, up to {} contact springs at once",
            b.max_contacts
        ),
        None => "never touched the net".to_string(),
    };
    let _ = writeln!(
        out,
        "ball: {} ({contact}); ends at {} moving {}",
        b.outcome.name(),
        triple(b.position, 1),
        triple(b.velocity, 1)
    );
    let rest = match n.rest_time {
        Some(t) => format!("at rest from {t:.3} s"),
        None => "still moving at the end".to_string(),
    };
    let _ = writeln!(
        out,
        "net: max deflection {:.2}, {} springs broken, {} particles detached, kinetic energy {:.4} at the end, {rest}",
        n.max_deflection, n.broken, n.detached, n.kinetic_energy
    );
}

/// Sub-step and CG figures over a run, for the human summary.
#[derive(Debug, Default)]
struct StepStats {
    min_substeps: u32,
    max_substeps: u32,
    max_cg: u32,
    total_cg: u64,
    max_residual: f64,
    steps: u64,
}

impl StepStats {
    fn observe(&mut self, sim: &GoalSim) {
        let k = sim.substeps_taken();
        self.min_substeps = if self.steps == 0 {
            k
        } else {
            self.min_substeps.min(k)
        };
        self.max_substeps = self.max_substeps.max(k);
        self.max_cg = self.max_cg.max(sim.cg_iterations());
        self.total_cg += sim.cg_iterations() as u64;
        self.max_residual = self.max_residual.max(sim.cg_residual());
        self.steps += 1;
    }

    fn text(&self, out: &mut String, scene: &Scene, sim: &GoalSim) {
        if self.steps == 0 {
            return;
        }
        if matches!(scene.sim.substeps, deforma::scene::Substeps::Auto) {
            let _ = writeln!(
                out,
                "sub-steps: auto, {}..{} per step (last {}, stability limit {:.3e} s)",
                self.min_substeps,
                self.max_substeps,
                sim.substeps_taken(),
                sim.stability_limit()
            );
        } else if self.max_substeps > 1 {
            let _ = writeln!(out, "sub-steps: {} per step", self.max_substeps);
        }
        if sim.integrator() == deforma::scene::Integrator::ImplicitEuler {
            let _ = writeln!(
                out,
                "conjugate gradients: {:.1} iterations per step on average, {} at most, worst relative residual {:.1e} (tolerance {:e}, cap {})",
                self.total_cg as f64 / self.steps as f64,
                self.max_cg,
                self.max_residual,
                sim.cg_tolerance(),
                sim.cg_max_iterations()
            );
        }
    }
}

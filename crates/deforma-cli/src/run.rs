//! `deforma run`: runs a scene, prints a summary, writes outputs.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;
use deforma::goal::{GoalRecorder, GoalSim, GoalSummary};
use deforma::scene::{Scene, SceneKind};

use crate::output::OutputSet;
use crate::{load_scene, Failure};

/// Arguments of `deforma run`.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Built-in scene name or path to a TOML file.
    pub scene: String,
    /// Override a key: --set net.layout=shear (VALUE is TOML; a bare word is a string).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Simulated seconds (overrides sim.duration).
    #[arg(long, conflicts_with = "steps")]
    pub duration: Option<f64>,
    /// Number of steps (overrides sim.duration).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Write summary.json and series.csv (and frames) into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Output frame rate of series.csv rows and frames: frame k is the state at time k / FPS.
    #[arg(long, default_value_t = 60.0)]
    pub fps: f64,
}

impl RunArgs {
    /// Steps to run for a scene.
    pub fn steps_for(&self, scene: &Scene) -> Result<u64, Failure> {
        if let Some(s) = self.steps {
            return Ok(s);
        }
        match self.duration {
            Some(d) if !(d.is_finite() && d >= 0.0) => Err(Failure::Input(format!(
                "--duration {d}: must be a finite number of seconds >= 0"
            ))),
            Some(d) => Ok((d / scene.sim.dt).round() as u64),
            None => Ok(scene.steps()),
        }
    }

    /// Checks the flags that do not depend on the scene.
    pub fn check(&self) -> Result<(), Failure> {
        if !(self.fps.is_finite() && self.fps > 0.0) {
            return Err(Failure::Input(format!(
                "--fps {}: must be a finite number > 0",
                self.fps
            )));
        }
        Ok(())
    }
}

/// `deforma run`.
pub fn run(args: &RunArgs) -> Result<(), Failure> {
    args.check()?;
    let scene = load_scene(&args.scene, &args.set)?;
    match scene.kind() {
        SceneKind::Goal => run_goal(args, &scene),
        SceneKind::Sea => Err(Failure::Input(format!(
            "scene {}: sea scenes are not supported by this build yet",
            scene.name
        ))),
    }
}

/// Steps at which output frames fall: frame k at the step nearest to time k / fps.
pub fn frame_steps(steps: u64, dt: f64, fps: f64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut k = 0u64;
    loop {
        let s = (k as f64 / (fps * dt)).round() as u64;
        if s > steps {
            break;
        }
        if out.last() != Some(&s) {
            out.push(s);
        }
        k += 1;
    }
    out
}

fn run_goal(args: &RunArgs, scene: &Scene) -> Result<(), Failure> {
    let steps = args.steps_for(scene)?;
    let mut sim = GoalSim::new(scene)?;
    let mut rec = GoalRecorder::new(&sim);
    let frames = frame_steps(steps, sim.dt, args.fps);
    let mut series = String::from(
        "time,ball_x,ball_y,ball_z,ball_vx,ball_vy,ball_vz,contacts,broken,kinetic_energy,deflection,max_deflection,cg_iterations\n",
    );
    let mut next = 0usize;
    let row = |sim: &GoalSim, rec: &GoalRecorder, series: &mut String| {
        let p = sim.ball_position();
        let v = sim.ball_velocity();
        let _ = writeln!(
            series,
            "{},{},{},{},{},{},{},{},{},{},{},{},{}",
            sim.time,
            p[0],
            p[1],
            p[2],
            v[0],
            v[1],
            v[2],
            sim.contacts,
            sim.broken,
            sim.net_kinetic_energy(),
            sim.deflection(),
            rec.max_deflection,
            sim.cg_iterations
        );
    };
    if args.out.is_some() && frames.first() == Some(&0) {
        row(&sim, &rec, &mut series);
        next = 1;
    }
    for _ in 0..steps {
        sim.step()?;
        rec.observe(&sim);
        if args.out.is_some() && next < frames.len() && sim.steps == frames[next] {
            row(&sim, &rec, &mut series);
            next += 1;
        }
    }
    let summary = rec.summary(&sim, &scene.name);
    let json = serde_json::to_string(&summary).expect("summary serialises");
    if let Some(dir) = &args.out {
        let mut out = OutputSet::default();
        out.add("summary.json", format!("{json}\n").into_bytes());
        out.add("series.csv", series.into_bytes());
        out.commit(dir)?;
    }
    if args.json {
        println!("{json}");
    } else {
        print_goal(scene, &sim, &summary);
        if let Some(dir) = &args.out {
            println!("wrote {}/summary.json and series.csv", dir.display());
        }
    }
    Ok(())
}

fn print_goal(scene: &Scene, sim: &GoalSim, s: &GoalSummary) {
    let n = &s.net;
    let b = &s.ball;
    println!(
        "{}: {} net {}x{} ({} particles, {} springs), {} steps of {} s = {:.3} s, {}",
        s.scene,
        n.layout,
        sim.net.nx,
        sim.net.ny,
        n.particles,
        n.springs,
        s.steps,
        scene.sim.dt,
        s.time,
        sim.integrator.name()
    );
    let contact = match b.first_contact_time {
        Some(t) => format!(
            "first contact at {t:.3} s, up to {} contact springs at once",
            b.max_contacts
        ),
        None => "never touched the net".to_string(),
    };
    println!(
        "ball: {} ({contact}); ends at ({:.1}, {:.1}, {:.1}) moving ({:.1}, {:.1}, {:.1})",
        b.outcome.name(),
        b.position[0],
        b.position[1],
        b.position[2],
        b.velocity[0],
        b.velocity[1],
        b.velocity[2]
    );
    let rest = match n.rest_time {
        Some(t) => format!("at rest from {t:.3} s"),
        None => "still moving at the end".to_string(),
    };
    println!(
        "net: max deflection {:.2}, {} springs broken, {} particles detached, kinetic energy {:.4} at the end, {rest}",
        n.max_deflection, n.broken, n.detached, n.kinetic_energy
    );
}

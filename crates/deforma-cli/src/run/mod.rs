//! `deforma run`: runs a scene, prints a summary (or one JSON object), and with `--out DIR`
//! writes `summary.json` and every output format asked for. One loop for every scene kind: it
//! steps a [`Simulation`] and hands each output frame ([`frames`]) to every registered
//! [`FrameOutput`] (`export::outputs`); what differs by kind is only what a run gathers and how
//! it reports ([`goal`], [`sea`]).

mod args;
mod frames;
mod goal;
mod report;
mod sea;

use std::cell::Cell;
use std::path::Path;

use deforma::goal::GoalRecorder;
use deforma::progress::{Flow, ProgressInfo, ProgressMeter};
use deforma::Simulation;

use crate::error::Failure;
use crate::export;
use crate::load::load_scene_for_run;
use crate::output::{FrameInput, FrameOutput, OutputSet, Wrote};
use crate::progress::Bar;

pub use args::RunArgs;
use frames::FrameTimes;
use goal::GoalRun;
use report::Report;

/// What a run gathers beside its outputs, by scene kind.
enum Gathered {
    /// A goal run's figures.
    Goal(GoalRun),
    /// A sea run needs nothing beyond its simulation.
    Sea,
}

impl Gathered {
    fn new(sim: &mut Simulation, steps: u64) -> Gathered {
        match sim {
            Simulation::Goal(g) => Gathered::Goal(GoalRun::new(g, steps)),
            Simulation::Sea(_) => Gathered::Sea,
        }
    }

    fn observe(&mut self, sim: &Simulation) {
        if let (Gathered::Goal(run), Some(g)) = (self, sim.goal()) {
            run.observe(g);
        }
    }

    fn record(&self) -> Option<&GoalRecorder> {
        match self {
            Gathered::Goal(run) => Some(run.record()),
            Gathered::Sea => None,
        }
    }

    fn report(&self, scene: &deforma::Scene, sim: &Simulation) -> Report {
        match (self, sim) {
            (Gathered::Goal(run), Simulation::Goal(g)) => run.report(scene, g),
            (_, Simulation::Sea(s)) => sea::report(scene, s),
            (Gathered::Sea, Simulation::Goal(_)) => unreachable!("a goal run gathers"),
        }
    }
}

/// `deforma run`.
pub fn run(args: &RunArgs) -> Result<(), Failure> {
    args.check()?;
    let scene = load_scene_for_run(&args.scene, &args.set, args.steps, args.duration)?;
    let steps = args.steps_for(&scene)?;
    let fps = args.fps_for(scene.sim.dt)?;
    let mut sim = Simulation::new(&scene)?;
    if args.out.is_some() {
        let frames = frame_count(&sim, fps, steps);
        export::check(&args.outputs, &sim, fps, frames)?;
    }
    let mut gathered = Gathered::new(&mut sim, steps);
    // One transaction for everything --out writes: staged beside DIR as the run goes, moved
    // into place at the end; dropped on any error (or removed by a signal), it leaves nothing.
    let staged = match &args.out {
        Some(dir) => Some(OutputSet::begin(dir, export::entries(&args.outputs))?),
        None => None,
    };
    let mut outputs = match &staged {
        Some(out) => export::outputs(&args.outputs, out, &scene, &sim, fps)?,
        None => Vec::new(),
    };
    let surface = outputs.iter().any(|o| o.reads_surface());
    let writes = !outputs.is_empty();
    let mut times = FrameTimes::new(&sim, fps, steps, surface);
    let written = Cell::new(0u64);
    let mut emit = |sim: &Simulation, gathered: &Gathered, done: u64| {
        if outputs.is_empty() {
            return Ok(());
        }
        times.due(sim, done, |frame, at_step| {
            let input = FrameInput {
                frame,
                at_step,
                sim,
                record: gathered.record(),
            };
            outputs.iter_mut().try_for_each(|o| o.frame(&input))?;
            written.set(written.get() + 1);
            Ok(())
        })
    };
    let bar = Bar::new(&scene.name, steps, "steps");
    let mut meter = ProgressMeter::new(steps, sim.time(), sim.time() + steps as f64 * sim.dt());
    let mut show = |p: &ProgressInfo| {
        if bar.is_live() {
            bar.set(p.step);
            bar.message(progress_line(p, writes.then(|| written.get())));
        }
        Flow::Continue
    };
    emit(&sim, &gathered, 0)?;
    for done in 1..=steps {
        sim.step()?;
        gathered.observe(&sim);
        emit(&sim, &gathered, done)?;
        meter.tick(done, sim.time(), &mut show);
    }
    meter.finish(steps, sim.time(), &mut show);
    bar.finish();
    let report = gathered.report(&scene, &sim);
    let wrote = match staged {
        Some(out) => finish(outputs, out, &report)?,
        None => Vec::new(),
    };
    if args.json {
        println!("{}", report.json);
    } else {
        print!("{}", report.text);
        if let Some(dir) = &args.out {
            print_wrote(dir, &wrote);
        }
    }
    Ok(())
}

/// The output frames of a run of `steps` steps at `fps` (for a goal run, an upper bound that
/// is exact but at a rounding tie).
fn frame_count(sim: &Simulation, fps: f64, steps: u64) -> u64 {
    match FrameTimes::new(sim, fps, steps, false) {
        FrameTimes::Exact { count, .. } => count,
        FrameTimes::Steps(_) => {
            let dt = sim.goal().map(|g| g.dt()).unwrap_or(1.0);
            let k = ((steps as f64 + 0.5) * fps * dt).floor() + 1.0;
            (k.min(u64::MAX as f64) as u64).min(steps.saturating_add(1))
        }
    }
}

/// Completes every output's files and `summary.json` in `out`, then moves them into place,
/// whole or not at all; returns what each wrote.
fn finish(
    outputs: Vec<Box<dyn FrameOutput>>,
    mut out: OutputSet,
    report: &Report,
) -> Result<Vec<Wrote>, Failure> {
    let mut wrote = Vec::new();
    // Assembling a long run's GIF or glTF takes a while: a bar of its own (shown past a second).
    let bar = Bar::new("finishing", outputs.len() as u64, "outputs");
    for o in outputs {
        wrote.extend(o.finish(&mut out)?);
        bar.inc(1);
    }
    out.add("summary.json", format!("{}\n", report.json).as_bytes())?;
    out.commit()?;
    bar.finish();
    Ok(wrote)
}

/// The text after a run's bar: `t 1.20/3.00 s  0.41× real time  37 frames` (the frames when
/// the run writes some).
fn progress_line(p: &ProgressInfo, frames: Option<u64>) -> String {
    let mut line = format!("t {:.2}/{:.2} s", p.time, p.end_time);
    if let Some(f) = p.real_time_factor() {
        let digits = match f {
            f if f >= 100.0 => 0,
            f if f >= 10.0 => 1,
            f if f >= 0.1 => 2,
            _ => 3,
        };
        line += &format!("  {f:.digits$}× real time");
    }
    if let Some(n) = frames {
        line += &format!("  {n} frame{}", if n == 1 { "" } else { "s" });
    }
    line
}

/// `wrote DIR/summary.json, A and B` (what the outputs name beside it), then a line for each
/// output that has its own.
fn print_wrote(dir: &Path, wrote: &[Wrote]) {
    let mut first = vec!["summary.json"];
    for w in wrote {
        if let Wrote::WithSummary(what) = w {
            first.push(what);
        }
    }
    let last = first.pop().unwrap_or_default();
    let names = if first.is_empty() {
        last.to_string()
    } else {
        format!("{} and {last}", first.join(", "))
    };
    println!("wrote {}/{names}", dir.display());
    for w in wrote {
        if let Wrote::Line(line) = w {
            println!("wrote {}/{line}", dir.display());
        }
    }
}

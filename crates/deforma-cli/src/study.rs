//! `deforma study`: the report's "Variando parámetros" as a command. A study runs one scene once
//! per value of a swept key, all runs in parallel (rayon over runs), and reports one row per
//! value; `--out` adds CSV, JSON, one plot per measured column and a `report.md` that checks the
//! report's claims (SPEC.md, "What the report observed") against the rows.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write as _};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use clap::Args;
use deforma::goal::{GoalRecorder, GoalSim};
use deforma::net::Net;
use deforma::scene::{parse_value, Integrator, Layout, Scene, SceneKind};
use rayon::prelude::*;
use serde::Serialize;

use crate::output::OutputSet;
use crate::{load_scene, Failure};

mod claims;

/// Arguments of `deforma study`.
#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// A named study (listed below); or sweep any key with --key.
    #[arg(required_unless_present = "key", conflicts_with = "key")]
    pub name: Option<String>,
    /// Sweep this scene key instead of a named study: --key contact.stiffness --values 100,500,2000.
    #[arg(long)]
    pub key: Option<String>,
    /// Comma-separated values (TOML values; commas inside [..] belong to the value). A named
    /// study has defaults; --key needs --values.
    #[arg(long, value_name = "V1,V2,...")]
    pub values: Option<String>,
    /// Built-in scene name or path to a TOML file (a goal-net scene).
    #[arg(long, default_value = "goal")]
    pub scene: String,
    /// Override a key in every run: --set net.layout=shear (applied after the study's own sets).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Simulated seconds of each run (overrides sim.duration).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Write study.csv, study.json, a PNG plot per measured column and report.md here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// How a named study turns one value into scene overrides.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Sweep {
    /// `ball.velocity = [0, 0, -v]`, v >= 0.
    Speed,
    /// One positive number for the key.
    Positive,
    /// One number >= 0 for the key.
    NonNegative,
    /// `ball.radius = r`, with the contact reach following: activation distance and contact rest
    /// length `r + 1` (the seed's 51 for its radius 50).
    Radius,
    /// `net.nodes = [n, n]` over the base scene's extent: the spacing follows.
    Nodes,
    /// A layout name.
    Layout,
    /// An integrator name.
    Integrator,
}

/// A named study.
pub struct StudyDef {
    /// Its name on the command line.
    pub name: &'static str,
    /// The scene key it sweeps.
    pub key: &'static str,
    /// What a value means, with its unit (the plots' x axis).
    pub axis: &'static str,
    /// Default values.
    pub defaults: &'static [&'static str],
    /// Overrides applied to every run, before the user's --set.
    pub fixed: &'static [&'static str],
    /// Why these defaults, in one line.
    pub about: &'static str,
    sweep: Sweep,
}

/// The named studies.
pub const STUDIES: &[StudyDef] = &[
    StudyDef {
        name: "ball-speed",
        key: "ball.velocity",
        axis: "ball speed toward the net (units/s)",
        defaults: &["250", "500", "750", "1000", "1125", "1250", "1500", "2000", "3000"],
        fixed: &["net.break_force=inf"],
        about: "ball.velocity = [0, 0, -v]; an unbreakable net, so that a pass is the contact springs \
                failing to turn the ball back (report item 3), not a tear; with the seed's break force 200 \
                the net tears and the ball passes from about 350",
        sweep: Sweep::Speed,
    },
    StudyDef {
        name: "ball-mass",
        key: "ball.mass",
        axis: "ball mass",
        defaults: &["0.5", "1", "2", "3", "5", "7", "10"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net, so the deflection is the stretch, not a hole (item 4); a ball that \
                passes leaves the trend check; --set net.layout=bend --values 1,3,5,7,10,15 is its bend case",
        sweep: Sweep::Positive,
    },
    StudyDef {
        name: "ball-radius",
        key: "ball.radius",
        axis: "ball radius (units)",
        defaults: &["5", "10", "15", "20", "25", "35", "50", "80"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net; contact.activation_distance and contact.rest_length follow as r + 1 (the seed's 51 \
                for 50), since contact springs act from the ball's centre (item 5)",
        sweep: Sweep::Radius,
    },
    StudyDef {
        name: "node-mass",
        key: "net.node_mass",
        axis: "node mass",
        defaults: &["0.02", "0.05", "0.1", "0.2", "0.3", "0.5"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net, so the deflection is the stretch (item 6); 0.02 is near the explicit \
                damping limit of dt = 1 ms, and past 0.5 the deflection levels off (57.2 at 1 against 56.5 at 0.5)",
        sweep: Sweep::Positive,
    },
    StudyDef {
        name: "nodes",
        key: "net.nodes",
        axis: "nodes per side (n x n over the same net size)",
        defaults: &["4", "6", "8", "10", "14", "20", "30", "40"],
        fixed: &[],
        about: "net.nodes = [n, n] with net.spacing scaled so the net keeps the scene's extent (760 x 380 \
                in the seed) (item 7)",
        sweep: Sweep::Nodes,
    },
    StudyDef {
        name: "stiffness",
        key: "net.stiffness",
        axis: "net spring stiffness k",
        defaults: &["25", "50", "100", "200", "400", "800", "1600"],
        fixed: &["net.break_force=inf"],
        about: "unbreakable net, so that stiffer springs are not simply torn sooner (item 8)",
        sweep: Sweep::Positive,
    },
    StudyDef {
        name: "damping",
        key: "net.damping",
        axis: "net damping kd",
        defaults: &["0", "1", "2", "5", "10", "20", "30"],
        fixed: &["net.break_force=inf", "sim.duration=10"],
        about: "unbreakable net, 10 s runs so that light damping has time to rest; 30 is past the \
                explicit stability limit of dt = 1 ms (item 9)",
        sweep: Sweep::NonNegative,
    },
    StudyDef {
        name: "layout",
        key: "net.layout",
        axis: "spring layout",
        defaults: &[
            "structural",
            "shear",
            "bend",
            "structural-shear",
            "structural-bend",
            "shear-bend",
            "structural-shear-bend",
        ],
        fixed: &["net.break_force=inf"],
        about: "all seven layouts on an unbreakable net, so deflection measures stiffness (item 1)",
        sweep: Sweep::Layout,
    },
    StudyDef {
        name: "integrator",
        key: "sim.integrator",
        axis: "integrator",
        defaults: &["explicit-euler", "symplectic-euler", "rk4", "implicit-euler"],
        fixed: &[],
        about: "every integrator on the seed scene as it is; a run that fails is a row with outcome \"error\"",
        sweep: Sweep::Integrator,
    },
];

/// The text after `deforma study --help`: the named studies and their defaults.
pub fn help() -> String {
    let mut s = String::from("Named studies (default values; overrides every run gets):\n");
    for d in STUDIES {
        let fixed = if d.fixed.is_empty() {
            String::new()
        } else {
            format!(" [--set {}]", d.fixed.join(" --set "))
        };
        let _ = writeln!(
            s,
            "  {:<12} {} = {}{fixed}",
            d.name,
            d.key,
            d.defaults.join(",")
        );
        let _ = writeln!(s, "               {}", d.about);
    }
    s.push_str(
        "\nEach row: outcome (bounced | caught | passed_through | error), max deflection (units), \
         max contact springs at once, springs broken, rest time (s; none if the net never rests).\n\
         Examples:\n  deforma study ball-speed\n  deforma study damping --values 0,2,8 --out damping\n  \
         deforma study --key contact.stiffness --values 100,500,2000 --json\n",
    );
    s
}

/// A swept value as it appears in outputs.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number (plotted on a numeric axis).
    Num(f64),
    /// Anything else (plotted as a category).
    Text(String),
}

impl Value {
    /// The value as printed.
    pub fn label(&self) -> String {
        match self {
            Value::Num(x) => fmt_num(*x),
            Value::Text(t) => t.clone(),
        }
    }
    fn json(&self) -> serde_json::Value {
        match self {
            Value::Num(x) => serde_json::Number::from_f64(*x)
                .map(serde_json::Value::Number)
                .unwrap_or(serde_json::Value::Null),
            Value::Text(t) => serde_json::Value::String(t.clone()),
        }
    }
    /// The number, if it is one.
    pub fn num(&self) -> Option<f64> {
        match self {
            Value::Num(x) => Some(*x),
            Value::Text(_) => None,
        }
    }
}

/// A number printed without needless digits: 1000, 0.5, 1e-6.
pub fn fmt_num(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

/// One run's results.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The swept value.
    #[serde(serialize_with = "ser_value")]
    pub value: Value,
    /// bounced | caught | passed_through | error.
    pub outcome: String,
    /// Largest distance of a particle from its rest position, units.
    pub max_deflection: Option<f64>,
    /// Most contact springs active at once.
    pub max_contacts: Option<usize>,
    /// Springs broken.
    pub broken: Option<usize>,
    /// Rest time, s (none if the net never rests).
    pub rest_time: Option<f64>,
    /// The error of a failed run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Facts of this run's scene that the claims need (not printed).
    #[serde(skip)]
    pub facts: Facts,
}

/// Facts of a row's scene.
#[derive(Debug, Clone, Default)]
pub struct Facts {
    /// Contact activation distance.
    pub activation: f64,
    /// Distance from the ball's path (the net's normal through its start point) to the nearest
    /// free node, at rest.
    pub nearest_node: f64,
    /// Layout.
    pub layout: Option<Layout>,
    /// Integrator.
    pub integrator: Option<Integrator>,
}

fn ser_value<S: serde::Serializer>(v: &Value, s: S) -> Result<S::Ok, S::Error> {
    v.json().serialize(s)
}

/// A study's full result.
#[derive(Debug, Clone, Serialize)]
pub struct StudyResult {
    /// Study name (the key for `--key`).
    pub study: String,
    /// The swept scene key.
    pub key: String,
    /// What a value means, with its unit.
    #[serde(skip)]
    pub axis: String,
    /// The scene.
    pub scene: String,
    /// Overrides every run got (the study's, then the user's).
    pub sets: Vec<String>,
    /// Simulated seconds of each run.
    pub duration: f64,
    /// One row per value, in the order of the values.
    pub rows: Vec<Row>,
}

/// Splits `--values` at commas outside brackets and braces.
fn split_values(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut cur = String::new();
    for c in s.chars() {
        match c {
            '[' | '{' => depth += 1,
            ']' | '}' => depth -= 1,
            _ => {}
        }
        if c == ',' && depth == 0 {
            out.push(cur.trim().to_string());
            cur.clear();
        } else {
            cur.push(c);
        }
    }
    out.push(cur.trim().to_string());
    out
}

fn number(study: &str, v: &str, what: &str) -> Result<f64, Failure> {
    let x: f64 = v.parse().map_err(|_| {
        Failure::Input(format!(
            "--values {v}: study {study} takes {what}; `{v}` is not a number"
        ))
    })?;
    if !x.is_finite() {
        return Err(Failure::Input(format!(
            "--values {v}: study {study} takes {what}, finite"
        )));
    }
    Ok(x)
}

/// The overrides of one value of a named study, and the value as reported.
fn assignments(def: &StudyDef, v: &str, base: &Scene) -> Result<(Value, Vec<String>), Failure> {
    let (name, key) = (def.name, def.key);
    match def.sweep {
        Sweep::Speed => {
            let x = number(name, v, "speeds >= 0 in units/s")?;
            if x < 0.0 {
                return Err(Failure::Input(format!(
                    "--values {v}: study {name} takes speeds >= 0 in units/s (the ball flies straight at the net)"
                )));
            }
            Ok((
                Value::Num(x),
                vec![format!("ball.velocity=[0.0, 0.0, {}]", -x)],
            ))
        }
        Sweep::Positive | Sweep::NonNegative => {
            let x = number(name, v, &format!("numbers for {key}"))?;
            let ok = if def.sweep == Sweep::Positive {
                x > 0.0
            } else {
                x >= 0.0
            };
            if !ok {
                let rule = if def.sweep == Sweep::Positive {
                    "> 0"
                } else {
                    ">= 0"
                };
                return Err(Failure::Input(format!(
                    "--values {v}: study {name} sweeps {key}, which must be {rule}"
                )));
            }
            Ok((Value::Num(x), vec![format!("{key}={x:?}")]))
        }
        Sweep::Radius => {
            let x = number(name, v, "radii > 0")?;
            if x <= 0.0 {
                return Err(Failure::Input(format!(
                    "--values {v}: study {name} takes radii > 0"
                )));
            }
            Ok((
                Value::Num(x),
                vec![
                    format!("ball.radius={x:?}"),
                    format!("contact.activation_distance={:?}", x + 1.0),
                    format!("contact.rest_length={:?}", x + 1.0),
                ],
            ))
        }
        Sweep::Nodes => {
            let n: u32 = v.parse().ok().filter(|&n| n >= 2).ok_or_else(|| {
                Failure::Input(format!(
                    "--values {v}: study {name} takes whole numbers of nodes per side >= 2 (the net is n x n)"
                ))
            })?;
            let net = base.net_or_default();
            let w = (net.nodes[0] - 1) as f64 * net.spacing[0];
            let h = (net.nodes[1] - 1) as f64 * net.spacing[1];
            let m = (n - 1) as f64;
            Ok((
                Value::Num(n as f64),
                vec![
                    format!("net.nodes=[{n}, {n}]"),
                    format!("net.spacing=[{:?}, {:?}]", w / m, h / m),
                ],
            ))
        }
        Sweep::Layout => {
            if Layout::from_name(v).is_none() {
                let all: Vec<&str> = Layout::ALL.iter().map(|l| l.name()).collect();
                return Err(Failure::Input(format!(
                    "--values {v}: study {name} takes layouts: {}",
                    all.join(", ")
                )));
            }
            Ok((Value::Text(v.to_string()), vec![format!("net.layout={v}")]))
        }
        Sweep::Integrator => {
            if !Integrator::ALL.iter().any(|i| i.name() == v) {
                let all: Vec<&str> = Integrator::ALL.iter().map(|i| i.name()).collect();
                return Err(Failure::Input(format!(
                    "--values {v}: study {name} takes integrators: {}",
                    all.join(", ")
                )));
            }
            Ok((
                Value::Text(v.to_string()),
                vec![format!("sim.integrator={v}")],
            ))
        }
    }
}

fn facts(scene: &Scene) -> Facts {
    let cfg = scene.net_or_default();
    let net = Net::new(&cfg);
    let rest = net.rest_positions();
    let nearest = (0..net.len())
        .filter(|&p| !net.pinned[p])
        .map(|p| rest[0][p].hypot(rest[1][p]))
        .fold(f64::INFINITY, f64::min);
    Facts {
        activation: scene.contact_or_default().activation_distance,
        nearest_node: nearest,
        layout: Some(cfg.layout),
        integrator: Some(scene.sim.integrator),
    }
}

/// Progress over all runs, drawn on stderr when it is a terminal.
struct Progress {
    done: AtomicU64,
    total: u64,
    runs_done: AtomicU64,
    runs: usize,
    finished: AtomicBool,
}

impl Progress {
    fn draw(&self, start: Instant) {
        let done = self.done.load(Ordering::Relaxed).min(self.total);
        let frac = if self.total == 0 {
            1.0
        } else {
            done as f64 / self.total as f64
        };
        let width = 30;
        let filled = (frac * width as f64).round() as usize;
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r[{}{}] {:3.0}%  {}/{} runs  {:.1} s ",
            "#".repeat(filled),
            "-".repeat(width - filled),
            100.0 * frac,
            self.runs_done.load(Ordering::Relaxed),
            self.runs,
            start.elapsed().as_secs_f64()
        );
        let _ = err.flush();
    }
}

/// Runs every scene, in parallel, one row each.
fn run_all(items: &[(Value, Scene)]) -> Vec<Row> {
    let total: u64 = items.iter().map(|(_, s)| s.steps()).sum();
    let progress = Progress {
        done: AtomicU64::new(0),
        total,
        runs_done: AtomicU64::new(0),
        runs: items.len(),
        finished: AtomicBool::new(false),
    };
    let tty = std::io::stderr().is_terminal();
    let start = Instant::now();
    std::thread::scope(|scope| {
        if tty {
            let p = &progress;
            scope.spawn(move || {
                while !p.finished.load(Ordering::Relaxed) {
                    p.draw(start);
                    std::thread::sleep(Duration::from_millis(100));
                }
                p.draw(start);
                eprintln!();
            });
        }
        let rows = items
            .par_iter()
            .map(|(value, scene)| {
                let row = run_one(value, scene, &progress);
                progress.runs_done.fetch_add(1, Ordering::Relaxed);
                row
            })
            .collect();
        progress.finished.store(true, Ordering::Relaxed);
        rows
    })
}

fn run_one(value: &Value, scene: &Scene, progress: &Progress) -> Row {
    let facts = facts(scene);
    let error_row = |msg: String| Row {
        value: value.clone(),
        outcome: "error".into(),
        max_deflection: None,
        max_contacts: None,
        broken: None,
        rest_time: None,
        error: Some(msg),
        facts: facts.clone(),
    };
    let steps = scene.steps();
    let mut sim = match GoalSim::new(scene) {
        Ok(s) => s,
        Err(e) => {
            progress.done.fetch_add(steps, Ordering::Relaxed);
            return error_row(e.to_string());
        }
    };
    let mut rec = GoalRecorder::new(&sim);
    for k in 0..steps {
        if let Err(e) = sim.step() {
            progress.done.fetch_add(steps - k, Ordering::Relaxed);
            return error_row(e.to_string());
        }
        rec.observe(&sim);
        if k % 64 == 63 {
            progress.done.fetch_add(64, Ordering::Relaxed);
        }
    }
    progress.done.fetch_add(steps % 64, Ordering::Relaxed);
    let s = rec.summary(&sim, &scene.name);
    Row {
        value: value.clone(),
        outcome: s.ball.outcome.name().to_string(),
        max_deflection: Some(s.net.max_deflection),
        max_contacts: Some(s.ball.max_contacts),
        broken: Some(s.net.broken),
        rest_time: s.net.rest_time,
        error: None,
        facts,
    }
}

/// `deforma study`.
pub fn study(args: &StudyArgs) -> Result<(), Failure> {
    let def = match &args.name {
        Some(n) => Some(STUDIES.iter().find(|d| d.name == n).ok_or_else(|| {
            let names: Vec<&str> = STUDIES.iter().map(|d| d.name).collect();
            Failure::Input(format!(
                "no study `{n}`: the studies are {} (or sweep any key with --key KEY --values V1,V2)",
                names.join(", ")
            ))
        })?),
        None => None,
    };
    let key = match (def, &args.key) {
        (Some(d), _) => d.key.to_string(),
        (None, Some(k)) => k.clone(),
        (None, None) => return Err(Failure::Input("give a study name or --key KEY".into())),
    };
    let values: Vec<String> = match (&args.values, def) {
        (Some(v), _) => split_values(v),
        (None, Some(d)) => d.defaults.iter().map(|s| s.to_string()).collect(),
        (None, None) => {
            return Err(Failure::Input(format!(
                "--key {key} needs --values V1,V2,... (e.g. --values 100,500,2000)"
            )))
        }
    };
    if let Some(bad) = values.iter().find(|v| v.is_empty()) {
        return Err(Failure::Input(format!(
            "--values {}: an empty value {bad:?}; give comma-separated values, e.g. --values 100,500,2000",
            args.values.clone().unwrap_or_default()
        )));
    }
    if let Some(d) = args.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(Failure::Input(format!(
                "--duration {d}: must be a finite number of seconds > 0"
            )));
        }
    }
    // The user may not --set what the study sweeps.
    let swept: Vec<&str> = match def.map(|d| d.sweep) {
        Some(Sweep::Radius) => vec![
            "ball.radius",
            "contact.activation_distance",
            "contact.rest_length",
        ],
        Some(Sweep::Nodes) => vec!["net.nodes", "net.spacing"],
        _ => vec![key.as_str()],
    };
    for s in &args.set {
        let k = s.split_once('=').map(|(k, _)| k.trim()).unwrap_or(s);
        if swept.contains(&k) {
            return Err(Failure::Input(format!(
                "--set {s}: this study sweeps {}; choose its values with --values",
                swept.join(", ")
            )));
        }
    }
    let mut sets: Vec<String> = def
        .map(|d| d.fixed.iter().map(|s| s.to_string()).collect())
        .unwrap_or_default();
    sets.extend(args.set.iter().cloned());
    if let Some(d) = args.duration {
        sets.push(format!("sim.duration={d:?}"));
    }
    let base = load_scene(&args.scene, &sets)?;
    if base.kind() != SceneKind::Goal {
        return Err(Failure::Input(format!(
            "--scene {}: a study runs goal-net scenes; this is a sea scene",
            args.scene
        )));
    }
    // Every value's scene is built and validated before anything runs.
    let mut items = Vec::with_capacity(values.len());
    for v in &values {
        let (value, extra) = match def {
            Some(d) => assignments(d, v, &base)?,
            None => {
                let value = match parse_value(v) {
                    toml::Value::Integer(i) => Value::Num(i as f64),
                    toml::Value::Float(x) => Value::Num(x),
                    _ => Value::Text(v.clone()),
                };
                (value, vec![format!("{key}={v}")])
            }
        };
        let mut all = sets.clone();
        all.extend(extra);
        let scene = load_scene(&args.scene, &all).map_err(|e| match e {
            Failure::Input(m) => Failure::Input(format!("--values {v} (for {key}): {m}")),
            other => other,
        })?;
        items.push((value, scene));
    }
    let start = Instant::now();
    let rows = run_all(&items);
    let wall = start.elapsed().as_secs_f64();
    let result = StudyResult {
        study: def
            .map(|d| d.name.to_string())
            .unwrap_or_else(|| key.clone()),
        key: key.clone(),
        axis: def
            .map(|d| d.axis.to_string())
            .unwrap_or_else(|| key.clone()),
        scene: base.name.clone(),
        sets: sets.clone(),
        duration: base.sim.duration,
        rows,
    };
    let json = serde_json::to_string(&result).expect("study serialises");
    if let Some(dir) = &args.out {
        let mut out = OutputSet::default();
        out.add("study.json", format!("{json}\n").into_bytes());
        out.add("study.csv", csv(&result).into_bytes());
        let plots = crate::plot::study_plots(&result).map_err(Failure::Runtime)?;
        let names: Vec<(String, String)> = plots
            .iter()
            .map(|p| (p.file.clone(), p.title.clone()))
            .collect();
        for p in plots {
            out.add(p.file, p.png);
        }
        out.add("report.md", report_md(&result, &names).into_bytes());
        out.commit(dir)?;
    }
    if args.json {
        println!("{json}");
    } else {
        print!("{}", table_text(&result, wall));
        if let Some(dir) = &args.out {
            println!(
                "wrote {}/study.csv, study.json, report.md and {} plots",
                dir.display(),
                MEASURED.len()
            );
        }
    }
    Ok(())
}

/// The measured columns: (name, title, unit).
pub const MEASURED: &[(&str, &str, &str)] = &[
    ("outcome", "outcome", ""),
    ("max_deflection", "max deflection", "units"),
    ("max_contacts", "max contact springs at once", "springs"),
    ("broken", "springs broken", "springs"),
    ("rest_time", "rest time", "s"),
];

fn opt<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map(|v| v.to_string()).unwrap_or_default()
}

fn csv(r: &StudyResult) -> String {
    let mut s = String::from("value,outcome,max_deflection,max_contacts,broken,rest_time,error\n");
    for row in &r.rows {
        let value = row.value.label();
        let q = |t: &str| {
            if t.contains([',', '"', '\n']) {
                format!("\"{}\"", t.replace('"', "\"\""))
            } else {
                t.to_string()
            }
        };
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{}",
            q(&value),
            row.outcome,
            opt(row.max_deflection),
            opt(row.max_contacts),
            opt(row.broken),
            opt(row.rest_time),
            q(row.error.as_deref().unwrap_or(""))
        );
    }
    s
}

fn rest_text(row: &Row) -> String {
    match (row.rest_time, &row.error) {
        (_, Some(_)) => "-".into(),
        (Some(t), None) => format!("{t:.3}"),
        (None, None) => "never".into(),
    }
}

fn header(r: &StudyResult) -> String {
    let sets = if r.sets.is_empty() {
        String::new()
    } else {
        format!(", --set {}", r.sets.join(" --set "))
    };
    format!(
        "study {}: scene {}, sweeping {} ({}), {} s per run{sets}",
        r.study, r.scene, r.key, r.axis, r.duration
    )
}

fn table_text(r: &StudyResult, wall: f64) -> String {
    let mut s = header(r);
    let _ = writeln!(
        s,
        "; {} runs on {} threads in {wall:.1} s",
        r.rows.len(),
        rayon::current_num_threads()
    );
    let w = r
        .rows
        .iter()
        .map(|x| x.value.label().len())
        .max()
        .unwrap_or(5)
        .max(5);
    let _ = writeln!(
        s,
        "{:<w$}  {:<14}  {:>14}  {:>12}  {:>6}  {:>13}",
        "value", "outcome", "max deflection", "max contacts", "broken", "rest time (s)"
    );
    for row in &r.rows {
        let f = |x: Option<f64>| x.map(|v| format!("{v:.2}")).unwrap_or_else(|| "-".into());
        let u = |x: Option<usize>| x.map(|v| v.to_string()).unwrap_or_else(|| "-".into());
        let _ = writeln!(
            s,
            "{:<w$}  {:<14}  {:>14}  {:>12}  {:>6}  {:>13}",
            row.value.label(),
            row.outcome,
            f(row.max_deflection),
            u(row.max_contacts),
            u(row.broken),
            rest_text(row)
        );
        if let Some(e) = &row.error {
            let _ = writeln!(s, "{:<w$}    error: {e}", "");
        }
    }
    s
}

fn report_md(r: &StudyResult, plots: &[(String, String)]) -> String {
    let mut s = format!("# Study `{}`\n\n{}.\n\n", r.study, header(r));
    s.push_str(
        "| value | outcome | max deflection (units) | max contacts | broken | rest time (s) |\n",
    );
    s.push_str("|---|---|---:|---:|---:|---:|\n");
    for row in &r.rows {
        let f = |x: Option<f64>| x.map(|v| format!("{v:.2}")).unwrap_or_else(|| "–".into());
        let u = |x: Option<usize>| x.map(|v| v.to_string()).unwrap_or_else(|| "–".into());
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            row.value.label(),
            row.outcome,
            f(row.max_deflection),
            u(row.max_contacts),
            u(row.broken),
            rest_text(row)
        );
    }
    for row in r.rows.iter().filter(|x| x.error.is_some()) {
        let _ = writeln!(
            s,
            "\nError at {}: {}",
            row.value.label(),
            row.error.as_deref().unwrap_or("")
        );
    }
    s.push_str("\n## Plots\n\n");
    for (file, title) in plots {
        let _ = writeln!(s, "![{title}]({file})\n");
    }
    let c = claims::check(r);
    s.push_str("## What the report observed (SPEC.md items 1–10), and what this run shows\n\n");
    for line in &c.items {
        let _ = writeln!(s, "{line}");
    }
    s.push_str("\n## Row by row\n\n");
    for line in &c.rows {
        let _ = writeln!(s, "- {line}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_split_at_top_level_commas() {
        assert_eq!(split_values("1, 2,3"), ["1", "2", "3"]);
        assert_eq!(
            split_values("[0,0,-500],[0, 1, 2]"),
            ["[0,0,-500]", "[0, 1, 2]"]
        );
        assert_eq!(split_values("{a = 1, b = 2},x"), ["{a = 1, b = 2}", "x"]);
        assert_eq!(split_values("1,,2"), ["1", "", "2"]);
    }

    #[test]
    fn numbers_print_without_needless_digits() {
        assert_eq!(fmt_num(1000.0), "1000");
        assert_eq!(fmt_num(0.5), "0.5");
        assert_eq!(fmt_num(-3.0), "-3");
    }

    #[test]
    fn nodes_keep_the_net_extent() {
        let base = Scene::builtin("goal").unwrap();
        let def = STUDIES.iter().find(|d| d.name == "nodes").unwrap();
        let (v, sets) = assignments(def, "39", &base).ok().unwrap();
        assert_eq!(v, Value::Num(39.0));
        // The seed net is 19 x 40 = 760 wide and 19 x 20 = 380 high: 38 gaps of 20 and 10.
        assert_eq!(sets, ["net.nodes=[39, 39]", "net.spacing=[20.0, 10.0]"]);
    }
}

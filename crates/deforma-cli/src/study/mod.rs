//! `deforma study`: the report's "Variando parámetros" as a command. A study runs one scene once
//! per value of a swept key, all runs in parallel (rayon over runs), and reports one row per
//! value; `--out` adds CSV, JSON, one plot per measured column and a `report.md` that checks the
//! report's claims (SPEC.md, "What the report observed") against the rows.

mod claims;
mod help;
mod plot;
mod report;
mod runs;

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use deforma::scene::{parse_value, SceneKind};

use crate::error::Failure;
use crate::load::load_scene;
use crate::output::{Entry, OutputSet};

use deforma::study::{assignments, split_values, StudyResult, Value, MEASURED, STUDIES};
pub use help::help;
use report::{csv, report_md, table_text};

/// The most values a study sweeps.
pub const MAX_VALUES: usize = 1000;

/// Arguments of `deforma study`.
#[derive(Args, Debug, Clone)]
pub struct StudyArgs {
    /// A named study (listed below); or sweep any key with --key. Without either, the studies
    /// are listed.
    #[arg(conflicts_with = "key")]
    pub name: Option<String>,
    /// Sweep this scene key instead of a named study: --key contact.stiffness --values 100,500,2000.
    #[arg(long)]
    pub key: Option<String>,
    /// Comma-separated values, at most 1000 (TOML values; commas inside [..] belong to the
    /// value). A named study has defaults; --key needs --values.
    #[arg(long, value_name = "V1,V2,...")]
    pub values: Option<String>,
    /// Built-in scene name or path to a TOML file (a goal-net scene).
    #[arg(long, default_value = "goal")]
    pub scene: String,
    /// Override a key in every run: --set net.layout=shear (applied after the study's own sets).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Simulated seconds of each run, > 0 (overrides sim.duration; at most sim.dt × 1e9).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Write study.csv, study.json, a PNG plot per measured column and report.md here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The files of `deforma study --out`.
fn entries() -> Vec<Entry> {
    let mut e = vec![Entry::file("study.json"), Entry::file("study.csv")];
    e.extend(
        MEASURED
            .iter()
            .map(|(col, ..)| Entry::file(&format!("{col}.png"))),
    );
    e.push(Entry::file("report.md"));
    e
}

/// `deforma study`.
pub fn study(args: &StudyArgs) -> Result<(), Failure> {
    if args.name.is_none() && args.key.is_none() {
        print!("{}", help());
        return Ok(());
    }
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
    if values.len() > MAX_VALUES {
        return Err(Failure::Input(format!(
            "--values: {} values; a study runs at most {MAX_VALUES}",
            values.len()
        )));
    }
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
    let swept: Vec<&str> = match def {
        Some(d) => d.swept_keys(),
        None => vec![key.as_str()],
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
    let base = load_scene(&args.scene, &sets).map_err(|e| match (e, args.duration) {
        (Failure::Input(m), Some(d)) if m.contains("sim.duration") => {
            Failure::Input(format!("--duration {}: {m}", deforma::scene::num(d)))
        }
        (e, _) => e,
    })?;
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
            Some(d) => assignments(d, v, &base).map_err(|e| Failure::Input(e.0))?,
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
    // The output folder is checked (nothing in the way) and staged before the runs.
    let staged = match &args.out {
        Some(dir) => Some(OutputSet::begin(dir, entries())?),
        None => None,
    };
    let start = Instant::now();
    let rows = runs::run_all(&items);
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
    if let Some(mut out) = staged {
        out.add("study.json", format!("{json}\n").as_bytes())?;
        out.add("study.csv", csv(&result).as_bytes())?;
        let plots = plot::study_plots(&result).map_err(Failure::Runtime)?;
        let names: Vec<(String, String)> = plots
            .iter()
            .map(|p| (p.file.clone(), p.title.clone()))
            .collect();
        for p in plots {
            out.add(&p.file, &p.png)?;
        }
        out.add("report.md", report_md(&result, &names).as_bytes())?;
        out.commit()?;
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

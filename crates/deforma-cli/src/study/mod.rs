//! `deforma study`: the report's "Variando parámetros" as a command. A study runs one scene once
//! per value of a swept key (or per point of the cartesian product of several keys' values), all
//! runs in parallel (rayon over runs), and reports one row per run; `--out` adds CSV, JSON, one
//! plot per measured column and a `report.md` that checks the report's claims (SPEC.md, "What
//! the report observed") against the rows.
//!
//! A study can be cut into shards (`--shard I/N`, or a Slurm job array's variables), each run
//! anywhere, and `deforma study merge` puts their rows back into the files the whole study
//! writes, byte for byte (`shard.rs`).

mod claims;
mod help;
mod plan;
mod plot;
mod report;
mod runs;
mod shard;

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, Subcommand};

use crate::error::Failure;
use crate::output::{Entry, OutputSet};

use deforma::study::{StudyResult, MEASURED};
pub use help::help;
use report::{csv, report_md, table_text};

/// The most values a study sweeps of one key.
pub const MAX_VALUES: usize = 1000;

/// The most runs of a study (the product of its keys' value counts).
pub const MAX_RUNS: usize = 100_000;

/// Arguments of `deforma study`.
#[derive(Args, Debug, Clone)]
#[command(args_conflicts_with_subcommands = true)]
pub struct StudyArgs {
    /// `deforma study merge DIR... --out DIR`: the shards' rows into the whole study's files.
    #[command(subcommand)]
    pub command: Option<StudyCommand>,
    /// A named study (listed below); or sweep any key with --key. Without either, the studies
    /// are listed.
    #[arg(conflicts_with = "key")]
    pub name: Option<String>,
    /// Sweep this scene key instead of a named study: --key contact.stiffness --values 100,500,2000.
    /// Given again with its own --values, the study runs every combination (the cartesian
    /// product): --key net.stiffness --values 100,400 --key ball.mass --values 1,2 is 4 runs.
    #[arg(long)]
    pub key: Vec<String>,
    /// Comma-separated values, at most 1000 (TOML values; commas inside [..] belong to the
    /// value), one --values for each --key in the same order. A named study has defaults;
    /// --key needs --values.
    #[arg(long, value_name = "V1,V2,...")]
    pub values: Vec<String>,
    /// Built-in scene name or path to a TOML file (a goal-net scene).
    #[arg(long, default_value = "goal")]
    pub scene: String,
    /// Override a key in every run: --set net.layout=shear (applied after the study's own sets).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Simulated seconds of each run, > 0 (overrides sim.duration; at most sim.dt × 1e9).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Run only shard I of N (1-based): runs k with k mod N = I - 1, so each run is in exactly
    /// one shard. Needs --out (its rows go to DIR/shard.json for `deforma study merge`).
    /// Without it, a Slurm array task's SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT are used.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Write study.csv, study.json, a PNG plot per measured column and report.md here (with
    /// --shard: shard.json).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

/// The subcommands of `deforma study`.
#[derive(Subcommand, Debug, Clone)]
pub enum StudyCommand {
    /// Merge the shards of one study (each DIR a `deforma study --shard I/N --out DIR`) into
    /// study.csv, study.json, the plots and report.md, exactly as the whole study writes them.
    Merge(shard::MergeArgs),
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
    if let Some(StudyCommand::Merge(m)) = &args.command {
        return shard::merge(m);
    }
    if args.name.is_none() && args.key.is_empty() {
        print!("{}", help());
        return Ok(());
    }
    let shard = shard::choice(args.shard.as_deref())?;
    if shard.is_some() && args.out.is_none() {
        return Err(Failure::Input(
            "--shard: a shard writes its rows for `deforma study merge`; give --out DIR".into(),
        ));
    }
    let plan = plan::plan(args)?;
    if let Some((i, n)) = shard {
        return shard::run_shard(args, &plan, i, n);
    }
    // The output folder is checked (nothing in the way) and staged before the runs.
    let staged = match &args.out {
        Some(dir) => Some(OutputSet::begin(dir, entries())?),
        None => None,
    };
    let start = Instant::now();
    let rows = runs::run_all(&plan.runs);
    let wall = start.elapsed().as_secs_f64();
    let result = StudyResult {
        study: plan.study.clone(),
        key: plan.key(),
        keys: plan.result_keys(),
        axis: plan.axis.clone(),
        scene: plan.base.name.clone(),
        sets: plan.sets.clone(),
        duration: plan.base.sim.duration,
        rows,
    };
    let json = result_json(&result);
    if let Some(out) = staged {
        write_study(out, &result)?;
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

/// The `--json` object and study.json's line.
fn result_json(result: &StudyResult) -> String {
    serde_json::to_string(result).expect("study serialises")
}

/// Writes a study's files (study.json, study.csv, the plots, report.md) into the staged
/// output and moves them into place: the same bytes whether the rows come from one run of
/// the whole study or from its shards.
fn write_study(mut out: OutputSet, result: &StudyResult) -> Result<(), Failure> {
    out.add(
        "study.json",
        format!("{}\n", result_json(result)).as_bytes(),
    )?;
    out.add("study.csv", csv(result).as_bytes())?;
    let plots = plot::study_plots(result).map_err(Failure::Runtime)?;
    let names: Vec<(String, String)> = plots
        .iter()
        .map(|p| (p.file.clone(), p.title.clone()))
        .collect();
    for p in plots {
        out.add(&p.file, &p.png)?;
    }
    out.add("report.md", report_md(result, &names).as_bytes())?;
    out.commit()
}

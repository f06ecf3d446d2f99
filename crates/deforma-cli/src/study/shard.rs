//! Shards of a study and their merge.
//!
//! `deforma study ... --shard I/N --out DIR` runs the runs k with k mod N = I - 1 (the library's
//! [`deforma::study::in_shard`]) and writes `DIR/shard.json`: the study it belongs to (its name,
//! keys, values, scene with a digest of the scene as built with every override, the overrides,
//! the duration, the number of runs), the deforma version, and its rows with their run numbers
//! and what the claims need of each run's scene. Every number in it is written as Rust prints
//! an `f64` (shortest text that reads back to the same bits, `NaN`/`inf` included), in a string,
//! so the merge rebuilds the rows bit for bit.
//!
//! `deforma study merge DIR... --out DIR` reads the shards, refuses (exit 2, nothing written)
//! shards of different studies or versions naming the difference, and missing or repeated
//! shards naming them, and writes the whole study's files through the same code as an
//! unsharded study.

use std::path::{Path, PathBuf};

use clap::Args;
use deforma::scene::{Integrator, Layout};
use deforma::study::{shard_runs, Facts, Row, StudyResult, Value, MEASURED};
use serde::{Deserialize, Serialize};

use super::plan::Plan;
use super::report::table_text;
use super::{entries, runs, write_study, StudyArgs};
use crate::error::Failure;
use crate::output::{Entry, OutputSet};

/// The first field of every shard.json.
const FORMAT: &str = "deforma study shard 1";

/// Arguments of `deforma study merge`.
#[derive(Args, Debug, Clone)]
pub struct MergeArgs {
    /// The shards: each the --out folder of `deforma study ... --shard I/N` (or its shard.json).
    #[arg(required = true, value_name = "DIR")]
    pub shards: Vec<PathBuf>,
    /// Write study.csv, study.json, a PNG plot per measured column and report.md here.
    #[arg(long, value_name = "DIR", required = true)]
    pub out: PathBuf,
    /// Print exactly one JSON object (study.json's) on stdout.
    #[arg(long)]
    pub json: bool,
}

/// An `f64` as the exact text Rust prints for it.
#[derive(Debug, Clone, Copy)]
struct Exact(f64);

impl Serialize for Exact {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{:?}", self.0))
    }
}

impl<'de> Deserialize<'de> for Exact {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let t = String::deserialize(d)?;
        t.parse::<f64>()
            .map(Exact)
            .map_err(|_| serde::de::Error::custom(format!("`{t}` is not a number")))
    }
}

impl PartialEq for Exact {
    fn eq(&self, o: &Self) -> bool {
        self.0.to_bits() == o.0.to_bits()
    }
}

/// A row's value, tagged.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
enum ShardValue {
    Num(Exact),
    Text(String),
    Point(Vec<ShardValue>),
}

impl ShardValue {
    fn of(v: &Value) -> ShardValue {
        match v {
            Value::Num(x) => ShardValue::Num(Exact(*x)),
            Value::Text(t) => ShardValue::Text(t.clone()),
            Value::Point(vs) => ShardValue::Point(vs.iter().map(ShardValue::of).collect()),
        }
    }
    fn value(&self) -> Value {
        match self {
            ShardValue::Num(x) => Value::Num(x.0),
            ShardValue::Text(t) => Value::Text(t.clone()),
            ShardValue::Point(vs) => Value::Point(vs.iter().map(ShardValue::value).collect()),
        }
    }
}

/// The study a shard belongs to: two shards merge only if these are equal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Context {
    study: String,
    keys: Vec<String>,
    axis: String,
    values: Vec<Vec<String>>,
    scene: String,
    /// FNV-1a of the base scene as built (every override applied), as TOML.
    scene_digest: String,
    sets: Vec<String>,
    duration: Exact,
    runs: usize,
}

/// One row of a shard.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ShardRow {
    run: usize,
    value: ShardValue,
    outcome: String,
    max_deflection: Option<Exact>,
    max_contacts: Option<usize>,
    broken: Option<usize>,
    rest_time: Option<Exact>,
    error: Option<String>,
    activation: Exact,
    nearest_node: Exact,
    layout: Option<String>,
    integrator: Option<String>,
}

/// A shard.json.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct ShardFile {
    format: String,
    deforma: String,
    shard: usize,
    shards: usize,
    /// `--scene` as given (not compared: the digest is).
    scene_source: String,
    study: Context,
    rows: Vec<ShardRow>,
}

fn fnv1a(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn shard_row(run: usize, r: &Row) -> ShardRow {
    ShardRow {
        run,
        value: ShardValue::of(&r.value),
        outcome: r.outcome.clone(),
        max_deflection: r.max_deflection.map(Exact),
        max_contacts: r.max_contacts,
        broken: r.broken,
        rest_time: r.rest_time.map(Exact),
        error: r.error.clone(),
        activation: Exact(r.facts.activation),
        nearest_node: Exact(r.facts.nearest_node),
        layout: r.facts.layout.map(|l| l.name().to_string()),
        integrator: r.facts.integrator.map(|i| i.name().to_string()),
    }
}

fn row_of(s: &ShardRow, at: &Path) -> Result<Row, Failure> {
    let layout = match &s.layout {
        Some(n) => Some(Layout::from_name(n).ok_or_else(|| {
            Failure::Input(format!(
                "{}: run {}: unknown layout `{n}`",
                at.display(),
                s.run
            ))
        })?),
        None => None,
    };
    let integrator = match &s.integrator {
        Some(n) => Some(
            Integrator::ALL
                .iter()
                .copied()
                .find(|i| i.name() == n)
                .ok_or_else(|| {
                    Failure::Input(format!(
                        "{}: run {}: unknown integrator `{n}`",
                        at.display(),
                        s.run
                    ))
                })?,
        ),
        None => None,
    };
    Ok(Row {
        value: s.value.value(),
        outcome: s.outcome.clone(),
        max_deflection: s.max_deflection.map(|x| x.0),
        max_contacts: s.max_contacts,
        broken: s.broken,
        rest_time: s.rest_time.map(|x| x.0),
        error: s.error.clone(),
        facts: Facts {
            activation: s.activation.0,
            nearest_node: s.nearest_node.0,
            layout,
            integrator,
        },
    })
}

fn parse_shard(spec: &str, from: &str) -> Result<(usize, usize), Failure> {
    let bad = || {
        Failure::Input(format!(
            "{from} {spec}: give I/N, whole numbers with 1 <= I <= N (shard I of N), e.g. --shard 2/4"
        ))
    };
    let (i, n) = spec.split_once('/').ok_or_else(bad)?;
    let i: usize = i.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if n == 0 || i == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The shard to run: `--shard I/N`, else a Slurm array task's (`SLURM_ARRAY_TASK_ID` and
/// `SLURM_ARRAY_TASK_COUNT`, both set; the ID counted from `SLURM_ARRAY_TASK_MIN`, so
/// `--array=1-N` and `--array=0-(N-1)` both work), said on stderr; else none.
pub fn choice(flag: Option<&str>) -> Result<Option<(usize, usize)>, Failure> {
    if let Some(s) = flag {
        return parse_shard(s, "--shard").map(Some);
    }
    let var = |k: &str| std::env::var(k).ok().filter(|v| !v.trim().is_empty());
    let (Some(id), Some(count)) = (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT"))
    else {
        return Ok(None);
    };
    let whole = |k: &str, v: &str| -> Result<usize, Failure> {
        v.trim().parse().map_err(|_| {
            Failure::Input(format!(
                "{k}={v}: not a whole number (deforma reads the Slurm array's task variables when --shard is absent)"
            ))
        })
    };
    let id_n = whole("SLURM_ARRAY_TASK_ID", &id)?;
    let count_n = whole("SLURM_ARRAY_TASK_COUNT", &count)?;
    let step = match var("SLURM_ARRAY_TASK_STEP") {
        Some(s) => whole("SLURM_ARRAY_TASK_STEP", &s)?,
        None => 1,
    };
    if step > 1 {
        return Err(Failure::Input(format!(
            "SLURM_ARRAY_TASK_STEP={step}: a study's shards are a job array without a step, \
             e.g. sbatch --array=1-{count_n}; or give --shard I/N"
        )));
    }
    let min = match var("SLURM_ARRAY_TASK_MIN") {
        Some(m) => whole("SLURM_ARRAY_TASK_MIN", &m)?,
        None => 1,
    };
    let index = id_n + 1;
    let index = index.checked_sub(min).filter(|&i| i >= 1 && i <= count_n);
    let Some(index) = index else {
        return Err(Failure::Input(format!(
            "SLURM_ARRAY_TASK_ID={id_n} with SLURM_ARRAY_TASK_MIN={min} and SLURM_ARRAY_TASK_COUNT={count_n}: \
             not a shard 1..={count_n}; submit the study as sbatch --array=1-{count_n}, or give --shard I/N"
        )));
    };
    eprintln!(
        "study: shard {index}/{count_n} from the Slurm array task (SLURM_ARRAY_TASK_ID={id_n}, \
         SLURM_ARRAY_TASK_COUNT={count_n}); --shard I/N overrides"
    );
    Ok(Some((index, count_n)))
}

fn context(plan: &Plan) -> Context {
    Context {
        study: plan.study.clone(),
        keys: plan.keys.clone(),
        axis: plan.axis.clone(),
        values: plan.values.clone(),
        scene: plan.base.name.clone(),
        scene_digest: fnv1a(plan.base.to_toml_string().as_bytes()),
        sets: plan.sets.clone(),
        duration: Exact(plan.base.sim.duration),
        runs: plan.runs.len(),
    }
}

fn result_of(c: &Context, rows: Vec<Row>) -> StudyResult {
    StudyResult {
        study: c.study.clone(),
        key: c.keys.join(" × "),
        keys: if c.keys.len() > 1 {
            c.keys.clone()
        } else {
            Vec::new()
        },
        axis: c.axis.clone(),
        scene: c.scene.clone(),
        sets: c.sets.clone(),
        duration: c.duration.0,
        rows,
    }
}

/// `deforma study ... --shard I/N --out DIR`: runs shard I of N, writes DIR/shard.json.
pub fn run_shard(args: &StudyArgs, plan: &Plan, i: usize, n: usize) -> Result<(), Failure> {
    let dir = args.out.as_ref().expect("checked: --shard needs --out");
    let mine = shard_runs(plan.runs.len(), i, n);
    let out = OutputSet::begin(dir, vec![Entry::file("shard.json")])?;
    let items: Vec<_> = mine.iter().map(|&k| plan.runs[k].clone()).collect();
    let start = std::time::Instant::now();
    let rows = runs::run_all(&items);
    let wall = start.elapsed().as_secs_f64();
    let file = ShardFile {
        format: FORMAT.into(),
        deforma: env!("CARGO_PKG_VERSION").into(),
        shard: i,
        shards: n,
        scene_source: args.scene.clone(),
        study: context(plan),
        rows: mine
            .iter()
            .zip(&rows)
            .map(|(&k, r)| shard_row(k, r))
            .collect(),
    };
    let json = serde_json::to_string(&file).expect("a shard serialises");
    let mut out = out;
    out.add("shard.json", format!("{json}\n").as_bytes())?;
    out.commit()?;
    if args.json {
        println!("{json}");
    } else {
        let part = result_of(&file.study, rows);
        print!("shard {i}/{n}: ");
        print!("{}", table_text(&part, wall));
        println!(
            "wrote {}/shard.json ({} of the study's {} runs); merge all {n} shards with \
             `deforma study merge DIR... --out DIR`",
            dir.display(),
            mine.len(),
            plan.runs.len()
        );
    }
    Ok(())
}

fn read_shard(dir: &Path) -> Result<(PathBuf, ShardFile), Failure> {
    let path = if dir.is_dir() {
        dir.join("shard.json")
    } else {
        dir.to_path_buf()
    };
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Failure::Input(format!(
            "{}: cannot read it ({e}); give the --out folder of `deforma study ... --shard I/N`",
            path.display()
        ))
    })?;
    // The format line first, so that another JSON file is named as such.
    let format = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("format").and_then(|f| f.as_str()).map(String::from));
    if format.as_deref() != Some(FORMAT) {
        return Err(Failure::Input(format!(
            "{}: not a shard of `deforma study --shard` (its \"format\" is {}, expected \"{FORMAT}\")",
            path.display(),
            format.map(|f| format!("\"{f}\"")).unwrap_or_else(|| "missing".into())
        )));
    }
    let file: ShardFile = serde_json::from_str(&text)
        .map_err(|e| Failure::Input(format!("{}: a damaged shard: {e}", path.display())))?;
    Ok((path, file))
}

/// The first difference between two shards' studies, in words, or none.
fn difference(a: &ShardFile, b: &ShardFile) -> Option<String> {
    let (x, y) = (&a.study, &b.study);
    let list = |v: &[String]| format!("[{}]", v.join(", "));
    if a.deforma != b.deforma {
        return Some(format!(
            "deforma version {} against {}",
            a.deforma, b.deforma
        ));
    }
    if a.shards != b.shards {
        return Some(format!(
            "the number of shards: {} against {}",
            a.shards, b.shards
        ));
    }
    if x.study != y.study {
        return Some(format!("study `{}` against `{}`", x.study, y.study));
    }
    if x.keys != y.keys {
        return Some(format!("keys {} against {}", list(&x.keys), list(&y.keys)));
    }
    for (k, (p, q)) in x.values.iter().zip(&y.values).enumerate() {
        if p != q {
            return Some(format!(
                "values of {}: {} against {}",
                x.keys.get(k).map(String::as_str).unwrap_or("?"),
                p.join(","),
                q.join(",")
            ));
        }
    }
    if x.values.len() != y.values.len() {
        return Some("the number of value lists".into());
    }
    if x.scene != y.scene {
        return Some(format!("scene {} against {}", x.scene, y.scene));
    }
    if x.sets != y.sets {
        return Some(format!(
            "overrides (--set, --duration) {} against {}",
            list(&x.sets),
            list(&y.sets)
        ));
    }
    if x.duration != y.duration {
        return Some(format!(
            "duration {} s against {} s",
            x.duration.0, y.duration.0
        ));
    }
    if x.scene_digest != y.scene_digest {
        return Some(format!(
            "the scene's contents (scene {} from {} against {}: same name, other keys; digest {} against {})",
            x.scene, a.scene_source, b.scene_source, x.scene_digest, y.scene_digest
        ));
    }
    if x != y {
        return Some(format!(
            "the study (axis `{}` against `{}`, {} runs against {})",
            x.axis, y.axis, x.runs, y.runs
        ));
    }
    None
}

/// `deforma study merge DIR... --out DIR`.
pub fn merge(args: &MergeArgs) -> Result<(), Failure> {
    let mut shards = Vec::with_capacity(args.shards.len());
    for d in &args.shards {
        shards.push(read_shard(d)?);
    }
    let (first_path, first) = &shards[0];
    for (path, s) in &shards[1..] {
        if let Some(d) = difference(first, s) {
            return Err(Failure::Input(format!(
                "{} and {} are shards of different studies: {d}; nothing written",
                first_path.display(),
                path.display()
            )));
        }
    }
    let n = first.shards;
    let mut by_index: Vec<Vec<&Path>> = vec![Vec::new(); n + 1];
    for (path, s) in &shards {
        if s.shard == 0 || s.shard > n {
            return Err(Failure::Input(format!(
                "{}: shard {}/{n} is not one of 1..={n}; nothing written",
                path.display(),
                s.shard
            )));
        }
        by_index[s.shard].push(path);
    }
    let mut problems = Vec::new();
    for (i, paths) in by_index.iter().enumerate().skip(1) {
        if paths.len() > 1 {
            let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
            problems.push(format!(
                "shard {i}/{n} is given {} times ({})",
                paths.len(),
                names.join(", ")
            ));
        }
    }
    let missing: Vec<String> = (1..=n)
        .filter(|&i| by_index[i].is_empty())
        .map(|i| format!("{i}/{n}"))
        .collect();
    if !missing.is_empty() {
        problems.push(format!(
            "shard{} {} {} missing",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            if missing.len() == 1 { "is" } else { "are" }
        ));
    }
    if !problems.is_empty() {
        return Err(Failure::Input(format!(
            "study {}: {}; give each of the {n} shards once; nothing written",
            first.study.study,
            problems.join("; ")
        )));
    }
    let runs = first.study.runs;
    let mut rows: Vec<Option<Row>> = vec![None; runs];
    for (path, s) in &shards {
        let want = shard_runs(runs, s.shard, n);
        let have: Vec<usize> = s.rows.iter().map(|r| r.run).collect();
        if have != want {
            return Err(Failure::Input(format!(
                "{}: shard {}/{n} holds runs {:?}, not its runs {:?} (a damaged or edited shard); nothing written",
                path.display(),
                s.shard,
                have,
                want
            )));
        }
        for r in &s.rows {
            rows[r.run] = Some(row_of(r, path)?);
        }
    }
    let rows: Vec<Row> = rows
        .into_iter()
        .map(|r| r.expect("every run is in one shard"))
        .collect();
    let result = result_of(&first.study, rows);
    let out = OutputSet::begin(&args.out, entries())?;
    write_study(out, &result)?;
    if args.json {
        println!("{}", super::result_json(&result));
    } else {
        println!(
            "merged {n} shard{} of study {} ({runs} runs): wrote {}/study.csv, study.json, report.md and {} plots",
            if n == 1 { "" } else { "s" },
            result.study,
            args.out.display(),
            MEASURED.len()
        );
    }
    Ok(())
}

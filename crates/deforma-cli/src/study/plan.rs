//! A study as the command line says it, made into its runs: the named study or the keys (one or
//! several, their cartesian product), the values, the overrides, every run's scene built and
//! checked before anything runs.

use deforma::scene::{parse_value, Scene, SceneKind};
use deforma::study::{assignments, point, split_values, StudyDef, Value, STUDIES};

use super::{StudyArgs, MAX_RUNS, MAX_VALUES};
use crate::error::Failure;
use crate::load::load_scene;

/// A study ready to run: what its result says of it, and every run.
pub struct Plan {
    /// The study's name (the keys, for `--key`).
    pub study: String,
    /// The swept keys, in order.
    pub keys: Vec<String>,
    /// What a value means.
    pub axis: String,
    /// The values given for each key, as written.
    pub values: Vec<Vec<String>>,
    /// The base scene (with every run's overrides, before the swept ones).
    pub base: Scene,
    /// Overrides every run gets (the study's, the user's, `--duration`).
    pub sets: Vec<String>,
    /// Each run's value and scene, in run order.
    pub runs: Vec<(Value, Scene)>,
}

impl Plan {
    /// `key` of the study's result: the key, or the keys joined by ` × `.
    pub fn key(&self) -> String {
        self.keys.join(" × ")
    }

    /// `keys` of the study's result: empty for one key.
    pub fn result_keys(&self) -> Vec<String> {
        if self.keys.len() > 1 {
            self.keys.clone()
        } else {
            Vec::new()
        }
    }
}

fn named(n: &str) -> Result<&'static StudyDef, Failure> {
    STUDIES.iter().find(|d| d.name == n).ok_or_else(|| {
        let names: Vec<&str> = STUDIES.iter().map(|d| d.name).collect();
        Failure::Input(format!(
            "no study `{n}`: the studies are {} (or sweep any key with --key KEY --values V1,V2)",
            names.join(", ")
        ))
    })
}

/// The study `args` describe, its runs built and checked.
pub fn plan(args: &StudyArgs) -> Result<Plan, Failure> {
    let def = args.name.as_deref().map(named).transpose()?;
    let keys: Vec<String> = match def {
        Some(d) => vec![d.key.to_string()],
        None if args.key.is_empty() => {
            return Err(Failure::Input("give a study name or --key KEY".into()))
        }
        None => args.key.clone(),
    };
    for (i, k) in keys.iter().enumerate() {
        if keys[..i].contains(k) {
            return Err(Failure::Input(format!(
                "--key {k} is given twice: sweep each key once (--key A --values ... --key B --values ...)"
            )));
        }
    }
    // One --values per key, in the order given.
    let lists: Vec<Vec<String>> = match (def, args.values.len()) {
        (Some(d), 0) => vec![d.defaults.iter().map(|s| s.to_string()).collect()],
        (Some(_), 1) => vec![split_values(&args.values[0])],
        (Some(d), n) => {
            return Err(Failure::Input(format!(
                "--values is given {n} times; study {} sweeps one key ({}): give --values once, \
                 or sweep several keys with --key A --values ... --key B --values ...",
                d.name, d.key
            )))
        }
        (None, n) if n == keys.len() => args.values.iter().map(|v| split_values(v)).collect(),
        (None, 0) if keys.len() == 1 => {
            return Err(Failure::Input(format!(
                "--key {} needs --values V1,V2,... (e.g. --values 100,500,2000)",
                keys[0]
            )))
        }
        (None, n) => {
            return Err(Failure::Input(format!(
                "--key is given {} times ({}) and --values {n} times: give one --values after each --key, \
                 e.g. --key net.stiffness --values 100,400 --key ball.mass --values 1,2",
                keys.len(),
                keys.join(", ")
            )))
        }
    };
    for (k, (list, given)) in lists
        .iter()
        .zip(args.values.iter().map(Some).chain(std::iter::repeat(None)))
        .enumerate()
    {
        if list.len() > MAX_VALUES {
            return Err(Failure::Input(format!(
                "--values: {} values{}; a study runs at most {MAX_VALUES}",
                list.len(),
                if keys.len() > 1 {
                    format!(" for {}", keys[k])
                } else {
                    String::new()
                }
            )));
        }
        if let Some(bad) = list.iter().find(|v| v.is_empty()) {
            return Err(Failure::Input(format!(
                "--values {}: an empty value {bad:?}; give comma-separated values, e.g. --values 100,500,2000",
                given.cloned().unwrap_or_default()
            )));
        }
    }
    let total = lists
        .iter()
        .try_fold(1usize, |a, l| a.checked_mul(l.len()))
        .unwrap_or(usize::MAX);
    if total > MAX_RUNS {
        let sizes: Vec<String> = lists.iter().map(|l| l.len().to_string()).collect();
        return Err(Failure::Input(format!(
            "--values: {} runs ({} values of {}); a study runs at most {MAX_RUNS}",
            total,
            sizes.join(" × "),
            keys.join(", ")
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
        None => keys.iter().map(String::as_str).collect(),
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
    // Each value of each key: its reported value and its overrides.
    let mut per_key: Vec<Vec<(Value, Vec<String>)>> = Vec::with_capacity(keys.len());
    for (key, list) in keys.iter().zip(&lists) {
        let mut vals = Vec::with_capacity(list.len());
        for v in list {
            vals.push(match def {
                Some(d) => assignments(d, v, &base).map_err(|e| Failure::Input(e.0))?,
                None => {
                    let value = match parse_value(v) {
                        toml::Value::Integer(i) => Value::Num(i as f64),
                        toml::Value::Float(x) => Value::Num(x),
                        _ => Value::Text(v.clone()),
                    };
                    (value, vec![format!("{key}={v}")])
                }
            });
        }
        per_key.push(vals);
    }
    // Every run's scene is built and validated before anything runs.
    let lens: Vec<usize> = lists.iter().map(Vec::len).collect();
    let mut runs = Vec::with_capacity(total);
    for run in 0..total {
        let idx = point(run, &lens);
        let mut all = sets.clone();
        let mut parts = Vec::with_capacity(keys.len());
        for (k, &i) in idx.iter().enumerate() {
            let (value, extra) = &per_key[k][i];
            all.extend(extra.iter().cloned());
            parts.push(value.clone());
        }
        let scene = load_scene(&args.scene, &all).map_err(|e| match e {
            Failure::Input(m) => {
                let at: Vec<String> = idx
                    .iter()
                    .enumerate()
                    .map(|(k, &i)| format!("{} (for {})", lists[k][i], keys[k]))
                    .collect();
                Failure::Input(format!("--values {}: {m}", at.join(", ")))
            }
            other => other,
        })?;
        let value = if parts.len() == 1 {
            parts.pop().expect("one")
        } else {
            Value::Point(parts)
        };
        runs.push((value, scene));
    }
    let key = keys.join(" × ");
    Ok(Plan {
        study: def
            .map(|d| d.name.to_string())
            .unwrap_or_else(|| key.clone()),
        axis: def.map(|d| d.axis.to_string()).unwrap_or(key),
        keys,
        values: lists,
        base,
        sets,
        runs,
    })
}

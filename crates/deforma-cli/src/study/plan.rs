//! A study as the command line says it (`NAME` or `--key`s, `--values`, `--set`, `--duration`,
//! `--scene`), made into the library's [`Plan`]: the flags' own checks here (one `--values` per
//! `--key`, how many values, empty ones), the rest in [`deforma::study::plan`].

use deforma::study::{plan as library_plan, split_values, Plan, StudySpec};

use super::{StudyArgs, MAX_RUNS, MAX_VALUES};
use crate::error::Failure;
use crate::load::load_scene;

/// The study `args` describe, its runs built and checked.
pub fn plan(args: &StudyArgs) -> Result<Plan, Failure> {
    let def = args
        .name
        .as_deref()
        .map(deforma::study::named)
        .transpose()
        .map_err(|e| Failure::Input(e.0))?;
    let keys: Vec<String> = match def {
        Some(d) => vec![d.key.to_string()],
        None => args.key.clone(),
    };
    // One --values per key, in the order given.
    match (def, args.values.len()) {
        (Some(d), n) if n > 1 => {
            return Err(Failure::Input(format!(
                "--values is given {n} times; study {} sweeps one key ({}): give --values once, \
                 or sweep several keys with --key A --values ... --key B --values ...",
                d.name, d.key
            )))
        }
        (None, 0) if keys.len() == 1 => {
            return Err(Failure::Input(format!(
                "--key {} needs --values V1,V2,... (e.g. --values 100,500,2000)",
                keys[0]
            )))
        }
        (None, n) if n != keys.len() => {
            return Err(Failure::Input(format!(
                "--key is given {} times ({}) and --values {n} times: give one --values after each --key, \
                 e.g. --key net.stiffness --values 100,400 --key ball.mass --values 1,2",
                keys.len(),
                keys.join(", ")
            )))
        }
        _ => {}
    }
    let lists: Vec<Vec<String>> = args.values.iter().map(|v| split_values(v)).collect();
    for (k, (list, given)) in lists.iter().zip(&args.values).enumerate() {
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
                "--values {given}: an empty value {bad:?}; give comma-separated values, e.g. --values 100,500,2000"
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
    let spec = StudySpec {
        name: args.name.clone(),
        keys: args.key.clone(),
        values: lists,
        sets: args.set.clone(),
        duration: args.duration,
        scene: args.scene.clone(),
    };
    // load_scene's errors are all bad input (exit 2).
    let load = |sets: &[String]| {
        load_scene(&args.scene, sets).map_err(|e| match e {
            Failure::Input(m) | Failure::Runtime(m) => m,
        })
    };
    library_plan(&spec, &load).map_err(|e| Failure::Input(e.0))
}

//! A study made into its runs: the named study or the keys (one or several: their cartesian
//! product), their values, the overrides, every run's scene built and checked before anything
//! runs. Scenes come from a loader the front end gives (a built-in's text, a file it read), so
//! the library reads no files.

use super::defs::{assignments, StudyDef, STUDIES};
use super::grid::point;
use super::result::{Row, StudyResult, Value};
use super::StudyError;
use crate::scene::{num, parse_value, Scene, SceneKind};

/// A study as a front end says it.
#[derive(Debug, Clone, Default)]
pub struct StudySpec {
    /// A named study (one of [`STUDIES`]); or none, and `keys`.
    pub name: Option<String>,
    /// The scene keys swept, when no name is given.
    pub keys: Vec<String>,
    /// One list of values per key (TOML values, as written); for a named study none (its
    /// defaults) or one.
    pub values: Vec<Vec<String>>,
    /// Overrides every run gets, after the named study's own (`--set`).
    pub sets: Vec<String>,
    /// Simulated seconds of each run (`sim.duration`), when given.
    pub duration: Option<f64>,
    /// The scene as messages name it (`--scene`); empty: the scene's own name.
    pub scene: String,
}

/// A study ready to run: what its result says of it, and every run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The study's name (the keys joined by ` × `, for keys).
    pub study: String,
    /// The swept keys, in order.
    pub keys: Vec<String>,
    /// What a value means.
    pub axis: String,
    /// The values of each key, as written.
    pub values: Vec<Vec<String>>,
    /// The base scene: every run's overrides applied, none of the swept ones.
    pub base: Scene,
    /// Overrides every run gets (the named study's, the spec's, the duration).
    pub sets: Vec<String>,
    /// Each run's value and scene, in run order (the first key outermost: [`point`]).
    pub runs: Vec<(Value, Scene)>,
}

impl Plan {
    /// The result of the study, given one row per run (in run order).
    pub fn result(&self, rows: Vec<Row>) -> StudyResult {
        StudyResult {
            study: self.study.clone(),
            key: self.keys.join(" × "),
            keys: if self.keys.len() > 1 {
                self.keys.clone()
            } else {
                Vec::new()
            },
            axis: self.axis.clone(),
            scene: self.base.name.clone(),
            sets: self.sets.clone(),
            duration: self.base.sim.duration,
            rows,
        }
    }
}

/// The named study `name`.
pub fn named(name: &str) -> Result<&'static StudyDef, StudyError> {
    STUDIES.iter().find(|d| d.name == name).ok_or_else(|| {
        let names: Vec<&str> = STUDIES.iter().map(|d| d.name).collect();
        StudyError(format!(
            "no study `{name}`: the studies are {} (or sweep any key with --key KEY --values V1,V2)",
            names.join(", ")
        ))
    })
}

/// The study `spec` describes, its runs built with `load` (a scene from its overrides) and
/// checked.
pub fn plan(
    spec: &StudySpec,
    load: &dyn Fn(&[String]) -> Result<Scene, String>,
) -> Result<Plan, StudyError> {
    let def = spec.name.as_deref().map(named).transpose()?;
    let keys: Vec<String> = match def {
        Some(d) => vec![d.key.to_string()],
        None if spec.keys.is_empty() => {
            return Err(StudyError("give a study name or --key KEY".into()))
        }
        None => spec.keys.clone(),
    };
    for (i, k) in keys.iter().enumerate() {
        if keys[..i].contains(k) {
            return Err(StudyError(format!(
                "--key {k} is given twice: sweep each key once (--key A --values ... --key B --values ...)"
            )));
        }
    }
    let lists: Vec<Vec<String>> = match (def, spec.values.len()) {
        (Some(d), 0) => vec![d.defaults.iter().map(|s| s.to_string()).collect()],
        (Some(_), 1) => spec.values.clone(),
        (None, n) if n == keys.len() => spec.values.clone(),
        (_, n) => {
            return Err(StudyError(format!(
                "{} key{} ({}) and {n} lists of values: give one list of values per key",
                keys.len(),
                if keys.len() == 1 { "" } else { "s" },
                keys.join(", ")
            )))
        }
    };
    if let Some(d) = spec.duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(StudyError(format!(
                "--duration {d}: must be a finite number of seconds > 0"
            )));
        }
    }
    // The overrides may not touch what the study sweeps.
    let swept: Vec<&str> = match def {
        Some(d) => d.swept_keys(),
        None => keys.iter().map(String::as_str).collect(),
    };
    for s in &spec.sets {
        let k = s.split_once('=').map(|(k, _)| k.trim()).unwrap_or(s);
        if swept.contains(&k) {
            return Err(StudyError(format!(
                "--set {s}: this study sweeps {}; choose its values with --values",
                swept.join(", ")
            )));
        }
    }
    let mut sets: Vec<String> = def
        .map(|d| d.fixed.iter().map(|s| s.to_string()).collect())
        .unwrap_or_default();
    sets.extend(spec.sets.iter().cloned());
    if let Some(d) = spec.duration {
        sets.push(format!("sim.duration={d:?}"));
    }
    let base = load(&sets).map_err(|m| match spec.duration {
        Some(d) if m.contains("sim.duration") => StudyError(format!("--duration {}: {m}", num(d))),
        _ => StudyError(m),
    })?;
    if base.kind() != SceneKind::Goal {
        return Err(StudyError(format!(
            "--scene {}: a study runs goal-net scenes; this is a sea scene",
            if spec.scene.is_empty() {
                &base.name
            } else {
                &spec.scene
            }
        )));
    }
    // Each value of each key: its reported value and its overrides.
    let mut per_key: Vec<Vec<(Value, Vec<String>)>> = Vec::with_capacity(keys.len());
    for (key, list) in keys.iter().zip(&lists) {
        let mut vals = Vec::with_capacity(list.len());
        for v in list {
            vals.push(match def {
                Some(d) => assignments(d, v, &base)?,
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
    let total: usize = lens.iter().product();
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
        let scene = load(&all).map_err(|m| {
            let at: Vec<String> = idx
                .iter()
                .enumerate()
                .map(|(k, &i)| format!("{} (for {})", lists[k][i], keys[k]))
                .collect();
            StudyError(format!("--values {}: {m}", at.join(", ")))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn goal(sets: &[String]) -> Result<Scene, String> {
        Scene::from_toml_with(Scene::builtin_text("goal").unwrap(), sets).map_err(|e| e.to_string())
    }

    #[test]
    fn two_keys_make_their_product_each_scene_with_both_values() {
        let spec = StudySpec {
            keys: vec!["net.stiffness".into(), "ball.mass".into()],
            values: vec![
                vec!["50".into(), "800".into()],
                vec!["0.5".into(), "1".into(), "4".into()],
            ],
            duration: Some(0.25),
            ..Default::default()
        };
        let p = plan(&spec, &goal).unwrap();
        assert_eq!(p.runs.len(), 6);
        let (v, s) = &p.runs[4];
        assert_eq!(*v, Value::Point(vec![Value::Num(800.0), Value::Num(1.0)]));
        assert_eq!(s.net_or_default().stiffness, 800.0);
        assert_eq!(s.ball_or_default().mass, Some(1.0));
        assert_eq!(s.sim.duration, 0.25);
        let r = p.result(Vec::new());
        assert_eq!(r.key, "net.stiffness × ball.mass");
        assert_eq!(r.keys, ["net.stiffness", "ball.mass"]);
    }

    #[test]
    fn a_named_study_keeps_its_fixed_overrides_and_refuses_its_own_key() {
        let spec = StudySpec {
            name: Some("stiffness".into()),
            values: vec![vec!["100".into()]],
            ..Default::default()
        };
        let p = plan(&spec, &goal).unwrap();
        assert_eq!(p.sets, ["net.break_force=inf"]);
        assert!(p.result(Vec::new()).keys.is_empty());
        let bad = StudySpec {
            sets: vec!["net.stiffness=5".into()],
            ..spec
        };
        let e = plan(&bad, &goal).unwrap_err();
        assert!(e.0.contains("this study sweeps net.stiffness"), "{e}");
    }
}

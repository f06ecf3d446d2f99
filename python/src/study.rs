//! `deforma.study(...)`: a named study of the library (`deforma::study`), its rows as the
//! CLI's study.json holds them.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString};

use crate::errors::{scene_err, scene_msg};
use crate::scene::{to_toml, Scene};

/// A study value as the CLI's `--values` writes it.
fn value_text(v: &Bound<'_, PyAny>) -> PyResult<String> {
    if v.is_instance_of::<PyString>() {
        return v.extract();
    }
    if v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() || v.hasattr("item")? {
        // Numbers as Python writes them (repr is exact for floats); NumPy scalars too.
        let plain = if v.hasattr("item")? {
            v.call_method0("item")?
        } else {
            v.clone()
        };
        return Ok(plain.repr()?.to_string());
    }
    Err(scene_msg(format!(
        "values: {}: a study value is a number or a string",
        v.repr()?
    )))
}

/// Runs a named study (``deforma study NAME``): the scene once per value of the study's key,
/// in parallel, with the GIL released. Returns the rows as dicts, as the CLI's study.json
/// holds them (``value``, ``outcome``, ``max_deflection``, ``max_contacts``, ``broken``,
/// ``rest_time``, ``error``, ``facts``): ``deforma.study("ball-speed", values=[250, 3000])``
/// is the rows of ``deforma study ball-speed --values 250,3000 --json``.
///
/// ``values`` defaults to the study's own; ``set`` adds overrides to every run (the study's
/// swept keys excepted), ``scene`` is the base scene (a name or a ``Scene``; ``"goal"`` by
/// default), ``duration`` each run's simulated time, s. A bad study name, value or override
/// raises ``SceneError`` with the CLI's message; a run that diverges is a row with its
/// ``error``, as in the CLI.
#[pyfunction]
#[pyo3(signature = (name, values = None, *, set = None, scene = None, duration = None))]
pub fn study<'py>(
    py: Python<'py>,
    name: &str,
    values: Option<Vec<Bound<'py, PyAny>>>,
    set: Option<&Bound<'py, PyDict>>,
    scene: Option<&Bound<'py, PyAny>>,
    duration: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    use deforma::study::{assignments, run_all, Quiet, STUDIES};
    let def = STUDIES.iter().find(|d| d.name == name).ok_or_else(|| {
        let names: Vec<&str> = STUDIES.iter().map(|d| d.name).collect();
        scene_msg(format!(
            "no study `{name}`: the studies are {}",
            names.join(", ")
        ))
    })?;
    let values: Vec<String> = match values {
        Some(v) => v.iter().map(value_text).collect::<PyResult<_>>()?,
        None => def.defaults.iter().map(|s| s.to_string()).collect(),
    };
    // The base scene's text: a built-in's, or a Scene's own.
    let text = match scene {
        None => deforma::Scene::builtin_text("goal")
            .map_err(scene_err)?
            .to_string(),
        Some(s) => match s.extract::<String>() {
            Ok(n) => deforma::Scene::builtin_text(&n)
                .map_err(scene_err)?
                .to_string(),
            Err(_) => s.cast::<Scene>()?.get().scene.to_toml_string(),
        },
    };
    let swept = def.swept_keys();
    let mut sets: Vec<String> = def.fixed.iter().map(|s| s.to_string()).collect();
    if let Some(set) = set {
        for (k, v) in set.iter() {
            let key: String = k.extract()?;
            if swept.contains(&key.as_str()) {
                return Err(scene_msg(format!(
                    "set {key}: this study sweeps {}; choose its values with values=",
                    swept.join(", ")
                )));
            }
            sets.push(format!("{key}={}", to_toml(&key, &v)?));
        }
    }
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(scene_msg(format!(
                "duration {d}: must be a finite number of seconds > 0"
            )));
        }
        sets.push(format!("sim.duration={d:?}"));
    }
    let base = deforma::Scene::from_toml_with(&text, &sets).map_err(scene_err)?;
    if base.kind() != deforma::scene::SceneKind::Goal {
        return Err(scene_msg(format!(
            "scene {}: a study runs goal-net scenes; this is a sea scene",
            base.name
        )));
    }
    let mut items = Vec::with_capacity(values.len());
    for v in &values {
        let (value, extra) = assignments(def, v, &base).map_err(|e| scene_msg(e.0))?;
        let mut all = sets.clone();
        all.extend(extra);
        let scene = deforma::Scene::from_toml_with(&text, &all)
            .map_err(|e| scene_msg(format!("values {v}: {e}")))?;
        items.push((value, scene));
    }
    let rows = py.detach(|| run_all(&items, u64::MAX, &Quiet));
    let json = serde_json::to_string(&rows).expect("rows serialise");
    py.import("json")?.call_method1("loads", (json,))
}

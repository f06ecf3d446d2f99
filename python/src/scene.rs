//! `deforma.Scene`, `deforma.scenes()` and `deforma.keys()`.

use std::path::PathBuf;

use pyo3::exceptions::{PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::{scene_err, scene_msg};

/// A scene: what a run simulates (a goal net hit by a ball, or a sea with a beach ball).
///
/// ``Scene(name, set={...})`` is a built-in scene (``deforma.scenes()`` lists them) with
/// overrides: each key of ``set`` is a dotted scene key (``deforma.keys()`` lists them, as
/// ``deforma keys`` does) and its value a number, bool, string, list or dict, applied in
/// order as ``deforma run NAME --set KEY=VALUE`` would. ``Scene.from_file(path)`` and
/// ``Scene.from_toml(text)`` read a scene file, with the same ``set=``. Every scene is
/// checked when it is built: a bad key or value raises ``deforma.SceneError`` (a
/// ``ValueError``) with the CLI's message, naming the key and what is allowed.
///
/// A scene is immutable; ``to_toml()`` gives TOML text that ``from_toml`` reads back to an
/// equal scene.
#[pyclass(module = "deforma", name = "Scene", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct Scene {
    pub(crate) scene: deforma::Scene,
}

/// A Python value as a TOML value of scene key `key`.
pub(crate) fn to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    let bad = |why: &str| {
        let shown = v
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_else(|_| "?".into());
        scene_msg(format!("{key} = {shown}: {why}"))
    };
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract::<bool>()?));
    }
    if v.is_instance_of::<PyInt>() {
        return v
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| bad("an integer must fit in 64 bits"));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract::<f64>()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract::<String>()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, item) in d.iter() {
            let k: String = k.extract().map_err(|_| bad("a table's keys are strings"))?;
            let sub = format!("{key}.{k}");
            t.insert(k, to_toml(&sub, &item)?);
        }
        return Ok(toml::Value::Table(t));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut a = Vec::new();
        for (i, item) in v.try_iter()?.enumerate() {
            a.push(to_toml(&format!("{key}.{i}"), &item?)?);
        }
        return Ok(toml::Value::Array(a));
    }
    // NumPy scalars and arrays: their Python equivalents.
    if v.hasattr("tolist")? {
        let plain = v.call_method0("tolist")?;
        if !plain.is(v) {
            return to_toml(key, &plain);
        }
    }
    Err(bad(
        "a scene value is a number, a bool, a string, a list of them or a dict",
    ))
}

/// Parses `text` as a scene table, applies `set` in order, checks the keys, deserialises and
/// validates: the library's `Scene::from_toml_with`, with Python values.
fn build(text: &str, set: Option<&Bound<'_, PyDict>>) -> PyResult<(deforma::Scene, toml::Table)> {
    let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        scene_err(deforma::SceneError::Parse(format!(
            "scene TOML does not parse: {e}"
        )))
    })?;
    let original = table.clone();
    if let Some(set) = set {
        for (k, v) in set.iter() {
            let key: String = k
                .extract()
                .map_err(|_| scene_msg(format!("set: a key is a string, not {k}")))?;
            let value = to_toml(&key, &v)?;
            deforma::scene::set_key(&mut table, &key, value).map_err(scene_err)?;
        }
    }
    let scene = deforma::Scene::from_table(table).map_err(scene_err)?;
    scene.validate().map_err(scene_err)?;
    Ok((scene, original))
}

#[pymethods]
impl Scene {
    /// A built-in scene (``deforma.scenes()``), with ``set`` overrides applied in order.
    #[new]
    #[pyo3(signature = (name = "goal", *, set = None))]
    fn new(name: &str, set: Option<&Bound<'_, PyDict>>) -> PyResult<Scene> {
        let text = deforma::Scene::builtin_text(name).map_err(|e| {
            if name.ends_with(".toml") || name.contains('/') {
                scene_msg(format!("{e}; for a scene file, Scene.from_file({name:?})"))
            } else {
                scene_err(e)
            }
        })?;
        Ok(Scene {
            scene: build(text, set)?.0,
        })
    }

    /// A scene file, with ``set`` overrides. A file without a ``name`` key is named after
    /// the file (``my.toml`` is ``my``), as ``deforma run my.toml`` names it.
    #[staticmethod]
    #[pyo3(signature = (path, *, set = None))]
    fn from_file(
        py: Python<'_>,
        path: PathBuf,
        set: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Scene> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            let msg = format!("cannot read scene file {shown}: {e}");
            if e.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err(msg)
            } else {
                PyOSError::new_err(msg)
            }
        })?;
        // The CLI's message: the file, then what is wrong in it.
        let (mut scene, original) = build(&text, set).map_err(|e| {
            if e.is_instance_of::<crate::errors::SceneError>(py) {
                scene_msg(format!("{shown}: {}", e.value(py)))
            } else {
                e
            }
        })?;
        let named = original.contains_key("name")
            || set.is_some_and(|s| s.contains("name").unwrap_or(false));
        if !named {
            if let Some(stem) = path.file_stem() {
                scene.name = stem.to_string_lossy().into_owned();
            }
        }
        Ok(Scene { scene })
    }

    /// A scene from TOML text (what a scene file holds), with ``set`` overrides.
    #[staticmethod]
    #[pyo3(signature = (text, *, set = None))]
    fn from_toml(text: &str, set: Option<&Bound<'_, PyDict>>) -> PyResult<Scene> {
        Ok(Scene {
            scene: build(text, set)?.0,
        })
    }

    /// The scene as TOML text; ``Scene.from_toml`` reads it back to an equal scene.
    fn to_toml(&self) -> String {
        self.scene.to_toml_string()
    }

    /// A copy of this scene with more overrides applied (a sweep changes one key at a time).
    #[pyo3(signature = (set))]
    fn with_set(&self, set: &Bound<'_, PyDict>) -> PyResult<Scene> {
        Ok(Scene {
            scene: build(&self.scene.to_toml_string(), Some(set))?.0,
        })
    }

    /// The scene's name, as outputs show it.
    #[getter]
    fn name(&self) -> String {
        self.scene.name.clone()
    }

    /// ``"goal"`` (a net hit by a ball) or ``"sea"`` (waves and a beach ball).
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.scene.kind())
    }

    /// The time step ``sim.dt``, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.scene.sim.dt
    }

    /// The run's simulated time ``sim.duration``, s.
    #[getter]
    fn duration(&self) -> f64 {
        self.scene.sim.duration
    }

    /// Steps of a whole run (``sim.duration / sim.dt``, rounded), what ``Simulation.run()``
    /// takes.
    #[getter]
    fn steps(&self) -> u64 {
        self.scene.steps()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene({:?}, kind={:?}, dt={}, duration={}, steps={})",
            self.scene.name,
            self.kind(),
            deforma::scene::num(self.scene.sim.dt),
            deforma::scene::num(self.scene.sim.duration),
            self.scene.steps()
        )
    }
}

/// `"goal"` or `"sea"`.
pub fn kind_name(k: deforma::scene::SceneKind) -> &'static str {
    match k {
        deforma::scene::SceneKind::Goal => "goal",
        deforma::scene::SceneKind::Sea => "sea",
    }
}

/// The built-in scenes: a dict of name to kind (``"goal"`` or ``"sea"``), in the order
/// ``deforma scenes`` lists them.
#[pyfunction]
pub fn scenes(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for name in deforma::Scene::builtin_names() {
        let scene = deforma::Scene::builtin(name).map_err(scene_err)?;
        d.set_item(name, kind_name(scene.kind()))?;
    }
    Ok(d)
}

/// Every scene key: a dict of dotted key to its description with its unit, allowed values
/// and default, as ``deforma keys`` prints them.
#[pyfunction]
pub fn keys(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for k in deforma::scene::keys() {
        d.set_item(k.key, k.describe())?;
    }
    Ok(d)
}

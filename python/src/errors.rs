//! The package's exceptions, carrying the library's (and so the CLI's) messages.

use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    deforma,
    SceneError,
    PyValueError,
    "A scene that cannot be built: an unknown key, a value of the wrong type or out of its \
     range, a TOML text that does not parse. The message names the key and what is allowed, \
     as `deforma run` prints it. A subclass of ValueError."
);

pyo3::create_exception!(
    deforma,
    SimulationError,
    PyRuntimeError,
    "A run that cannot go on: the state went non-finite or diverged. The message names the \
     step and the time, what was seen, and what to change, as `deforma run` prints it. A \
     simulation that raised it refuses further steps."
);

/// A library scene error as a Python `SceneError`.
pub fn scene_err(e: deforma::SceneError) -> PyErr {
    SceneError::new_err(e.to_string())
}

/// A message as a Python `SceneError`.
pub fn scene_msg(msg: impl Into<String>) -> PyErr {
    SceneError::new_err(msg.into())
}

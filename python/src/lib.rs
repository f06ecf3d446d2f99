//! The `deforma` Python package's native module (`deforma._deforma`): the library's scenes and
//! simulations, their state as NumPy arrays without copies, and the CLI's error messages as
//! Python exceptions. `python/deforma/__init__.py` re-exports it; `python/deforma/_deforma.pyi`
//! holds the type stubs.

use pyo3::prelude::*;

mod errors;
mod scene;
mod sim;
mod study;
mod views;

/// Mass–spring goal nets and ocean waves, simulated by the deforma library (Rust).
///
/// Build a scene (a built-in one by name, a TOML file or text, with overrides), step a
/// simulation of it, read its state as NumPy arrays that are views of the live state (no
/// copies), and get the same summary as `deforma run NAME --json`.
#[pymodule]
mod _deforma {
    #[pymodule_export]
    use crate::errors::{SceneError, SimulationError};
    #[pymodule_export]
    use crate::scene::{keys, scenes, Scene};
    #[pymodule_export]
    use crate::sim::Simulation;
    #[pymodule_export]
    use crate::study::study;
}

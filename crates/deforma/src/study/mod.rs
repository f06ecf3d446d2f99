//! Studies: one goal-net scene run once per value of a swept key (the report's "Variando
//! parámetros"), one [`Row`] per run. This module holds what any front end needs — the named
//! studies ([`STUDIES`], [`assignments`]: how a value becomes scene overrides), the runs
//! ([`run_all`], [`run_one`]) and the rows ([`Row`], [`StudyResult`]) — and nothing that draws,
//! prints or writes files: the command line adds the table, CSV, plots and report.md, the
//! Python package returns the rows.
//!
//! ```
//! use deforma::scene::Scene;
//! use deforma::study::{assignments, run_all, Quiet, STUDIES};
//!
//! let def = STUDIES.iter().find(|d| d.name == "ball-speed").unwrap();
//! let mut items = Vec::new();
//! for v in ["250", "3000"] {
//!     let base = Scene::builtin("goal").unwrap();
//!     let (value, sets) = assignments(def, v, &base).unwrap();
//!     let mut all: Vec<String> = def.fixed.iter().map(|s| s.to_string()).collect();
//!     all.extend(sets);
//!     all.push("sim.duration=0.5".into());
//!     let scene = Scene::from_toml_with(Scene::builtin_text("goal").unwrap(), &all).unwrap();
//!     items.push((value, scene));
//! }
//! let rows = run_all(&items, u64::MAX, &Quiet);
//! assert_eq!(rows.len(), 2);
//! assert_eq!(rows[1].outcome, "passed_through");
//! ```

mod defs;
mod grid;
mod result;
mod runs;

pub use defs::{assignments, split_values, StudyDef, STUDIES};
pub use grid::{in_shard, point, shard_runs};
pub use result::{fmt_num, Facts, Row, StudyResult, Value, MEASURED};
pub use runs::{at_once, net_bytes, run_all, run_one, Gate, Progress, Quiet};

/// A value a study cannot take: the message names the value and what the study takes.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyError(pub String);

impl std::fmt::Display for StudyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for StudyError {}

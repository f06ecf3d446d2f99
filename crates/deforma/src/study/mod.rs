//! Studies: one goal-net scene run once per value of a swept key (the report's "Variando
//! parámetros"), one [`Row`] per run. This module holds what any front end needs — the named
//! studies ([`STUDIES`], [`assignments`]: how a value becomes scene overrides), a study made into
//! its runs ([`plan`]: one key or the cartesian product of several, every scene checked), the
//! runs ([`run_all`], [`run_one`]) and the rows ([`Row`], [`StudyResult`]) — and nothing that draws,
//! prints or writes files: the command line adds the table, CSV, plots and report.md, the
//! Python package returns the rows.
//!
//! ```
//! use deforma::scene::Scene;
//! use deforma::study::{plan, run_all, Quiet, StudySpec};
//!
//! // A named study, as `deforma study ball-speed --values 250,3000 --duration 0.5` says it.
//! let spec = StudySpec {
//!     name: Some("ball-speed".into()),
//!     values: vec![vec!["250".into(), "3000".into()]],
//!     duration: Some(0.5),
//!     ..Default::default()
//! };
//! let goal = |sets: &[String]| {
//!     Scene::from_toml_with(Scene::builtin_text("goal").unwrap(), sets).map_err(|e| e.to_string())
//! };
//! let study = plan(&spec, &goal).unwrap();
//! let rows = run_all(&study.runs, u64::MAX, &Quiet);
//! let result = study.result(rows);
//! assert_eq!(result.rows.len(), 2);
//! assert_eq!(result.rows[1].outcome, "passed_through");
//! ```

mod defs;
mod grid;
mod plan;
mod result;
mod runs;

pub use defs::{assignments, split_values, StudyDef, STUDIES};
pub use grid::{in_shard, point, shard_runs};
pub use plan::{named, plan, Plan, StudySpec};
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

//! A study's result: one row per swept value. The leaf every other part of a study reads
//! (the runs fill it, the report, the claims and the plots read it).

use serde::Serialize;

use crate::scene::{Integrator, Layout};

/// A swept value as it appears in outputs.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number (plotted on a numeric axis).
    Num(f64),
    /// Anything else (plotted as a category).
    Text(String),
    /// One value per key of a study over several keys, in the order of the keys (plotted as a
    /// category, printed `a × b`, a JSON array).
    Point(Vec<Value>),
}

impl Value {
    /// The value as printed.
    pub fn label(&self) -> String {
        match self {
            Value::Num(x) => fmt_num(*x),
            Value::Text(t) => t.clone(),
            Value::Point(vs) => vs.iter().map(Value::label).collect::<Vec<_>>().join(" × "),
        }
    }
    /// The number, if it is one.
    pub fn num(&self) -> Option<f64> {
        match self {
            Value::Num(x) => Some(*x),
            Value::Text(_) | Value::Point(_) => None,
        }
    }
}

/// A number printed without needless digits: 1000, 0.5, 1e-6.
pub fn fmt_num(x: f64) -> String {
    if x == x.trunc() && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

/// One run's results.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The swept value.
    pub value: Value,
    /// bounced | caught | passed_through | not_reached | error (see `deforma::goal::Outcome`).
    pub outcome: String,
    /// Largest distance of a particle from its rest position, units.
    pub max_deflection: Option<f64>,
    /// Most contact springs active at once.
    pub max_contacts: Option<usize>,
    /// Springs broken.
    pub broken: Option<usize>,
    /// Rest time, s (none if the net never rests).
    pub rest_time: Option<f64>,
    /// The error of a failed run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Facts of this run's scene that the claims need (not printed).
    #[serde(skip)]
    pub facts: Facts,
}

/// Facts of a row's scene.
#[derive(Debug, Clone, Default)]
pub struct Facts {
    /// Contact activation distance.
    pub activation: f64,
    /// Distance from the ball's path (the net's normal through its start point) to the nearest
    /// free node, at rest.
    pub nearest_node: f64,
    /// Layout.
    pub layout: Option<Layout>,
    /// Integrator.
    pub integrator: Option<Integrator>,
}

/// A number as a JSON number (a non-finite one as `null`, as JSON has none), text as a string.
impl Serialize for Value {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Value::Num(x) if x.is_finite() => s.serialize_f64(*x),
            Value::Num(_) => s.serialize_none(),
            Value::Text(t) => s.serialize_str(t),
            Value::Point(vs) => vs.serialize(s),
        }
    }
}

/// A study's full result.
#[derive(Debug, Clone, Serialize)]
pub struct StudyResult {
    /// Study name (the key for `--key`).
    pub study: String,
    /// The swept scene key (the keys joined by ` × ` for a study over several).
    pub key: String,
    /// The swept keys of a study over several keys, in order (empty for one key); each row's
    /// value is then a [`Value::Point`] with one value per key.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub keys: Vec<String>,
    /// What a value means, with its unit.
    #[serde(skip)]
    pub axis: String,
    /// The scene.
    pub scene: String,
    /// Overrides every run got (the study's, then the user's).
    pub sets: Vec<String>,
    /// Simulated seconds of each run.
    pub duration: f64,
    /// One row per value, in the order of the values (over several keys, their cartesian
    /// product with the first key outermost: see [`super::point`]).
    pub rows: Vec<Row>,
}

/// The measured columns: (name, title, unit).
pub const MEASURED: &[(&str, &str, &str)] = &[
    ("outcome", "outcome", ""),
    ("max_deflection", "max deflection", "units"),
    ("max_contacts", "max contact springs at once", "springs"),
    ("broken", "springs broken", "springs"),
    ("rest_time", "rest time", "s"),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_without_needless_digits() {
        assert_eq!(fmt_num(1000.0), "1000");
        assert_eq!(fmt_num(0.5), "0.5");
        assert_eq!(fmt_num(-3.0), "-3");
    }
}

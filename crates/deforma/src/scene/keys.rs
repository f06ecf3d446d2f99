//! Every scene key with what it is and its default, composed from the modules that own them:
//! each module lists its keys (`net::KEYS`, `contact::KEYS`, …) and its `Default` impl holds
//! the defaults, so a default is written once and `deforma keys`, the viewer and the error
//! messages all read it from there.

use crate::body::{BallConfig, GOAL_MASS};
use crate::check::num;
use crate::contact::ContactConfig;
use crate::integrate::SimConfig;
use crate::net::NetConfig;
use crate::waves::{SeaConfig, DEFAULT_DENSITY_RATIO, DEFAULT_DRAG};

/// The top-level keys.
const TOP_KEYS: &[(&str, &str)] = &[
    ("name", "scene name shown in outputs"),
    ("gravity", "uniform gravity [x, y, z], units/s²"),
];

/// One scene key, for help texts.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyDoc {
    /// Dotted name, `net.stiffness`.
    pub key: &'static str,
    /// What it is, with its unit and allowed values.
    pub about: &'static str,
    /// Its default as a scene would write it (`100`, `[20, 20]`, `border`), or what holds when
    /// it is absent; `None` when absent means "none".
    pub default: Option<String>,
}

impl KeyDoc {
    /// `about (default D)`, as `deforma keys` prints it.
    #[must_use]
    pub fn describe(&self) -> String {
        match &self.default {
            Some(d) => format!("{} (default {d})", self.about),
            None => self.about.to_string(),
        }
    }
}

/// The names of every scene key, in `deforma keys` order.
pub fn key_names() -> impl Iterator<Item = &'static str> {
    all().map(|(k, _)| k)
}

fn all() -> impl Iterator<Item = (&'static str, &'static str)> {
    TOP_KEYS
        .iter()
        .chain(crate::integrate::KEYS)
        .chain(crate::net::KEYS)
        .chain(crate::body::KEYS)
        .chain(crate::contact::KEYS)
        .chain(crate::wind::KEYS)
        .chain(crate::waves::SEA_KEYS)
        .copied()
}

/// A TOML value as a scene file would write it, numbers as a person would (`0.001`, `1e-6`).
fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => num(*f),
        toml::Value::Array(a) => format!("[{}]", a.iter().map(show).collect::<Vec<_>>().join(", ")),
        other => other.to_string(),
    }
}

/// Every scene key with its default, read from the owning module's `Default`.
pub fn keys() -> Vec<KeyDoc> {
    let section = |v: Result<toml::Value, toml::ser::Error>| match v {
        Ok(toml::Value::Table(t)) => t,
        _ => toml::Table::new(),
    };
    let tables = [
        ("sim", section(toml::Value::try_from(SimConfig::default()))),
        ("net", section(toml::Value::try_from(NetConfig::default()))),
        (
            "ball",
            section(toml::Value::try_from(BallConfig::default())),
        ),
        (
            "contact",
            section(toml::Value::try_from(ContactConfig::default())),
        ),
        ("sea", section(toml::Value::try_from(SeaConfig::default()))),
        (
            "wind",
            section(toml::Value::try_from(crate::wind::WindConfig::default())),
        ),
    ];
    // The preset's keys are absent by default; what holds then is the preset's parameters
    // with their defaults filled in (`SeaConfig::preset_params`).
    let preset = section(toml::Value::try_from(SeaConfig::default().preset_params()));
    // Likewise a spectrum sea's keys (`SeaConfig::spectrum_params`).
    let spectrum = section(toml::Value::try_from(
        SeaConfig::default().spectrum_params(),
    ));
    all()
        .map(|(key, about)| {
            let default = match key {
                "name" => Some("\"scene\"".to_string()),
                "gravity" => Some("[0, 0, 0]".to_string()),
                // Absent keys whose default is worked out where they are used.
                "ball.mass" => Some(format!(
                    "{} in a goal scene; in a sea, {} x the water's density times the volume",
                    num(GOAL_MASS),
                    num(DEFAULT_DENSITY_RATIO)
                )),
                "ball.density" => Some(format!(
                    "{} x the water's, when ball.mass is not given either",
                    num(DEFAULT_DENSITY_RATIO)
                )),
                "ball.drag" => Some(num(DEFAULT_DRAG)),
                "ball.fixed" => Some("false".to_string()),
                "sea.preset" | "sea.waves" | "sea.spectrum" => None,
                k if k.starts_with("sea.") && preset.contains_key(&k[4..]) => {
                    preset.get(&k[4..]).map(show)
                }
                k if k.starts_with("sea.") && spectrum.contains_key(&k[4..]) => {
                    spectrum.get(&k[4..]).map(show)
                }
                _ => {
                    let (sec, field) = key.split_once('.').unwrap_or(("", key));
                    tables
                        .iter()
                        .find(|(s, _)| *s == sec)
                        .and_then(|(_, t)| t.get(field))
                        .map(show)
                }
            };
            KeyDoc {
                key,
                about,
                default,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_come_from_the_default_impls() {
        let k = keys();
        let get = |name: &str| k.iter().find(|d| d.key == name).unwrap().describe();
        assert_eq!(get("net.stiffness"), "spring stiffness k (default 100)");
        assert_eq!(
            get("net.nodes"),
            "particles [nx, ny], each >= 2 (default [20, 20])"
        );
        assert_eq!(get("sim.dt"), "time step, s (default 0.001)");
        assert_eq!(
            get("net.pinned"),
            "none | corners | border | top | goal | [[i, j], ...] (default border)"
        );
        assert!(get("sim.integrator").ends_with("(default symplectic-euler)"));
        assert_eq!(k.len(), key_names().count());
        // Every key is set in a default scene section or has a stated default or none.
        let mut seen = std::collections::HashSet::new();
        assert!(key_names().all(|n| seen.insert(n)), "a key is listed twice");
    }
}

//! Scene descriptions: the TOML a user writes, its validation, `--set` overrides and the
//! built-in scenes (the same TOML files as `scenes/`, embedded).
//!
//! A scene is data. It is parsed once, overridden key by key, validated once, and then built
//! into a simulator ([`crate::goal::GoalSim::new`] for a goal net,
//! [`crate::sea::SeaSim::new`] for a sea). Every key carries its unit and its default in its
//! module; [`keys`] lists them all, with their defaults, for help texts and user interfaces.

use serde::{Deserialize, Serialize};

use crate::check::finite_vec;

mod keys;
mod overrides;

use crate::error::SceneError;
pub use keys::{key_names, keys, KeyDoc};
use overrides::check_keys;
pub use overrides::{apply_override, parse_value, set_key};

pub use crate::body::{BallConfig, BallMode};
pub use crate::check::num;
pub use crate::contact::{ContactConfig, ContactMode};
pub use crate::integrate::{Integrator, Precision, SimConfig, Substeps, MAX_STEPS};
pub use crate::net::{DampingMode, Layout, NetConfig, Pinned};
pub use crate::wind::WindConfig;

/// A whole scene: either a goal net (`[net]`, the default) or a sea (`[sea]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// A short name, shown in outputs. Default `"scene"`.
    #[serde(default = "default_name")]
    pub name: String,
    /// Uniform gravity, units/s². Default `[0, 0, 0]` (the report names none).
    #[serde(default)]
    pub gravity: [f64; 3],
    /// Time stepping.
    #[serde(default)]
    pub sim: SimConfig,
    /// The net (goal scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub net: Option<NetConfig>,
    /// The ball.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ball: Option<BallConfig>,
    /// Ball–net contact (goal scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact: Option<ContactConfig>,
    /// The sea (sea scenes).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sea: Option<crate::waves::SeaConfig>,
    /// Air blowing on the net (goal scenes; see [`crate::wind`]). Absent: no wind.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<crate::wind::WindConfig>,
    /// What a hand does to the net during the run (goal scenes; see [`crate::events`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub events: Vec<crate::events::Event>,
}

fn default_name() -> String {
    "scene".to_string()
}

/// What a scene simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SceneKind {
    /// Part 1: a net hit by a ball.
    Goal,
    /// Part 2: waves on a height map with a beach ball.
    Sea,
}

/// The built-in scenes: name and TOML text (the files of `scenes/`).
pub const BUILTINS: &[(&str, &str)] = &[
    ("goal", include_str!("../../../../scenes/goal.toml")),
    ("calm-sea", include_str!("../../../../scenes/calm-sea.toml")),
    (
        "rough-sea",
        include_str!("../../../../scenes/rough-sea.toml"),
    ),
    (
        "directional-wave",
        include_str!("../../../../scenes/directional-wave.toml"),
    ),
    (
        "radial-wave",
        include_str!("../../../../scenes/radial-wave.toml"),
    ),
    (
        "gerstner-wave",
        include_str!("../../../../scenes/gerstner-wave.toml"),
    ),
    ("ocean", include_str!("../../../../scenes/ocean.toml")),
    (
        "ocean-shallow",
        include_str!("../../../../scenes/ocean-shallow.toml"),
    ),
    ("flag", include_str!("../../../../scenes/flag.toml")),
    ("drape", include_str!("../../../../scenes/drape.toml")),
];

impl Scene {
    /// The names of the built-in scenes.
    pub fn builtin_names() -> Vec<&'static str> {
        BUILTINS.iter().map(|(n, _)| *n).collect()
    }

    /// The TOML text of a built-in scene.
    pub fn builtin_text(name: &str) -> Result<&'static str, SceneError> {
        BUILTINS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| *t)
            .ok_or_else(|| SceneError::UnknownScene {
                name: name.to_string(),
                known: Scene::builtin_names().join(", "),
            })
    }

    /// A built-in scene, parsed and validated.
    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        Scene::from_toml_with(Scene::builtin_text(name)?, &[])
    }

    /// Parses and validates scene TOML text.
    pub fn from_toml(text: &str) -> Result<Scene, SceneError> {
        Scene::from_toml_with(text, &[])
    }

    /// Parses scene TOML text, applies `KEY=VALUE` overrides in order, and validates.
    pub fn from_toml_with(text: &str, overrides: &[String]) -> Result<Scene, SceneError> {
        let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
            SceneError::Parse(format!("scene TOML does not parse: {e}"))
        })?;
        for o in overrides {
            apply_override(&mut table, o)?;
        }
        let scene = Scene::from_table(table)?;
        scene.validate()?;
        Ok(scene)
    }

    /// Deserialises an already-parsed table (no validation).
    pub fn from_table(table: toml::Table) -> Result<Scene, SceneError> {
        check_keys(&table)?;
        serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            SceneError::Parse(format!("{path}: {}", inner.message()))
        })
    }

    /// The scene as TOML text that [`Scene::from_toml`] reads back to an equal scene.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a scene always serialises to TOML")
    }

    /// What this scene simulates.
    pub fn kind(&self) -> SceneKind {
        if self.sea.is_some() {
            SceneKind::Sea
        } else {
            SceneKind::Goal
        }
    }

    /// The net section, with defaults when absent.
    pub fn net_or_default(&self) -> NetConfig {
        self.net.clone().unwrap_or_default()
    }

    /// The ball section, with defaults when absent.
    pub fn ball_or_default(&self) -> BallConfig {
        self.ball.clone().unwrap_or_default()
    }

    /// The contact section, with defaults when absent.
    pub fn contact_or_default(&self) -> ContactConfig {
        self.contact.clone().unwrap_or_default()
    }

    /// Number of steps of `sim.duration` at `sim.dt`, rounded to nearest (at most
    /// [`MAX_STEPS`] for a validated scene).
    pub fn steps(&self) -> u64 {
        (self.sim.duration / self.sim.dt).round() as u64
    }

    /// Checks every value against its allowed range: each section by its own module's checks
    /// ([`SimConfig::validate`], [`NetConfig::validate`], [`ContactConfig::validate`],
    /// [`BallConfig::validate_goal`] or [`crate::waves::validate_sea_ball`],
    /// [`crate::waves::SeaConfig::validate`]), and what only the whole scene can tell.
    pub fn validate(&self) -> Result<(), SceneError> {
        self.sim.validate()?;
        finite_vec("gravity", &self.gravity)?;
        if self.sea.is_some() && (self.net.is_some() || self.contact.is_some()) {
            return Err(SceneError::invalid(
                "sea",
                "[sea] together with [net] or [contact]",
                "a scene is either a goal net ([net], [contact]) or a sea ([sea]), not both",
            ));
        }
        match self.kind() {
            SceneKind::Goal => {
                self.net_or_default().validate()?;
                let ball = self.ball_or_default();
                ball.validate_goal()?;
                let contact = self.contact_or_default();
                contact.validate()?;
                if self.sim.precision == Precision::F32 && contact.mode == ContactMode::Swept {
                    return Err(SceneError::invalid(
                        "sim.precision",
                        "\"f32\"",
                        "f32 is the fused sweep's, which takes contact springs: use \
                         contact.mode = \"springs\" (now \"swept\") or sim.precision = \"f64\"",
                    ));
                }
                if let Some(w) = &self.wind {
                    w.validate()?;
                }
                if ball.fixed && ball.velocity != [0.0; 3] {
                    return Err(SceneError::invalid(
                        "ball.velocity",
                        format!("{:?}", ball.velocity),
                        "a fixed ball (ball.fixed = true) does not move: give [0, 0, 0]",
                    ));
                }
                crate::events::validate(
                    &self.events,
                    self.net_or_default().nodes,
                    self.sim.duration,
                )?;
                if let (ContactMode::Swept, Substeps::Fixed(k)) = (contact.mode, self.sim.substeps)
                {
                    crate::contact::check_swept_travel(
                        ball.velocity,
                        self.sim.dt / k.max(1) as f64,
                        ball.radius,
                    )?;
                }
                Ok(())
            }
            SceneKind::Sea => {
                if self.sim.precision == Precision::F32 {
                    return Err(SceneError::invalid(
                        "sim.precision",
                        "\"f32\"",
                        "f32 steps a goal net; a sea is computed in f64: use \"f64\"",
                    ));
                }
                if self.ball_or_default().fixed {
                    return Err(SceneError::invalid(
                        "ball.fixed",
                        "true",
                        "only a goal scene's ball can be held fixed; a sea ball floats",
                    ));
                }
                if self.wind.is_some() {
                    return Err(SceneError::invalid(
                        "wind",
                        "present",
                        "the wind blows on a net: only a goal scene has [wind]",
                    ));
                }
                if !self.events.is_empty() {
                    return Err(SceneError::invalid(
                        "events",
                        format!("({} given)", self.events.len()),
                        "events act on a net: only a goal scene has them",
                    ));
                }
                self.sea
                    .as_ref()
                    .expect("sea scene")
                    .validate_in(self.gravity)?;
                crate::waves::validate_sea_ball(
                    &self.ball_or_default(),
                    self.ball.is_some(),
                    self.gravity,
                )
            }
        }
    }
}

//! Waves on a height map (Part 2): directional, radial and Gerstner waves, sea presets and the
//! floating beach ball. (Placeholder: filled in by the waves work.)

use serde::{Deserialize, Serialize};

use crate::error::SceneError;
use crate::scene::BallConfig;

/// The keys of one entry of `sea.waves`.
pub const WAVE_KEYS: &[&str] = &[
    "kind",
    "amplitude",
    "wavelength",
    "speed",
    "direction",
    "epicentre",
    "steepness",
];

/// `[sea]`: the height map and its waves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SeaConfig {
    /// Size of the height map `[x, z]`, units.
    pub size: [f64; 2],
}

impl SeaConfig {
    /// Checks every value against its allowed range.
    pub fn validate(&self) -> Result<(), SceneError> {
        Ok(())
    }
}

/// Checks the `[ball]` of a sea scene.
pub fn validate_sea_ball(_ball: &BallConfig, _given: bool) -> Result<(), SceneError> {
    Ok(())
}

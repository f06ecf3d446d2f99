//! Rigid balls: the ball shot at the net, and the beach ball on the sea; `[ball]`'s configuration.

use serde::{Deserialize, Serialize};

use crate::check::{finite_vec, positive};
use crate::error::SceneError;

/// A rigid sphere. Its position and velocity live in the simulator's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    /// Radius, units.
    pub radius: f64,
    /// Mass.
    pub mass: f64,
}

/// `[ball]`: the ball. In a goal scene it is shot at the net (`radius`, `mass`, `velocity`,
/// `distance`); in a sea scene it is the beach ball (`radius`, `mass` or `density`, `position`,
/// `mode`, `water_density`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BallConfig {
    /// Radius, units. Default 50.
    pub radius: f64,
    /// Mass. Default 3 (goal scene). In a sea scene, either `mass` or `density` is given.
    pub mass: Option<f64>,
    /// Goal scene: initial velocity, units/s. Default `[0, 0, -500]`, straight at the net.
    pub velocity: [f64; 3],
    /// Goal scene: distance from the ball's centre to the net's rest plane, units. Default 200.
    pub distance: f64,
    /// Sea scene: `"kinematic"` (the report's) or `"buoyant"`. Default `"kinematic"`.
    pub mode: BallMode,
    /// Sea scene: density, mass per cubic unit (instead of `mass`).
    pub density: Option<f64>,
    /// Sea scene: initial centre `[x, y, z]`, units. Default `[0, 0, 0]`.
    pub position: [f64; 3],
    /// Sea scene: density of the water, mass per cubic unit. Default 0.001 (1000 kg/m³ in
    /// kilograms per cubic centimetre).
    pub water_density: f64,
    /// Sea scene, buoyant ball: water drag rate, 1/s (force −drag · mass of water displaced ·
    /// velocity relative to the water; at rest afloat, the damping rate). Default 8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<f64>,
    /// Goal scene: the ball is held where it starts (gravity and the net do not move it: a
    /// ball resting on something, for a net dropped over it). Default false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub fixed: bool,
}

impl Default for BallConfig {
    fn default() -> Self {
        BallConfig {
            radius: 50.0,
            mass: None,
            velocity: [0.0, 0.0, -500.0],
            distance: 200.0,
            mode: BallMode::Kinematic,
            density: None,
            position: [0.0, 0.0, 0.0],
            water_density: 0.001,
            drag: None,
            fixed: false,
        }
    }
}

/// The goal ball's mass when `ball.mass` is not given (the report's 3).
pub const GOAL_MASS: f64 = 3.0;

impl BallConfig {
    /// Checks the `[ball]` of a goal scene (a sea scene's: [`crate::waves::validate_sea_ball`]).
    pub fn validate_goal(&self) -> Result<(), SceneError> {
        let b = self;
        positive("ball.radius", b.radius)?;
        // The sea ball's keys mean nothing to a goal ball: refuse them rather than ignore them.
        let d = BallConfig::default();
        for (key, given) in [
            ("ball.mode", b.mode != d.mode),
            ("ball.position", b.position != d.position),
            ("ball.water_density", b.water_density != d.water_density),
        ] {
            if given {
                return Err(SceneError::invalid(
                    key,
                    "(given)",
                    "only a sea scene's ball has it; a goal ball is placed by ball.distance and \
                     shot with ball.velocity",
                ));
            }
        }
        if b.density.is_some() {
            return Err(SceneError::invalid(
                "ball.density",
                b.density.unwrap_or_default(),
                "only a sea scene's ball has a density; give ball.mass",
            ));
        }
        if let Some(d) = b.drag {
            return Err(SceneError::invalid(
                "ball.drag",
                d,
                "only a sea scene's ball has a water drag",
            ));
        }
        positive("ball.mass", b.goal_mass())?;
        finite_vec("ball.velocity", &b.velocity)?;
        // Every energy of the run is measured against the ball's: it must be a finite number.
        let v2: f64 = b.velocity.iter().map(|v| v * v).sum();
        let m = b.goal_mass();
        let kinetic = 0.5 * m * v2;
        if !kinetic.is_finite() {
            let (key, value) = if m > v2 {
                ("ball.mass", crate::check::num(m))
            } else {
                ("ball.velocity", format!("{:?}", b.velocity))
            };
            return Err(SceneError::invalid(
                key,
                value,
                &format!(
                    "the ball's kinetic energy ½ m |v|² overflows ({kinetic:e}): keep \
                     m |v|² below 1e308 (mass {}, speed {:e})",
                    crate::check::num(m),
                    v2.sqrt()
                ),
            ));
        }
        positive("ball.distance", b.distance)?;
        Ok(())
    }

    /// The goal ball's mass: `mass`, or [`GOAL_MASS`] when not given.
    pub fn goal_mass(&self) -> f64 {
        self.mass.unwrap_or(GOAL_MASS)
    }
}

/// How the beach ball moves on the sea (`ball.mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum BallMode {
    /// The report's: sits on the surface point under it and spins as it travels.
    #[default]
    Kinematic,
    /// Gravity, Archimedes' force from the submerged cap, and water drag.
    Buoyant,
}

/// The keys of `[ball]` (dotted name, what it is and its unit; the default comes from `Default`, see
/// [`crate::scene::keys`]).
pub const KEYS: &[(&str, &str)] = &[
    ("ball.radius", "ball radius, units"),
    ("ball.mass", "ball mass (goal and sea); a sea ball may give ball.density instead"),
    ("ball.velocity", "goal: initial velocity [x, y, z], units/s"),
    ("ball.distance", "goal: ball centre to net plane, units"),
    ("ball.mode", "sea: kinematic (rides the surface) | buoyant (gravity, Archimedes, drag)"),
    ("ball.density", "sea: ball density, mass per cubic unit, instead of mass"),
    ("ball.position", "sea: initial centre [x, y, z], units; kinematic uses x, z only"),
    ("ball.water_density", "sea: water density, mass per cubic unit"),
    ("ball.fixed", "goal: the ball is held where it starts (true | false)"),
    ("ball.drag", "sea, buoyant: water drag rate, 1/s: force -drag * displaced water mass * relative velocity"),
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The key a goal ball's check refuses, or `None` when it passes.
    fn refused(b: &BallConfig) -> Option<String> {
        match b.validate_goal() {
            Ok(()) => None,
            Err(SceneError::Invalid { key, .. }) => Some(key),
            Err(e) => panic!("not a range error: {e}"),
        }
    }

    fn with(f: impl FnOnce(&mut BallConfig)) -> Option<String> {
        let mut b = BallConfig::default();
        f(&mut b);
        refused(&b)
    }

    /// Each value of a goal ball at its range's edge, on both sides, refused by its key; the
    /// sea ball's keys refused on a goal ball.
    #[test]
    fn a_goal_ball_is_checked_key_by_key() {
        let key = |k: &str| Some(k.to_string());
        assert_eq!(refused(&BallConfig::default()), None);
        assert_eq!(with(|b| b.radius = 0.0), key("ball.radius"));
        assert_eq!(with(|b| b.radius = 1e-300), None);
        assert_eq!(with(|b| b.mass = Some(0.0)), key("ball.mass"));
        assert_eq!(with(|b| b.mass = Some(1e-300)), None);
        assert_eq!(with(|b| b.distance = 0.0), key("ball.distance"));
        assert_eq!(with(|b| b.distance = 1e-300), None);
        assert_eq!(with(|b| b.velocity[1] = f64::NAN), key("ball.velocity"));
        assert_eq!(with(|b| b.mode = BallMode::Buoyant), key("ball.mode"));
        assert_eq!(with(|b| b.position[2] = 1.0), key("ball.position"));
        assert_eq!(with(|b| b.water_density = 0.002), key("ball.water_density"));
        assert_eq!(with(|b| b.density = Some(0.001)), key("ball.density"));
        assert_eq!(with(|b| b.drag = Some(8.0)), key("ball.drag"));
        assert_eq!(with(|b| b.fixed = true), None);
        assert_eq!(BallConfig::default().goal_mass(), GOAL_MASS);
        assert_eq!(with(|b| b.mass = Some(2.5)), None);
    }

    /// ½ m |v|² must be a finite number: just below the largest float it passes, above it the
    /// check names the larger of m and |v|² (the velocity on a tie).
    #[test]
    fn the_ball_s_kinetic_energy_must_be_finite() {
        let key = |k: &str| Some(k.to_string());
        let ball = |m: f64, v: [f64; 3]| {
            with(|b| {
                b.mass = Some(m);
                b.velocity = v;
            })
        };
        // m |v|² = 3e308 overflows, ½ m |v|² = 1.5e308 does not.
        assert_eq!(ball(3.0, [1e154, 0.0, 0.0]), None);
        assert_eq!(ball(3.0, [0.0, 0.0, -1e154]), None);
        assert_eq!(ball(3.0, [1e154, 1e154, 0.0]), key("ball.velocity"));
        // ½ m |v|² = 1.5e310 from m = 3e10 and |v|² = 1e300.
        assert_eq!(ball(3e10, [0.0, 1e150, 0.0]), key("ball.velocity"));
        assert_eq!(ball(1e300, [1e5, 0.0, 0.0]), key("ball.mass"));
        let two = |e: i32| 2f64.powi(e);
        assert_eq!(ball(two(600), [two(300), 0.0, 0.0]), key("ball.velocity"));
    }
}

//! Helpers shared by the integration tests.
#![allow(dead_code)]

use deforma::goal::{GoalSim, GoalSummary};
use deforma::scene::Scene;

/// The seed scene with `KEY=VALUE` overrides.
pub fn seed_with(overrides: &[&str]) -> Scene {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scene::from_toml_with(Scene::builtin_text("goal").unwrap(), &o).unwrap()
}

/// Runs the seed scene with overrides for its full duration.
pub fn run_seed(overrides: &[&str]) -> GoalSummary {
    let scene = seed_with(overrides);
    let mut sim = GoalSim::new(&scene).unwrap();
    sim.run(scene.steps()).unwrap()
}

//! # deforma
//!
//! Mass–spring nets and ocean waves, fast: the simulation library behind the `deforma` command
//! line and viewer. It never draws, prints or reads files.
//!
//! - Part 1, the goal net: [`net::Net`] (a grid of particles, seven spring layouts, tearing),
//!   [`contact::Contact`] (the ball's contact springs) and [`goal::GoalSim`], which steps both.
//! - Part 2, the waves: [`waves::Wave`] (directional, radial and Gerstner waves, docs/SPEC.md's
//!   formulas), [`waves::HeightMap`] (a grid displaced in place each step, with analytic
//!   normals), [`waves::preset`] (the report's calm and rough seas, seeded),
//!   [`waves::FloatingBall`] (the beach ball, kinematic or buoyant) and [`sea::SeaSim`], which
//!   steps them; [`waves::find_rest_point`] is the height query under a Gerstner sea.
//! - Scenes: [`scene::Scene`] reads, overrides and validates the TOML that describes a run.
//!
//! ```
//! use deforma::scene::Scene;
//! use deforma::goal::GoalSim;
//!
//! let scene = Scene::builtin("goal").unwrap();
//! let mut sim = GoalSim::new(&scene).unwrap();
//! let summary = sim.run(500).unwrap();
//! assert_eq!(summary.net.particles, 400);
//! ```
#![warn(missing_docs)]

pub mod body;
mod check;
pub mod collide;
pub mod contact;
pub mod error;
pub mod events;
pub mod forces;
pub mod goal;
pub mod implicit;
pub mod integrate;
pub mod net;
pub mod par;
pub mod scene;
pub mod sea;
pub mod sim;
pub mod term;
pub mod waves;
pub mod wind;

pub use error::{SceneError, SimError};
pub use goal::GoalSim;
pub use scene::Scene;
pub use sea::SeaSim;
pub use sim::{Frame, Simulation};

/// Three arrays, one per axis (x, y, z): the layout of all particle data.
pub type Vec3s = [Vec<f64>; 3];

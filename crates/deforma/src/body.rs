//! Rigid balls: the ball shot at the net, and the beach ball on the sea.

/// A rigid sphere. Its position and velocity live in the simulator's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball {
    /// Radius, units.
    pub radius: f64,
    /// Mass.
    pub mass: f64,
}

impl Ball {
    /// Volume of the sphere, cubic units.
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3)
    }
}

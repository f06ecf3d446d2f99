//! The beach ball on the sea: kinematic (the report's: it rides the surface point under it and
//! spins as it travels) or buoyant (gravity, Archimedes' force from the exact submerged
//! spherical cap, and water drag relative to the surface's own motion).

use std::f64::consts::PI;

use super::surface::{sample_surface, Surface};
use crate::body::{BallConfig, BallMode};

/// Default `ball.drag`, 1/s. The drag force is −drag · ρ_w V_sub · (v − u): proportional to
/// the mass of the water displaced, so a ball floating at rest (ρ_w V_sub = m) is damped at
/// the rate c / m = drag whatever its density. Its heave frequency is
/// ω² = ρ_w g π (2Rh − h²) / m (h the draft): ω ≈ 5.4 rad/s for half the water's density,
/// ≈ 9.6 rad/s for a tenth (radius 50, gravity 981), so the damping ratio drag / 2ω is 0.4–0.75:
/// it bobs once or twice and settles within a second or two.
pub const DEFAULT_DRAG: f64 = 8.0;

/// Density of a sea ball given neither `ball.mass` nor `ball.density`: a tenth of the water's.
pub const DEFAULT_DENSITY_RATIO: f64 = 0.1;

/// Volume of the cap of depth `depth` of a sphere of radius `r`: π h² (3r − h) / 3, with h
/// clamped to [0, 2r] (0 when the sphere is out of the water, the whole sphere when under).
pub fn cap_volume(r: f64, depth: f64) -> f64 {
    let h = depth.clamp(0.0, 2.0 * r);
    PI * h * h * (3.0 * r - h) / 3.0
}

/// The depth h ∈ [0, 2r] at which the cap holds `fraction` of the sphere's volume
/// (h²(3r − h) / 4r³ = fraction), by bisection to full precision. Fractions ≥ 1 give 2r.
pub fn equilibrium_draft(r: f64, fraction: f64) -> f64 {
    if fraction <= 0.0 {
        return 0.0;
    }
    if fraction >= 1.0 {
        return 2.0 * r;
    }
    let f = |u: f64| u * u * (3.0 - u) / 4.0;
    let (mut lo, mut hi) = (0.0f64, 2.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) < fraction {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi) * r
}

/// The beach ball.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatingBall {
    /// Radius, units.
    pub radius: f64,
    /// Mass.
    pub mass: f64,
    /// Centre, units.
    pub position: [f64; 3],
    /// Velocity of the centre, units/s.
    pub velocity: [f64; 3],
    /// Orientation, a unit quaternion `[w, x, y, z]`, body to world.
    pub rotation: [f64; 4],
    /// Kinematic or buoyant.
    pub mode: BallMode,
    /// Density of the water, mass per cubic unit.
    pub water_density: f64,
    /// Buoyant mode: drag rate, 1/s; the drag force is −drag · ρ_w V_sub · (v − u), ρ_w V_sub
    /// the mass of water displaced and u the water's velocity at the surface point under the
    /// ball.
    pub drag: f64,
    /// Height of the centre above the waterline when floating at rest: radius − the draft at
    /// which the submerged cap's volume times the water's density is the mass. The kinematic
    /// ball's centre is this far above the surface point under it.
    pub float_offset: f64,
    /// Kinematic mode: the rest point `[x, z]` of the surface particle the ball rides on.
    pub anchor: [f64; 2],
}

impl FloatingBall {
    /// The density of a sea scene's ball: `density`, or `mass` / volume, or a tenth of the
    /// water's when neither is given.
    pub fn density_of(cfg: &BallConfig) -> f64 {
        let volume = 4.0 / 3.0 * PI * cfg.radius.powi(3);
        match (cfg.density, cfg.mass) {
            (Some(d), _) => d,
            (None, Some(m)) => m / volume,
            (None, None) => DEFAULT_DENSITY_RATIO * cfg.water_density,
        }
    }

    /// A ball from a validated sea scene's `[ball]`, at `position` as given (the simulator then
    /// puts a kinematic ball on the surface), at rest, unrotated.
    pub fn from_config(cfg: &BallConfig) -> FloatingBall {
        let volume = 4.0 / 3.0 * PI * cfg.radius.powi(3);
        let density = FloatingBall::density_of(cfg);
        let draft = equilibrium_draft(cfg.radius, density / cfg.water_density);
        FloatingBall {
            radius: cfg.radius,
            mass: density * volume,
            position: cfg.position,
            velocity: [0.0; 3],
            rotation: [1.0, 0.0, 0.0, 0.0],
            mode: cfg.mode,
            water_density: cfg.water_density,
            drag: cfg.drag.unwrap_or(DEFAULT_DRAG),
            float_offset: cfg.radius - draft,
            anchor: [cfg.position[0], cfg.position[2]],
        }
    }

    /// Volume, cubic units.
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * PI * self.radius.powi(3)
    }

    /// Density, mass per cubic unit.
    pub fn density(&self) -> f64 {
        self.mass / self.volume()
    }

    /// Volume under the tangent plane of the surface at `point` with unit `normal`: the
    /// spherical cap of depth radius − (centre − point) · normal.
    pub fn submerged_volume(&self, point: [f64; 3], normal: [f64; 3]) -> f64 {
        let c = self.position;
        let s = (c[0] - point[0]) * normal[0]
            + (c[1] - point[1]) * normal[1]
            + (c[2] - point[2]) * normal[2];
        cap_volume(self.radius, self.radius - s)
    }

    /// Turns the ball as if it rolled from `from` to `to`: about the horizontal axis ŷ × Δ̂
    /// perpendicular to the horizontal travel Δ, by |Δ| / radius.
    pub fn roll(&mut self, from: [f64; 3], to: [f64; 3]) {
        let (dx, dz) = (to[0] - from[0], to[2] - from[2]);
        let dist = dx.hypot(dz);
        if dist == 0.0 || !dist.is_finite() {
            return;
        }
        let angle = dist / self.radius;
        let (s, c) = (0.5 * angle).sin_cos();
        let axis = [dz / dist, 0.0, -dx / dist];
        let r = [c, s * axis[0], s * axis[1], s * axis[2]];
        let q = quat_mul(r, self.rotation);
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        self.rotation = [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
    }

    /// Kinematic mode: puts the ball on its surface particle at time `t` (centre
    /// `float_offset` above it, velocity the particle's) and rolls it by the horizontal travel.
    pub fn place_kinematic<S: Surface + ?Sized>(&mut self, waves: &S, t: f64) {
        let [ax, az] = self.anchor;
        let d = waves.displacement(ax, az, t);
        let to = [ax + d[0], d[1] + self.float_offset, az + d[2]];
        let from = self.position;
        self.roll(from, to);
        self.position = to;
        self.velocity = waves.velocity(ax, az, t);
    }

    /// Buoyant mode: one symplectic-Euler step of length `h` from time `t`: the forces at the
    /// start (gravity, Archimedes' −ρ V_sub g from the cap under the tangent plane at the
    /// surface point under the centre, drag relative to the water's velocity there), then
    /// v += h a, x += h v, and the roll by the horizontal travel.
    pub fn step_buoyant<S: Surface + ?Sized>(
        &mut self,
        waves: &S,
        t: f64,
        h: f64,
        gravity: [f64; 3],
    ) {
        let a = self.acceleration(waves, t, gravity);
        let from = self.position;
        for (k, ak) in a.iter().enumerate() {
            self.velocity[k] += h * ak;
            self.position[k] += h * self.velocity[k];
        }
        let to = self.position;
        self.roll(from, to);
    }

    /// Buoyant mode: the acceleration at time `t`.
    pub fn acceleration<S: Surface + ?Sized>(
        &self,
        waves: &S,
        t: f64,
        gravity: [f64; 3],
    ) -> [f64; 3] {
        let c = self.position;
        let s = sample_surface(waves, c[0], c[2], t);
        let vsub = self.submerged_volume(s.point, s.normal);
        // displaced water mass over the ball's mass
        let displaced = self.water_density * vsub / self.mass;
        let mut a = [0.0; 3];
        for k in 0..3 {
            a[k] = gravity[k] * (1.0 - displaced)
                - self.drag * displaced * (self.velocity[k] - s.velocity[k]);
        }
        a
    }
}

fn quat_mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// Rotates vector `v` by unit quaternion `q` (`[w, x, y, z]`).
pub fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let p = quat_mul(
        quat_mul(q, [0.0, v[0], v[1], v[2]]),
        [q[0], -q[1], -q[2], -q[3]],
    );
    [p[1], p[2], p[3]]
}

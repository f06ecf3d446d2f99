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
    // 200 halvings of [0, 2] reach the last bit of any draft over 1e-44 of the radius; once
    // the interval is two neighbouring numbers, mid is one of them and halving keeps it.
    let (mut lo, mut hi) = (0.0f64, 2.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Water whose surface is the plane y = level + slope x (no horizontal motion), flowing
    /// at `current` everywhere.
    struct Plane {
        level: f64,
        slope: f64,
        current: [f64; 3],
    }

    impl Surface for Plane {
        fn displacement(&self, x: f64, _z: f64, _t: f64) -> [f64; 3] {
            [0.0, self.level + self.slope * x, 0.0]
        }
        fn velocity(&self, _x: f64, _z: f64, _t: f64) -> [f64; 3] {
            self.current
        }
        fn partials(&self, _x: f64, _z: f64, _t: f64) -> ([f64; 3], [f64; 3]) {
            ([1.0, self.slope, 0.0], [0.0, 0.0, 1.0])
        }
        fn amplitude_sum(&self) -> f64 {
            0.0
        }
        fn reach(&self) -> f64 {
            0.0
        }
        fn has_horizontal(&self) -> bool {
            false
        }
    }

    const G: [f64; 3] = [0.0, -981.0, 0.0];

    fn ball(density_ratio: f64) -> FloatingBall {
        let cfg = BallConfig {
            radius: 2.0,
            density: Some(density_ratio * 1.5),
            water_density: 1.5,
            drag: Some(3.0),
            mode: BallMode::Buoyant,
            position: [1.0, 0.0, -2.0],
            ..BallConfig::default()
        };
        FloatingBall::from_config(&cfg)
    }

    #[test]
    fn the_density_is_given_or_comes_from_the_mass_or_is_a_tenth_of_the_waters() {
        let r: f64 = 2.0;
        let volume = 4.0 / 3.0 * PI * r.powi(3);
        let cfg = BallConfig {
            radius: r,
            water_density: 1.5,
            ..BallConfig::default()
        };
        let of = |mass, density| {
            FloatingBall::density_of(&BallConfig {
                mass,
                density,
                ..cfg.clone()
            })
        };
        assert_eq!(of(None, None), DEFAULT_DENSITY_RATIO * 1.5);
        assert!((of(Some(6.0), None) - 6.0 / volume).abs() < 1e-15);
        assert_eq!(of(Some(6.0), Some(0.7)), 0.7);
        let b = FloatingBall::from_config(&BallConfig {
            mass: Some(6.0),
            ..cfg.clone()
        });
        assert!((b.mass - 6.0).abs() < 1e-12 && (b.density() - 6.0 / volume).abs() < 1e-15);
        assert!((b.volume() - volume).abs() < 1e-12);
        // Afloat at rest, the water displaced weighs what the ball does.
        let cap = cap_volume(r, r - b.float_offset);
        assert!((cap * 1.5 / b.mass - 1.0).abs() < 1e-12);
        assert_eq!(b.anchor, [cfg.position[0], cfg.position[2]]);
    }

    #[test]
    fn the_submerged_cap_is_the_sphere_below_the_tangent_plane() {
        // Against counting the points of a fine grid inside the sphere and below a tilted
        // plane (an independent measure of the same volume; the grid's error at 160 cells a
        // diameter is under 1 %).
        let b = FloatingBall {
            position: [0.3, 1.1, -0.4],
            ..ball(0.5)
        };
        let r = b.radius;
        let n = {
            let v = [-0.3f64, 1.0, 0.2];
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [v[0] / l, v[1] / l, v[2] / l]
        };
        // Points off the centre on every axis (a zero coordinate would hide its term's sign).
        for p in [[0.4, 0.5, 0.7], [-0.2, 2.0, -0.6], [0.3, -0.5, 0.3]] {
            let exact = b.submerged_volume(p, n);
            let cells = 160;
            let step = 2.0 * r / cells as f64;
            let mut inside = 0usize;
            for i in 0..cells {
                for j in 0..cells {
                    for k in 0..cells {
                        let q = [i, j, k].map(|c| -r + (c as f64 + 0.5) * step);
                        if q[0] * q[0] + q[1] * q[1] + q[2] * q[2] > r * r {
                            continue;
                        }
                        let w = [0, 1, 2].map(|a| b.position[a] + q[a] - p[a]);
                        if w[0] * n[0] + w[1] * n[1] + w[2] * n[2] < 0.0 {
                            inside += 1;
                        }
                    }
                }
            }
            let counted = inside as f64 * step.powi(3);
            assert!(
                (counted - exact).abs() <= 0.01 * b.volume(),
                "plane through {p:?}: {exact} against {counted} counted"
            );
        }
    }

    #[test]
    fn archimedes_gravity_and_drag_relative_to_the_water() {
        let current = [4.0, 0.5, -2.0];
        let still = Plane {
            level: 0.0,
            slope: 0.0,
            current,
        };
        for ratio in [0.1, 0.5, 0.9] {
            let mut b = ball(ratio);
            let velocity = [1.0, -3.0, 2.0];
            b.velocity = velocity;
            // Afloat at its draft: buoyancy holds gravity, drag at the rate `drag` (the water
            // displaced is the ball's mass) pulls v toward the water's.
            b.position[1] = b.float_offset;
            let a = b.acceleration(&still, 0.0, G);
            for k in 0..3 {
                let want = -b.drag * (velocity[k] - current[k]);
                assert!((a[k] - want).abs() < 1e-9, "ratio {ratio} axis {k}: {a:?}");
            }
            // Out of the water: gravity alone, whatever the relative velocity.
            b.position[1] = b.radius + 1e-9;
            assert_eq!(b.acceleration(&still, 0.0, G), [0.0, G[1], 0.0]);
            // Under it: gravity less the whole sphere's buoyancy, drag at drag · ρ_w / ρ.
            b.position[1] = -b.radius - 1e-9;
            let a = b.acceleration(&still, 0.0, G);
            let lift = 1.0 / ratio;
            for k in 0..3 {
                let want = G[k] * (1.0 - lift) - b.drag * lift * (velocity[k] - current[k]);
                assert!(
                    (a[k] - want).abs() < 1e-9 * (1.0 + want.abs()),
                    "{k}: {a:?}"
                );
            }
        }
    }

    #[test]
    fn on_a_slope_the_cap_is_under_the_tangent_plane() {
        // The surface point under the centre and its normal (−s, 1, 0)/√(1 + s²): the depth of
        // the cap is r − the centre's distance from that plane.
        let slope = 0.5;
        let sea = Plane {
            level: 0.2,
            slope,
            current: [0.0; 3],
        };
        let b = FloatingBall {
            position: [1.0, 1.0, -2.0],
            ..ball(0.5)
        };
        let s = sample_surface(&sea, b.position[0], b.position[2], 0.0);
        let under = 0.2 + slope * b.position[0];
        assert!((s.point[1] - under).abs() < 1e-15);
        let distance = (b.position[1] - under) / (1.0 + slope * slope).sqrt();
        let want = cap_volume(b.radius, b.radius - distance);
        assert!((b.submerged_volume(s.point, s.normal) - want).abs() < 1e-12 * b.volume());
    }

    #[test]
    fn a_buoyant_step_is_symplectic_euler_and_rolls_by_the_travel() {
        let sea = Plane {
            level: -100.0,
            slope: 0.0,
            current: [0.0; 3],
        };
        let mut b = ball(0.5);
        b.position = [0.0, 5.0, 0.0];
        b.velocity = [2.0, 1.0, 0.0];
        let h = 0.01;
        b.step_buoyant(&sea, 0.0, h, G);
        // In the air: v += h g, then x += h v (the new velocity).
        let v = [2.0, 1.0 + h * G[1], 0.0];
        assert_eq!(b.velocity, v);
        let x = [h * v[0], 5.0 + h * v[1], 0.0];
        for k in 0..3 {
            assert!(
                (b.position[k] - x[k]).abs() < 1e-15,
                "{k}: {:?}",
                b.position
            );
        }
        // Rolled along +x by the horizontal travel h v_x: about −z by h v_x / r.
        let angle = h * v[0] / b.radius;
        let want = [(0.5 * angle).cos(), 0.0, 0.0, -(0.5 * angle).sin()];
        for k in 0..4 {
            assert!((b.rotation[k] - want[k]).abs() < 1e-15, "{:?}", b.rotation);
        }
    }

    /// Rodrigues' formula: v turned by θ about unit axis a is
    /// v cos θ + (a × v) sin θ + a (a·v)(1 − cos θ).
    fn rodrigues(a: [f64; 3], th: f64, v: [f64; 3]) -> [f64; 3] {
        let cross = [
            a[1] * v[2] - a[2] * v[1],
            a[2] * v[0] - a[0] * v[2],
            a[0] * v[1] - a[1] * v[0],
        ];
        let dot = a[0] * v[0] + a[1] * v[1] + a[2] * v[2];
        [0, 1, 2].map(|k| v[k] * th.cos() + cross[k] * th.sin() + a[k] * dot * (1.0 - th.cos()))
    }

    /// The unit quaternion of a turn by θ about unit axis a.
    fn axis_angle(a: [f64; 3], th: f64) -> [f64; 4] {
        let (s, c) = (0.5 * th).sin_cos();
        [c, a[0] * s, a[1] * s, a[2] * s]
    }

    #[test]
    fn rotate_turns_a_vector_as_rodrigues_does() {
        let (th, a) = (0.7f64, [2.0f64 / 3.0, -1.0 / 3.0, 2.0 / 3.0]);
        let q = axis_angle(a, th);
        let v = [0.3, -1.2, 2.5];
        let got = rotate(q, v);
        let want = rodrigues(a, th, v);
        for k in 0..3 {
            assert!((got[k] - want[k]).abs() < 1e-14, "{k}: {got:?}");
        }
    }

    #[test]
    fn the_cap_and_the_draft_against_the_sphere() {
        // A radius other than 2 (where 2r = r + 2 = r²), so each use of the radius counts.
        let r: f64 = 1.7;
        let sphere = 4.0 / 3.0 * PI * r.powi(3);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * sphere;
        assert_eq!(cap_volume(r, -0.3), 0.0);
        assert_eq!(cap_volume(r, 0.0), 0.0);
        assert!(close(cap_volume(r, r), 0.5 * sphere));
        assert!(close(cap_volume(r, 2.0 * r), sphere));
        assert!(close(cap_volume(r, 2.0 * r + 0.4), sphere));
        // A cap of depth h against the disc slices π (r² − y²) integrated from −r to h − r
        // (Simpson's rule on a cubic: exact).
        let h = 0.6;
        let slice = |y: f64| PI * (r * r - y * y);
        let simpson = h / 6.0 * (slice(-r) + 4.0 * slice(-r + 0.5 * h) + slice(-r + h));
        assert!(close(cap_volume(r, h), simpson));
        // The draft holds the fraction asked, half at the centre, none and all at the ends.
        assert_eq!(equilibrium_draft(r, 0.0), 0.0);
        assert_eq!(equilibrium_draft(r, -0.2), 0.0);
        assert_eq!(equilibrium_draft(r, 1.0), 2.0 * r);
        assert_eq!(equilibrium_draft(r, 1.3), 2.0 * r);
        assert!((equilibrium_draft(r, 0.5) - r).abs() < 1e-14);
        for f in [1e-6, 0.1, 0.37, 0.9, 1.0 - 1e-9] {
            let d = equilibrium_draft(r, f);
            assert!(d > 0.0 && d < 2.0 * r, "{f}: {d}");
            assert!(close(cap_volume(r, d), f * sphere), "{f}: {d}");
        }
    }

    #[test]
    fn a_roll_turns_the_ball_about_the_horizontal_axis_across_its_travel() {
        // From an arbitrary orientation, a travel (dx, dz) turns every body vector further by
        // |Δ| / r about (dz, 0, −dx) / |Δ| (rolling without slipping on the ground plane).
        let mut b = ball(0.5);
        b.rotation = axis_angle([0.6, 0.0, 0.8], 1.1);
        let before = b.rotation;
        let (from, to) = ([1.0, 0.5, 2.0], [1.3, 0.9, 1.6]);
        b.roll(from, to);
        let (dx, dz) = (0.3, -0.4);
        let dist = 0.5;
        let axis = [dz / dist, 0.0, -dx / dist];
        let norm: f64 = b.rotation.iter().map(|c| c * c).sum();
        assert!((norm - 1.0).abs() < 1e-15, "{:?}", b.rotation);
        let v = [0.3, -1.2, 2.5];
        let got = rotate(b.rotation, v);
        let want = rodrigues(axis, dist / b.radius, rotate(before, v));
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() < 1e-14,
                "{k}: {got:?} against {want:?}"
            );
        }
        // No horizontal travel (or none that is finite): no turn, not a NaN.
        for to in [
            [1.0, 7.0, 2.0],
            [f64::INFINITY, 0.0, 2.0],
            [f64::NAN, 0.0, 0.0],
        ] {
            let mut c = b;
            c.roll(from, to);
            assert_eq!(c.rotation, b.rotation, "{to:?}");
        }
    }

    #[test]
    fn many_rolls_keep_the_orientation_a_rotation() {
        // Each product of unit quaternions is unit only to rounding; the roll divides by the
        // norm, so after 10⁵ rolls round a circle (the ball of a long sea run) the norm is
        // still 1 to a few ε. Without the division it wanders off, and multiplying by the norm
        // instead squares the error every roll.
        let mut b = ball(0.5);
        let mut from = [3.0, 0.0, 0.0];
        for k in 1..=100_000 {
            let a = k as f64 * 0.01;
            let to = [3.0 * a.cos(), 0.0, 3.0 * a.sin()];
            b.roll(from, to);
            from = to;
        }
        let norm = b.rotation.iter().map(|c| c * c).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() <= 4.0 * f64::EPSILON, "{norm}");
        // An orientation that has drifted off unit (here by 10 %, to see each component) comes
        // back from one roll as the roll of its unit self.
        let (th, a) = (0.9f64, [2.0f64 / 3.0, -1.0 / 3.0, 2.0 / 3.0]);
        let unit = axis_angle(a, th);
        let (from, to) = ([0.0, 0.0, 0.0], [0.7, 0.0, -0.2]);
        let mut drifted = FloatingBall {
            rotation: unit.map(|c| 1.1 * c),
            ..b
        };
        drifted.roll(from, to);
        let mut exact = FloatingBall {
            rotation: unit,
            ..b
        };
        exact.roll(from, to);
        for k in 0..4 {
            assert!(exact.rotation[k].abs() > 0.05, "{:?}", exact.rotation);
            let d = (drifted.rotation[k] - exact.rotation[k]).abs();
            assert!(d <= 4.0 * f64::EPSILON, "{k}: {:?}", drifted.rotation);
        }
    }

    /// Water that carries its surface sideways at `drift` (units/s) over a level `level`. The
    /// kinematic ball reads only the displacement and velocity of its particle, never the
    /// height query that `reach` bounds.
    struct Drift {
        level: f64,
        drift: [f64; 2],
    }

    impl Surface for Drift {
        fn displacement(&self, _x: f64, _z: f64, t: f64) -> [f64; 3] {
            [self.drift[0] * t, self.level, self.drift[1] * t]
        }
        fn velocity(&self, _x: f64, _z: f64, _t: f64) -> [f64; 3] {
            [self.drift[0], 0.0, self.drift[1]]
        }
        fn partials(&self, _x: f64, _z: f64, _t: f64) -> ([f64; 3], [f64; 3]) {
            ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0])
        }
        fn amplitude_sum(&self) -> f64 {
            0.0
        }
        fn reach(&self) -> f64 {
            f64::INFINITY
        }
        fn has_horizontal(&self) -> bool {
            true
        }
    }

    #[test]
    fn a_kinematic_ball_rides_its_surface_particle_float_offset_above_and_rolls() {
        let sea = Drift {
            level: 0.25,
            drift: [3.0, -4.0],
        };
        let mut b = FloatingBall {
            mode: BallMode::Kinematic,
            anchor: [1.0, -2.0],
            ..ball(0.3)
        };
        assert!(b.float_offset > 0.0 && b.float_offset < b.radius);
        // At t = 0 the particle is at its rest point: the ball only rises onto it, no turn.
        b.place_kinematic(&sea, 0.0);
        assert_eq!(b.position, [1.0, 0.25 + b.float_offset, -2.0]);
        assert_eq!(b.velocity, [3.0, 0.0, -4.0]);
        assert_eq!(b.rotation, [1.0, 0.0, 0.0, 0.0]);
        // At t = 0.2 it has travelled (0.6, −0.8) with the particle: turned by 1 / r about
        // (−0.8, 0, −0.6).
        b.place_kinematic(&sea, 0.2);
        let want = [1.0 + 3.0 * 0.2, 0.25 + b.float_offset, -2.0 - 4.0 * 0.2];
        for k in 0..3 {
            assert!((b.position[k] - want[k]).abs() < 1e-15, "{:?}", b.position);
        }
        assert_eq!(b.velocity, [3.0, 0.0, -4.0]);
        let v = [0.3, -1.2, 2.5];
        let got = rotate(b.rotation, v);
        let turned = rodrigues([-0.8, 0.0, -0.6], 1.0 / b.radius, v);
        for k in 0..3 {
            assert!((got[k] - turned[k]).abs() < 1e-14, "{k}: {got:?}");
        }
    }
}

//! The force list of a goal net: every force on the net's particles and the ball besides the
//! net's own springs, written once and used by every integrator path.
//!
//! A term implements [`ForceTerm`], whose four methods are the four ways the integrators read a
//! force, so a term cannot be missing from one of them (no method has a default):
//! - [`ForceTerm::acceleration`]: a uniform, mass-independent acceleration of every free
//!   particle and of the ball (gravity);
//! - [`ForceTerm::add_forces`]: the forces at a whole state, gathered (explicit Euler, RK4, and
//!   implicit Euler's right-hand side);
//! - [`ForceTerm::add_row`]: the forces on one row of the net, inside the fused symplectic
//!   sweep ([`crate::net::Net::fused_symplectic_step`], generic over the term, so the call is
//!   inlined, not dispatched through a trait object);
//! - [`ForceTerm::add_blocks`]: the term's linearised stiffness and damping, as 3 × 3 blocks of
//!   implicit Euler's system matrix ([`crate::implicit`]).
//!
//! [`ForceList`] is the list a [`crate::goal::GoalSim`] steps with: gravity, the contact
//! springs, and any [`Extra`] terms, always summed in that order (so a given list gives the same
//! bits on every run). The net's springs are not in the list: they are the net's own
//! (`crate::net`), with their law in [`crate::net::spring`].
//!
//! To add a force term: write its struct and its `ForceTerm` impl (in its own module, or here
//! if small), add a variant to [`Extra`] and the compiler names the matches to extend. That is
//! all: every integrator path then sees it (`crates/deforma/tests/force_list.rs` checks a term
//! through all four).

use crate::collide::SelfCollision;
use crate::contact::Contact;
pub use crate::term::{ForceTerm, PointBlocks, Row};
use crate::wind::Wind;
use crate::Vec3s;

/// Uniform gravity (the scene's `gravity`): an acceleration, no force.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Gravity {
    /// Acceleration, units/s².
    pub acceleration: [f64; 3],
}

impl ForceTerm for Gravity {
    fn acceleration(&self) -> [f64; 3] {
        self.acceleration
    }
    fn add_forces(&self, _: &Vec3s, _: &Vec3s, _: usize, _: &mut Vec3s) -> usize {
        0
    }
    fn add_row(&self, _: &Row<'_>, _: [&mut [f64]; 3], _: &mut [f64; 3]) -> usize {
        0
    }
    /// Always: gravity is the update's acceleration, not a row force.
    fn idle_on(&self, _: [&[f64]; 3], _: [f64; 3]) -> bool {
        true
    }
    fn add_blocks(&self, _: &Vec3s, _: usize, _: f64, _: &mut PointBlocks) {}
    fn energy(&self, _: &Vec3s, _: usize) -> f64 {
        0.0
    }
    fn rates(&self, _: f64) -> (f64, f64) {
        (0.0, 0.0)
    }
    fn add_ball(&self, _: &Vec3s, _: &Vec3s, _: usize, _: &mut [f64; 3]) {}
    fn prepare(&mut self, _: &Vec3s, _: &Vec3s) {}
}

/// Springs that hold chosen particles to fixed points: `f_p = −k (x_p − t_p) − c v_p`. A soft
/// pin, a tether, the spring of a grab.
#[derive(Debug, Clone, PartialEq)]
pub struct Anchor {
    /// The anchored particles (net indices `< n`).
    pub particles: Vec<usize>,
    /// Each one's target point.
    pub targets: Vec<[f64; 3]>,
    /// Stiffness k, force per unit of distance.
    pub stiffness: f64,
    /// Damping c, force per unit of speed.
    pub damping: f64,
}

impl Anchor {
    /// The anchor's force on particle `n` (the ball) at state (x, v), if it holds it.
    fn on(&self, n: usize, x: &Vec3s, v: &Vec3s) -> [f64; 3] {
        let mut f = [0.0; 3];
        for (&p, &t) in self.particles.iter().zip(&self.targets) {
            if p == n {
                let fp = self.force([x[0][p], x[1][p], x[2][p]], [v[0][p], v[1][p], v[2][p]], t);
                for a in 0..3 {
                    f[a] += fp[a];
                }
            }
        }
        f
    }

    /// The force on a particle at `x` moving at `v` held to `t`.
    #[inline]
    pub fn force(&self, x: [f64; 3], v: [f64; 3], t: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|a| -self.stiffness * (x[a] - t[a]) - self.damping * v[a])
    }
}

impl ForceTerm for Anchor {
    fn acceleration(&self) -> [f64; 3] {
        [0.0; 3]
    }

    fn add_forces(&self, x: &Vec3s, v: &Vec3s, _n: usize, f: &mut Vec3s) -> usize {
        for (&p, &t) in self.particles.iter().zip(&self.targets) {
            let fp = self.force([x[0][p], x[1][p], x[2][p]], [v[0][p], v[1][p], v[2][p]], t);
            for a in 0..3 {
                f[a][p] += fp[a];
            }
        }
        0
    }

    fn add_row(&self, row: &Row<'_>, acc: [&mut [f64]; 3], _: &mut [f64; 3]) -> usize {
        let len = row.x[0].len();
        let [ax, ay, az] = acc;
        for (&p, &t) in self.particles.iter().zip(&self.targets) {
            if p < row.p0 || p >= row.p0 + len {
                continue;
            }
            let i = p - row.p0;
            let fp = self.force(
                [row.x[0][i], row.x[1][i], row.x[2][i]],
                [row.v[0][i], row.v[1][i], row.v[2][i]],
                t,
            );
            ax[i] += fp[0];
            ay[i] += fp[1];
            az[i] += fp[2];
        }
        0
    }

    /// Only when it anchors nothing.
    fn idle_on(&self, _: [&[f64]; 3], _: [f64; 3]) -> bool {
        self.particles.is_empty()
    }

    fn add_blocks(&self, _: &Vec3s, _: usize, h: f64, blocks: &mut PointBlocks) {
        let c = h * self.damping + h * h * self.stiffness;
        for &p in &self.particles {
            PointBlocks::add(&mut blocks.to_ground[p], [0.0; 3], c, 0.0);
        }
    }

    fn energy(&self, x: &Vec3s, _: usize) -> f64 {
        let half_k = 0.5 * self.stiffness;
        self.particles
            .iter()
            .zip(&self.targets)
            .map(|(&p, t)| half_k * (0..3).map(|a| (x[a][p] - t[a]).powi(2)).sum::<f64>())
            .sum()
    }

    /// A spring to a fixed point: `k/m` and `c/m` on the particle's row.
    fn rates(&self, m: f64) -> (f64, f64) {
        (self.stiffness / m, self.damping / m)
    }

    fn add_ball(&self, x: &Vec3s, v: &Vec3s, n: usize, ball_force: &mut [f64; 3]) {
        let f = self.on(n, x, v);
        for a in 0..3 {
            ball_force[a] += f[a];
        }
    }

    fn prepare(&mut self, _: &Vec3s, _: &Vec3s) {}
}

/// A hand on the net: a spring from a grab point (one particle, or a weighted average of a
/// few: a triangle's, barycentrically) to a target, as stiff and as damped as a spring of
/// frequency `omega` and damping ratio `zeta` on the grabbed mass, so a heavy net and a light
/// one follow alike; its pull is capped at `max_acceleration` × the grabbed mass, so a grab
/// can never blow a step up.
///
/// With g = Σ wᵢ xᵢ, M = Σ wᵢ mᵢ, k = M ω², c = 2 ζ M ω, the pull is
/// `F = −k (g − t) − c ġ`, scaled down to `|F| ≤ M a_max`, and particle i gets wᵢ F.
#[derive(Debug, Clone, PartialEq)]
pub struct Grab {
    /// The grabbed particles and their weights (summing to 1).
    pub particles: Vec<(usize, f64)>,
    /// The point the grab point is pulled to.
    pub target: [f64; 3],
    /// The grabbed mass M = Σ wᵢ mᵢ.
    pub mass: f64,
    /// Angular frequency ω of the pull, rad/s.
    pub omega: f64,
    /// Damping ratio ζ (1: critical).
    pub zeta: f64,
    /// Largest acceleration of the grab point the pull may give, units/s².
    pub max_acceleration: f64,
    /// The pull at the start of the present fused sweep ([`ForceTerm::prepare`]).
    pulled: [f64; 3],
}

impl Grab {
    /// A grab of `mass` with the defaults front ends use: ω = 40 rad/s (a 0.16 s period),
    /// critically damped, the pull capped at 2·10⁵ units/s².
    #[must_use]
    pub fn new(particles: Vec<(usize, f64)>, target: [f64; 3], mass: f64) -> Grab {
        Grab {
            particles,
            target,
            mass,
            omega: 40.0,
            zeta: 1.0,
            max_acceleration: 2e5,
            pulled: [0.0; 3],
        }
    }

    /// The pull on the grab point at state (x, v), after the cap.
    fn pull(&self, x: &Vec3s, v: &Vec3s) -> [f64; 3] {
        let (mut g, mut gv) = ([0.0; 3], [0.0; 3]);
        for &(p, w) in &self.particles {
            for a in 0..3 {
                g[a] += w * x[a][p];
                gv[a] += w * v[a][p];
            }
        }
        let (k, c) = self.gains();
        let f: [f64; 3] = std::array::from_fn(|a| -k * (g[a] - self.target[a]) - c * gv[a]);
        self.capped(f)
    }

    fn gains(&self) -> (f64, f64) {
        let m = self.mass;
        (
            m * self.omega * self.omega,
            2.0 * self.zeta * m * self.omega,
        )
    }

    fn capped(&self, f: [f64; 3]) -> [f64; 3] {
        let norm = (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt();
        let cap = self.mass * self.max_acceleration;
        if norm > cap && norm.is_finite() {
            let s = cap / norm;
            [f[0] * s, f[1] * s, f[2] * s]
        } else {
            f
        }
    }
}

impl ForceTerm for Grab {
    fn acceleration(&self) -> [f64; 3] {
        [0.0; 3]
    }

    fn add_forces(&self, x: &Vec3s, v: &Vec3s, _n: usize, f: &mut Vec3s) -> usize {
        let pull = self.pull(x, v);
        for &(p, w) in &self.particles {
            for a in 0..3 {
                f[a][p] += w * pull[a];
            }
        }
        0
    }

    /// The pull of [`ForceTerm::prepare`] (the state at the sweep's start, as the gather
    /// reads it), shared out to the grabbed particles of the row.
    fn add_row(&self, row: &Row<'_>, acc: [&mut [f64]; 3], _: &mut [f64; 3]) -> usize {
        let len = row.x[0].len();
        let [ax, ay, az] = acc;
        for &(p, w) in &self.particles {
            if p >= row.p0 && p < row.p0 + len {
                let i = p - row.p0;
                ax[i] += w * self.pulled[0];
                ay[i] += w * self.pulled[1];
                az[i] += w * self.pulled[2];
            }
        }
        0
    }

    /// Only when it holds nothing.
    fn idle_on(&self, _: [&[f64]; 3], _: [f64; 3]) -> bool {
        self.particles.is_empty()
    }

    /// `wᵢ² (h c + h² k)` on each grabbed particle's diagonal: the exact block for one
    /// particle; for a triangle the coupling between its corners is left out.
    fn add_blocks(&self, _: &Vec3s, _: usize, h: f64, blocks: &mut PointBlocks) {
        let (k, c) = self.gains();
        for &(p, w) in &self.particles {
            PointBlocks::add(
                &mut blocks.to_ground[p],
                [0.0; 3],
                w * w * (h * c + h * h * k),
                0.0,
            );
        }
    }

    fn energy(&self, x: &Vec3s, _: usize) -> f64 {
        let mut g = [0.0; 3];
        for &(p, w) in &self.particles {
            for a in 0..3 {
                g[a] += w * x[a][p];
            }
        }
        let (k, _) = self.gains();
        0.5 * k * (0..3).map(|a| (g[a] - self.target[a]).powi(2)).sum::<f64>()
    }

    /// ω² and 2ζω: the rates of a particle carrying the whole grabbed mass (the most any
    /// grabbed particle of a net of equal masses sees).
    fn rates(&self, _m: f64) -> (f64, f64) {
        (self.omega * self.omega, 2.0 * self.zeta * self.omega)
    }

    fn add_ball(&self, _: &Vec3s, _: &Vec3s, n: usize, ball_force: &mut [f64; 3]) {
        for &(p, w) in &self.particles {
            if p == n {
                for a in 0..3 {
                    ball_force[a] += w * self.pulled[a];
                }
            }
        }
    }

    fn prepare(&mut self, x: &Vec3s, v: &Vec3s) {
        self.pulled = self.pull(x, v);
    }
}

/// The terms a scene or a front end adds to a goal net beyond gravity and contact.
#[derive(Debug, Clone, PartialEq)]
pub enum Extra {
    /// Springs to fixed points.
    Anchor(Anchor),
    /// A hand on the net.
    Grab(Grab),
    /// Air blowing on the net's faces (`[wind]`, [`crate::wind`]).
    Wind(Wind),
    /// The net against itself (`net.self_collision`, [`crate::collide`]).
    SelfCollision(SelfCollision),
}

/// Calls `$body` with `$t` bound to the term inside an [`Extra`] (static dispatch: one match
/// per call, per row in the fused sweep).
macro_rules! with_extra {
    ($e:expr, $t:ident => $body:expr) => {
        match $e {
            Extra::Anchor($t) => $body,
            Extra::Grab($t) => $body,
            Extra::Wind($t) => $body,
            Extra::SelfCollision($t) => $body,
        }
    };
}

/// Every force of a goal net besides its springs: gravity, the contact springs, extras.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceList {
    /// Uniform gravity.
    pub gravity: Gravity,
    /// The ball's contact springs.
    pub contact: Contact,
    /// Further terms, summed after the contact springs in list order.
    pub extra: Vec<Extra>,
}

impl ForceList {
    /// Sets the time the time-dependent terms (the wind's gust) are evaluated at, s.
    pub fn set_time(&mut self, t: f64) {
        for e in &mut self.extra {
            if let Extra::Wind(w) = e {
                w.set_time(t);
            }
        }
    }

    /// The power the non-conservative terms (the wind) deliver at velocities `v` with the
    /// forces of the last [`ForceTerm::prepare`], Σ f · v.
    #[must_use]
    pub fn extra_power(&self, v: &Vec3s) -> f64 {
        self.extra
            .iter()
            .map(|e| match e {
                Extra::Wind(w) => w.power(v),
                _ => 0.0,
            })
            .sum()
    }

    /// The wind term, if the list has one.
    #[must_use]
    pub fn wind(&self) -> Option<&Wind> {
        self.extra.iter().find_map(|e| match e {
            Extra::Wind(w) => Some(w),
            _ => None,
        })
    }

    /// The wind term, if the list has one, to edit.
    pub fn wind_mut(&mut self) -> Option<&mut Wind> {
        self.extra.iter_mut().find_map(|e| match e {
            Extra::Wind(w) => Some(w),
            _ => None,
        })
    }

    /// The self-collision term, if the list has one.
    #[must_use]
    pub fn self_collision(&self) -> Option<&SelfCollision> {
        self.extra.iter().find_map(|e| match e {
            Extra::SelfCollision(c) => Some(c),
            _ => None,
        })
    }

    /// The self-collision term, if the list has one, to edit.
    pub fn self_collision_mut(&mut self) -> Option<&mut SelfCollision> {
        self.extra.iter_mut().find_map(|e| match e {
            Extra::SelfCollision(c) => Some(c),
            _ => None,
        })
    }
}

impl ForceTerm for ForceList {
    fn acceleration(&self) -> [f64; 3] {
        // −0 is the identity of addition, so gravity alone comes out bit-exact.
        let mut g = [-0.0f64; 3];
        let terms = std::iter::once(ForceTerm::acceleration(&self.gravity)).chain(
            self.extra
                .iter()
                .map(|t| with_extra!(t, x => x.acceleration())),
        );
        for a in terms {
            for k in 0..3 {
                g[k] += a[k];
            }
        }
        g
    }

    /// The list's forces; the count is the contact springs' (gravity and the extra terms
    /// make none: checked in debug builds).
    fn add_forces(&self, x: &Vec3s, v: &Vec3s, n: usize, f: &mut Vec3s) -> usize {
        let none = self.gravity.add_forces(x, v, n, f);
        let c = self.contact.add_forces(x, n, f);
        for t in &self.extra {
            let extra = with_extra!(t, e => e.add_forces(x, v, n, f));
            debug_assert_eq!(extra, 0, "an extra term made contact springs");
        }
        debug_assert_eq!(none, 0);
        c
    }

    #[inline(always)]
    fn add_row(&self, row: &Row<'_>, acc: [&mut [f64]; 3], ball_force: &mut [f64; 3]) -> usize {
        let [ax, ay, az] = acc;
        let none = self.gravity.add_row(row, [ax, ay, az], ball_force);
        let c = ForceTerm::add_row(&self.contact, row, [ax, ay, az], ball_force);
        for t in &self.extra {
            let extra = with_extra!(t, e => e.add_row(row, [ax, ay, az], ball_force));
            debug_assert_eq!(extra, 0, "an extra term made contact springs");
        }
        debug_assert_eq!(none, 0);
        c
    }

    /// When every term is.
    fn idle_on(&self, x: [&[f64]; 3], ball: [f64; 3]) -> bool {
        self.gravity.idle_on(x, ball)
            && self.contact.idle_on(x, ball)
            && self
                .extra
                .iter()
                .all(|t| with_extra!(t, e => e.idle_on(x, ball)))
    }

    fn add_blocks(&self, x: &Vec3s, n: usize, h: f64, blocks: &mut PointBlocks) {
        self.gravity.add_blocks(x, n, h, blocks);
        ForceTerm::add_blocks(&self.contact, x, n, h, blocks);
        for t in &self.extra {
            with_extra!(t, e => e.add_blocks(x, n, h, blocks));
        }
    }

    /// Gravity's and the extras' rates: the contact springs' bound depends on whether the ball
    /// is near and on its mass, which [`crate::goal::GoalSim::stiffness_bounds`] works out.
    fn rates(&self, m: f64) -> (f64, f64) {
        let (mut w2, mut g) = self.gravity.rates(m);
        for t in &self.extra {
            let (a, b) = with_extra!(t, e => e.rates(m));
            w2 += a;
            g += b;
        }
        (w2, g)
    }

    fn add_ball(&self, x: &Vec3s, v: &Vec3s, n: usize, ball_force: &mut [f64; 3]) {
        self.gravity.add_ball(x, v, n, ball_force);
        self.contact.add_ball(x, v, n, ball_force);
        for t in &self.extra {
            with_extra!(t, e => e.add_ball(x, v, n, ball_force));
        }
    }

    fn prepare(&mut self, x: &Vec3s, v: &Vec3s) {
        self.gravity.prepare(x, v);
        self.contact.prepare(x, v);
        for t in &mut self.extra {
            with_extra!(t, e => e.prepare(x, v));
        }
    }

    fn energy(&self, x: &Vec3s, n: usize) -> f64 {
        let mut e = self.gravity.energy(x, n) + self.contact.energy(x, n);
        for t in &self.extra {
            e += with_extra!(t, a => a.energy(x, n));
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactConfig;

    fn anchor() -> Anchor {
        Anchor {
            particles: vec![1, 4, 3],
            targets: vec![[1.0, 2.0, 3.0], [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
            stiffness: 10.0,
            damping: 2.0,
        }
    }

    /// Six particles on two rows of three; particle 5 is the ball, far away.
    fn state() -> (Vec3s, Vec3s) {
        let x = [
            vec![0.0, 2.0, 0.0, 0.0, 1.0, 1e9],
            vec![0.0, 2.0, 0.0, 0.0, -1.0, 1e9],
            vec![0.0, 3.0, 0.0, 0.0, 0.5, 1e9],
        ];
        let v = [
            vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
            vec![0.0, 0.0, 0.0, 0.0, 3.0, 0.0],
            vec![0.0, -1.0, 0.0, 0.0, 0.0, 0.0],
        ];
        (Vec3s::from_axes(x), Vec3s::from_axes(v))
    }

    #[test]
    fn an_anchor_pulls_to_its_target_and_damps_alike_on_every_path() {
        let a = anchor();
        let (x, v) = state();
        let mut f = crate::integrate::zeros3(6);
        ForceTerm::add_forces(&a, &x, &v, 5, &mut f);
        // Particle 1: −10 (x − t) − 2 v = −10 (1, 0, 0) − 2 (1, 0, −1).
        assert_eq!([f[0][1], f[1][1], f[2][1]], [-12.0, 0.0, 2.0]);
        // Particle 4: −10 (1, −1, 0.5) − 2 (0, 3, 0).
        assert_eq!([f[0][4], f[1][4], f[2][4]], [-10.0, 4.0, -5.0]);
        assert_eq!(f[0][0], 0.0);
        // Particle 3, the first of the second row, at its target's x and y: −10 (0, 0, −1).
        assert_eq!([f[0][3], f[1][3], f[2][3]], [0.0, 0.0, 10.0]);
        // Row by row (rows of 3) gives the same forces.
        let mut acc = crate::integrate::zeros3(6);
        let mut ball = [0.0; 3];
        for r in 0..2 {
            let row = Row {
                p0: 3 * r,
                x: std::array::from_fn(|c| &x[c][3 * r..3 * r + 3]),
                v: std::array::from_fn(|c| &v[c][3 * r..3 * r + 3]),
                ball: [1e9; 3],
            };
            let [ax, ay, az] = acc.split_mut();
            let c = a.add_row(
                &row,
                [
                    &mut ax[3 * r..3 * r + 3],
                    &mut ay[3 * r..3 * r + 3],
                    &mut az[3 * r..3 * r + 3],
                ],
                &mut ball,
            );
            assert_eq!(c, 0);
        }
        for c in 0..3 {
            assert_eq!(acc[c][..5], f[c][..5]);
        }
        assert_eq!(ball, [0.0; 3]);
        // Its energy and rates, and its blocks (h c + h² k on the diagonal).
        assert!((a.energy(&x, 5) - 0.5 * 10.0 * (1.0 + 2.25 + 1.0)).abs() < 1e-12);
        assert_eq!(a.rates(0.5), (20.0, 4.0));
        assert_eq!(a.acceleration(), [0.0; 3]);
        let mut b = PointBlocks::default();
        b.clear(6);
        a.add_blocks(&x, 5, 0.1, &mut b);
        assert!((b.to_ground[1][3] - (0.1 * 2.0 + 0.01 * 10.0)).abs() < 1e-15);
        assert_eq!(b.to_ground[0], [0.0; 5]);
        assert_eq!(b.to_ball[1], [0.0; 5]);
    }

    #[test]
    fn the_list_sums_its_terms_in_order() {
        let contact = Contact::new(&ContactConfig::default());
        let mut list = ForceList {
            gravity: Gravity {
                acceleration: [0.0, -9.81, 0.0],
            },
            contact,
            extra: vec![],
        };
        assert_eq!(list.acceleration(), [0.0, -9.81, 0.0]);
        assert_eq!(list.rates(0.1), (0.0, 0.0));
        let (x, v) = state();
        let mut alone = crate::integrate::zeros3(6);
        assert_eq!(list.add_forces(&x, &v, 5, &mut alone), 0);
        assert!(alone.iter().all(|a| a.iter().all(|&f| f == 0.0)));
        assert_eq!(list.energy(&x, 5), 0.0);
        let row = Row {
            p0: 0,
            x: std::array::from_fn(|c| &x[c][..3]),
            v: std::array::from_fn(|c| &v[c][..3]),
            ball: [1e9; 3],
        };
        let (mut a0, mut a1, mut a2, mut ball) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
        assert_eq!(
            list.add_row(&row, [&mut a0, &mut a1, &mut a2], &mut ball),
            0
        );
        assert_eq!((a0, a1, a2, ball), ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]));
        list.extra.push(Extra::Anchor(anchor()));
        list.extra.push(Extra::Anchor(anchor()));
        let mut f = crate::integrate::zeros3(6);
        list.add_forces(&x, &v, 5, &mut f);
        assert_eq!([f[0][1], f[1][1], f[2][1]], [-24.0, 0.0, 4.0]);
        let (w2, g) = list.rates(0.5);
        assert_eq!((w2, g), (40.0, 8.0));
        assert!((list.energy(&x, 5) - 2.0 * 0.5 * 10.0 * 4.25).abs() < 1e-12);
        let mut b = PointBlocks::default();
        b.clear(6);
        list.add_blocks(&x, 5, 0.1, &mut b);
        assert!((b.to_ground[4][3] - 2.0 * 0.3).abs() < 1e-15);
        // −0 is the identity: gravity alone comes out with its own sign bits.
        list.gravity.acceleration = [-0.0, 0.0, -0.0];
        list.extra.clear();
        let g = list.acceleration();
        assert!(g[0].is_sign_negative() && g[1].is_sign_positive() && g[2].is_sign_negative());
    }

    #[test]
    fn the_list_counts_and_sums_its_contact_springs() {
        // The ball (particle 5) 30 from particle 4 and nothing else: one contact spring,
        // compressed by 21 of its 51.
        let (mut x, v) = state();
        (x[0][4], x[1][4], x[2][4]) = (500.0, 500.0, 0.0);
        (x[0][5], x[1][5], x[2][5]) = (500.0, 500.0, 30.0);
        // An anchor far from the contact, on particle 1: it adds no contact to the count.
        let far = Anchor {
            particles: vec![1],
            targets: vec![[2.0, 2.0, 3.0]],
            stiffness: 0.0,
            damping: 0.0,
        };
        let list = ForceList {
            gravity: Gravity::default(),
            contact: Contact::new(&ContactConfig::default()),
            extra: vec![Extra::Anchor(far)],
        };
        let mut f = crate::integrate::zeros3(6);
        assert_eq!(list.add_forces(&x, &v, 5, &mut f), 1);
        assert!((f[2][4] + 500.0 * 21.0).abs() < 1e-9, "{}", f[2][4]);
        assert!(
            (f[2][5] - 500.0 * 21.0).abs() < 1e-9,
            "the reaction on the ball"
        );
        let e = 0.5 * 500.0 * 21.0 * 21.0;
        assert!((list.energy(&x, 5) - e).abs() < 1e-9);
        let row = Row {
            p0: 3,
            x: std::array::from_fn(|c| &x[c][3..5]),
            v: std::array::from_fn(|c| &v[c][3..5]),
            ball: [x[0][5], x[1][5], x[2][5]],
        };
        let (mut a0, mut a1, mut a2, mut ball) = ([0.0; 2], [0.0; 2], [0.0; 2], [0.0; 3]);
        assert_eq!(
            list.add_row(&row, [&mut a0, &mut a1, &mut a2], &mut ball),
            1
        );
        assert!((a2[1] + 500.0 * 21.0).abs() < 1e-9 && (ball[2] - 500.0 * 21.0).abs() < 1e-9);
    }

    /// `idle_on` says a term adds nothing to the net's rows only where that is so: gravity
    /// always (it is the update's acceleration); the contact springs while no particle is
    /// strictly within the activation distance (51 by default) of the ball; an anchor or a
    /// grab holding nothing; the wind never; the list when all its terms are. Where it says
    /// idle, every row's call adds nothing indeed.
    #[test]
    fn a_term_is_idle_only_where_its_rows_get_nothing() {
        let (mut x, v) = state();
        let rows = |list: &ForceList, x: &Vec3s, ball: [f64; 3]| {
            let mut acc = [[0.0; 3]; 3];
            let mut on_ball = [0.0; 3];
            let mut contacts = 0;
            // The net's particles 0..5 in rows of three and two (the ball is particle 5).
            for (p0, len) in [(0, 3), (3, 2)] {
                let row = Row {
                    p0,
                    x: std::array::from_fn(|c| &x[c][p0..p0 + len]),
                    v: std::array::from_fn(|c| &v[c][p0..p0 + len]),
                    ball,
                };
                let [a0, a1, a2] = &mut acc;
                contacts += list.add_row(
                    &row,
                    [&mut a0[..len], &mut a1[..len], &mut a2[..len]],
                    &mut on_ball,
                );
            }
            contacts == 0 && acc == [[0.0; 3]; 3] && on_ball == [0.0; 3]
        };
        let mut list = ForceList {
            gravity: Gravity {
                acceleration: [0.0, -9.81, 0.0],
            },
            contact: Contact::new(&ContactConfig::default()),
            extra: vec![],
        };
        let net = |x: &Vec3s| -> [Vec<f64>; 3] { std::array::from_fn(|c| x[c][..5].to_vec()) };
        // Particle 4 moved to (500, 500, 0), far from the others; the ball 51 from it along z
        // (not strictly within), then 50.9.
        (x[0][4], x[1][4], x[2][4]) = (500.0, 500.0, 0.0);
        for (dz, idle) in [(51.0, true), (50.9, false), (1e9, true)] {
            let ball = [500.0, 500.0, dz];
            (x[0][5], x[1][5], x[2][5]) = (ball[0], ball[1], ball[2]);
            let xs = net(&x);
            let xs = [&xs[0][..], &xs[1][..], &xs[2][..]];
            assert!(list.gravity.idle_on(xs, ball));
            assert_eq!(list.contact.idle_on(xs, ball), idle, "ball {dz} away");
            assert_eq!(list.idle_on(xs, ball), idle, "ball {dz} away");
            assert_eq!(rows(&list, &x, ball), idle, "ball {dz} away");
        }
        let far = [1e9; 3];
        let xs = net(&x);
        let xs = [&xs[0][..], &xs[1][..], &xs[2][..]];
        for (term, idle) in [
            (Extra::Anchor(anchor()), false),
            (
                Extra::Anchor(Anchor {
                    particles: vec![],
                    targets: vec![],
                    ..anchor()
                }),
                true,
            ),
            (Extra::Grab(Grab::new(vec![(4, 1.0)], [0.0; 3], 1.0)), false),
            (Extra::Grab(Grab::new(vec![], [0.0; 3], 1.0)), true),
            (
                Extra::Wind(crate::wind::Wind::new(
                    &crate::wind::WindConfig::default(),
                    3,
                    2,
                    [1.0, 1.0],
                )),
                false,
            ),
        ] {
            list.extra = vec![term];
            assert_eq!(list.idle_on(xs, far), idle, "{:?}", list.extra);
            if idle {
                assert!(rows(&list, &x, far), "{:?}", list.extra);
            }
        }
        // Self-collision: idle until its first `prepare` (which gives every particle an entry).
        let mut c = crate::collide::SelfCollision::new(2.0, 50.0, 3, 5);
        assert!(c.idle_on(xs, far));
        c.prepare(&x, &v);
        assert!(!c.idle_on(xs, far));
    }

    #[test]
    fn point_blocks_add_their_isotropic_parts_and_keep_one_direction() {
        let mut b = [0.0; 5];
        PointBlocks::add(&mut b, [0.0, 1.0, 0.0], 0.0, 2.0);
        PointBlocks::add(&mut b, [0.0; 3], 0.5, 0.0);
        PointBlocks::add(&mut b, [0.0; 3], 0.25, 0.0);
        assert_eq!(b, [0.0, 1.0, 0.0, 0.75, 2.0]);
    }
}

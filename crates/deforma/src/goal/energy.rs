//! What a goal run's state measures: energies, momentum, deflection, where the ball is.

use rayon::prelude::*;

use super::*;
use crate::par::parallel;

impl GoalSim {
    /// Kinetic energy of the net's particles.
    pub fn net_kinetic_energy(&self) -> f64 {
        let n = self.net.len();
        let v = &self.state.v;
        let m = self.net.node_mass;
        let sum = |p: usize| v[0][p] * v[0][p] + v[1][p] * v[1][p] + v[2][p] * v[2][p];
        // Fixed chunks, each summed in order, then the chunks in order: the same bits on one
        // thread or many.
        let chunk = crate::par::CHUNK;
        let part = |c: usize| (c * chunk..((c + 1) * chunk).min(n)).map(sum).sum::<f64>();
        let chunks = n.div_ceil(chunk);
        let total: f64 = if parallel(n) {
            let parts: Vec<f64> = (0..chunks).into_par_iter().map(part).collect();
            parts.iter().sum()
        } else {
            (0..chunks).map(part).sum()
        };
        0.5 * m * total
    }

    /// Kinetic energy of the ball.
    pub fn ball_kinetic_energy(&self) -> f64 {
        let v = self.ball_velocity();
        0.5 * self.ball.mass * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    }

    /// Elastic energy stored in the live springs, ½ k (l − L)².
    pub fn spring_energy(&self) -> f64 {
        let x = &self.state.x;
        let law = self.net.law();
        let mut e = 0.0;
        self.net.for_each_spring(|a, b, fam| {
            let d = [x[0][b] - x[0][a], x[1][b] - x[1][a], x[2][b] - x[2][a]];
            e += law.energy(crate::net::spring::length(d), fam.rest_length);
        });
        e
    }

    /// Elastic energy stored in the contact springs.
    pub fn contact_energy(&self) -> f64 {
        self.forces.contact.energy(&self.state.x, self.net.len())
    }

    /// Energy stored in the force list's terms (contact springs and extras; gravity's
    /// potential is counted apart, as its work).
    pub fn forces_energy(&self) -> f64 {
        self.forces.energy(&self.state.x, self.net.len())
    }

    /// Total mechanical energy: kinetic (net and ball), springs, contacts, and the potential
    /// of gravity.
    pub fn total_energy(&self) -> f64 {
        let n = self.net.len();
        let g = self.forces.gravity.acceleration;
        let mut pot = 0.0;
        for p in 0..=n {
            let m = if p == n {
                self.ball.mass
            } else if self.inv_mass[p] > 0.0 {
                self.net.node_mass
            } else {
                0.0
            };
            let x = self.state.position(p);
            pot -= m * (g[0] * x[0] + g[1] * x[1] + g[2] * x[2]);
        }
        self.net_kinetic_energy()
            + self.ball_kinetic_energy()
            + self.spring_energy()
            + self.forces_energy()
            + pot
    }

    /// Total linear momentum of net and ball.
    pub fn momentum(&self) -> [f64; 3] {
        let n = self.net.len();
        let mut p = [0.0; 3];
        for i in 0..=n {
            let m = if i == n {
                self.ball.mass
            } else {
                self.net.node_mass
            };
            for a in 0..3 {
                p[a] += m * self.state.v[a][i];
            }
        }
        p
    }

    /// The largest distance of any net particle from its rest position, now.
    pub fn deflection(&self) -> f64 {
        let n = self.net.len();
        let (x, r) = (&self.state.x, &self.rest);
        let d = |p: usize| {
            let a = x[0][p] - r[0][p];
            let b = x[1][p] - r[1][p];
            let c = x[2][p] - r[2][p];
            a * a + b * b + c * c
        };
        let m = if parallel(n) {
            (0..n).into_par_iter().map(d).reduce(|| 0.0, f64::max)
        } else {
            (0..n).map(d).fold(0.0, f64::max)
        };
        m.sqrt()
    }

    /// Where the ball is relative to the net now: see [`Outcome`] for the rule.
    pub fn outcome(&self) -> Outcome {
        Outcome::of(
            self.ball_position()[2] * self.start_side,
            self.ball_velocity()[2] * self.start_side,
            self.contacts > 0 || self.impulses > 0,
            self.touched,
        )
    }
}

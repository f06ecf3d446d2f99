//! Stability bounds of a goal net: the graph Laplacian's bound, spring degrees, stiffness and
//! damping bounds (see [`GoalSim::stiffness_bounds`]).

use rayon::prelude::*;

use super::*;
use crate::par::parallel;

/// An upper bound of the largest eigenvalue of the graph Laplacian of `net`'s springs (every
/// spring weight 1). On the infinite grid the Laplacian of the offsets `o_f = (di, dj)` acts on
/// the wave `e^{i θ·(i, j)}` as `σ(θ) = Σ_f 2 (1 − cos(θ·o_f))`; a finite grid with its
/// border pinned or free is a restriction of it (a Rayleigh quotient of the restriction is one
/// of the whole), and broken springs only lower it (L_torn ≤ L), so `max σ` bounds every
/// eigenvalue at every step. The maximum is found on a grid of θ in steps of π/180 (σ''s
/// magnitude is at most `Σ 2|o_f|²`, which bounds the grid's miss) and returned with that
/// margin. Structural: 8; structural-shear: 12 (Gershgorin says 16).
pub fn laplacian_bound(net: &Net) -> f64 {
    let offs: Vec<(f64, f64)> = net
        .families
        .iter()
        .map(|f| (f.di as f64, f.dj as f64))
        .collect();
    let curv: f64 = offs.iter().map(|(a, b)| 2.0 * (a * a + b * b)).sum();
    let steps = 180;
    let d = std::f64::consts::PI / steps as f64;
    let mut best = 0.0f64;
    for a in 0..=steps {
        for b in 0..=2 * steps {
            let (tx, ty) = (a as f64 * d, b as f64 * d - std::f64::consts::PI);
            let s: f64 = offs
                .iter()
                .map(|(di, dj)| 2.0 * (1.0 - (tx * di + ty * dj).cos()))
                .sum();
            best = best.max(s);
        }
    }
    // The grid point nearest the maximum is within d/√2 of it; there the gradient is 0, so
    // σ falls short by at most curv × (d/√2)² / 2.
    best + curv * d * d / 4.0
}

impl GoalSim {
    /// Recomputes the most and fewest live springs at a free particle.
    pub(super) fn update_degrees(&mut self) {
        let mut deg = std::mem::take(&mut self.deg);
        self.net.degrees_into(&mut deg);
        let free = deg
            .iter()
            .zip(&self.net.pinned)
            .filter(|(_, &p)| !p)
            .map(|(&d, _)| d);
        self.deg_max = free.clone().max().unwrap_or(0);
        self.deg_min = free.filter(|&d| d > 0).min().unwrap_or(0);
        self.deg = deg;
    }

    /// Bounds on the stiffness and damping at the present state (see [`StiffnessBounds`]).
    /// With λ_L ≥ λ_max of the net's graph Laplacian L ([`laplacian_bound`], or Gershgorin's
    /// 2 × the most springs at a particle if smaller): each spring's stiffness block is ≤ k I
    /// (its definite part; see [`crate::implicit`]) so `K_net ≤ k L ⊗ I`, and each damping
    /// block is ≤ kd I so `D ≤ kd L ⊗ I`; hence `ω² ≤ k λ_L / m + ω_c²` and `γ ≤ kd λ_L / m`,
    /// with ω_c² the contact springs' Gershgorin bound (`k_c/m + k_c/√(mM)` on a particle's
    /// row, `n_c (k_c/M + k_c/√(mM))` on the ball's, n_c the contacts of the last step).
    /// The contact spring counts when the ball can reach a particle within the next step: its
    /// centre is within the activation distance of the net's bounding box, grown by how far
    /// the ball and the fastest particle travel in `dt`.
    pub fn stiffness_bounds(&self) -> StiffnessBounds {
        let m = self.net.node_mass;
        let big_m = self.ball.mass;
        let (k, kd) = (self.net.stiffness, self.net.damping);
        let (lo, hi, vmax2) = self.extent();
        let c = self.ball_position();
        let vb = self.ball_velocity();
        let reach = self.forces.contact.activation_distance
            + self.dt * ((vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2]).sqrt() + vmax2.sqrt());
        let gap2: f64 = (0..3)
            .map(|a| {
                let g = (lo[a] - c[a]).max(c[a] - hi[a]).max(0.0);
                g * g
            })
            .sum();
        let near = gap2 <= reach * reach || self.contacts > 0;
        let kc = if near {
            self.forces.contact.stiffness
        } else {
            0.0
        };
        let nc = self.contacts.max(1) as f64;
        let (lam, dmin) = (
            self.lambda_l.min(2.0 * self.deg_max as f64),
            self.deg_min as f64,
        );
        let cross = kc / (m * big_m).sqrt();
        // The extra terms of the force list (none in a scene file; a front end's anchors).
        let (w2_extra, g_extra) = self.forces.rates(m);
        let omega2 = k * lam / m + (kc / m + cross).max(nc * (kc / big_m + cross)) + w2_extra;
        let gamma = kd * lam / m + g_extra;
        let min_damping_ratio =
            if kd > 0.0 && self.net.damping_mode == DampingMode::Relative && dmin > 0.0 {
                kd * dmin / (k * dmin + kc)
            } else {
                0.0
            };
        StiffnessBounds {
            omega2,
            gamma,
            min_damping_ratio,
            horizon: self.horizon,
        }
    }

    /// The net's bounding box and its particles' largest speed² (min and max are exact in
    /// any order: the same bits whatever the thread count).
    fn extent(&self) -> ([f64; 3], [f64; 3], f64) {
        let n = self.net.len();
        let (x, v) = (&self.state.x, &self.state.v);
        let part = |r: std::ops::Range<usize>| {
            let mut lo = [f64::INFINITY; 3];
            let mut hi = [f64::NEG_INFINITY; 3];
            for a in 0..3 {
                for &u in &x[a][r.clone()] {
                    lo[a] = lo[a].min(u);
                    hi[a] = hi[a].max(u);
                }
            }
            let top = r
                .map(|p| v[0][p] * v[0][p] + v[1][p] * v[1][p] + v[2][p] * v[2][p])
                .fold(0.0, f64::max);
            (lo, hi, top)
        };
        let merge = |a: ([f64; 3], [f64; 3], f64), b: ([f64; 3], [f64; 3], f64)| {
            (
                [a.0[0].min(b.0[0]), a.0[1].min(b.0[1]), a.0[2].min(b.0[2])],
                [a.1[0].max(b.1[0]), a.1[1].max(b.1[1]), a.1[2].max(b.1[2])],
                a.2.max(b.2),
            )
        };
        if parallel(n) {
            (0..n.div_ceil(MONITOR_CHUNK))
                .into_par_iter()
                .map(|c| part(c * MONITOR_CHUNK..((c + 1) * MONITOR_CHUNK).min(n)))
                .reduce(|| part(0..0), merge)
        } else {
            part(0..n)
        }
    }

    /// The estimated stability limit of the present state, computed if this step has not yet.
    pub(super) fn limit(&mut self) -> f64 {
        if self.stability_limit.is_nan() {
            self.stability_limit =
                integrate::stable_step(self.integrator, &self.stiffness_bounds());
        }
        self.stability_limit
    }
}

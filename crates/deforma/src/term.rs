//! What a force term is: [`ForceTerm`], the four ways the integrators read a force, and the
//! shapes it reads and writes them in ([`Row`] for the fused sweep, [`PointBlocks`] for
//! implicit Euler). The terms themselves and their list are in [`crate::forces`].

use crate::Vec3s;

/// One row of the net's state as the fused sweep reads it, before the row is integrated.
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    /// Index of the row's first particle.
    pub p0: usize,
    /// Positions of the row's particles, per axis.
    pub x: [&'a [f64]; 3],
    /// Velocities of the row's particles, per axis.
    pub v: [&'a [f64]; 3],
    /// The ball's centre.
    pub ball: [f64; 3],
}

/// Implicit Euler's per-particle blocks: for each particle, `[ux, uy, uz, ci, cu]` stands for
/// the 3 × 3 block `ci I + cu u uᵀ` (already multiplied by the step: `h D + h² K`, with
/// `D = −∂f/∂v` and `K = −∂f/∂x` in their definite parts).
#[derive(Debug, Clone, Default)]
pub struct PointBlocks {
    /// Blocks that join a particle to the ball's centre (a force between the two, equal and
    /// opposite: row p gets `B (w_p − w_ball)`, the ball's row the opposite sum).
    pub to_ball: Vec<[f64; 5]>,
    /// Blocks that join a particle to a fixed point (row p gets `B w_p`).
    pub to_ground: Vec<[f64; 5]>,
}

impl PointBlocks {
    /// Zeroes the blocks of `n` particles.
    pub fn clear(&mut self, n: usize) {
        for v in [&mut self.to_ball, &mut self.to_ground] {
            v.clear();
            v.resize(n, [0.0; 5]);
        }
    }

    /// Adds `ci I + cu u uᵀ` to `block`. The isotropic parts add; a block holds one direction,
    /// so a second term with a direction on the same particle is a logic error (checked in
    /// debug builds).
    #[inline]
    pub fn add(block: &mut [f64; 5], u: [f64; 3], ci: f64, cu: f64) {
        if cu != 0.0 {
            debug_assert!(block[4] == 0.0, "two directional blocks on one particle");
            block[0] = u[0];
            block[1] = u[1];
            block[2] = u[2];
            block[4] = cu;
        }
        block[3] += ci;
    }
}

/// A force on the particles of a goal system (the net's `0..n`, the ball at `n`). See the
/// module documentation for how each method is used; all are required.
pub trait ForceTerm {
    /// The uniform acceleration the term gives every free particle and the ball, units/s²
    /// (`[0, 0, 0]` for a term that is a force). Pinned particles do not feel it.
    fn acceleration(&self) -> [f64; 3];

    /// Adds the term's forces at state (x, v) to `f`: particles `0..n` and the ball at `n`
    /// (its reactions included). Returns the contact springs it made (0 for other terms).
    /// Implicit Euler evaluates it at v = 0 for its right-hand side, so a term's dependence on
    /// velocity must be linear and be given by its damping block in [`ForceTerm::add_blocks`].
    fn add_forces(&self, x: &Vec3s, v: &Vec3s, n: usize, f: &mut Vec3s) -> usize;

    /// The same forces on one row of the net, in the fused sweep: adds the force on each of
    /// the row's particles to `acc` (one entry per particle of the row) and the reactions on
    /// the ball to `ball_force`. Returns the contact springs it made.
    fn add_row(&self, row: &Row<'_>, acc: [&mut [f64]; 3], ball_force: &mut [f64; 3]) -> usize;

    /// Whether [`ForceTerm::add_row`] on every row of the net at positions `x` (all of it,
    /// particles `0..x[0].len()`), the ball at `ball`, adds nothing to any particle or to the
    /// ball, so the sweep may leave the rows' calls out: a cheap test, `false` when unsure.
    fn idle_on(&self, x: [&[f64]; 3], ball: [f64; 3]) -> bool;

    /// The term's linearised stiffness and damping at positions `x`, for a step of `h`, added
    /// to `blocks` (`h D + h² K`, see [`PointBlocks`]).
    fn add_blocks(&self, x: &Vec3s, n: usize, h: f64, blocks: &mut PointBlocks);

    /// The energy the term stores at positions `x` (a spring's elastic energy; 0 for a term
    /// that only does work, such as gravity, whose work the divergence watch counts apart).
    fn energy(&self, x: &Vec3s, n: usize) -> f64;

    /// Upper bounds of the stiffness and damping rates `(ω², γ)` the term adds at one free
    /// particle of mass `m` (its Gershgorin row: see [`crate::integrate::StiffnessBounds`]),
    /// 1/s² and 1/s, so `sim.substeps = "auto"` and the stability limit account for it.
    fn rates(&self, m: f64) -> (f64, f64);

    /// The term's force on the ball (particle `n`) at state (x, v) for the fused sweep, which
    /// sweeps the net's rows only, added to `ball_force` (a term's reactions to row forces go
    /// through [`ForceTerm::add_row`]'s `ball_force`; this is for a force on the ball itself,
    /// such as a hand holding it). Called with the state at the sweep's start.
    fn add_ball(&self, x: &Vec3s, v: &Vec3s, n: usize, ball_force: &mut [f64; 3]);

    /// Called with the state at the start of each fused sweep, before any row: a term whose
    /// force on a particle depends on particles of other rows (which the in-place sweep has
    /// overwritten by then) computes what it needs here. Most terms do nothing.
    fn prepare(&mut self, x: &Vec3s, v: &Vec3s);
}

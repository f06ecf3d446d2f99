//! Linearised backward Euler (Baraff & Witkin 1998, "Large Steps in Cloth Simulation") for a
//! net and the ball, solved matrix-free by preconditioned conjugate gradients.
//!
//! # The step
//! With `f(x, v)` the forces, `K = ∂f/∂x`, `D = ∂f/∂v`, one step of `h` solves
//!
//! ```text
//! (M − h D − h² K) Δv = h (f0 + h K v0),    v1 = v0 + Δv,    x1 = x0 + h v1.
//! ```
//!
//! Because every damping force here is linear in the velocities (`f_d = D v`, relative and
//! axial alike), the same system reads `A v1 = M v0 + h (f0 − D v0)`, with `f0 − D v0` the
//! forces without damping (elastic springs, contact springs, gravity). We solve that form for
//! `v1`, starting CG from `v0`; its first residual is Baraff–Witkin's right-hand side, and CG
//! stops when the residual falls below `tolerance` × that first residual.
//!
//! # The Jacobians
//! A net spring a→b (d = x_b − x_a, l = |d|, u = d/l, rest L, stiffness k) gives
//! `∂f_a/∂x_b = k (u uᵀ + (1 − L/l)(I − u uᵀ))`. When the spring is compressed (l < L) the
//! transverse term is negative, `K` becomes indefinite and CG can fail; like Baraff and Witkin
//! (and Choi & Ko 2002) we keep its **definite part**: `(1 − L/l)` is clamped at 0. The
//! damping gives `∂f_a/∂v_b = kd I` (relative) or `kd u uᵀ` (axial); for axial damping the
//! position derivative of `kd ((v_b − v_a)·u) u` is not symmetric and is left out, as Baraff
//! and Witkin do. Each spring thus adds the 3×3 block `B = h kd P + h² k S` (P = I or u uᵀ,
//! S the clamped stiffness block) to A as `B (p_a − p_b)` in row a and `B (p_b − p_a)` in row
//! b, and A = M + Σ B is symmetric positive definite on the free particles.
//!
//! # Contact: implicit, ball included
//! The contact springs are stiff (k_c 500 on a 0.1 mass: as stiff as five net springs) and
//! they are what moves the ball, so they are **in the implicit system**, the ball's centre a
//! degree of freedom coupled to every particle it touches. A push-only contact spring with
//! d = x_p − c, l < rest r: `f_p = k_c (r − l) u`, `∂f_p/∂x_p = −k_c (u uᵀ + (1 − r/l)(I − u
//! uᵀ))`; while it acts l < r, so `(1 − r/l) < 0` is always the indefinite term and its
//! definite part is `k_c u uᵀ` (block `h² k_c u uᵀ`). Treating contact explicitly would
//! keep momentum too, but would leave the step bound by the contact's explicit limit, which
//! is what an implicit integrator is for removing.
//!
//! # Momentum
//! Every block enters as `B (p_a − p_b)` and its opposite, so the columns of `A − M` sum to
//! zero and `Σ_i (A w)_i = Σ_i m_i w_i` for any w. Summing the system's rows, the momentum
//! change is `h Σ (internal forces) = 0` up to the sum of CG's final residual: without pins,
//! momentum is kept to `tolerance` (pinned particles have their rows and columns removed — the
//! Baraff–Witkin filter with everything constrained — and exert the net's external force).
//!
//! # Cost and determinism
//! Each spring's length is computed once a step, in the assembly of its block, which also
//! keeps its tension `e = k (l − L)`: the right-hand side's spring forces `±e u` are summed
//! from the blocks in the same pass as the preconditioner, not by a second force evaluation.
//! The product `A p` gathers per particle (each row reads its own springs, no scatter), rows in
//! parallel for large nets; dot products sum fixed chunks in a fixed order. The result is the
//! same bits whatever the thread count. All buffers are kept between steps: a step allocates
//! nothing once the first one has run.

use rayon::prelude::*;

use crate::forces::{ForceList, ForceTerm, PointBlocks};
use crate::integrate::{zeros3, State};
use crate::net::Net;
use crate::par::{chunks6, par_chunks6, parallel, CHUNK};
use crate::Vec3s;

/// What the implicit integrator needs of the system it steps.
#[derive(Debug, Clone, Copy)]
pub struct ImplicitSystem<'a> {
    /// The net (particles `0..net.len()`).
    pub net: &'a Net,
    /// Every force besides the net's springs (gravity, the contact springs between the net and
    /// the ball, particle `net.len()`, and extras): their forces and their blocks.
    pub forces: &'a ForceList,
    /// Inverse masses, net then ball; 0 marks a pinned particle.
    pub inv_mass: &'a [f64],
    /// CG stops when the residual is below this fraction of the first one.
    pub tolerance: f64,
    /// CG iteration cap.
    pub max_iterations: u32,
}

/// What one implicit step did.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CgReport {
    /// CG iterations taken.
    pub iterations: u32,
    /// Final residual over the first one (0 when the first one was 0).
    pub relative_residual: f64,
    /// Whether the residual reached the tolerance within the cap.
    pub converged: bool,
    /// Contact springs active at the step's start.
    pub contacts: usize,
}

/// Buffers of the implicit integrator, kept between steps.
#[derive(Debug, Clone, Default)]
pub struct ImplicitEuler {
    /// Per spring family, the five components `[ux, uy, uz, cI, cU]` of the block
    /// `cI I + cU u uᵀ` and the spring's elastic tension `e` (its force on the source end is
    /// `e u`), each an array over source particles (zero for dead or off-grid springs), so
    /// that `apply`'s row loops read them contiguously.
    blocks: Vec<[Vec<f64>; 6]>,
    /// Per particle, the force list's blocks (see [`PointBlocks`]): to the ball (the contact
    /// springs) and to fixed points.
    points: PointBlocks,
    /// The net's particles with a non-zero point block (`points`), ascending: the few that
    /// `apply` visits for them.
    active: Vec<usize>,
    /// Mass of each particle (0 for pinned ones), the ball last.
    mass: Vec<f64>,
    /// Jacobi preconditioner: the inverse diagonal of A (0 on pinned particles).
    inv_diag: Vec3s,
    /// Right-hand side, residual, preconditioned residual, search direction, A·direction.
    b: Vec3s,
    r: Vec3s,
    z: Vec3s,
    p: Vec3s,
    q: Vec3s,
    /// Zero velocities (to get elastic forces only from the net's force kernel).
    zero: Vec3s,
    /// Partial sums of the reductions.
    partials: Vec<f64>,
    /// The ball row's partial sums.
    ball_partials: Vec<[f64; 3]>,
    /// Partial sums of the CG update's two reductions (r·r, r·z).
    partials2: Vec<[f64; 2]>,
}

impl ImplicitEuler {
    /// Buffers for `n` particles (the net's and the ball).
    pub fn new(n: usize) -> ImplicitEuler {
        let mut s = ImplicitEuler::default();
        s.resize(n);
        s
    }

    fn resize(&mut self, n: usize) {
        if self.mass.len() == n {
            return;
        }
        self.mass = vec![0.0; n];
        self.points.clear(n);
        for v in [
            &mut self.inv_diag,
            &mut self.b,
            &mut self.r,
            &mut self.z,
            &mut self.p,
            &mut self.q,
            &mut self.zero,
        ] {
            *v = zeros3(n);
        }
        let chunks = n.div_ceil(CHUNK).max(1);
        self.partials = vec![0.0; chunks];
        self.ball_partials = vec![[0.0; 3]; chunks];
    }

    /// One linearised backward-Euler step of `h` on `s` (net particles then the ball).
    pub fn step(&mut self, sys: &ImplicitSystem, s: &mut State, h: f64) -> CgReport {
        let n = sys.net.len();
        debug_assert_eq!(s.len(), n + 1);
        // The blocks, the preconditioner, and in b the springs' elastic forces.
        self.prepare(sys, &s.x, h);

        // b = M v0 + h (elastic + contact + gravity forces).
        // The contact springs that exist (within the activation distance), counted as the
        // explicit paths count them: a stretched one, which pushes nothing, counts too.
        let contacts = sys.forces.add_forces(&s.x, &self.zero, n, &mut self.b);
        let mass = &self.mass;
        let gravity = sys.forces.acceleration();
        for (axis, arr) in self.b.iter_mut().enumerate() {
            let g = gravity[axis];
            let v0 = &s.v[axis];
            for (i, bi) in arr.iter_mut().enumerate() {
                let m = mass[i];
                *bi = if m > 0.0 {
                    m * v0[i] + h * (*bi + m * g)
                } else {
                    0.0
                };
            }
        }

        // CG on A v1 = b from v1 = v0 (kept in s.v; pinned entries are 0 and stay 0).
        self.apply(sys, &s.v);
        sub_into(&mut self.r, &self.b, &self.q);
        let r0 = dot(&self.r, &self.r, &mut self.partials).sqrt();
        let mut report = CgReport {
            iterations: 0,
            relative_residual: 0.0,
            converged: true,
            contacts,
        };
        if r0 > 0.0 && r0.is_finite() {
            precondition(&mut self.z, &self.inv_diag, &self.r);
            copy3(&mut self.p, &self.z);
            let mut rz = dot(&self.r, &self.z, &mut self.partials);
            let mut rnorm = r0;
            report.converged = false;
            while report.iterations < sys.max_iterations {
                report.iterations += 1;
                let p = std::mem::take(&mut self.p);
                self.apply(sys, &p);
                self.p = p;
                let pq = dot(&self.p, &self.q, &mut self.partials);
                if pq.is_nan() || pq <= 0.0 {
                    break; // not positive: the system lost definiteness (non-finite state)
                }
                let alpha = rz / pq;
                // v += α p, r −= α q, |r|², z = D⁻¹ r and r·z in one pass.
                let (rr, rz_new) = cg_update(
                    [&mut s.v, &mut self.r, &mut self.z],
                    [&self.p, &self.q, &self.inv_diag],
                    alpha,
                    &mut self.partials2,
                );
                rnorm = rr.sqrt();
                if rnorm <= sys.tolerance * r0 {
                    report.converged = true;
                    break;
                }
                let beta = rz_new / rz;
                rz = rz_new;
                xpby3(&mut self.p, &self.z, beta);
            }
            report.relative_residual = rnorm / r0;
        }
        // x1 = x0 + h v1.
        crate::integrate::axpy(&mut s.x, h, &s.v);
        report
    }

    /// The buffers sized for the net and the ball, the masses, and the system's blocks,
    /// preconditioner and spring forces at positions `x` ([`ImplicitEuler::assemble`]).
    fn prepare(&mut self, sys: &ImplicitSystem, x: &Vec3s, h: f64) {
        let n = sys.net.len();
        self.resize(n + 1);
        if self.blocks.len() != sys.net.families.len()
            || self.blocks.first().is_some_and(|b| b[0].len() != n)
        {
            self.blocks = (0..sys.net.families.len())
                .map(|_| [(); 6].map(|_| vec![0.0; n]))
                .collect();
        }
        for (m, &w) in self.mass.iter_mut().zip(sys.inv_mass) {
            *m = if w > 0.0 { 1.0 / w } else { 0.0 };
        }
        self.assemble(sys, x, h);
    }

    /// Fills the spring and contact blocks and the preconditioner at positions `x`, and sets
    /// `b` to the springs' elastic forces there (the ball's entry 0): each particle's sum over
    /// its springs of `±e u` from the blocks, in the order of a loop over its own springs
    /// (family by family, source end first), the pass that sums the diagonal.
    fn assemble(&mut self, sys: &ImplicitSystem, x: &Vec3s, h: f64) {
        let net = sys.net;
        let (nx, ny) = (net.nx, net.ny);
        let n = net.len();
        let law = net.law();
        let parallel = parallel(n);
        for (fam, blocks) in net.families.iter().zip(self.blocks.iter_mut()) {
            let (di, dj, rest) = (fam.di, fam.dj, fam.rest_length);
            // Families point along +x, or up with any di ≥ 0 (net/mod.rs), so the sources with
            // a far end on the grid (the only ones alive) are columns 0..len.
            assert!(di >= 0, "a family pointing to −x");
            let len = nx.saturating_sub(di as usize);
            let row = |j: usize, mut out: [&mut [f64]; 6]| {
                let jb = j as isize + dj;
                if jb < 0 || jb >= ny as isize || len == 0 {
                    for o in out {
                        o.fill(0.0);
                    }
                    return;
                }
                for o in out.iter_mut() {
                    o[len..].fill(0.0);
                }
                // The source ends a (columns 0..len of row j) and far ends b, contiguous.
                let (a0, b0) = (j * nx, jb as usize * nx + di as usize);
                let xa: [&[f64]; 3] = std::array::from_fn(|k| &x[k][a0..a0 + len]);
                let xb: [&[f64]; 3] = std::array::from_fn(|k| &x[k][b0..b0 + len]);
                // A row without a cut spring needs no look at the alive bits.
                let intact = fam.row_intact(j);
                let [o0, o1, o2, o3, o4, o5] = out.map(|o| &mut o[..len]);
                for t in 0..len {
                    let d = [
                        xb[0][t] - xa[0][t],
                        xb[1][t] - xa[1][t],
                        xb[2][t] - xa[2][t],
                    ];
                    let mut o = law.jacobian_block(d, rest, h);
                    if !intact && !fam.is_alive(t, j) {
                        o = [0.0; 6];
                    }
                    [o0[t], o1[t], o2[t], o3[t], o4[t], o5[t]] = o;
                }
            };
            debug_assert_eq!(blocks[0].len(), nx * ny);
            let blocks = blocks.each_mut().map(|b| b.as_mut_slice());
            if parallel {
                par_chunks6(blocks, nx)
                    .enumerate()
                    .for_each(|(j, out)| row(j, out));
            } else {
                chunks6(blocks, nx)
                    .enumerate()
                    .for_each(|(j, out)| row(j, out));
            }
        }
        // The force list's blocks (the contact springs: h² k_c u uᵀ while one pushes).
        self.points.clear(n + 1);
        sys.forces.add_blocks(x, n, h, &mut self.points);
        // A block with a direction has cu ≠ 0 (`PointBlocks::add`), so a live one is one with
        // any entry set.
        let live = |b: &[f64; 5]| *b != [0.0; 5];
        self.active.clear();
        self.active.extend(
            (0..n).filter(|&a| live(&self.points.to_ball[a]) || live(&self.points.to_ground[a])),
        );
        // Jacobi preconditioner: 1 / diag(A), row by row: M, then for each family the
        // springs whose source end is in the row and those whose far end is (each particle's
        // terms in the order of a loop over its own springs, as in `apply`), then the list's
        // blocks; 0 for a pinned particle.
        let mass = &self.mass;
        let (blocks, points) = (&self.blocks, &self.points);
        let row = |j: usize, out: [&mut [f64]; 6]| {
            let [ox, oy, oz, fx, fy, fz] = out;
            let (mut o, fo) = ([ox, oy, oz], [fx, fy, fz]);
            let base = j * nx;
            let mut d: [[f64; 64]; 3] = [[0.0; 64]; 3];
            let mut f: [[f64; 64]; 3] = [[0.0; 64]; 3];
            // In pieces of 64 columns, so the sums stay in registers and L1.
            for s0 in (0..nx).step_by(64) {
                let s1 = (s0 + 64).min(nx);
                let w = s1 - s0;
                for d in d.iter_mut() {
                    d[..w].copy_from_slice(&mass[base + s0..base + s1]);
                }
                for f in f.iter_mut() {
                    f[..w].fill(0.0);
                }
                for (fam, fb) in net.families.iter().zip(blocks) {
                    // Sources in columns 0..nx − di (di ≥ 0: `assemble`), far ends di...
                    let (di, dj) = (fam.di as usize, fam.dj);
                    let springs = nx.saturating_sub(di);
                    for (end, source) in [(j as isize + dj, true), (j as isize - dj, false)] {
                        if end < 0 || end >= ny as isize {
                            continue;
                        }
                        // Columns lo..hi of this row in the piece with such a spring, and
                        // where their blocks start (the source end's): as sources, columns
                        // 0..nx − di; as far ends, di..nx (of sources di columns back).
                        let (lo, hi, src) = if source {
                            (s0, springs.min(s1), base + s0)
                        } else {
                            let lo = di.max(s0);
                            (lo, s1, end as usize * nx + lo - di)
                        };
                        if lo >= hi {
                            continue;
                        }
                        let len = hi - lo;
                        let [u0, u1, u2, ci, cu, e] =
                            std::array::from_fn(|k| &fb[k][src..src + len]);
                        for (ax, u) in [u0, u1, u2].into_iter().enumerate() {
                            let dd = &mut d[ax][lo - s0..hi - s0];
                            let ff = &mut f[ax][lo - s0..hi - s0];
                            for t in 0..len {
                                dd[t] += ci[t] + cu[t] * u[t] * u[t];
                                // e u pulls the source end toward the far end, the far end back.
                                if source {
                                    ff[t] += e[t] * u[t];
                                } else {
                                    ff[t] -= e[t] * u[t];
                                }
                            }
                        }
                    }
                }
                for i in s0..s1 {
                    let a = base + i;
                    for blk in [&points.to_ball[a], &points.to_ground[a]] {
                        for (ax, d) in d.iter_mut().enumerate() {
                            d[i - s0] += blk[3] + blk[4] * blk[ax] * blk[ax];
                        }
                    }
                }
                for (ax, o) in o.iter_mut().enumerate() {
                    for i in s0..s1 {
                        o[i] = if mass[base + i] == 0.0 {
                            0.0
                        } else {
                            1.0 / d[ax][i - s0]
                        };
                    }
                    fo[ax][s0..s1].copy_from_slice(&f[ax][..w]);
                }
            }
        };
        // Each array split at the ball: the net's rows, then the ball's entry.
        let [d0, d1, d2] = self.inv_diag.split_mut();
        let [b0, b1, b2] = self.b.split_mut();
        let [s0, s1, s2, s3, s4, s5] = [d0, d1, d2, b0, b1, b2].map(|a| a.split_at_mut(n));
        let out = [s0.0, s1.0, s2.0, s3.0, s4.0, s5.0];
        let ball_diag = [s0.1, s1.1, s2.1];
        for b in [s3.1, s4.1, s5.1] {
            b[0] = 0.0;
        }
        if parallel {
            par_chunks6(out, nx)
                .enumerate()
                .for_each(|(j, out)| row(j, out));
        } else {
            chunks6(out, nx)
                .enumerate()
                .for_each(|(j, out)| row(j, out));
        }
        // The ball's row: its mass, every contact block, and a term holding the ball itself
        // (a hand: its block to a fixed point).
        let mut dsum = [mass[n]; 3];
        for blk in points.to_ball[..n].iter().chain([&points.to_ground[n]]) {
            for (ax, d) in dsum.iter_mut().enumerate() {
                *d += blk[3] + blk[4] * blk[ax] * blk[ax];
            }
        }
        for (ax, o) in ball_diag.into_iter().enumerate() {
            o[0] = if mass[n] == 0.0 { 0.0 } else { 1.0 / dsum[ax] };
        }
    }

    /// `q = A p` (rows of pinned particles 0).
    fn apply(&mut self, sys: &ImplicitSystem, p: &Vec3s) {
        let net = sys.net;
        let (nx, ny) = (net.nx, net.ny);
        let n = net.len();
        let blocks = &self.blocks;
        let (to_ball, to_ground) = (&self.points.to_ball, &self.points.to_ground);
        let mass = &self.mass;
        let pb = [p[0][n], p[1][n], p[2][n]];
        // Row j of q: M p, then for each family the springs whose source end is in row j
        // (to row j + dj) and those whose far end is (from row j − dj), as loops over the
        // row's columns (each particle's terms in the same order as a loop over its own
        // springs: family by family, source end first), then the force list's blocks.
        let row = |j: usize, ox: &mut [f64], oy: &mut [f64], oz: &mut [f64]| {
            let o = [ox, oy, oz];
            let base = j * nx;
            for ax in 0..3 {
                for (q, (&m, &v)) in o[ax]
                    .iter_mut()
                    .zip(mass[base..base + nx].iter().zip(&p[ax][base..base + nx]))
                {
                    *q = m * v;
                }
            }
            let [ox, oy, oz] = o;
            for (fam, fb) in net.families.iter().zip(blocks) {
                // Source columns with a far end on the grid: 0..nx − di (di ≥ 0: `assemble`),
                // far ends di...
                let (di, dj) = (fam.di as usize, fam.dj);
                let len = nx.saturating_sub(di);
                if len == 0 {
                    continue;
                }
                for (end, source) in [(j as isize + dj, true), (j as isize - dj, false)] {
                    if end < 0 || end >= ny as isize {
                        continue;
                    }
                    let end = end as usize;
                    // This row's particles a (columns ca..) and the other ends q (columns
                    // cq..); the block is the source end's.
                    let (ca, cq, src) = if source {
                        (0, di, base)
                    } else {
                        (di, 0, end * nx)
                    };
                    let (a0, q0) = (base + ca, end * nx + cq);
                    let pa = [
                        &p[0][a0..a0 + len],
                        &p[1][a0..a0 + len],
                        &p[2][a0..a0 + len],
                    ];
                    let pq = [
                        &p[0][q0..q0 + len],
                        &p[1][q0..q0 + len],
                        &p[2][q0..q0 + len],
                    ];
                    let blk: [&[f64]; 5] = std::array::from_fn(|k| &fb[k][src..src + len]);
                    let out = (
                        &mut ox[ca..ca + len],
                        &mut oy[ca..ca + len],
                        &mut oz[ca..ca + len],
                    );
                    for t in 0..len {
                        let d = [
                            pa[0][t] - pq[0][t],
                            pa[1][t] - pq[1][t],
                            pa[2][t] - pq[2][t],
                        ];
                        let s =
                            blk[4][t] * (blk[0][t] * d[0] + blk[1][t] * d[1] + blk[2][t] * d[2]);
                        out.0[t] += blk[3][t] * d[0] + s * blk[0][t];
                        out.1[t] += blk[3][t] * d[1] + s * blk[1][t];
                        out.2[t] += blk[3][t] * d[2] + s * blk[2][t];
                    }
                }
            }
            // Pinned rows are 0 (the point blocks are added below, for the few that have one).
            for (t, &m) in mass[base..base + nx].iter().enumerate() {
                if m == 0.0 {
                    ox[t] = 0.0;
                    oy[t] = 0.0;
                    oz[t] = 0.0;
                }
            }
        };
        // The ball's row: its partial sums by chunk of particles, as a sum over every
        // particle would group them (a zero block adds nothing).
        let chunks = n.div_ceil(CHUNK);
        let bp = &mut self.ball_partials[..chunks];
        bp.fill([0.0; 3]);
        for &a in &self.active {
            let d = [pb[0] - p[0][a], pb[1] - p[1][a], pb[2] - p[2][a]];
            block(&mut bp[a / CHUNK], &to_ball[a], d);
        }
        let parallel = parallel(n);
        let mut ball = [mass[n] * pb[0], mass[n] * pb[1], mass[n] * pb[2]];
        for part in bp.iter() {
            for ax in 0..3 {
                ball[ax] += part[ax];
            }
        }
        block(&mut ball, &to_ground[n], pb);
        let [ox, oy, oz] = self.q.split_mut();
        let (ax_, ay_, az_) = (&mut ox[..n], &mut oy[..n], &mut oz[..n]);
        if parallel {
            ax_.par_chunks_mut(nx)
                .zip(ay_.par_chunks_mut(nx))
                .zip(az_.par_chunks_mut(nx))
                .enumerate()
                .for_each(|(j, ((x, y), z))| row(j, x, y, z));
        } else {
            for (j, ((x, y), z)) in ax_
                .chunks_mut(nx)
                .zip(ay_.chunks_mut(nx))
                .zip(az_.chunks_mut(nx))
                .enumerate()
            {
                row(j, x, y, z);
            }
        }
        for &a in &self.active {
            if mass[a] == 0.0 {
                continue;
            }
            let pa = [p[0][a], p[1][a], p[2][a]];
            let mut acc = [ox[a], oy[a], oz[a]];
            block(
                &mut acc,
                &to_ball[a],
                [pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2]],
            );
            block(&mut acc, &to_ground[a], pa);
            ox[a] = acc[0];
            oy[a] = acc[1];
            oz[a] = acc[2];
        }
        // A fixed ball's row is 0, as a pinned particle's is: its velocity is not solved for
        // (its b and its preconditioner entry are 0), so its row must not enter the residual.
        if mass[n] == 0.0 {
            ball = [0.0; 3];
        }
        ox[n] = ball[0];
        oy[n] = ball[1];
        oz[n] = ball[2];
    }
}

/// Adds `(ci I + cu u uᵀ) d` of a [`PointBlocks`] block `[ux, uy, uz, ci, cu]` to `acc`.
#[inline(always)]
fn block(acc: &mut [f64; 3], b: &[f64; 5], d: [f64; 3]) {
    if b[4] != 0.0 {
        let s = b[4] * (b[0] * d[0] + b[1] * d[1] + b[2] * d[2]);
        acc[0] += s * b[0];
        acc[1] += s * b[1];
        acc[2] += s * b[2];
    }
    if b[3] != 0.0 {
        acc[0] += b[3] * d[0];
        acc[1] += b[3] * d[1];
        acc[2] += b[3] * d[2];
    }
}

/// Dot product of two vectors, summed in fixed chunks in a fixed order.
fn dot(u: &Vec3s, w: &Vec3s, partials: &mut [f64]) -> f64 {
    let len = u[0].len();
    let chunks = len.div_ceil(CHUNK);
    let part = |c: usize| -> f64 {
        let r = c * CHUNK..((c + 1) * CHUNK).min(len);
        let mut s = 0.0;
        for ax in 0..3 {
            s += u[ax][r.clone()]
                .iter()
                .zip(&w[ax][r.clone()])
                .map(|(x, y)| x * y)
                .sum::<f64>();
        }
        s
    };
    if parallel(len) {
        partials[..chunks]
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, o)| *o = part(c));
    } else {
        partials[..chunks]
            .iter_mut()
            .enumerate()
            .for_each(|(c, o)| *o = part(c));
    }
    partials[..chunks].iter().sum()
}

/// One pass of a CG iteration after the product: `v += α p`, `r −= α q`, `z = D⁻¹ r` (with
/// `[v, r, z]` and `[p, q, D⁻¹]`), returning `(r·r, r·z)` of the new r. The same arithmetic and
/// the same chunked sums as the separate passes (`axpy`, `dot`, `precondition`), so the same
/// bits, with each chunk of the vectors in cache for all of it and one parallel dispatch
/// instead of eleven. z and r·z are made on the last iteration too (nothing reads them).
fn cg_update(
    out: [&mut Vec3s; 3],
    inp: [&Vec3s; 3],
    alpha: f64,
    partials: &mut Vec<[f64; 2]>,
) -> (f64, f64) {
    let [v, r, z] = out;
    let [p, q, d] = inp;
    let len = v[0].len();
    let chunks = len.div_ceil(CHUNK);
    partials.resize(chunks, [0.0; 2]);
    let [v0, v1, v2] = v.split_mut();
    let [r0, r1, r2] = r.split_mut();
    let [z0, z1, z2] = z.split_mut();
    type Chunk<'a> = ((&'a mut [f64], &'a mut [f64]), &'a mut [f64]);
    let part = |c: usize, axes: [Chunk; 3]| -> [f64; 2] {
        let base = c * CHUNK;
        let (mut rr, mut rz) = (0.0, 0.0);
        for (ax, ((v, r), z)) in axes.into_iter().enumerate() {
            let span = base..base + v.len();
            let (p, q, d) = (&p[ax][span.clone()], &q[ax][span.clone()], &d[ax][span]);
            v.iter_mut().zip(p).for_each(|(y, x)| *y += alpha * x);
            r.iter_mut().zip(q).for_each(|(y, x)| *y += -alpha * x);
            rr += r.iter().map(|x| x * x).sum::<f64>();
            z.iter_mut()
                .zip(d)
                .zip(r.iter())
                .for_each(|((z, d), r)| *z = d * r);
            rz += r.iter().zip(z.iter()).map(|(x, y)| x * y).sum::<f64>();
        }
        [rr, rz]
    };
    if parallel(len) {
        partials
            .par_iter_mut()
            .zip(
                v0.par_chunks_mut(CHUNK)
                    .zip(r0.par_chunks_mut(CHUNK))
                    .zip(z0.par_chunks_mut(CHUNK)),
            )
            .zip(
                v1.par_chunks_mut(CHUNK)
                    .zip(r1.par_chunks_mut(CHUNK))
                    .zip(z1.par_chunks_mut(CHUNK)),
            )
            .zip(
                v2.par_chunks_mut(CHUNK)
                    .zip(r2.par_chunks_mut(CHUNK))
                    .zip(z2.par_chunks_mut(CHUNK)),
            )
            .enumerate()
            .for_each(|(c, (((o, a0), a1), a2))| *o = part(c, [a0, a1, a2]));
    } else {
        for (c, (((o, a0), a1), a2)) in partials
            .iter_mut()
            .zip(
                v0.chunks_mut(CHUNK)
                    .zip(r0.chunks_mut(CHUNK))
                    .zip(z0.chunks_mut(CHUNK)),
            )
            .zip(
                v1.chunks_mut(CHUNK)
                    .zip(r1.chunks_mut(CHUNK))
                    .zip(z1.chunks_mut(CHUNK)),
            )
            .zip(
                v2.chunks_mut(CHUNK)
                    .zip(r2.chunks_mut(CHUNK))
                    .zip(z2.chunks_mut(CHUNK)),
            )
            .enumerate()
        {
            *o = part(c, [a0, a1, a2]);
        }
    }
    (
        partials.iter().map(|p| p[0]).sum(),
        partials.iter().map(|p| p[1]).sum(),
    )
}

/// Element-wise kernels on [`Vec3s`]; each entry is independent, so splitting is free.
fn zip_map(out: &mut Vec3s, f: impl Fn(usize, usize, &mut f64) + Sync) {
    let n = out[0].len();
    if parallel(n) {
        for (ax, o) in out.iter_mut().enumerate() {
            o.par_chunks_mut(CHUNK).enumerate().for_each(|(c, oc)| {
                oc.iter_mut()
                    .enumerate()
                    .for_each(|(t, v)| f(ax, c * CHUNK + t, v))
            });
        }
    } else {
        for (ax, o) in out.iter_mut().enumerate() {
            o.iter_mut().enumerate().for_each(|(i, v)| f(ax, i, v));
        }
    }
}

fn sub_into(out: &mut Vec3s, a: &Vec3s, b: &Vec3s) {
    zip_map(out, |ax, i, o| *o = a[ax][i] - b[ax][i]);
}

fn precondition(out: &mut Vec3s, inv_diag: &Vec3s, r: &Vec3s) {
    zip_map(out, |ax, i, o| *o = inv_diag[ax][i] * r[ax][i]);
}

fn copy3(out: &mut Vec3s, a: &Vec3s) {
    for (o, s) in out.iter_mut().zip(a) {
        o.copy_from_slice(s);
    }
}

/// `p = z + beta p`.
fn xpby3(p: &mut Vec3s, z: &Vec3s, beta: f64) {
    zip_map(p, |ax, i, o| *o = z[ax][i] + beta * *o);
}

#[cfg(test)]
#[path = "implicit_tests.rs"]
mod tests;

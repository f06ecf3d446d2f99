//! The fused symplectic-Euler step of a grid net: spring and damping forces, contact springs,
//! gravity, integration, the tension check for tearing and the finite check, in one sweep over
//! the rows, with each spring evaluated once.
//!
//! Rows are cut into bands of a fixed height (not a function of the thread count). A band
//! sweeps its rows upward; the springs of source row r (normalised so they point to rows
//! r, r+1, r+2) add to three rolling force rows, and row r is integrated as soon as its last
//! spring is in. A band first re-evaluates the springs of the two rows below it that reach into
//! it (its halo), in the same order as the band below does, so every particle's force is the
//! same sum in the same order whatever the band cut: the result is bit-identical for any thread
//! count, and equal to a single-band sweep.
//!
//! The step works in place: a row is overwritten as soon as it is integrated (no spring still
//! to come reads it), so each state line is read once and written back while it is in cache,
//! with no second buffer to fetch lines of (half the memory traffic of a ping-pong step). The
//! only rows a band reads but does not own, the two below it and the two above, are copied
//! into the band's ghost rows before any band starts writing.

use rayon::prelude::*;

use super::kernel::{Both, SpringRow, Tgt};
use super::lanes::Lanes;
use super::real::{Real, RowBuf};
use super::sweep::{FusedReport, Up};
use super::update::{update_row, WriteBack};
use super::Net;
use crate::net::DampingMode;
use crate::par::{chunks6, par_chunks6, parallel};
use crate::term::ForceTerm;
use crate::Vec3s;

/// One band's work: its index, its scratch, its ghost rows, and its rows of the six state arrays
/// and of the write-back.
type BandJob<'a, R> = (
    (
        usize,
        ((&'a mut Band<R>, &'a [Vec<R>; 6]), &'a mut [[f64; 7]]),
    ),
    ([&'a mut [R]; 6], WriteBack<'a>),
);

#[derive(Debug, Clone, Default)]
struct Band<R> {
    acc: [Vec3s<R>; 3],
    /// Forces on the far ends of the current row's in-row springs.
    h: Vec3s<R>,
    mask: Vec<R>,
    /// The row in f64 for the force list, in a precision other than f64.
    buf: RowBuf,
    contacts: usize,
    over: Vec<(usize, usize)>,
    bad: bool,
}

/// Scratch of the fused step in the float type `R` (`sim.precision`), kept between steps so a
/// step allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct FusedScratch<R = f64> {
    nx: usize,
    band_rows: usize,
    fixed: bool,
    /// The flat sweep's buffers (a small net: [`super::flat`]).
    pub(super) flat: super::flat::FlatScratch<R>,
    bands: Vec<Band<R>>,
    /// Per row: Σ|v|² and Σx (x, y, z) of its new state, and the contact force on the ball
    /// (x, y, z), summed in column order.
    pub(super) row_sums: Vec<[f64; 7]>,
    /// Per band, the old state (x0, x1, x2, v0, v1, v2) of rows b0 − 2, b0 − 1, b1, b1 + 1.
    ghosts: Vec<[Vec<R>; 6]>,
    pub(super) ups: Vec<Up>,
}

impl<R: Real> FusedScratch<R> {
    /// Scratch with a fixed band height, for tests: the result must not depend on it. It takes
    /// the banded sweep whatever the net's size (the default takes the flat one for a small net).
    pub fn with_band_rows(rows: usize) -> FusedScratch<R> {
        FusedScratch {
            band_rows: rows.max(1),
            fixed: true,
            ..FusedScratch::default()
        }
    }

    fn fit(&mut self, nx: usize, ny: usize, threads: usize) {
        let band_rows = if self.fixed {
            self.band_rows.min(ny)
        } else {
            band_rows_for(nx, ny, threads)
        };
        if self.row_sums.len() != ny {
            self.row_sums = vec![[0.0; 7]; ny];
        }
        if self.nx == nx
            && self.band_rows == band_rows
            && self.bands.len() == ny.div_ceil(band_rows)
        {
            return;
        }
        let row = || Vec3s::zeroed(nx);
        self.nx = nx;
        self.band_rows = band_rows;
        self.bands = (0..ny.div_ceil(band_rows))
            .map(|_| Band {
                acc: [row(), row(), row()],
                h: row(),
                mask: vec![R::ZERO; nx],
                contacts: 0,
                over: Vec::new(),
                bad: false,
                buf: RowBuf::default(),
            })
            .collect();
        self.ghosts = (0..self.bands.len())
            .map(|_| std::array::from_fn(|_| vec![R::ZERO; 4 * nx]))
            .collect();
    }
}

/// The rows of a band of the sweep, for an nx × ny net and `threads` threads: the whole net on
/// one thread or below [`parallel`]'s threshold. Each band re-evaluates the springs of the 2
/// rows below it and copies 4 ghost rows, so few tall bands waste least: up to 4 per thread
/// (so a core that runs slower can hand bands over), each at least 32 rows tall where the grid
/// allows. The cut changes no result (every particle's force is summed in the same order
/// whatever the cut, and the sums are kept per row: `fused_tests` checks every cut), so this
/// decides only the speed.
fn band_rows_for(nx: usize, ny: usize, threads: usize) -> usize {
    if threads > 1 && parallel(nx * ny) {
        let per_thread = (ny / (32 * threads)).clamp(1, 4);
        ny.div_ceil(per_thread * threads).max(4).min(ny)
    } else {
        ny
    }
}

/// The fewest particles for which the f32 sweep's write-back into the f64 state streams past
/// the caches: 2¹⁸ (an f64 state of 12.6 MB and an f32 copy of 6.3 MB, most of a 32 MB L3
/// shared with everything else). Measured (`deforma bench --set sim.precision=f32`, same-minute
/// A/B on a 2-core AMD EPYC, Zen 5): streaming is faster at 724 × 724 and 1000 × 1000 (the f64
/// state is written and never read by the step, so reading each line before writing it is
/// wasted traffic), even at 512 × 512, and slower at 100 × 100 and 316 × 316, where the state
/// stays in cache; the threshold sits between those.
const STREAM_BACK: usize = 1 << 18;

/// Whether the write-back of a net of `n` particles, if it has one (`back`), streams (see
/// [`STREAM_BACK`]).
fn streams_back(back: bool, n: usize) -> bool {
    back && n >= STREAM_BACK
}

impl Net {
    /// The families pointing upward, into `out` (kept between steps: no allocation).
    fn up_families(&self, out: &mut Vec<Up>) {
        out.clear();
        out.extend(self.families.iter().enumerate().map(|(fam, f)| {
            if f.dj < 0 {
                Up {
                    fam,
                    di: -f.di,
                    dj: (-f.dj) as usize,
                    rest: f.rest_length,
                    bit_at_target: true,
                }
            } else {
                Up {
                    fam,
                    di: f.di,
                    dj: f.dj as usize,
                    rest: f.rest_length,
                    bit_at_target: false,
                }
            }
        }));
    }

    /// One symplectic-Euler step of the net's particles `0..len()`, in place:
    /// v ← v + dt (F/m + g), x ← x + dt v (the new v), with F the springs' forces plus the
    /// force list's (`terms`, row by row: [`ForceTerm::add_row`]) from the state at the start
    /// of the step, and g the list's uniform acceleration. Entries of `x` and `v` past `len()`
    /// (the ball's) are left alone: the ball, centred at `ball`, gets its reactions in
    /// [`FusedReport::ball_force`] and its update is the caller's. `inv_mass` is 0 for pinned
    /// particles. Generic over the terms, so their row pass is inlined into the sweep.
    #[allow(clippy::too_many_arguments)]
    pub fn fused_symplectic_step<T: ForceTerm + Sync>(
        &self,
        x: &mut Vec3s,
        v: &mut Vec3s,
        inv_mass: &[f64],
        terms: &T,
        ball: [f64; 3],
        dt: f64,
        scratch: &mut FusedScratch,
    ) -> FusedReport {
        self.fused_step(x, v, inv_mass, terms, ball, dt, scratch, None)
    }

    /// [`Net::fused_symplectic_step`] in f32 (`sim.precision = "f32"`): the state, the
    /// inverse masses, the springs' forces and the update in f32, the force list's terms in
    /// f64 from the f32 state (rounded once as they are added), the tension check and the
    /// report's sums in f64. Bit-identical at any thread count, as in f64. With `back` (the
    /// f64 state: particles `0..len()` are written, the rest left alone), the new state is
    /// also written there, exactly, from each row while it is in cache.
    #[allow(clippy::too_many_arguments)]
    pub fn fused_symplectic_step_f32<T: ForceTerm + Sync>(
        &self,
        x: &mut Vec3s<f32>,
        v: &mut Vec3s<f32>,
        inv_mass: &[f32],
        terms: &T,
        ball: [f64; 3],
        dt: f64,
        scratch: &mut FusedScratch<f32>,
        back: Option<(&mut Vec3s, &mut Vec3s)>,
    ) -> FusedReport {
        self.fused_step(x, v, inv_mass, terms, ball, dt, scratch, back)
    }

    /// The fused step in the float type `R`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn fused_step<R: Lanes, T: ForceTerm + Sync>(
        &self,
        x: &mut Vec3s<R>,
        v: &mut Vec3s<R>,
        inv_mass: &[R],
        terms: &T,
        ball: [f64; 3],
        dt: f64,
        scratch: &mut FusedScratch<R>,
        back: Option<(&mut Vec3s, &mut Vec3s)>,
    ) -> FusedReport {
        let gravity = terms.acceleration().map(R::of);
        let dt_r = R::of(dt);
        let (nx, ny) = (self.nx, self.ny);
        let n = nx * ny;
        // The write-back's six arrays, the net's particles only.
        let back: WriteBack = back.map(|(bx, bv)| {
            let [a, b, c] = bx.split_mut();
            let [d, e, f] = bv.split_mut();
            [a, b, c, d, e, f].map(|s| &mut s[..n])
        });
        // From the net every step (a few families): a scratch may serve another net next.
        self.up_families(&mut scratch.ups);
        if !scratch.fixed && super::flat::fits(nx, ny) {
            if scratch.row_sums.len() != ny {
                scratch.row_sums = vec![[0.0; 7]; ny];
            }
            return self.flat_step(
                x,
                v,
                inv_mass,
                terms,
                ball,
                dt,
                &scratch.ups,
                &mut scratch.flat,
                &mut scratch.row_sums,
                back,
            );
        }
        scratch.fit(nx, ny, rayon::current_num_threads());
        let band_rows = scratch.band_rows;
        let ups = std::mem::take(&mut scratch.ups);
        let chunk = band_rows * nx;
        let bands = scratch.bands.len();
        let parallel = parallel(n);
        // Phase 1: copies of the rows each band reads but does not own, before any writes
        // (none where one band holds the whole net: its ghost rows are all off the grid).
        {
            let (xs, vs) = (&*x, &*v);
            let copy = |(b, ghost): (usize, &mut [Vec<R>; 6])| {
                let b0 = b * band_rows;
                let b1 = (b0 + band_rows).min(ny);
                for (slot, r) in [
                    b0 as isize - 2,
                    b0 as isize - 1,
                    b1 as isize,
                    b1 as isize + 1,
                ]
                .into_iter()
                .enumerate()
                {
                    if r < 0 || r as usize >= ny {
                        continue;
                    }
                    let p0 = r as usize * nx;
                    for a in 0..6 {
                        let src = if a < 3 { &xs[a] } else { &vs[a - 3] };
                        ghost[a][slot * nx..(slot + 1) * nx].copy_from_slice(&src[p0..p0 + nx]);
                    }
                }
            };
            // On this thread: 4 rows a band is little, and a second parallel dispatch per step
            // (waking the pool's threads) costs more than the copy.
            scratch.ghosts.iter_mut().enumerate().for_each(copy);
        }
        // Phase 2: the sweep, each band writing only its own rows.
        let [x0, x1, x2] = x.split_mut();
        let [v0, v1, v2] = v.split_mut();
        let work = |((b, ((band, ghost), sums)), (own, back)): BandJob<R>| {
            let b0 = b * band_rows;
            let b1 = (b0 + band_rows).min(ny);
            let mut own = own;
            let rows = (b0, b1);
            self.sweep_band(
                band, ghost, sums, &ups, rows, &mut own, back, inv_mass, gravity, terms, ball, dt_r,
            );
        };
        let state = [x0, x1, x2, v0, v1, v2].map(|s| &mut s[..n]);
        if parallel {
            // Each band's rows of the write-back too, or none.
            let backs = match back {
                Some(b) => rayon::iter::Either::Left(par_chunks6(b, chunk).map(Some)),
                None => rayon::iter::Either::Right((0..bands).into_par_iter().map(|_| None)),
            };
            scratch
                .bands
                .par_iter_mut()
                .zip(scratch.ghosts.par_iter())
                .zip(scratch.row_sums.par_chunks_mut(band_rows))
                .enumerate()
                .zip(par_chunks6(state, chunk).zip(backs))
                .for_each(work);
        } else {
            let backs = back
                .map(|b| chunks6(b, chunk))
                .into_iter()
                .flatten()
                .map(Some)
                .chain(std::iter::repeat_with(|| None));
            scratch
                .bands
                .iter_mut()
                .zip(scratch.ghosts.iter())
                .zip(scratch.row_sums.chunks_mut(band_rows))
                .enumerate()
                .zip(chunks6(state, chunk).zip(backs))
                .for_each(work);
        }
        scratch.ups = ups;
        let mut rep = FusedReport::from_rows(&scratch.row_sums);
        for band in &mut scratch.bands {
            rep.contacts += band.contacts;
            rep.over_limit.append(&mut band.over);
            if band.bad {
                rep.finite = false;
            }
        }
        rep
    }

    /// Rows b0..b1 of one band; `own` holds them (x0, x1, x2, v0, v1, v2), row b0 first.
    #[allow(clippy::too_many_arguments)]
    fn sweep_band<R: Lanes, T: ForceTerm>(
        &self,
        band: &mut Band<R>,
        ghost: &[Vec<R>; 6],
        sums: &mut [[f64; 7]],
        ups: &[Up],
        (b0, b1): (usize, usize),
        own: &mut [&mut [R]; 6],
        mut back: WriteBack,
        inv_mass: &[R],
        gravity: [R; 3],
        terms: &T,
        ball: [f64; 3],
        dt: R,
    ) {
        band.contacts = 0;
        band.over.clear();
        band.bad = false;
        for slot in band.acc.iter_mut() {
            for a in slot.iter_mut() {
                a.fill(R::ZERO);
            }
        }
        let first = b0.saturating_sub(2);
        for r in first..b1 {
            let rows = Rows {
                own: [&*own[0], &*own[1], &*own[2], &*own[3], &*own[4], &*own[5]],
                ghost_rows: std::array::from_fn(|a| &ghost[a][..]),
                nx: self.nx,
                b0,
                b1,
            };
            for up in ups {
                let rt = r + up.dj;
                if rt >= self.ny || (r < b0 && (rt < b0 || rt >= b1)) {
                    continue;
                }
                self.family_row(band, up, r, rt, b0, &rows);
            }
            if r >= b0 {
                let sum = &mut sums[r - b0];
                let o0 = (r - b0) * self.nx;
                let row_back = back
                    .as_mut()
                    .map(|b| b.each_mut().map(|s| &mut s[o0..o0 + self.nx]));
                self.integrate_row(
                    band, sum, r, b0, own, row_back, inv_mass, gravity, terms, ball, dt,
                );
            }
            let slot = &mut band.acc[r % 3];
            for a in slot.iter_mut() {
                a.fill(R::ZERO);
            }
        }
    }

    /// The springs of one family from source row r to row rt: forces into the rolling rows
    /// (on the source end, and its negative on the far end), and the tension check.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn family_row<R: Lanes>(
        &self,
        band: &mut Band<R>,
        up: &Up,
        r: usize,
        rt: usize,
        b0: usize,
        rows: &Rows<R>,
    ) {
        let nx = self.nx as isize;
        let di = up.di;
        let i0 = (-di).max(0) as usize;
        let i1 = (nx - di).min(nx) as usize;
        if i0 >= i1 {
            return;
        }
        let len = i1 - i0;
        let j0 = (i0 as isize + di) as usize;
        let fam = &self.families[up.fam];
        // Alive mask: the bit of column t in the row that stores the family's springs, the
        // source row, or the upper row for families stored pointing down. Every family has
        // di ≥ 0 ([`SpringFamily::di`]), so the stored end's columns start at 0: i0 = 0 where the
        // source stores the bits, j0 = 0 where the upper end does. Only built for rows that
        // have broken springs.
        debug_assert_eq!(
            if up.bit_at_target { j0 } else { i0 },
            0,
            "a family with di < 0"
        );
        let brow = if up.bit_at_target { rt } else { r };
        let intact = !fam.row_cut[brow];
        if !intact {
            let words = &fam.alive[brow * fam.wpr..(brow + 1) * fam.wpr];
            for (c, m) in band.mask[..len].iter_mut().enumerate() {
                *m = if (words[c >> 6] >> (c & 63)) & 1 == 1 {
                    R::ONE
                } else {
                    R::ZERO
                };
            }
        }
        let (pr, qr) = (rows.row(r), rows.row(rt));
        let sp = |a: usize| &pr[a][i0..i0 + len];
        let sq = |a: usize| &qr[a][j0..j0 + len];
        let args = SpringRow {
            xp: [sp(0), sp(1), sp(2)],
            xq: [sq(0), sq(1), sq(2)],
            vp: [sp(3), sp(4), sp(5)],
            vq: [sq(3), sq(4), sq(5)],
            mask: &band.mask[..len],
            law: self.law(),
            rest: up.rest,
            limit: self.break_force,
        };
        let axial = self.damping_mode == DampingMode::Axial;
        // The source row is this band's, or a ghost row below it (whose springs the caller
        // passes only when they reach into the band). The far row is always given its forces:
        // past the band's top (rt = b1 or b1 + 1, from its last two rows) they land in the ring
        // slot of a row already done (integrated, or a ghost row) and cleared, which nothing
        // reads before the next step clears the ring.
        let src_in = r >= b0;
        let over = if rt == r {
            // Both ends in this row: the far ends' forces go to a row of their own (`h`, added
            // in at integration), so the two ends never alias and the loop vectorises.
            let [sx, sy, sz] = band.acc[r % 3].split_mut();
            let [hx, hy, hz] = band.h.split_mut();
            let src = [&mut sx[i0..i1], &mut sy[i0..i1], &mut sz[i0..i1]];
            let tgt = [
                &mut hx[j0..j0 + len],
                &mut hy[j0..j0 + len],
                &mut hz[j0..j0 + len],
            ];
            R::both(&args, intact, axial, Both(src, tgt))
        } else {
            let [s0, s1, s2] = &mut band.acc;
            let (src, tgt) = match (r % 3, rt % 3) {
                (0, 1) => (s0, s1),
                (0, 2) => (s0, s2),
                (1, 0) => (s1, s0),
                (1, 2) => (s1, s2),
                (2, 0) => (s2, s0),
                (2, 1) => (s2, s1),
                _ => unreachable!("source and target rows differ by 1 or 2"),
            };
            let [sx, sy, sz] = src.split_mut();
            let [tx, ty, tz] = tgt.split_mut();
            let src = [&mut sx[i0..i1], &mut sy[i0..i1], &mut sz[i0..i1]];
            let tgt = [
                &mut tx[j0..j0 + len],
                &mut ty[j0..j0 + len],
                &mut tz[j0..j0 + len],
            ];
            if src_in {
                R::both(&args, intact, axial, Both(src, tgt))
            } else {
                R::tgt(&args, intact, axial, Tgt(tgt))
            }
        };
        if src_in && over {
            let [xp, yp, zp] = args.xp;
            let [xq, yq, zq] = args.xq;
            let law = self.law();
            for t in 0..len {
                // Measured in f64 whatever the sweep's precision (exact from f32).
                let d = [
                    xq[t].wide() - xp[t].wide(),
                    yq[t].wide() - yp[t].wide(),
                    zq[t].wide() - zp[t].wide(),
                ];
                let l = super::spring::length(d);
                if (intact || band.mask[t] > R::ZERO) && law.tears(l, up.rest, self.break_force) {
                    band.over.push((up.fam, brow * self.nx + t));
                }
            }
        }
    }

    /// The force list's terms, gravity and the symplectic-Euler update of row r, in place.
    #[allow(clippy::too_many_arguments)]
    fn integrate_row<R: Lanes, T: ForceTerm>(
        &self,
        band: &mut Band<R>,
        sum: &mut [f64; 7],
        r: usize,
        b0: usize,
        own: &mut [&mut [R]; 6],
        back: WriteBack,
        inv_mass: &[R],
        gravity: [R; 3],
        terms: &T,
        ball: [f64; 3],
        dt: R,
    ) {
        let nx = self.nx;
        let p0 = r * nx;
        let o0 = (r - b0) * nx;
        let acc = &mut band.acc[r % 3];
        let mut ball_force = [0.0; 3];
        {
            let [ax, ay, az] = acc.split_mut();
            band.contacts += R::add_row(
                terms,
                p0,
                [
                    &own[0][o0..o0 + nx],
                    &own[1][o0..o0 + nx],
                    &own[2][o0..o0 + nx],
                ],
                [
                    &own[3][o0..o0 + nx],
                    &own[4][o0..o0 + nx],
                    &own[5][o0..o0 + nx],
                ],
                ball,
                [&mut ax[..], &mut ay[..], &mut az[..]],
                &mut ball_force,
                &mut band.buf,
            );
        }
        let w = &inv_mass[p0..p0 + nx];
        let stream = streams_back(back.is_some(), self.len());
        let (xo, vo) = own.split_at_mut(3);
        let [hx, hy, hz] = band.h.split_mut();
        let [xx, xy, xz] = xo else { unreachable!() };
        let [vx, vy, vz] = vo else { unreachable!() };
        let [v2, sx0, sx1, sx2] = update_row(
            [&acc[0][..nx], &acc[1][..nx], &acc[2][..nx]],
            [&mut hx[..nx], &mut hy[..nx], &mut hz[..nx]],
            [
                &mut xx[o0..o0 + nx],
                &mut xy[o0..o0 + nx],
                &mut xz[o0..o0 + nx],
            ],
            [
                &mut vx[o0..o0 + nx],
                &mut vy[o0..o0 + nx],
                &mut vz[o0..o0 + nx],
            ],
            w,
            gravity,
            dt,
            back,
            stream,
        );
        band.bad |= !(v2.is_finite() && sx0.is_finite() && sx1.is_finite() && sx2.is_finite());
        *sum = [
            v2,
            sx0,
            sx1,
            sx2,
            ball_force[0],
            ball_force[1],
            ball_force[2],
        ];
    }
}

/// The rows a band reads: its own (row b0 first) and its ghost rows (b0 − 2, b0 − 1, b1,
/// b1 + 1), for x0, x1, x2, v0, v1, v2.
struct Rows<'a, R> {
    own: [&'a [R]; 6],
    ghost_rows: [&'a [R]; 6],
    nx: usize,
    b0: usize,
    b1: usize,
}

impl<R> Rows<'_, R> {
    /// The six arrays of row r (b0 − 2 ≤ r < b1 + 2).
    #[inline(always)]
    fn row(&self, r: usize) -> [&[R]; 6] {
        let nx = self.nx;
        let (src, o): (&[&[R]; 6], usize) = if r < self.b0 {
            (&self.ghost_rows, (r + 2 - self.b0) * nx)
        } else if r >= self.b1 {
            (&self.ghost_rows, (2 + r - self.b1) * nx)
        } else {
            (&self.own, (r - self.b0) * nx)
        };
        std::array::from_fn(|a| &src[a][o..o + nx])
    }
}

#[cfg(test)]
#[path = "fused_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "precision_tests.rs"]
mod precision_tests;

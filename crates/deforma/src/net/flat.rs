//! The fused step of a net small enough to live in the caches ([`fits`]: the report's 20 × 20
//! nets and up to [`FLAT_LIMIT`] particles): the banded sweep's step (`fused.rs`) to the last
//! bit, with each spring family evaluated in one loop over the whole grid instead of one call
//! per row. At the report's 20-wide rows the per-row set-up of the banded sweep (slices, sinks,
//! the rolling rows) cost more than the springs themselves.
//!
//! 1. Each family's springs, from the state at the start of the step: spring t joins particle
//!    t to t + o (o = dj·nx + di, the family pointing upward), for every t in 0..n − o, into a
//!    buffer of the family's own. The loop is the one the banded sweep gives the family's rows
//!    ([`Lanes::put`]), over one row n − o long: with AVX-512 in f64 and relative damping, the
//!    AVX-512 loop for a family with no broken spring (each spring computed alike wherever it
//!    falls in the vectors); in f32 and relative damping, the f32 AVX-512 loop, masked (the
//!    portable loop's bits); else the portable loop, masked. The mask is 1 for a whole spring
//!    and 0 for a broken one or where t's column has no far end (i + di off the grid: the flat
//!    loop's wrap-around), and only where it is 1 can a spring report a tension over the limit;
//!    the wrap-around pairs' forces are then set to +0 (so a NaN or an infinity in the state
//!    reaches no particle the banded sweep keeps finite). The mask multiplies exactly, so a
//!    whole spring's force is the banded sweep's bits. A family with broken springs, where the
//!    banded sweep's rows take two loops (AVX-512 for whole rows, the masked one for torn ones:
//!    [`Lanes::rows_differ`]), is called row by row, each row with its own.
//! 2. Each particle's force is summed in the banded sweep's order: the springs of the family
//!    rows two below pulling on it (far ends, in family order), then one below, then the
//!    springs it is the source of (in family order); the in-row springs' far ends apart, added
//!    at the update (the banded sweep's `h` row). Each sum starts at +0 and is taken eight
//!    particles at a time in registers, every term read at every particle: the family buffers
//!    hold +0 before and after their springs (`pad`), and ±0 from a masked or missing spring
//!    changes no sum (a sum that starts at +0 never becomes −0).
//! 3. Where the force list adds nothing to the whole net ([`Real::idle`]: the ball far from
//!    it, no other term), each axis's sums feed the update in the same pass (`fold_update`):
//!    no sum goes through memory. Otherwise the sums are stored, the force list's row pass
//!    adds to them row by row ([`ForceTerm::add_row`]), and the update of the whole net
//!    follows ([`super::update::update`], the banded sweep's own, particle by particle). Then
//!    each row's sums ([`super::update::row_sums`]).
//! 4. The tension check, where a family's loop found a spring possibly over the limit: each
//!    spring exactly, in the banded sweep's order (row, family, column).

use super::kernel::{Put, SpringRow};
use super::lanes::Lanes;
use super::real::{Real, RowBuf};
use super::sweep::{FusedReport, Up};
use super::update::{kick, row_sums as sums_of, update, write_back, WriteBack};
use super::{DampingMode, Net};
use crate::term::ForceTerm;
use crate::Vec3s;

/// The most particles the flat sweep takes. Its buffers (per family three force arrays and
/// the validity mask, and one mask, the sums and `h`: about 250 bytes a particle with six
/// families, 1 MB at the limit) are meant to stay in the caches; measured (`deforma bench`,
/// same-minute A/B on a 2-core EPYC with 512 KB of L2 a core), 40 × 40 is 1.5× faster than
/// the banded sweep and 64 × 64 about even, in AVX2 (Zen 3) and in AVX-512 (the loop of
/// `avx512.rs`: 20 × 20 structural 3.9–4.2 → 2.1–2.2 µs, 40 × 40 9.4–9.6 → 7.2–7.3 µs,
/// 64 × 64 21.0–21.7 → 19.8–20.2 µs; structural-shear-bend 8.4 → 4.4, 20.6 → 16.4, 50.1 →
/// 45.4 µs).
pub(super) const FLAT_LIMIT: usize = 4096;

/// Whether a net of nx × ny particles takes the flat sweep: at most [`FLAT_LIMIT`] particles.
/// (Any shape `net.nodes` allows, at least 2 × 2: a family's offset o = dj·nx + di is then
/// positive.)
pub(super) fn fits(nx: usize, ny: usize) -> bool {
    nx * ny <= FLAT_LIMIT
}

/// The flat sweep's buffers in the sweep's float type, kept between steps.
#[derive(Debug, Clone, Default)]
pub(crate) struct FlatScratch<R> {
    nx: usize,
    ny: usize,
    /// The families' offsets (di, dj) the buffers were made for.
    offsets: Vec<(isize, usize)>,
    /// Per family (pointing up): the force of spring t on its source end, per axis, at index
    /// `pad + t`; +0 everywhere else (`pad` entries before spring 0 and up to `pad + n` after
    /// it), so that stage 2 reads every family at every particle.
    pub(super) force: Vec<[Vec<R>; 3]>,
    /// The largest family offset (o = dj·nx + di) rounded up to 8.
    pad: usize,
    /// Per family: 1 where spring t has a far end on the grid, 0 where not.
    pub(super) valid: Vec<Vec<R>>,
    /// Per family: the columns whose spring has no far end on the grid (i + di off it).
    wrap: Vec<Vec<usize>>,
    /// A family's mask with its broken springs cleared (families with broken springs).
    mask: Vec<R>,
    /// The particles' summed spring forces, and the in-row springs' far ends (`h`).
    pub(super) acc: Vec3s<R>,
    h: Vec3s<R>,
    /// A row in f64 for the force list, in a precision other than f64.
    buf: RowBuf,
    /// Per family: whether its loop found a spring possibly over the limit.
    pub(super) over: Vec<bool>,
    /// Stage 2's sums in order: (family, far ends or sources).
    ops: Vec<(usize, bool)>,
}

impl<R: Real> FlatScratch<R> {
    fn fit(&mut self, nx: usize, ny: usize, ups: &[Up]) {
        let same_families = self.offsets.len() == ups.len()
            && self
                .offsets
                .iter()
                .zip(ups)
                .all(|(&o, up)| o == (up.di, up.dj));
        if self.nx == nx && self.ny == ny && same_families {
            return;
        }
        self.offsets = ups.iter().map(|up| (up.di, up.dj)).collect();
        let n = nx * ny;
        self.nx = nx;
        self.ny = ny;
        self.pad = ups
            .iter()
            .map(|up| offset(up, nx))
            .max()
            .unwrap_or(0)
            .next_multiple_of(8);
        self.force = ups
            .iter()
            .map(|_| std::array::from_fn(|_| vec![R::ZERO; self.pad + n]))
            .collect();
        self.valid = ups
            .iter()
            .map(|up| {
                (0..n)
                    .map(|t| {
                        let j = (t % nx) as isize + up.di;
                        if j >= 0 && j < nx as isize {
                            R::ONE
                        } else {
                            R::ZERO
                        }
                    })
                    .collect()
            })
            .collect();
        self.wrap = ups
            .iter()
            .map(|up| {
                (0..nx)
                    .filter(|&c| !(0..nx as isize).contains(&(c as isize + up.di)))
                    .collect()
            })
            .collect();
        self.mask = vec![R::ZERO; n];
        self.acc = Vec3s::zeroed(n);
        self.h = Vec3s::zeroed(n);
    }
}

/// Whether a family's loop is called row by row: a torn one whose whole and torn rows take
/// different loops ([`Lanes::rows_differ`]). Else one call over the family's whole grid-long
/// row gives every spring the loop a row call would have.
fn row_by_row<R: Lanes>(torn: bool, axial: bool) -> bool {
    torn && R::rows_differ(axial)
}

/// The offset from a family's source particle to its far end (positive: see [`fits`]).
fn offset(up: &Up, nx: usize) -> usize {
    (up.dj as isize * nx as isize + up.di) as usize
}

/// Stage 2's sums are taken for this many particles at a time, in registers.
const L: usize = 8;

/// The sums at particles `i..i + L`: from +0, each term's `f[i + l]` in the terms' order, added
/// for a source term (`false`) and subtracted for a far end (`true`): the sums the banded
/// sweep makes particle by particle. A +0 read where a term has no spring leaves a sum as it is
/// (a sum from +0 is never −0, and x ± 0 = x for every other x).
#[inline(always)]
fn sums_at<R: Real>(terms: &[(&[R], bool)], i: usize) -> [R; L] {
    let mut s = [R::ZERO; L];
    for &(f, far) in terms {
        let f = &f[i..i + L];
        if far {
            for l in 0..L {
                s[l] -= f[l];
            }
        } else {
            for l in 0..L {
                s[l] += f[l];
            }
        }
    }
    s
}

/// [`sums_at`] of one particle.
#[inline(always)]
fn sum_at<R: Real>(terms: &[(&[R], bool)], i: usize) -> R {
    let mut s = R::ZERO;
    for &(f, far) in terms {
        s = if far { s - f[i] } else { s + f[i] };
    }
    s
}

/// `out[i]` = [`sums_at`]'s sum at i, for every particle.
fn fold<R: Real>(terms: &[(&[R], bool)], out: &mut [R]) {
    let full = out.len() - out.len() % L;
    for (c, o) in out[..full].chunks_exact_mut(L).enumerate() {
        o.copy_from_slice(&sums_at(terms, c * L));
    }
    for (i, o) in out.iter_mut().enumerate().skip(full) {
        *o = sum_at(terms, i);
    }
}

/// For a net whose force list adds nothing: the sums of `terms` (f) and of `in_row` (the far
/// ends' h) at each particle, as [`fold`] makes them, then its update as [`update`] makes it,
/// v ← [`kick`], x ← x + dt v, in one pass: the bits of the
/// two folds into memory and the update after them, without the sums' round trip.
fn fold_update<R: Real>(
    terms: &[(&[R], bool)],
    in_row: &[(&[R], bool)],
    x: &mut [R],
    v: &mut [R],
    w: &[R],
    g: R,
    dt: R,
) {
    let n = x.len();
    let (v, w) = (&mut v[..n], &w[..n]);
    let full = n - n % L;
    for i in (0..full).step_by(L) {
        let (f, h) = (sums_at(terms, i), sums_at(in_row, i));
        let (x, v, w) = (&mut x[i..i + L], &mut v[i..i + L], &w[i..i + L]);
        for l in 0..L {
            v[l] = kick(v[l], f[l], h[l], w[l], g, dt);
            x[l] += dt * v[l];
        }
    }
    for i in full..n {
        let (f, h) = (sum_at(terms, i), sum_at(in_row, i));
        v[i] = kick(v[i], f, h, w[i], g, dt);
        x[i] += dt * v[i];
    }
}

impl Net {
    /// [`Net::fused_symplectic_step`] for a net that [`fits`]: the same result, bit for bit.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn flat_step<R: Lanes, T: ForceTerm>(
        &self,
        x: &mut Vec3s<R>,
        v: &mut Vec3s<R>,
        inv_mass: &[R],
        terms: &T,
        ball: [f64; 3],
        dt: f64,
        ups: &[Up],
        flat: &mut FlatScratch<R>,
        row_sums: &mut [[f64; 7]],
        back: WriteBack,
    ) -> FusedReport {
        let (nx, ny) = (self.nx, self.ny);
        let n = nx * ny;
        flat.fit(nx, ny, ups);
        let axial = self.damping_mode == DampingMode::Axial;
        // Stage 1: each family's springs, into its buffer.
        let mut over = std::mem::take(&mut flat.over);
        over.clear();
        over.resize(ups.len(), false);
        for (u, up) in ups.iter().enumerate() {
            let o = offset(up, nx);
            let len = n - o;
            let fam = &self.families[up.fam];
            let torn = fam.row_cut.contains(&true);
            let mask: &[R] = if !torn {
                &flat.valid[u][..len]
            } else {
                self.alive_mask(up, &flat.valid[u][..len], &mut flat.mask[..len]);
                &flat.mask[..len]
            };
            // Springs s of the family's loop, stored (from `pad` on).
            let pad = flat.pad;
            let [fx, fy, fz] = &mut flat.force[u];
            let [fx, fy, fz] = [&mut fx[pad..], &mut fy[pad..], &mut fz[pad..]];
            let mut springs = |s: std::ops::Range<usize>, intact: bool| {
                let q = s.start + o..s.end + o;
                let args = SpringRow {
                    xp: [&x[0][s.clone()], &x[1][s.clone()], &x[2][s.clone()]],
                    xq: [&x[0][q.clone()], &x[1][q.clone()], &x[2][q.clone()]],
                    vp: [&v[0][s.clone()], &v[1][s.clone()], &v[2][s.clone()]],
                    vq: [&v[0][q.clone()], &v[1][q.clone()], &v[2][q]],
                    mask: &mask[s.clone()],
                    law: self.law(),
                    rest: up.rest,
                    limit: self.break_force,
                };
                let sink = Put([&mut fx[s.clone()], &mut fy[s.clone()], &mut fz[s]]);
                R::put(&args, intact, axial, sink)
            };
            over[u] = if row_by_row::<R>(torn, axial) {
                // Row by row, each with the banded sweep's loop for it.
                let mut over = false;
                for (r, t0) in (0..len).step_by(nx).enumerate() {
                    let brow = if up.bit_at_target { r + up.dj } else { r };
                    let intact = r + up.dj < ny && !fam.row_cut[brow];
                    over |= springs(t0..(t0 + nx).min(len), intact);
                }
                over
            } else {
                springs(0..len, !torn)
            };
            // The wrap-around pairs, which the banded sweep never computes, to +0 (masking
            // them left ±0 for a finite state, but 0 × ∞ = NaN where the state is not).
            for r in 0..ny {
                for t in flat.wrap[u]
                    .iter()
                    .map(|&c| r * nx + c)
                    .filter(|&t| t < len)
                {
                    for f in flat.force[u].iter_mut() {
                        f[flat.pad..][..len][t] = R::ZERO;
                    }
                }
            }
        }
        // Stage 4's list, while the old positions are still there: the banded sweep's order.
        let mut over_limit = Vec::new();
        if over.iter().any(|&o| o) {
            for r in 0..ny {
                for (u, up) in ups.iter().enumerate() {
                    if over[u] {
                        self.tearing_in_row(up, r, x, &flat.valid[u], &mut over_limit);
                    }
                }
            }
        }
        // Stage 2: each particle's spring forces, in the banded sweep's order: the springs
        // from two rows below (the particle their far end), then from one row below, then the
        // springs it is the source of; a sum from +0, one pass over the net ([`fold`]). The
        // in-row springs' far ends likewise into `h` (the banded sweep's `h` row).
        let mut ops = std::mem::take(&mut flat.ops);
        ops.clear();
        for dj in [2, 1] {
            ops.extend(
                (0..ups.len())
                    .filter(|&u| ups[u].dj == dj)
                    .map(|u| (u, true)),
            );
        }
        ops.extend((0..ups.len()).map(|u| (u, false)));
        // A list that adds nothing anywhere (the ball far from the whole net, no other term):
        // each row's call would leave its forces and its ball force (+0) as they are, so
        // stage 3 needs no sums in memory and each axis is summed and updated in one pass.
        let idle = R::idle(
            terms,
            [&x[0][..n], &x[1][..n], &x[2][..n]],
            ball,
            &mut flat.buf,
        );
        let (gravity, dt_r) = (terms.acceleration().map(R::of), R::of(dt));
        let mut back = back;
        let pad = flat.pad;
        // Where each op reads particle 0's term: a source's own spring at `pad`, a far end's
        // spring o back.
        let start = |u: usize, far: bool| if far { pad - offset(&ups[u], nx) } else { pad };
        // (At most 16 terms: a layout has up to six families, ops.len() ≤ 2 × 6.)
        assert!(
            ops.len() <= 16,
            "more spring families than the flat sweep holds"
        );
        for a in 0..3 {
            let mut terms: [(&[R], bool); 16] = [(&[], false); 16];
            let mut in_row: [(&[R], bool); 16] = [(&[], false); 16];
            for (t, &(u, far)) in terms.iter_mut().zip(&ops) {
                *t = (&flat.force[u][a][start(u, far)..], far);
            }
            let mut k = 0;
            for (u, _) in ups.iter().enumerate().filter(|(_, up)| up.dj == 0) {
                in_row[k] = (&flat.force[u][a][start(u, true)..], true);
                k += 1;
            }
            let (terms, in_row) = (&terms[..ops.len()], &in_row[..k]);
            if idle {
                let (xs, vs) = (&mut x[a][..n], &mut v[a][..n]);
                fold_update(terms, in_row, xs, vs, &inv_mass[..n], gravity[a], dt_r);
                write_back(&mut back, a, xs, vs, false);
            } else {
                fold(terms, &mut flat.acc[a][..n]);
                fold(in_row, &mut flat.h[a][..n]);
            }
        }
        flat.over = over;
        flat.ops = ops;
        // Stage 3 (unless idle, done above): the list's row pass, row by row; the update, over
        // the whole net. Then the rows' sums.
        let mut contacts = 0;
        let [ax, ay, az] = flat.acc.split_mut();
        let [x0, x1, x2] = x.split_mut();
        let [v0, v1, v2] = v.split_mut();
        for (r, sum) in row_sums.iter_mut().enumerate() {
            let s = r * nx..(r + 1) * nx;
            let mut ball_force = [0.0; 3];
            if !idle {
                contacts += R::add_row(
                    terms,
                    s.start,
                    [&x0[s.clone()], &x1[s.clone()], &x2[s.clone()]],
                    [&v0[s.clone()], &v1[s.clone()], &v2[s.clone()]],
                    ball,
                    [&mut ax[s.clone()], &mut ay[s.clone()], &mut az[s]],
                    &mut ball_force,
                    &mut flat.buf,
                );
            }
            sum[4..].copy_from_slice(&ball_force);
        }
        if !idle {
            let [hx, hy, hz] = flat.h.split_mut();
            update(
                [&ax[..n], &ay[..n], &az[..n]],
                [&mut hx[..n], &mut hy[..n], &mut hz[..n]],
                [&mut x0[..n], &mut x1[..n], &mut x2[..n]],
                [&mut v0[..n], &mut v1[..n], &mut v2[..n]],
                &inv_mass[..n],
                gravity,
                dt_r,
                back,
                false,
            );
        }
        let mut finite = true;
        for (r, sum) in row_sums.iter_mut().enumerate() {
            let s = r * nx..(r + 1) * nx;
            let sums = sums_of(
                [&x0[s.clone()], &x1[s.clone()], &x2[s.clone()]],
                [&v0[s.clone()], &v1[s.clone()], &v2[s]],
            );
            finite &= sums.iter().all(|u| u.is_finite());
            sum[..4].copy_from_slice(&sums);
        }
        let mut rep = FusedReport::from_rows(row_sums);
        rep.contacts = contacts;
        rep.over_limit = over_limit;
        rep.finite = finite;
        rep
    }

    /// `valid` with the family's broken springs cleared, into `mask` (spring t's alive bit
    /// sits at its source, or at its far end for a family stored pointing down).
    fn alive_mask<R: Real>(&self, up: &Up, valid: &[R], mask: &mut [R]) {
        let nx = self.nx;
        let fam = &self.families[up.fam];
        for (r, (m, ok)) in mask.chunks_mut(nx).zip(valid.chunks(nx)).enumerate() {
            let brow = if up.bit_at_target { r + up.dj } else { r };
            if r + up.dj >= self.ny {
                // Past the last row with far ends (the loop's last, partial row).
                m.fill(R::ZERO);
                continue;
            }
            if !fam.row_cut[brow] {
                m.copy_from_slice(ok);
                continue;
            }
            let words = &fam.alive[brow * fam.wpr..(brow + 1) * fam.wpr];
            for (i, (m, &ok)) in m.iter_mut().zip(ok).enumerate() {
                // The bit's column: the source's, or the far end's (valid where ok > 0).
                let c = if up.bit_at_target {
                    (i as isize + up.di).clamp(0, nx as isize - 1) as usize
                } else {
                    i
                };
                *m = if (words[c >> 6] >> (c & 63)) & 1 == 1 {
                    ok
                } else {
                    R::ZERO
                };
            }
        }
    }

    /// The springs of family `up` from row r whose elastic tension is over the break force,
    /// pushed as (family, the particle that holds its alive bit).
    fn tearing_in_row<R: Real>(
        &self,
        up: &Up,
        r: usize,
        x: &Vec3s<R>,
        valid: &[R],
        out: &mut Vec<(usize, usize)>,
    ) {
        let (nx, o) = (self.nx, offset(up, self.nx));
        let fam = &self.families[up.fam];
        let law = self.law();
        for t in r * nx..((r + 1) * nx).min(self.len() - o) {
            if valid[t] == R::ZERO {
                continue;
            }
            let bit = if up.bit_at_target { t + o } else { t };
            if !fam.is_alive(bit % nx, bit / nx) {
                continue;
            }
            // Measured in f64 whatever the sweep's precision (exact from f32).
            let d = [
                x[0][t + o].wide() - x[0][t].wide(),
                x[1][t + o].wide() - x[1][t].wide(),
                x[2][t + o].wide() - x[2][t].wide(),
            ];
            if law.tears(super::spring::length(d), up.rest, self.break_force) {
                out.push((up.fam, bit));
            }
        }
    }
}

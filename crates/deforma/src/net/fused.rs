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
//! count, and equal to a single-band sweep. Reads come from the state at the start of the step,
//! writes go to a second buffer.

use rayon::prelude::*;

use super::Net;
use crate::contact::Contact;
use crate::scene::DampingMode;
use crate::Vec3s;

/// One band's work: its index, its scratch, and its rows of the six output arrays.
type BandJob<'a> = (
    usize,
    (
        &'a mut Band,
        (
            (
                ((&'a mut [f64], &'a mut [f64]), &'a mut [f64]),
                (&'a mut [f64], &'a mut [f64]),
            ),
            &'a mut [f64],
        ),
    ),
);

/// A family with its springs pointing upward (dj ≥ 0; dj = 0 ⇒ di > 0).
#[derive(Debug, Clone, Copy)]
struct Up {
    fam: usize,
    di: isize,
    dj: usize,
    rest: f64,
    /// The alive bit sits at the upper end (the family was stored pointing downward).
    bit_at_target: bool,
}

#[derive(Debug, Clone, Default)]
struct Band {
    acc: [Vec3s; 3],
    f: Vec3s,
    mask: Vec<f64>,
    ball: [f64; 3],
    contacts: usize,
    over: Vec<(usize, usize)>,
    bad: bool,
    v2: f64,
    sx: [f64; 3],
}

/// Scratch of the fused step, kept between steps so a step allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct FusedScratch {
    nx: usize,
    band_rows: usize,
    fixed: bool,
    bands: Vec<Band>,
    ups: Vec<Up>,
}

/// What a fused step found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FusedReport {
    /// Total contact force on the ball.
    pub ball_force: [f64; 3],
    /// Contact springs that existed.
    pub contacts: usize,
    /// Springs whose elastic tension exceeded the break force: (family index, source particle).
    pub over_limit: Vec<(usize, usize)>,
    /// Whether every new position and velocity is finite.
    pub finite: bool,
    /// Σ |v|² of the new velocities of the net's particles (for the divergence watch).
    pub v2: f64,
    /// Σ x of the new positions per axis.
    pub sx: [f64; 3],
}

impl FusedScratch {
    /// Scratch with a fixed band height (for tests: the result must not depend on it).
    pub fn with_band_rows(rows: usize) -> FusedScratch {
        FusedScratch {
            band_rows: rows.max(1),
            fixed: true,
            ..FusedScratch::default()
        }
    }

    fn fit(&mut self, nx: usize, ny: usize) {
        let band_rows = if self.fixed {
            self.band_rows.min(ny)
        } else if nx * ny < super::PARALLEL_THRESHOLD {
            ny
        } else {
            // Bands of about 64 Ki particles (their scratch rows stay in cache), and at least
            // 16 of them so both cores have work; a function of the grid only, never of the
            // thread count.
            (65536 / nx).min(ny.div_ceil(16)).clamp(4, ny)
        };
        if self.nx == nx
            && self.band_rows == band_rows
            && self.bands.len() == ny.div_ceil(band_rows)
        {
            return;
        }
        let row = || [vec![0.0; nx], vec![0.0; nx], vec![0.0; nx]];
        self.nx = nx;
        self.band_rows = band_rows;
        self.bands = (0..ny.div_ceil(band_rows))
            .map(|_| Band {
                acc: [row(), row(), row()],
                f: row(),
                mask: vec![0.0; nx],
                ..Band::default()
            })
            .collect();
    }
}

impl Net {
    fn up_families(&self) -> Vec<Up> {
        self.families
            .iter()
            .enumerate()
            .map(|(fam, f)| {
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
            })
            .collect()
    }

    /// One symplectic-Euler step of the net's particles `0..len()` from (x, v) into
    /// (x_out, v_out): v' = v + dt (F/m + g), x' = x + dt v'. Contact springs to a ball centred
    /// at `ball` are included; the ball's own update is the caller's (from
    /// [`FusedReport::ball_force`]). `inv_mass` is 0 for pinned particles.
    #[allow(clippy::too_many_arguments)]
    pub fn fused_symplectic_step(
        &self,
        x: &Vec3s,
        v: &Vec3s,
        x_out: &mut Vec3s,
        v_out: &mut Vec3s,
        inv_mass: &[f64],
        gravity: [f64; 3],
        contact: &Contact,
        ball: [f64; 3],
        dt: f64,
        scratch: &mut FusedScratch,
    ) -> FusedReport {
        let (nx, ny) = (self.nx, self.ny);
        scratch.fit(nx, ny);
        let band_rows = scratch.band_rows;
        if scratch.ups.len() != self.families.len() {
            scratch.ups = self.up_families();
        }
        let ups = std::mem::take(&mut scratch.ups);
        let chunk = band_rows * nx;
        let n = nx * ny;
        let [xo0, xo1, xo2] = x_out;
        let [vo0, vo1, vo2] = v_out;
        let work = |(b, (band, ((((xa, xb), xc), (va, vb)), vc))): BandJob| {
            let b0 = b * band_rows;
            let b1 = (b0 + band_rows).min(ny);
            let mut out = [xa, xb, xc, va, vb, vc];
            self.sweep_band(
                band, &ups, b0, b1, x, v, &mut out, inv_mass, gravity, contact, ball, dt,
            );
        };
        let iter = scratch.bands.iter_mut().enumerate();
        if n < super::PARALLEL_THRESHOLD {
            iter.zip(
                xo0[..n]
                    .chunks_mut(chunk)
                    .zip(xo1[..n].chunks_mut(chunk))
                    .zip(xo2[..n].chunks_mut(chunk))
                    .zip(vo0[..n].chunks_mut(chunk).zip(vo1[..n].chunks_mut(chunk)))
                    .zip(vo2[..n].chunks_mut(chunk)),
            )
            .map(|((b, band), o)| (b, (band, o)))
            .for_each(work);
        } else {
            scratch
                .bands
                .par_iter_mut()
                .enumerate()
                .zip(
                    xo0[..n]
                        .par_chunks_mut(chunk)
                        .zip(xo1[..n].par_chunks_mut(chunk))
                        .zip(xo2[..n].par_chunks_mut(chunk))
                        .zip(
                            vo0[..n]
                                .par_chunks_mut(chunk)
                                .zip(vo1[..n].par_chunks_mut(chunk)),
                        )
                        .zip(vo2[..n].par_chunks_mut(chunk)),
                )
                .map(|((b, band), o)| (b, (band, o)))
                .for_each(work);
        }
        scratch.ups = ups;
        let mut rep = FusedReport {
            finite: true,
            ..FusedReport::default()
        };
        for band in &mut scratch.bands {
            for a in 0..3 {
                rep.ball_force[a] += band.ball[a];
            }
            rep.contacts += band.contacts;
            rep.v2 += band.v2;
            for a in 0..3 {
                rep.sx[a] += band.sx[a];
            }
            rep.over_limit.append(&mut band.over);
            if band.bad {
                rep.finite = false;
            }
        }
        rep
    }

    #[allow(clippy::too_many_arguments)]
    fn sweep_band(
        &self,
        band: &mut Band,
        ups: &[Up],
        b0: usize,
        b1: usize,
        x: &Vec3s,
        v: &Vec3s,
        out: &mut [&mut [f64]; 6],
        inv_mass: &[f64],
        gravity: [f64; 3],
        contact: &Contact,
        ball: [f64; 3],
        dt: f64,
    ) {
        band.ball = [0.0; 3];
        band.contacts = 0;
        band.over.clear();
        band.bad = false;
        band.v2 = 0.0;
        band.sx = [0.0; 3];
        for slot in band.acc.iter_mut() {
            for a in slot.iter_mut() {
                a.fill(0.0);
            }
        }
        let first = b0.saturating_sub(2);
        for r in first..b1 {
            for up in ups {
                let rt = r + up.dj;
                if rt >= self.ny || (r < b0 && (rt < b0 || rt >= b1)) {
                    continue;
                }
                self.family_row(band, up, r, rt, b0, b1, x, v);
            }
            if r >= b0 {
                self.integrate_row(band, r, b0, x, v, out, inv_mass, gravity, contact, ball, dt);
            }
            let slot = &mut band.acc[r % 3];
            for a in slot.iter_mut() {
                a.fill(0.0);
            }
        }
    }

    /// The springs of one family from source row r to row rt: forces into the rolling rows
    /// (on the source end, and its negative on the far end), and the tension check.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn family_row(
        &self,
        band: &mut Band,
        up: &Up,
        r: usize,
        rt: usize,
        b0: usize,
        b1: usize,
        x: &Vec3s,
        v: &Vec3s,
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
        // Alive mask: bit of column i0 + t at the source, or of column j0 + t at the upper end
        // for families stored pointing down. Only built for rows that have broken springs.
        let (brow, bcol0) = if up.bit_at_target { (rt, j0) } else { (r, i0) };
        let intact = fam.row_broken[brow] == 0;
        if !intact {
            let words = &fam.alive[brow * fam.wpr..(brow + 1) * fam.wpr];
            for (t, m) in band.mask[..len].iter_mut().enumerate() {
                let c = bcol0 + t;
                *m = ((words[c >> 6] >> (c & 63)) & 1) as f64;
            }
        }
        let p0 = r * self.nx + i0;
        let q0 = rt * self.nx + j0;
        let args = SpringRow {
            xp: [
                &x[0][p0..p0 + len],
                &x[1][p0..p0 + len],
                &x[2][p0..p0 + len],
            ],
            xq: [
                &x[0][q0..q0 + len],
                &x[1][q0..q0 + len],
                &x[2][q0..q0 + len],
            ],
            vp: [
                &v[0][p0..p0 + len],
                &v[1][p0..p0 + len],
                &v[2][p0..p0 + len],
            ],
            vq: [
                &v[0][q0..q0 + len],
                &v[1][q0..q0 + len],
                &v[2][q0..q0 + len],
            ],
            mask: &band.mask[..len],
            k: self.stiffness,
            kd: self.damping,
            rest: up.rest,
            limit: self.break_force,
        };
        let axial = self.damping_mode == DampingMode::Axial;
        let (src_in, tgt_in) = (r >= b0, rt >= b0 && rt < b1);
        let over = if rt == r {
            // Both ends in this row: forces to a temporary row, then added at both ends.
            let [fx, fy, fz] = &mut band.f;
            let over = springs(
                &args,
                intact,
                axial,
                Temp([&mut fx[..len], &mut fy[..len], &mut fz[..len]]),
            );
            let s = &mut band.acc[r % 3];
            for (acc, f) in s.iter_mut().zip(band.f.iter()) {
                for (a, f) in acc[i0..i1].iter_mut().zip(&f[..len]) {
                    *a += f;
                }
                for (a, f) in acc[j0..j0 + len].iter_mut().zip(&f[..len]) {
                    *a -= f;
                }
            }
            over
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
            let [sx, sy, sz] = src;
            let [tx, ty, tz] = tgt;
            let src = [&mut sx[i0..i1], &mut sy[i0..i1], &mut sz[i0..i1]];
            let tgt = [
                &mut tx[j0..j0 + len],
                &mut ty[j0..j0 + len],
                &mut tz[j0..j0 + len],
            ];
            match (src_in, tgt_in) {
                (true, true) => springs(&args, intact, axial, Both(src, tgt)),
                (true, false) => springs(&args, intact, axial, Src(src)),
                (false, true) => springs(&args, intact, axial, Tgt(tgt)),
                (false, false) => false,
            }
        };
        if src_in && over {
            let [xp, yp, zp] = args.xp;
            let [xq, yq, zq] = args.xq;
            let k = self.stiffness;
            for t in 0..len {
                let dx = xq[t] - xp[t];
                let dy = yq[t] - yp[t];
                let dz = zq[t] - zp[t];
                let l = (dx * dx + dy * dy + dz * dz).sqrt();
                if (intact || band.mask[t] > 0.0) && k * (l - up.rest) > self.break_force {
                    let src = if up.bit_at_target { q0 + t } else { p0 + t };
                    band.over.push((up.fam, src));
                }
            }
        }
    }

    /// Contact springs, gravity and the symplectic-Euler update of row r.
    #[allow(clippy::too_many_arguments)]
    fn integrate_row(
        &self,
        band: &mut Band,
        r: usize,
        b0: usize,
        x: &Vec3s,
        v: &Vec3s,
        out: &mut [&mut [f64]; 6],
        inv_mass: &[f64],
        gravity: [f64; 3],
        contact: &Contact,
        ball: [f64; 3],
        dt: f64,
    ) {
        let nx = self.nx;
        let p0 = r * nx;
        let o0 = (r - b0) * nx;
        let acc = &mut band.acc[r % 3];
        // Contact springs: a cheap distance pass first; the spring pass only where needed.
        let r2 = contact.activation_distance * contact.activation_distance;
        let mut near = false;
        let (rx, ry, rz) = (&x[0][p0..p0 + nx], &x[1][p0..p0 + nx], &x[2][p0..p0 + nx]);
        for i in 0..nx {
            let dx = rx[i] - ball[0];
            let dy = ry[i] - ball[1];
            let dz = rz[i] - ball[2];
            near |= dx * dx + dy * dy + dz * dz < r2;
        }
        if near {
            for i in 0..nx {
                let p = p0 + i;
                let d = [x[0][p] - ball[0], x[1][p] - ball[1], x[2][p] - ball[2]];
                let l2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if l2 >= r2 {
                    continue;
                }
                if let Some(fc) = contact.force(d, l2.sqrt()) {
                    band.contacts += 1;
                    for a in 0..3 {
                        acc[a][i] += fc[a];
                        band.ball[a] -= fc[a];
                    }
                }
            }
        }
        let w = &inv_mass[p0..p0 + nx];
        let mut bad = false;
        let (xo, vo) = out.split_at_mut(3);
        for a in 0..3 {
            let g = gravity[a];
            let f = &acc[a][..nx];
            let (xs, vs) = (&x[a][p0..p0 + nx], &v[a][p0..p0 + nx]);
            let xo = &mut xo[a][o0..o0 + nx];
            let vo = &mut vo[a][o0..o0 + nx];
            for i in 0..nx {
                let acc_i = if w[i] > 0.0 { f[i] * w[i] + g } else { 0.0 };
                let vn = vs[i] + dt * acc_i;
                let xn = xs[i] + dt * vn;
                vo[i] = vn;
                xo[i] = xn;
                bad |= !(vn.is_finite() & xn.is_finite());
            }
        }
        band.bad |= bad;
        // The row's sums for the divergence watch, while the row is in cache: eight lanes in a
        // fixed order, so they vectorise and give the same bits whatever the thread count.
        let (xo, vo) = out.split_at(3);
        let (vx, vy, vz) = (
            &vo[0][o0..o0 + nx],
            &vo[1][o0..o0 + nx],
            &vo[2][o0..o0 + nx],
        );
        let mut lanes = [0.0f64; 8];
        for (t, l) in (0..nx).zip((0..8).cycle()) {
            lanes[l] += vx[t] * vx[t] + vy[t] * vy[t] + vz[t] * vz[t];
        }
        band.v2 += lane_sum(&lanes);
        for a in 0..3 {
            let xs = &xo[a][o0..o0 + nx];
            let mut lanes = [0.0f64; 8];
            for (t, l) in (0..nx).zip((0..8).cycle()) {
                lanes[l] += xs[t];
            }
            band.sx[a] += lane_sum(&lanes);
        }
    }
}

/// Sum of eight lanes in a fixed tree order.
#[inline(always)]
fn lane_sum(l: &[f64; 8]) -> f64 {
    ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]))
}

/// The inputs of one row of springs: source ends p, far ends q.
struct SpringRow<'a> {
    xp: [&'a [f64]; 3],
    xq: [&'a [f64]; 3],
    vp: [&'a [f64]; 3],
    vq: [&'a [f64]; 3],
    mask: &'a [f64],
    k: f64,
    kd: f64,
    rest: f64,
    limit: f64,
}

/// Where the force of spring t goes.
trait Sink {
    fn put(&mut self, t: usize, f: [f64; 3]);
}

/// Into a temporary row.
struct Temp<'a>([&'a mut [f64]; 3]);
/// Added at the source end, subtracted at the far end.
struct Both<'a>([&'a mut [f64]; 3], [&'a mut [f64]; 3]);
/// Source end only (the far end lies in another band).
struct Src<'a>([&'a mut [f64]; 3]);
/// Far end only (a halo row: the source lies in the band below).
struct Tgt<'a>([&'a mut [f64]; 3]);

impl Sink for Temp<'_> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [f64; 3]) {
        self.0[0][t] = f[0];
        self.0[1][t] = f[1];
        self.0[2][t] = f[2];
    }
}

impl Sink for Both<'_> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [f64; 3]) {
        for a in 0..3 {
            self.0[a][t] += f[a];
            self.1[a][t] -= f[a];
        }
    }
}

impl Sink for Src<'_> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [f64; 3]) {
        for a in 0..3 {
            self.0[a][t] += f[a];
        }
    }
}

impl Sink for Tgt<'_> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [f64; 3]) {
        for a in 0..3 {
            self.0[a][t] -= f[a];
        }
    }
}

/// Dispatches to the monomorphised spring loop.
#[inline(always)]
fn springs<S: Sink>(a: &SpringRow, intact: bool, axial: bool, sink: S) -> bool {
    match (intact, axial) {
        (true, false) => spring_row::<false, false, S>(a, sink),
        (true, true) => spring_row::<false, true, S>(a, sink),
        (false, false) => spring_row::<true, false, S>(a, sink),
        (false, true) => spring_row::<true, true, S>(a, sink),
    }
}

/// Forces of a row of springs on their source ends, into `sink`; returns whether any elastic
/// tension exceeds the limit. `MASKED`: multiply by the alive mask (a row with broken springs);
/// `AXIAL`: damping along the spring only. Written so the loop vectorises: no branches, no
/// order-dependent floating-point reductions.
#[inline(always)]
fn spring_row<const MASKED: bool, const AXIAL: bool, S: Sink>(a: &SpringRow, mut sink: S) -> bool {
    let len = a.mask.len();
    let (xp, yp, zp) = (&a.xp[0][..len], &a.xp[1][..len], &a.xp[2][..len]);
    let (xq, yq, zq) = (&a.xq[0][..len], &a.xq[1][..len], &a.xq[2][..len]);
    let (vxp, vyp, vzp) = (&a.vp[0][..len], &a.vp[1][..len], &a.vp[2][..len]);
    let (vxq, vyq, vzq) = (&a.vq[0][..len], &a.vq[1][..len], &a.vq[2][..len]);
    let mask = a.mask;
    let (k, kd, rest, limit) = (a.k, a.kd, a.rest, a.limit);
    let mut over = false;
    for t in 0..len {
        let dx = xq[t] - xp[t];
        let dy = yq[t] - yp[t];
        let dz = zq[t] - zp[t];
        let l = (dx * dx + dy * dy + dz * dz).sqrt();
        let inv_l = if l > 0.0 { 1.0 / l } else { 0.0 };
        let m = if MASKED { mask[t] } else { 1.0 };
        let stretch = k * (l - rest) * m;
        over |= stretch > limit;
        let e = stretch * inv_l;
        let (dvx, dvy, dvz) = (vxq[t] - vxp[t], vyq[t] - vyp[t], vzq[t] - vzp[t]);
        let f = if AXIAL {
            let c = kd * m * (dvx * dx + dvy * dy + dvz * dz) * inv_l * inv_l;
            [(e + c) * dx, (e + c) * dy, (e + c) * dz]
        } else {
            let kdm = kd * m;
            [e * dx + kdm * dvx, e * dy + kdm * dvy, e * dz + kdm * dvz]
        };
        sink.put(t, f);
    }
    over
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{ContactConfig, Layout, NetConfig, Pinned};

    /// A small deterministic generator for test states.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn setup(mode: DampingMode) -> (Net, Vec3s, Vec3s, Vec<f64>, Contact, [f64; 3]) {
        let cfg = NetConfig {
            nodes: [37, 29],
            spacing: [2.0, 1.5],
            layout: Layout::StructuralShearBend,
            pinned: Pinned::Corners,
            damping_mode: mode,
            break_force: 30.0,
            ..NetConfig::default()
        };
        let mut net = Net::new(&cfg);
        let mut rng = Lcg(7);
        let mut x = net.rest_positions();
        let mut v = crate::integrate::zeros3(net.len());
        for a in 0..3 {
            for p in 0..net.len() {
                x[a][p] += 0.3 * rng.next();
                v[a][p] = rng.next();
            }
        }
        // Break a scattered set of springs so the masked paths run.
        for f in 0..net.families.len() {
            for p in (f * 7..net.len()).step_by(53) {
                net.families[f].cut(p % net.nx, p / net.nx);
            }
        }
        let inv_mass: Vec<f64> = net
            .pinned
            .iter()
            .map(|&p| if p { 0.0 } else { 10.0 })
            .collect();
        let contact = Contact::new(&ContactConfig {
            activation_distance: 6.0,
            rest_length: 6.0,
            ..ContactConfig::default()
        });
        (net, x, v, inv_mass, contact, [1.0, 0.5, 3.0])
    }

    #[test]
    fn fused_step_matches_the_reference_and_is_independent_of_bands() {
        for mode in [DampingMode::Relative, DampingMode::Axial] {
            let (net, x, v, w, contact, ball) = setup(mode);
            let n = net.len();
            let (dt, g) = (1e-3, [0.0, -9.81, 0.0]);
            // Reference: the gather kernel plus the contact pass, then symplectic Euler.
            let mut xb = x.clone();
            for a in 0..3 {
                xb[a].push(ball[a]);
            }
            let mut f = crate::integrate::zeros3(n + 1);
            net.add_spring_forces(&x, &v, &mut f);
            let contacts = contact.add_forces(&xb, n, &mut f);
            assert!(contacts > 0, "the test should exercise contacts");
            let mut results = Vec::new();
            for rows in [29, 1, 2, 5, 8] {
                let mut xo = crate::integrate::zeros3(n);
                let mut vo = crate::integrate::zeros3(n);
                let mut sc = FusedScratch::with_band_rows(rows);
                let rep = net.fused_symplectic_step(
                    &x, &v, &mut xo, &mut vo, &w, g, &contact, ball, dt, &mut sc,
                );
                assert_eq!(rep.contacts, contacts);
                assert!(rep.finite);
                for a in 0..3 {
                    assert!((rep.ball_force[a] - f[a][n]).abs() < 1e-9 * (1.0 + f[a][n].abs()));
                    for p in 0..n {
                        let acc = if w[p] > 0.0 {
                            f[a][p] * w[p] + g[a]
                        } else {
                            0.0
                        };
                        let vn = v[a][p] + dt * acc;
                        assert!(
                            (vo[a][p] - vn).abs() < 1e-12 * (1.0 + vn.abs()),
                            "{mode:?} axis {a} particle {p}"
                        );
                        assert!(
                            (xo[a][p] - (x[a][p] + dt * vn)).abs() < 1e-12 * (1.0 + x[a][p].abs())
                        );
                    }
                }
                let mut over = rep.over_limit.clone();
                over.sort();
                let mut expect = net.over_limit(&x);
                expect.sort();
                assert!(!expect.is_empty());
                assert_eq!(over, expect, "{rows} rows per band");
                let bits: Vec<u64> = xo
                    .iter()
                    .chain(&vo)
                    .flat_map(|a| a.iter().map(|x| x.to_bits()))
                    .collect();
                results.push(bits);
            }
            for r in &results[1..] {
                assert!(*r == results[0], "the band height changed the result");
            }
        }
    }

    #[test]
    fn non_finite_input_is_reported() {
        let (net, mut x, v, w, contact, ball) = setup(DampingMode::Relative);
        x[1][100] = f64::NAN;
        let n = net.len();
        let (mut xo, mut vo) = (crate::integrate::zeros3(n), crate::integrate::zeros3(n));
        let rep = net.fused_symplectic_step(
            &x,
            &v,
            &mut xo,
            &mut vo,
            &w,
            [0.0; 3],
            &contact,
            ball,
            1e-3,
            &mut FusedScratch::default(),
        );
        assert!(!rep.finite);
    }
}

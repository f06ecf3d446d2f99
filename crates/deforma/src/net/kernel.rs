//! The fused sweep's row kernel: a row of springs of one family, their forces written into a
//! [`Sink`] (both ends, the source end only, or the far end only), in a loop written to
//! vectorise. The force is [`SpringLaw::force`], the one spring law.

use super::real::Real;
use super::spring::SpringLaw;
use super::DampingMode;

/// The inputs of one row of springs: source ends p, far ends q, in the sweep's float type.
pub(super) struct SpringRow<'a, R = f64> {
    pub(super) xp: [&'a [R]; 3],
    pub(super) xq: [&'a [R]; 3],
    pub(super) vp: [&'a [R]; 3],
    pub(super) vq: [&'a [R]; 3],
    pub(super) mask: &'a [R],
    pub(super) law: SpringLaw,
    pub(super) rest: f64,
    pub(super) limit: f64,
}

impl<R> SpringRow<'_, R> {
    /// See [`SpringLaw::tear_length2`].
    pub(super) fn tension_limit2(&self) -> f64 {
        self.law.tear_length2(self.rest, self.limit)
    }
}

/// Where the force of spring t goes.
pub(super) trait Sink<R = f64> {
    fn put(&mut self, t: usize, f: [R; 3]);
}

/// Added at the source end, subtracted at the far end.
pub(super) struct Both<'a, R = f64>(pub(super) [&'a mut [R]; 3], pub(super) [&'a mut [R]; 3]);
/// Far end only (a halo row: the source lies in the band below).
pub(super) struct Tgt<'a, R = f64>(pub(super) [&'a mut [R]; 3]);

/// Stored, one entry per spring (the flat sweep's per-family buffers; the tests' too).
pub(super) struct Put<'a, R = f64>(pub(super) [&'a mut [R]; 3]);

impl<R: Real> Sink<R> for Put<'_, R> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [R; 3]) {
        for a in 0..3 {
            self.0[a][t] = f[a];
        }
    }
}

impl<R: Real> Sink<R> for Both<'_, R> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [R; 3]) {
        for a in 0..3 {
            self.0[a][t] += f[a];
            self.1[a][t] -= f[a];
        }
    }
}

impl<R: Real> Sink<R> for Tgt<'_, R> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [R; 3]) {
        for a in 0..3 {
            self.0[a][t] -= f[a];
        }
    }
}

/// Forces of a row of springs on their source ends, into `sink`; returns whether any elastic
/// tension may exceed the limit (then the caller checks each spring exactly). `MASKED`:
/// multiply by the alive mask (a row with broken springs); `AXIAL`: damping along the spring
/// only. Written so the loop vectorises: no branches, no order-dependent floating-point
/// reductions.
#[inline(always)]
pub(super) fn spring_row<R: Real, const MASKED: bool, const AXIAL: bool, S: Sink<R>>(
    a: &SpringRow<R>,
    mut sink: S,
) -> bool {
    let len = a.mask.len();
    let (xp, yp, zp) = (&a.xp[0][..len], &a.xp[1][..len], &a.xp[2][..len]);
    let (xq, yq, zq) = (&a.xq[0][..len], &a.xq[1][..len], &a.xq[2][..len]);
    let (vxp, vyp, vzp) = (&a.vp[0][..len], &a.vp[1][..len], &a.vp[2][..len]);
    let (vxq, vyq, vzq) = (&a.vq[0][..len], &a.vq[1][..len], &a.vq[2][..len]);
    let mask = a.mask;
    // The law with the mode fixed at compile time, so each monomorphised loop has no branch.
    let law = SpringLaw {
        mode: if AXIAL {
            DampingMode::Axial
        } else {
            DampingMode::Relative
        },
        ..a.law
    };
    let rest = R::of(a.rest);
    let lim2 = R::tear_bound(a.tension_limit2());
    let mut over = false;
    for t in 0..len {
        let d = [xq[t] - xp[t], yq[t] - yp[t], zq[t] - zp[t]];
        let l2 = R::fma(d[0], d[0], R::fma(d[1], d[1], d[2] * d[2]));
        let m = if MASKED { mask[t] } else { R::ONE };
        over |= (l2 > lim2) & (m > R::ZERO);
        let dv = [vxq[t] - vxp[t], vyq[t] - vyp[t], vzq[t] - vzp[t]];
        let f = law.force_in(d, dv, rest, m);
        sink.put(t, f);
    }
    over
}

//! What both fused sweeps (`fused.rs` in bands of rows, `flat.rs` for a small net) do after
//! the forces: the symplectic-Euler update of particles in place, and a row's sums for the
//! divergence watch, in a fixed order (the same bits whatever the band cut or the sweep).
//! Generic over the sweep's float type; the sums are taken in f64 whatever it is.

use super::lanes::Lanes;
use super::real::Real;

/// Where the update also writes the new state in f64 (x0, x1, x2, v0, v1, v2 of the same
/// particles): the f32 sweep's write-back into the f64 state, from the row while it is in
/// cache; `None` in f64 (and wherever nothing is to be written back).
pub(super) type WriteBack<'a> = Option<[&'a mut [f64]; 6]>;

/// Gravity and the symplectic-Euler update of one row in place (see [`update`]), and the row's
/// sums ([`row_sums`]) while it is in cache. `stream`: see [`update`].
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn update_row<R: Lanes>(
    f: [&[R]; 3],
    h: [&mut [R]; 3],
    x: [&mut [R]; 3],
    v: [&mut [R]; 3],
    w: &[R],
    gravity: [R; 3],
    dt: R,
    back: WriteBack,
    stream: bool,
) -> [f64; 4] {
    let [x0, x1, x2] = x;
    let [v0, v1, v2] = v;
    update(
        f,
        h,
        [&mut *x0, &mut *x1, &mut *x2],
        [&mut *v0, &mut *v1, &mut *v2],
        w,
        gravity,
        dt,
        back,
        stream,
    );
    row_sums([x0, x1, x2], [v0, v1, v2])
}

/// Gravity and the symplectic-Euler update of particles in place: v ← v + dt ((f + h) w + g)
/// (g only where w > 0), x ← x + dt v; `h` (the far ends' forces of in-row springs) is zeroed
/// for the next step. Each particle on its own: any span of particles gives the same bits.
/// With `back`, the new x and v are also written there in f64 (exactly); `stream`: with
/// stores that do not read the lines first nor keep them in cache ([`Lanes::widen_into`]: for
/// a state larger than the caches, which no one reads before the next step writes it again).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn update<R: Lanes>(
    f: [&[R]; 3],
    h: [&mut [R]; 3],
    x: [&mut [R]; 3],
    v: [&mut [R]; 3],
    w: &[R],
    gravity: [R; 3],
    dt: R,
    mut back: WriteBack,
    stream: bool,
) {
    let n = w.len();
    for (a, ((h, xs), vs)) in h.into_iter().zip(x).zip(v).enumerate() {
        let g = gravity[a];
        let f = &f[a][..n];
        let (h, xs, vs) = (&mut h[..n], &mut xs[..n], &mut vs[..n]);
        // Two simple passes (in L1 by now), each of which vectorises.
        for (((v, &f), h), &w) in vs.iter_mut().zip(f).zip(h.iter_mut()).zip(w) {
            *v = kick(*v, f, *h, w, g, dt);
            *h = R::ZERO;
        }
        for (x, &v) in xs.iter_mut().zip(vs.iter()) {
            *x += dt * v;
        }
        write_back(&mut back, a, xs, vs, stream);
    }
}

/// One particle's new velocity in symplectic Euler: v + dt ((f + h) w + g), g only where
/// w > 0 (a pinned particle feels no gravity). Every sweep's update takes it from here, so
/// they agree to the bit; the position follows as x + dt v.
#[inline(always)]
pub(super) fn kick<R: Real>(v: R, f: R, h: R, w: R, g: R, dt: R) -> R {
    let gs = if w > R::ZERO { g } else { R::ZERO };
    v + dt * ((f + h) * w + gs)
}

/// Axis `a`'s new positions and velocities written into `back` in f64, if there is one
/// ([`WriteBack`]; `stream`: see [`update`]).
#[inline(always)]
pub(super) fn write_back<R: Lanes>(back: &mut WriteBack, a: usize, x: &[R], v: &[R], stream: bool) {
    if let Some(back) = back {
        let (bx, bv) = back.split_at_mut(3);
        R::widen_into(&mut bx[a][..x.len()], x, stream);
        R::widen_into(&mut bv[a][..v.len()], v, stream);
    }
}

/// A row's Σ|v|² and Σx per axis: eight lanes from the row's start in a fixed order, so they
/// vectorise and give the same bits whatever the thread count. They also stand for the finite
/// check: a NaN or an infinity in the row makes them non-finite (v² ≥ 0 never cancels; so do
/// |v| > 1e154 and an overflowing Σx, which only an exploded state reaches). Where the build
/// has AVX-512F, the same sums (the same bits) with the lanes in registers
/// ([`super::avx512::row_sums`]); else [`super::lanes::portable_row_sums`].
#[inline(always)]
pub(super) fn row_sums<R: Lanes>(x: [&[R]; 3], v: [&[R]; 3]) -> [f64; 4] {
    R::row_sums(x, v)
}

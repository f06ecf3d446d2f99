//! The spring loop in explicit AVX-512, for rows with relative damping: eight f64 lanes or
//! sixteen f32 lanes a vector (LLVM's tuning for these CPUs keeps its own vectorised loops at
//! 256 bits). In f64, for rows with every spring whole, 1/l comes from the 14-bit reciprocal
//! square root refined by two Newton steps (relative error about 3e-16, measured against
//! sqrt and division), so the loop never waits on the divider. In f32, for any row, 1/l is the
//! exact square root and division, and a row with broken springs is multiplied by its alive
//! mask, each operation the portable loop's in the same order ([`super::kernel::spring_row`],
//! [`super::spring::SpringLaw::force_in`]): the same bits, sixteen springs at a time.
//!
//! A row's last `len % lanes` springs take one masked pass of the same arithmetic (a portable
//! tail cost as much as the vectors before it on the report's 20-wide rows); which springs
//! those are depends on the row alone, so every spring is computed the same way whatever the
//! band cut. Each row's arrays are checked once to hold its springs, and the loop then loads
//! and stores through pointers, without a bounds check a vector (those checks, and the
//! pointer and length reloads they need, cost a quarter of the step). (One of the workspace's
//! two `unsafe` modules, with `waves::stream`: vector loads and stores within checked slices,
//! masked ones touching only the lanes their mask selects, and intrinsics in a module built
//! only for AVX-512F targets.)
//!
//! Beside the loop: a row's sums for the divergence watch ([`row_sums`], the portable sums'
//! bits with the lanes in registers) and the f32 write-back's streaming stores
//! ([`widen_streaming`]).
#![allow(unsafe_code)]

use super::kernel::{Both, Put, SpringRow, Tgt};
use super::real::Real;
use std::arch::x86_64::*;
use std::marker::PhantomData;

// The f32 loop's bits equal the portable loop's only if that one's `Real::fma` is fused too,
// which it is where the build has FMA (every AVX-512F target does; this says so at compile time).
const _: () = assert!(cfg!(target_feature = "fma"));

/// One 512-bit vector of a float type, and what the spring loop does with it. A mask's low
/// `LANES` bits select lanes; the loads and stores take a pointer checked by the caller.
///
/// # Safety
/// `LANES` is the number of floats `ld` reads and `st` writes, `FULL` has exactly its low
/// `LANES` bits set, and `ldm` / `stm` touch only the lanes of their mask: the loop's pointer
/// arithmetic relies on it.
pub(crate) unsafe trait Simd: Copy {
    /// The float type of a lane.
    type S: Real;
    /// The l² (f64) or l (f32) at or below which a lane gets no 1/l ([`Simd::inv_len`]).
    const TINY: Self::S;
    /// Lanes a vector.
    const LANES: usize;
    /// Every lane.
    const FULL: u16;
    /// # Safety
    /// `p.add(t)` points at `LANES` readable floats.
    unsafe fn ld(p: *const Self::S, t: usize) -> Self;
    /// The lanes `m` selects (its low n bits) from `p.add(t)`, the others 0.
    ///
    /// # Safety
    /// `p.add(t)` points at n readable floats.
    unsafe fn ldm(p: *const Self::S, t: usize, m: u16) -> Self;
    /// # Safety
    /// `p.add(t)` points at `LANES` writable floats.
    unsafe fn st(p: *mut Self::S, t: usize, v: Self);
    /// Stores the lanes `m` selects (its low n bits).
    ///
    /// # Safety
    /// `p.add(t)` points at n writable floats.
    unsafe fn stm(p: *mut Self::S, t: usize, m: u16, v: Self);
    /// Every lane where `m` is [`Simd::FULL`] (one whole load), else the lanes of `m`.
    ///
    /// # Safety
    /// As [`Simd::ldm`]'s (as [`Simd::ld`]'s for a full mask).
    #[inline(always)]
    unsafe fn load(p: *const Self::S, t: usize, m: u16) -> Self {
        // SAFETY: the contract.
        unsafe {
            if m == Self::FULL {
                Self::ld(p, t)
            } else {
                Self::ldm(p, t, m)
            }
        }
    }
    /// Every lane where `m` is [`Simd::FULL`] (one whole store), else the lanes of `m`.
    ///
    /// # Safety
    /// As [`Simd::stm`]'s (as [`Simd::st`]'s for a full mask).
    #[inline(always)]
    unsafe fn store(p: *mut Self::S, t: usize, m: u16, v: Self) {
        // SAFETY: the contract.
        unsafe {
            if m == Self::FULL {
                Self::st(p, t, v);
            } else {
                Self::stm(p, t, m, v);
            }
        }
    }
    fn splat(x: Self::S) -> Self;
    fn add(a: Self, b: Self) -> Self;
    fn sub(a: Self, b: Self) -> Self;
    fn mul(a: Self, b: Self) -> Self;
    /// a b + c, rounded once.
    fn fma(a: Self, b: Self, c: Self) -> Self;
    /// The lanes of `m` where a > b (false for a NaN).
    fn gt(m: u16, a: Self, b: Self) -> u16;
    /// 1/l from l² in the lanes `m` selects, 0 in the lanes `m` leaves out and where the
    /// spring has no length: in f64 where l² ≤ [`Simd::TINY`] (1e-300), in f32 where l ≤ its
    /// `TINY` (0, as the portable loop's `l > 0`). A NaN l² (a NaN position, whose force is
    /// NaN anyway) gives NaN in f64, 0 in f32.
    fn inv_len(l2: Self, m: u16) -> Self;
}

/// Eight f64 lanes. 1/l by the reciprocal square root and two Newton steps.
#[derive(Clone, Copy)]
pub(crate) struct F64x8(__m512d);

/// Sixteen f32 lanes. 1/l by the exact square root and division (the portable loop's bits).
#[derive(Clone, Copy)]
pub(crate) struct F32x16(__m512);

// SAFETY (every intrinsic below): this module is compiled only when the build targets
// AVX-512F (the cfg in `net/mod.rs`), so the CPU running it has the instructions; the memory
// ones are within what each function's contract makes readable or writable (an unaligned
// access needs no alignment, and a masked one neither reads, writes nor faults on a lane its
// mask leaves out).
// SAFETY: 8 f64 lanes, FULL = 8 bits, the masked intrinsics touch only their mask's lanes.
unsafe impl Simd for F64x8 {
    type S = f64;
    const TINY: f64 = 1e-300;
    const LANES: usize = 8;
    const FULL: u16 = 0xFF;
    #[inline(always)]
    unsafe fn ld(p: *const f64, t: usize) -> F64x8 {
        F64x8(unsafe { _mm512_loadu_pd(p.add(t)) })
    }
    #[inline(always)]
    unsafe fn ldm(p: *const f64, t: usize, m: u16) -> F64x8 {
        F64x8(unsafe { _mm512_maskz_loadu_pd(m as u8, p.add(t)) })
    }
    #[inline(always)]
    unsafe fn st(p: *mut f64, t: usize, v: F64x8) {
        unsafe { _mm512_storeu_pd(p.add(t), v.0) }
    }
    #[inline(always)]
    unsafe fn stm(p: *mut f64, t: usize, m: u16, v: F64x8) {
        unsafe { _mm512_mask_storeu_pd(p.add(t), m as u8, v.0) }
    }
    #[inline(always)]
    fn splat(x: f64) -> F64x8 {
        F64x8(unsafe { _mm512_set1_pd(x) })
    }
    #[inline(always)]
    fn add(a: F64x8, b: F64x8) -> F64x8 {
        F64x8(unsafe { _mm512_add_pd(a.0, b.0) })
    }
    #[inline(always)]
    fn sub(a: F64x8, b: F64x8) -> F64x8 {
        F64x8(unsafe { _mm512_sub_pd(a.0, b.0) })
    }
    #[inline(always)]
    fn mul(a: F64x8, b: F64x8) -> F64x8 {
        F64x8(unsafe { _mm512_mul_pd(a.0, b.0) })
    }
    #[inline(always)]
    fn fma(a: F64x8, b: F64x8, c: F64x8) -> F64x8 {
        F64x8(unsafe { _mm512_fmadd_pd(a.0, b.0, c.0) })
    }
    #[inline(always)]
    fn gt(m: u16, a: F64x8, b: F64x8) -> u16 {
        u16::from(unsafe { _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(m as u8, a.0, b.0) })
    }
    #[inline(always)]
    fn inv_len(l2: F64x8, m: u16) -> F64x8 {
        let whole = Self::gt(m, l2, Self::splat(Self::TINY)) as u8;
        unsafe {
            let mut y = _mm512_maskz_rsqrt14_pd(whole, l2.0);
            let hl2 = _mm512_mul_pd(_mm512_set1_pd(0.5), l2.0);
            for _ in 0..2 {
                let yy = _mm512_mul_pd(y, y);
                y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hl2, yy, _mm512_set1_pd(1.5)));
            }
            F64x8(y)
        }
    }
}

// SAFETY: 16 f32 lanes, FULL = 16 bits, the masked intrinsics touch only their mask's lanes.
unsafe impl Simd for F32x16 {
    type S = f32;
    const TINY: f32 = 0.0;
    const LANES: usize = 16;
    const FULL: u16 = 0xFFFF;
    #[inline(always)]
    unsafe fn ld(p: *const f32, t: usize) -> F32x16 {
        F32x16(unsafe { _mm512_loadu_ps(p.add(t)) })
    }
    #[inline(always)]
    unsafe fn ldm(p: *const f32, t: usize, m: u16) -> F32x16 {
        F32x16(unsafe { _mm512_maskz_loadu_ps(m, p.add(t)) })
    }
    #[inline(always)]
    unsafe fn st(p: *mut f32, t: usize, v: F32x16) {
        unsafe { _mm512_storeu_ps(p.add(t), v.0) }
    }
    #[inline(always)]
    unsafe fn stm(p: *mut f32, t: usize, m: u16, v: F32x16) {
        unsafe { _mm512_mask_storeu_ps(p.add(t), m, v.0) }
    }
    #[inline(always)]
    fn splat(x: f32) -> F32x16 {
        F32x16(unsafe { _mm512_set1_ps(x) })
    }
    #[inline(always)]
    fn add(a: F32x16, b: F32x16) -> F32x16 {
        F32x16(unsafe { _mm512_add_ps(a.0, b.0) })
    }
    #[inline(always)]
    fn sub(a: F32x16, b: F32x16) -> F32x16 {
        F32x16(unsafe { _mm512_sub_ps(a.0, b.0) })
    }
    #[inline(always)]
    fn mul(a: F32x16, b: F32x16) -> F32x16 {
        F32x16(unsafe { _mm512_mul_ps(a.0, b.0) })
    }
    #[inline(always)]
    fn fma(a: F32x16, b: F32x16, c: F32x16) -> F32x16 {
        F32x16(unsafe { _mm512_fmadd_ps(a.0, b.0, c.0) })
    }
    #[inline(always)]
    fn gt(m: u16, a: F32x16, b: F32x16) -> u16 {
        unsafe { _mm512_mask_cmp_ps_mask::<_CMP_GT_OQ>(m, a.0, b.0) }
    }
    /// l = √l², and 1/l where l > `TINY` = 0, as the portable loop does.
    #[inline(always)]
    fn inv_len(l2: F32x16, m: u16) -> F32x16 {
        unsafe {
            let l = _mm512_sqrt_ps(l2.0);
            let pos = Self::gt(m, F32x16(l), Self::splat(Self::TINY));
            F32x16(_mm512_maskz_div_ps(pos, _mm512_set1_ps(1.0), l))
        }
    }
}

/// Where the forces of springs t..t + `LANES` go.
///
/// # Safety
/// `holds(len)` is true only if every array `put` writes holds at least `len` entries.
pub(crate) unsafe trait Wide<V: Simd> {
    /// Whether every array of the sink holds at least `len` entries.
    fn holds(&self, len: usize) -> bool;
    /// The lanes `m` selects (all of them where `m` is [`Simd::FULL`]) of springs t...
    ///
    /// # Safety
    /// t + (bits of `m`) ≤ a `len` that [`Wide::holds`] returned true for.
    unsafe fn put(&mut self, t: usize, f: [V; 3], m: u16);
}

/// `v` ± `f` at lanes t.. of `p`: all of them, or the lanes of `m`.
///
/// # Safety
/// As [`Wide::put`]'s, for the array at `p`.
#[inline(always)]
unsafe fn accumulate<V: Simd>(p: *mut V::S, t: usize, m: u16, f: V, add: bool) {
    // SAFETY: the contract.
    unsafe {
        let old = V::load(p, t, m);
        V::store(p, t, m, if add { V::add(old, f) } else { V::sub(old, f) });
    }
}

// SAFETY (the three sinks): `holds` checks every array `put` writes.
unsafe impl<V: Simd> Wide<V> for Both<'_, V::S> {
    fn holds(&self, len: usize) -> bool {
        self.0.iter().chain(&self.1).all(|s| s.len() >= len)
    }

    #[inline(always)]
    unsafe fn put(&mut self, t: usize, f: [V; 3], m: u16) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY: the contract, for two distinct `&mut` slices (they do not overlap).
            unsafe {
                accumulate(self.0[a].as_mut_ptr(), t, m, f, true);
                accumulate(self.1[a].as_mut_ptr(), t, m, f, false);
            }
        }
    }
}

unsafe impl<V: Simd> Wide<V> for Tgt<'_, V::S> {
    fn holds(&self, len: usize) -> bool {
        self.0.iter().all(|s| s.len() >= len)
    }

    #[inline(always)]
    unsafe fn put(&mut self, t: usize, f: [V; 3], m: u16) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY: the contract.
            unsafe { accumulate(self.0[a].as_mut_ptr(), t, m, f, false) };
        }
    }
}

unsafe impl<V: Simd> Wide<V> for Put<'_, V::S> {
    fn holds(&self, len: usize) -> bool {
        self.0.iter().all(|s| s.len() >= len)
    }

    #[inline(always)]
    unsafe fn put(&mut self, t: usize, f: [V; 3], m: u16) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY: the contract.
            unsafe { V::store(self.0[a].as_mut_ptr(), t, m, f) };
        }
    }
}

/// [`super::spring_row`] for relative damping, `LANES` springs at a time; the row's last
/// `len % LANES` springs in one masked pass of the same arithmetic. `MASKED`: multiply by the
/// alive mask (f32 only: a torn f64 row takes the portable loop). `IN_MASK`: only the springs
/// the row's mask keeps can report a tension over the limit — the flat sweep's row of a whole
/// family (`net/flat.rs`), whose mask is 0 at the wrap-around pairs, pairs of particles no
/// spring joins: their forces are computed like any other (the caller clears them), but a
/// wrap-around pair spans the net's width.
#[inline(always)]
pub(crate) fn springs<V: Simd, S: Wide<V>, const IN_MASK: bool, const MASKED: bool>(
    a: &SpringRow<V::S>,
    mut sink: S,
) -> bool {
    let len = a.mask.len();
    let ins = Inputs::of(a, len);
    assert!(sink.holds(len), "a sink shorter than its row of springs");
    // SAFETY: every input array and every sink array holds `len` entries (checked above);
    // this module is built only for AVX-512F targets, which `lanes` requires.
    unsafe { lanes::<V, S, IN_MASK, MASKED>(a, &ins, &mut sink, len) }
}

/// A row's input arrays as pointers, each checked once to hold the row's springs (and
/// borrowed from the row for as long as the pointers live).
struct Inputs<'a, R> {
    xp: [*const R; 3],
    xq: [*const R; 3],
    vp: [*const R; 3],
    vq: [*const R; 3],
    mask: *const R,
    row: PhantomData<&'a [R]>,
}

impl<'a, R> Inputs<'a, R> {
    /// The pointers of `a`'s arrays; panics unless each holds `len` entries.
    fn of(a: &SpringRow<'a, R>, len: usize) -> Inputs<'a, R> {
        let all = a.xp.iter().chain(&a.xq).chain(&a.vp).chain(&a.vq);
        assert!(
            all.chain([&a.mask]).all(|s| s.len() >= len),
            "an input array shorter than its row of springs"
        );
        let p = |s: [&[R]; 3]| s.map(<[R]>::as_ptr);
        Inputs {
            xp: p(a.xp),
            xq: p(a.xq),
            vp: p(a.vp),
            vq: p(a.vq),
            mask: a.mask.as_ptr(),
            row: PhantomData,
        }
    }
}

/// The row's constants, in lanes.
#[derive(Clone, Copy)]
struct Consts<V> {
    k: V,
    kd: V,
    neg_k_rest: V,
    lim2: V,
}

/// The forces of springs t..t + `LANES` (the lanes `m` selects; the others 0) and the lanes
/// whose tension may exceed the limit. `IN_MASK`: a lane counts only where the row's mask is
/// positive; `MASKED`: the elastic and damping coefficients multiplied by the mask.
///
/// # Safety
/// Lanes t..t + (bits of `m`) of every input array are readable (`Inputs::of` checked the
/// arrays hold `len` entries; the caller, that t + bits ≤ `len`).
#[inline(always)]
unsafe fn forces<V: Simd, const IN_MASK: bool, const MASKED: bool>(
    p: &Inputs<'_, V::S>,
    t: usize,
    m: u16,
    c: &Consts<V>,
) -> ([V; 3], u16) {
    // SAFETY: the contract.
    let load = |s: *const V::S| unsafe { V::load(s, t, m) };
    let dx = |i: usize| V::sub(load(p.xq[i]), load(p.xp[i]));
    let d = [dx(0), dx(1), dx(2)];
    let l2 = V::fma(d[0], d[0], V::fma(d[1], d[1], V::mul(d[2], d[2])));
    let mask = if IN_MASK || MASKED {
        load(p.mask)
    } else {
        V::splat(V::S::ONE)
    };
    let zero = V::splat(V::S::ZERO);
    let counted = if IN_MASK || MASKED {
        V::gt(m, mask, zero)
    } else {
        m
    };
    let over = V::gt(counted, l2, c.lim2);
    let y = V::inv_len(l2, m);
    // k (l − L) / l = k − k L / l
    let mut e = V::fma(c.neg_k_rest, y, c.k);
    let mut kd = c.kd;
    if MASKED {
        e = V::mul(e, mask);
        kd = V::mul(kd, mask);
    }
    let fi = |i: usize| {
        let dv = V::sub(load(p.vq[i]), load(p.vp[i]));
        V::fma(e, d[i], V::mul(kd, dv))
    };
    ([fi(0), fi(1), fi(2)], over)
}

/// Springs 0..len of the row: whole vectors, two at a time (two independent chains for the
/// core to overlap: one vector's chain, from the loads through 1/l to the force, is far
/// longer than its throughput), then the last ones masked. `IN_MASK`: a tension over the
/// limit counts only where the row's mask is positive; `MASKED`: see [`forces`].
///
/// # Safety
/// Every array of `p` and of `sink` holds at least `len` entries.
#[target_feature(enable = "avx512f")]
unsafe fn lanes<V: Simd, S: Wide<V>, const IN_MASK: bool, const MASKED: bool>(
    a: &SpringRow<V::S>,
    p: &Inputs<'_, V::S>,
    sink: &mut S,
    len: usize,
) -> bool {
    let of = <V::S as Real>::of;
    let (k, kd, rest) = (of(a.law.stiffness), of(a.law.damping), of(a.rest));
    let c = Consts {
        k: V::splat(k),
        kd: V::splat(kd),
        neg_k_rest: V::splat(-(k * rest)),
        lim2: V::splat(<V::S as Real>::tear_bound(a.tension_limit2())),
    };
    let n = V::LANES;
    let mut over = 0u16;
    let mut t = 0;
    // SAFETY (each block below): t + 2n ≤ len, t + n ≤ len, or t + (bits of m) = len, and
    // every array holds `len` entries (the contract).
    while t + 2 * n <= len {
        let (f0, o0) = unsafe { forces::<V, IN_MASK, MASKED>(p, t, V::FULL, &c) };
        let (f1, o1) = unsafe { forces::<V, IN_MASK, MASKED>(p, t + n, V::FULL, &c) };
        over |= o0 | o1;
        unsafe {
            sink.put(t, f0, V::FULL);
            sink.put(t + n, f1, V::FULL);
        }
        t += 2 * n;
    }
    while t < len {
        // All lanes, or the row's last len − t.
        let left = len - t;
        let m = if left >= n {
            V::FULL
        } else {
            (1u16 << left) - 1
        };
        let (f, o) = unsafe { forces::<V, IN_MASK, MASKED>(p, t, m, &c) };
        over |= o;
        unsafe { sink.put(t, f, m) };
        t += n;
    }
    over != 0
}

/// `dst[i] = src[i]` widened to f64, the 64-byte lines of `dst` that it covers whole written
/// with non-temporal stores (no read of the line first), then a store fence.
pub(crate) fn widen_streaming(dst: &mut [f64], src: &[f32]) {
    let n = dst.len().min(src.len());
    let (dst, src) = (&mut dst[..n], &src[..n]);
    let head = dst.as_ptr().align_offset(64).min(n);
    for (d, &s) in dst[..head].iter_mut().zip(&src[..head]) {
        *d = f64::from(s);
    }
    let mut t = head;
    while t + 8 <= n {
        // SAFETY: t + 8 ≤ n, so 8 floats are readable at src[t..] and 8 f64s writable at
        // dst[t..], which is 64-byte aligned (head aligned it, and t − head is a multiple of
        // 8); AVX-512F as in the module.
        unsafe {
            let w = _mm512_cvtps_pd(_mm256_loadu_ps(src.as_ptr().add(t)));
            _mm512_stream_pd(dst.as_mut_ptr().add(t), w);
        }
        t += 8;
    }
    for (d, &s) in dst[t..].iter_mut().zip(&src[t..]) {
        *d = f64::from(s);
    }
    // SAFETY: a fence has no operands; SSE, which every x86-64 has.
    unsafe { _mm_sfence() };
}

/// A float type whose eight consecutive values load as eight f64 lanes (exactly: f32 → f64).
///
/// # Safety
/// `ld8` reads only the lanes its mask selects: [`row_sums`]' tail relies on it.
pub(crate) unsafe trait Eight: Real {
    /// The values at `p.add(t)` selected by `m` (its low bits), widened; the others +0.
    ///
    /// # Safety
    /// `p.add(t)` points at as many readable floats as `m` selects from its lowest bit.
    unsafe fn ld8(p: *const Self, t: usize, m: u8) -> __m512d;
}

// SAFETY: a whole load for the full mask, else a masked one (no access to other lanes).
unsafe impl Eight for f64 {
    #[inline(always)]
    unsafe fn ld8(p: *const f64, t: usize, m: u8) -> __m512d {
        unsafe {
            if m == 0xFF {
                _mm512_loadu_pd(p.add(t))
            } else {
                _mm512_maskz_loadu_pd(m, p.add(t))
            }
        }
    }
}

// SAFETY: as for f64, eight f32s.
unsafe impl Eight for f32 {
    #[inline(always)]
    unsafe fn ld8(p: *const f32, t: usize, m: u8) -> __m512d {
        unsafe {
            let h = if m == 0xFF {
                _mm256_loadu_ps(p.add(t))
            } else {
                _mm256_maskz_loadu_ps(m, p.add(t))
            };
            _mm512_cvtps_pd(h)
        }
    }
}

/// A row's Σ|v|² and Σx per axis with [`super::update::row_sums`]'s bits: the same eight
/// lanes from the row's start, each summed in the same order (axis by axis, `v * v` rounded
/// before the add), with the row's last `nx % 8` values one masked load whose missing lanes
/// are +0. Adding +0 changes no lane: each starts at +0 and no sum from +0 becomes −0 (in
/// round-to-nearest x + y is −0 only when both are), and x + 0 = x for every other x, NaN
/// and the infinities included. The lanes stay in registers; the portable loop's scalar
/// tail wrote them through memory, whose reloads as whole vectors stalled (a quarter of a
/// 20 × 20 step).
#[inline(always)]
pub(crate) fn row_sums<R: Eight>(x: [&[R]; 3], v: [&[R]; 3]) -> [f64; 4] {
    let nx = x[0].len();
    for s in x.iter().chain(&v) {
        assert!(
            s.len() >= nx,
            "a row's sums given arrays shorter than its x"
        );
    }
    let (full, rest) = (nx - nx % 8, (nx % 8) as u32);
    let tail = ((1u32 << rest) - 1) as u8;
    // SAFETY: every array holds nx values (checked above): the whole loads read t..t + 8 with
    // t + 8 ≤ full ≤ nx, the masked one the nx % 8 values from full; AVX-512F as in the module.
    unsafe {
        let mut v2 = _mm512_setzero_pd();
        let mut sx = [_mm512_setzero_pd(); 3];
        for (a, (xs, vs)) in x.into_iter().zip(v).enumerate() {
            let (xp, vp) = (xs.as_ptr(), vs.as_ptr());
            let mut t = 0;
            while t < full {
                let w = R::ld8(vp, t, 0xFF);
                v2 = _mm512_add_pd(v2, _mm512_mul_pd(w, w));
                sx[a] = _mm512_add_pd(sx[a], R::ld8(xp, t, 0xFF));
                t += 8;
            }
            // The last nx % 8 (where there are none, a load of no lane: +0 added).
            let w = R::ld8(vp, full, tail);
            v2 = _mm512_add_pd(v2, _mm512_mul_pd(w, w));
            sx[a] = _mm512_add_pd(sx[a], R::ld8(xp, full, tail));
        }
        let lanes = |l: __m512d| {
            let mut o = [0.0; 8];
            _mm512_storeu_pd(o.as_mut_ptr(), l);
            super::real::lane_sum(&o)
        };
        [lanes(v2), lanes(sx[0]), lanes(sx[1]), lanes(sx[2])]
    }
}

#[cfg(test)]
#[path = "avx512_tests.rs"]
mod tests;

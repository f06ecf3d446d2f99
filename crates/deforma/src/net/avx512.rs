//! The spring loop in explicit AVX-512 (eight f64 lanes; LLVM's tuning for these CPUs keeps
//! its own vectorised loops at four), for rows with every spring whole and relative damping.
//! 1/l comes from the 14-bit reciprocal square root refined by two Newton steps (relative
//! error about 3e-16, measured against sqrt and division), so the loop never waits on the
//! divider. A row's last `len % 8` springs take one masked pass of the same arithmetic (a
//! portable tail cost as much as the vectors before it on the report's 20-wide rows); which
//! springs those are depends on the row alone, so every spring is computed the same way
//! whatever the band cut. (One of the workspace's two `unsafe` modules, with `waves::stream`:
//! vector loads and stores of bounds-checked slices, masked ones touching only the lanes
//! their mask selects, and intrinsics in a module built only for AVX-512F targets.)
#![allow(unsafe_code)]

use super::kernel::{Both, Put, SpringRow, Tgt};
use std::arch::x86_64::*;

/// Lanes t..t + 8 of `s`.
#[inline(always)]
fn ld(s: &[f64], t: usize) -> __m512d {
    let s = &s[t..t + 8];
    // SAFETY: `s` has exactly 8 elements (the index above checked it), 64 readable bytes;
    // an unaligned load needs no alignment. This module is compiled only when the build
    // targets AVX-512F (the cfg above), so the CPU running it has the instruction.
    unsafe { _mm512_loadu_pd(s.as_ptr()) }
}

/// Stores `v` into lanes t..t + 8 of `s`.
#[inline(always)]
fn st(s: &mut [f64], t: usize, v: __m512d) {
    let s = &mut s[t..t + 8];
    // SAFETY: as in `ld`, with 64 writable bytes.
    unsafe { _mm512_storeu_pd(s.as_mut_ptr(), v) }
}

/// Lanes t..t + n of `s`, n the number of bits of `m` (its low bits: a row's last springs),
/// the others 0.
#[inline(always)]
fn ldm(s: &[f64], t: usize, m: __mmask8) -> __m512d {
    let s = &s[t..t + m.count_ones() as usize];
    // SAFETY: `m` selects lanes 0..n, and `s` has those n elements; an AVX-512 masked load
    // neither reads nor faults on a lane its mask leaves out. AVX-512F as in `ld`.
    unsafe { _mm512_maskz_loadu_pd(m, s.as_ptr()) }
}

/// Stores the lanes of `v` that `m` selects (its low n bits) into s[t..t + n].
#[inline(always)]
fn stm(s: &mut [f64], t: usize, m: __mmask8, v: __m512d) {
    let s = &mut s[t..t + m.count_ones() as usize];
    // SAFETY: as in `ldm`, with the n selected lanes writable; the others are not written.
    unsafe { _mm512_mask_storeu_pd(s.as_mut_ptr(), m, v) }
}

/// Where the forces of springs t..t + 8 go.
pub(crate) trait Wide {
    fn put8(&mut self, t: usize, f: [__m512d; 3]);
    /// The lanes `m` selects (its low bits) of springs t.. only.
    fn put_masked(&mut self, t: usize, f: [__m512d; 3], m: __mmask8);
}

impl Wide for Both<'_> {
    #[inline(always)]
    fn put8(&mut self, t: usize, f: [__m512d; 3]) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY (the intrinsics): this module is built only for AVX-512F targets.
            let (s, d) = unsafe {
                (
                    _mm512_add_pd(ld(self.0[a], t), f),
                    _mm512_sub_pd(ld(self.1[a], t), f),
                )
            };
            st(self.0[a], t, s);
            st(self.1[a], t, d);
        }
    }

    #[inline(always)]
    fn put_masked(&mut self, t: usize, f: [__m512d; 3], m: __mmask8) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY (the intrinsics): this module is built only for AVX-512F targets.
            let (s, d) = unsafe {
                (
                    _mm512_add_pd(ldm(self.0[a], t, m), f),
                    _mm512_sub_pd(ldm(self.1[a], t, m), f),
                )
            };
            stm(self.0[a], t, m, s);
            stm(self.1[a], t, m, d);
        }
    }
}

impl Wide for Tgt<'_> {
    #[inline(always)]
    fn put8(&mut self, t: usize, f: [__m512d; 3]) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY: as for `Both`.
            let d = unsafe { _mm512_sub_pd(ld(self.0[a], t), f) };
            st(self.0[a], t, d);
        }
    }

    #[inline(always)]
    fn put_masked(&mut self, t: usize, f: [__m512d; 3], m: __mmask8) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY: as for `Both`.
            let d = unsafe { _mm512_sub_pd(ldm(self.0[a], t, m), f) };
            stm(self.0[a], t, m, d);
        }
    }
}

impl Wide for Put<'_> {
    #[inline(always)]
    fn put8(&mut self, t: usize, f: [__m512d; 3]) {
        for (a, f) in f.into_iter().enumerate() {
            st(self.0[a], t, f);
        }
    }

    #[inline(always)]
    fn put_masked(&mut self, t: usize, f: [__m512d; 3], m: __mmask8) {
        for (a, f) in f.into_iter().enumerate() {
            stm(self.0[a], t, m, f);
        }
    }
}

/// [`super::spring_row`] for whole springs and relative damping, eight at a time; the row's
/// last `len % 8` springs in one masked pass of the same arithmetic.
#[inline(always)]
pub(crate) fn springs<S: Wide>(a: &SpringRow, mut sink: S) -> bool {
    // SAFETY: this module is built only for AVX-512F targets, which `lanes` requires.
    unsafe { lanes::<S, false>(a, &mut sink, a.mask.len()) }
}

/// [`springs`] over the flat sweep's row of a whole family (`net/flat.rs`), whose mask is 0 at
/// the wrap-around pairs, pairs of particles no spring joins: their forces are computed like
/// any other (the caller clears them), but only the springs the mask keeps can report a tension
/// over the limit (a wrap-around pair spans the net's width).
#[inline(always)]
pub(crate) fn springs_in_mask(a: &SpringRow, mut sink: Put) -> bool {
    // SAFETY: as in `springs`.
    unsafe { lanes::<Put, true>(a, &mut sink, a.mask.len()) }
}

/// Springs 0..len of the row: whole vectors of 8, then the last ones masked. `IN_MASK`: a
/// tension over the limit counts only where the row's mask is positive.
#[target_feature(enable = "avx512f")]
fn lanes<S: Wide, const IN_MASK: bool>(a: &SpringRow, sink: &mut S, len: usize) -> bool {
    let (k, kd, rest) = (a.law.stiffness, a.law.damping, a.rest);
    let lim2 = a.tension_limit2();
    let (vk, vkd, vnkr) = (
        _mm512_set1_pd(k),
        _mm512_set1_pd(kd),
        _mm512_set1_pd(-k * rest),
    );
    let (half, three_halves) = (_mm512_set1_pd(0.5), _mm512_set1_pd(1.5));
    let (vlim2, tiny) = (_mm512_set1_pd(lim2), _mm512_set1_pd(1e-300));
    let mut over: u8 = 0;
    let mut t = 0;
    while t < len {
        // All eight lanes, or the row's last len − t.
        let left = len - t;
        let m: __mmask8 = if left >= 8 { 0xFF } else { (1u8 << left) - 1 };
        let load = |s: &[f64]| if m == 0xFF { ld(s, t) } else { ldm(s, t, m) };
        let d: [__m512d; 3] = std::array::from_fn(|c| _mm512_sub_pd(load(a.xq[c]), load(a.xp[c])));
        let l2 = _mm512_fmadd_pd(
            d[0],
            d[0],
            _mm512_fmadd_pd(d[1], d[1], _mm512_mul_pd(d[2], d[2])),
        );
        let counted = if IN_MASK {
            _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(m, load(a.mask), _mm512_setzero_pd())
        } else {
            m
        };
        over |= _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(counted, l2, vlim2);
        // 1/l, 0 where l² ≤ 1e-300 (coincident ends: no direction, no elastic force).
        let whole = _mm512_mask_cmp_pd_mask::<_CMP_GT_OQ>(m, l2, tiny);
        let mut y = _mm512_maskz_rsqrt14_pd(whole, l2);
        let hl2 = _mm512_mul_pd(half, l2);
        for _ in 0..2 {
            y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hl2, _mm512_mul_pd(y, y), three_halves));
        }
        // k (l − L) / l = k − k L / l
        let e = _mm512_fmadd_pd(vnkr, y, vk);
        let f: [__m512d; 3] = std::array::from_fn(|c| {
            let dv = _mm512_sub_pd(load(a.vq[c]), load(a.vp[c]));
            _mm512_fmadd_pd(e, d[c], _mm512_mul_pd(vkd, dv))
        });
        if m == 0xFF {
            sink.put8(t, f);
        } else {
            sink.put_masked(t, f, m);
        }
        t += 8;
    }
    over != 0
}

//! The spring loop in explicit AVX-512 (eight f64 lanes; LLVM's tuning for these CPUs keeps
//! its own vectorised loops at four), for rows with every spring whole and relative damping.
//! 1/l comes from the 14-bit reciprocal square root refined by two Newton steps (relative
//! error about 3e-16, measured against sqrt and division), so the loop never waits on the
//! divider. A row's last `len % 8` springs take the portable loop; which springs those are
//! depends on the row alone, so every spring is computed the same way whatever the band cut.
//! (One of the workspace's two `unsafe` modules, with `waves::stream`: vector loads and stores of bounds-checked 8-element
//! slices, and intrinsics in a module built only for AVX-512F targets.)
#![allow(unsafe_code)]

use super::kernel::{spring_row, Both, Sink, SpringRow, Src, Tgt};
use std::arch::x86_64::*;

/// A sink that adds `off` to the spring index (for a row's tail, run on its own sub-row).
struct Offset<'a, S: Sink>(&'a mut S, usize);

impl<S: Sink> Sink for Offset<'_, S> {
    #[inline(always)]
    fn put(&mut self, t: usize, f: [f64; 3]) {
        self.0.put(t + self.1, f);
    }
}

/// The springs `from..` of a row, as a row of their own.
fn tail<'a>(a: &SpringRow<'a>, from: usize) -> SpringRow<'a> {
    let cut = |s: [&'a [f64]; 3]| [&s[0][from..], &s[1][from..], &s[2][from..]];
    SpringRow {
        xp: cut(a.xp),
        xq: cut(a.xq),
        vp: cut(a.vp),
        vq: cut(a.vq),
        mask: &a.mask[from..],
        ..*a
    }
}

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

/// Where the forces of springs t..t + 8 go.
pub(crate) trait Wide {
    fn put8(&mut self, t: usize, f: [__m512d; 3]);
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
}

impl Wide for Src<'_> {
    #[inline(always)]
    fn put8(&mut self, t: usize, f: [__m512d; 3]) {
        for (a, f) in f.into_iter().enumerate() {
            // SAFETY: as for `Both`.
            let s = unsafe { _mm512_add_pd(ld(self.0[a], t), f) };
            st(self.0[a], t, s);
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
}

/// [`super::spring_row`] for whole springs and relative damping, eight at a time.
#[inline(always)]
pub(crate) fn springs<S: Sink + Wide>(a: &SpringRow, mut sink: S) -> bool {
    let len = a.mask.len();
    let full = len - len % 8;
    // SAFETY: this module is built only for AVX-512F targets, which `lanes` requires.
    let mut over = unsafe { lanes(a, &mut sink, full) };
    if full < len {
        over |= spring_row::<false, false, _>(&tail(a, full), Offset(&mut sink, full));
    }
    over
}

/// Springs 0..full (a multiple of 8) of the row.
#[target_feature(enable = "avx512f")]
fn lanes<S: Wide>(a: &SpringRow, sink: &mut S, full: usize) -> bool {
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
    while t < full {
        let d: [__m512d; 3] =
            std::array::from_fn(|c| _mm512_sub_pd(ld(a.xq[c], t), ld(a.xp[c], t)));
        let l2 = _mm512_fmadd_pd(
            d[0],
            d[0],
            _mm512_fmadd_pd(d[1], d[1], _mm512_mul_pd(d[2], d[2])),
        );
        over |= _mm512_cmp_pd_mask::<_CMP_GT_OQ>(l2, vlim2);
        // 1/l, 0 where l² ≤ 1e-300 (coincident ends: no direction, no elastic force).
        let whole = _mm512_cmp_pd_mask::<_CMP_GT_OQ>(l2, tiny);
        let mut y = _mm512_maskz_rsqrt14_pd(whole, l2);
        let hl2 = _mm512_mul_pd(half, l2);
        for _ in 0..2 {
            y = _mm512_mul_pd(y, _mm512_fnmadd_pd(hl2, _mm512_mul_pd(y, y), three_halves));
        }
        // k (l − L) / l = k − k L / l
        let e = _mm512_fmadd_pd(vnkr, y, vk);
        let f: [__m512d; 3] = std::array::from_fn(|c| {
            let dv = _mm512_sub_pd(ld(a.vq[c], t), ld(a.vp[c], t));
            _mm512_fmadd_pd(e, d[c], _mm512_mul_pd(vkd, dv))
        });
        sink.put8(t, f);
        t += 8;
    }
    over != 0
}

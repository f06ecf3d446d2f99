//! The row loop each sweep calls, per float type ([`Lanes`]): where the build has AVX-512F, the
//! AVX-512 loop (`avx512.rs`) for f64 rows with every spring whole and relative damping and for
//! every f32 row with relative damping (whole or torn: in f32 it has the portable loop's bits);
//! the portable loop ([`spring_row`], `kernel.rs`) for every other row. The banded sweep
//! (`fused.rs`) and the flat one (`flat.rs`) both dispatch through it, so a spring takes the
//! same loop, and has the same bits, in either.

use super::kernel::{spring_row, Both, Put, Sink, SpringRow, Tgt};
use super::real::{lane_sum, Real};

/// The row loop for each sink in one precision: where the build has AVX-512F, rows with
/// relative damping take the AVX-512 loop (in f64 only those with every spring whole, the
/// common case); every other row the portable loop ([`spring_row`], which the compiler
/// vectorises to the build's width).
pub(super) trait Lanes: Real + Eight {
    /// Forces on both ends.
    fn both(a: &SpringRow<Self>, intact: bool, axial: bool, sink: Both<Self>) -> bool;
    /// Forces on the far ends only.
    fn tgt(a: &SpringRow<Self>, intact: bool, axial: bool, sink: Tgt<Self>) -> bool;
    /// The flat sweep's loop over a family's springs (`net/flat.rs`), each force stored: the
    /// loop the banded sweep gives a row with every spring whole (`intact`) or not, always
    /// masked by `a.mask` (0 at the wrap-around pairs) as far as the tension check goes.
    fn put(a: &SpringRow<Self>, intact: bool, axial: bool, sink: Put<Self>) -> bool;
    /// Whether the banded sweep's rows of one family may take two different loops (whole and
    /// torn rows, with this damping mode), so the flat sweep must call the loop row by row
    /// for a torn family to give the same bits.
    fn rows_differ(axial: bool) -> bool;
    /// `dst[i] = src[i].wide()` (the f32 sweep's write-back into the f64 state); `stream`:
    /// where the build has AVX-512F, the whole cache lines of `dst` by non-temporal stores, no
    /// read of each line first. For a state larger than the caches that is a third less memory
    /// traffic a particle: the step reads 28 bytes (x, v, 1/m in f32) and writes 24; the
    /// write-back's 48 bytes cost 96 with the read of each line before it is written, 48
    /// without (148 → 100).
    fn widen_into(dst: &mut [f64], src: &[Self], stream: bool);
    /// A row's Σ|v|² and Σx per axis ([`super::update::row_sums`]): where the build has
    /// AVX-512F, [`super::avx512::row_sums`]; else the portable loop. The same bits either way.
    #[inline(always)]
    fn row_sums(x: [&[Self]; 3], v: [&[Self]; 3]) -> [f64; 4] {
        #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
        return super::avx512::row_sums(x, v);
        #[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
        portable_row_sums(x, v)
    }
}

impl Lanes for f64 {
    #[inline(always)]
    fn both(a: &SpringRow, intact: bool, axial: bool, sink: Both) -> bool {
        wide(a, intact, axial, sink)
    }
    #[inline(always)]
    fn tgt(a: &SpringRow, intact: bool, axial: bool, sink: Tgt) -> bool {
        wide(a, intact, axial, sink)
    }
    #[inline(always)]
    fn put(a: &SpringRow, intact: bool, axial: bool, sink: Put) -> bool {
        match (intact, axial) {
            #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
            (true, false) => super::avx512::springs::<F64x8, Put, true, false>(a, sink),
            _ => masked(a, axial, sink),
        }
    }
    fn rows_differ(axial: bool) -> bool {
        cfg!(all(target_arch = "x86_64", target_feature = "avx512f")) && !axial
    }
    /// Never called: no f64 sweep writes back (its state is the f64 one).
    fn widen_into(dst: &mut [f64], src: &[f64], _stream: bool) {
        for (d, &s) in dst.iter_mut().zip(src) {
            *d = s;
        }
    }
}

impl Lanes for f32 {
    #[inline(always)]
    fn both(a: &SpringRow<f32>, intact: bool, axial: bool, sink: Both<f32>) -> bool {
        narrow(a, intact, axial, sink)
    }
    #[inline(always)]
    fn tgt(a: &SpringRow<f32>, intact: bool, axial: bool, sink: Tgt<f32>) -> bool {
        narrow(a, intact, axial, sink)
    }
    #[inline(always)]
    fn put(a: &SpringRow<f32>, _intact: bool, axial: bool, sink: Put<f32>) -> bool {
        #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
        if !axial {
            return super::avx512::springs::<F32x16, Put<f32>, true, true>(a, sink);
        }
        masked(a, axial, sink)
    }
    fn rows_differ(_axial: bool) -> bool {
        false
    }
    #[inline(always)]
    fn widen_into(dst: &mut [f64], src: &[f32], stream: bool) {
        #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
        if stream {
            return super::avx512::widen_streaming(dst, src);
        }
        // Without AVX-512 every write-back takes the plain stores.
        #[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
        let _ = stream;
        for (d, &s) in dst.iter_mut().zip(src) {
            *d = f64::from(s);
        }
    }
}

/// The AVX-512 loop's vectors and sinks (AVX-512 builds).
#[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
use super::avx512::{Eight, F32x16, F64x8, Wide};
/// Nothing to add without AVX-512.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
trait Wide<V> {}
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
impl<T, V> Wide<V> for T {}
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
pub(super) trait Eight {}
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
impl<T> Eight for T {}
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
struct F64x8;
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx512f")))]
struct F32x16;

/// The f64 dispatch: whole rows with relative damping to the AVX-512 loop where the build has
/// AVX-512F, the rest to the portable loop.
#[inline(always)]
fn wide<S: Sink + Wide<F64x8>>(a: &SpringRow, intact: bool, axial: bool, sink: S) -> bool {
    match (intact, axial) {
        #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
        (true, false) => super::avx512::springs::<F64x8, S, false, false>(a, sink),
        _ => portable(a, intact, axial, sink),
    }
}

/// The f32 dispatch: rows with relative damping, whole or torn, to the AVX-512 loop where the
/// build has AVX-512F (exact square root and division, the mask multiplied as the portable
/// loop does: its bits), the rest to the portable loop.
#[inline(always)]
fn narrow<S: Sink<f32> + Wide<F32x16>>(
    a: &SpringRow<f32>,
    intact: bool,
    axial: bool,
    sink: S,
) -> bool {
    #[cfg(all(target_arch = "x86_64", target_feature = "avx512f"))]
    if !axial {
        return if intact {
            super::avx512::springs::<F32x16, S, false, false>(a, sink)
        } else {
            super::avx512::springs::<F32x16, S, false, true>(a, sink)
        };
    }
    portable(a, intact, axial, sink)
}

/// Dispatches to the monomorphised portable loop.
#[inline(always)]
fn portable<R: Real, S: Sink<R>>(a: &SpringRow<R>, intact: bool, axial: bool, sink: S) -> bool {
    match (intact, axial) {
        (true, false) => spring_row::<R, false, false, S>(a, sink),
        (true, true) => spring_row::<R, false, true, S>(a, sink),
        (false, false) => spring_row::<R, true, false, S>(a, sink),
        (false, true) => spring_row::<R, true, true, S>(a, sink),
    }
}

/// The portable loop with the mask applied (a whole spring's force has the unmasked loop's
/// bits: the mask multiplies exactly).
#[inline(always)]
fn masked<R: Real>(a: &SpringRow<R>, axial: bool, sink: Put<R>) -> bool {
    portable(a, false, axial, sink)
}

/// [`super::update::row_sums`] in portable Rust: lane l sums the row's entries l, l + 8, ... of each axis in
/// turn (Σ|v|² over the three axes into the same lanes), then each lane array is summed by
/// [`lane_sum`].
// AVX-512 builds call it from the tests only.
#[cfg_attr(
    all(target_arch = "x86_64", target_feature = "avx512f"),
    allow(dead_code)
)]
#[inline(always)]
pub(super) fn portable_row_sums<R: Real>(x: [&[R]; 3], v: [&[R]; 3]) -> [f64; 4] {
    let nx = x[0].len();
    let mut v2 = [0.0f64; 8];
    let mut sx = [[0.0f64; 8]; 3];
    for (a, (xs, vs)) in x.into_iter().zip(v).enumerate() {
        let (xs, vs) = (&xs[..nx], &vs[..nx]);
        let lanes = &mut sx[a];
        let full = nx - nx % 8;
        for (xs, vs) in xs[..full].chunks_exact(8).zip(vs[..full].chunks_exact(8)) {
            for l in 0..8 {
                let v = vs[l].wide();
                v2[l] += v * v;
                lanes[l] += xs[l].wide();
            }
        }
        for i in full..nx {
            let v = vs[i].wide();
            v2[i - full] += v * v;
            lanes[i - full] += xs[i].wide();
        }
    }
    let sx = sx.map(|l| lane_sum(&l));
    [lane_sum(&v2), sx[0], sx[1], sx[2]]
}

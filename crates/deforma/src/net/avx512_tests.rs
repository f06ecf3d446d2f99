//! The AVX-512 spring loop against the portable one: in f32 the same bits for every sink, every
//! row length (whole pairs of vectors, one vector, the masked tail), whole and torn rows; in
//! f64 the exact law within the reciprocal square root's stated bound. And that bound itself.

use super::*;
use crate::net::kernel::{spring_row, Sink};
use crate::net::spring::SpringLaw;
use crate::net::DampingMode;

/// f64's unit roundoff, 2⁻⁵³.
const U64: f64 = 1.1102230246251565e-16;

/// The bound the module's doc states for 1/l after two Newton steps: 3e-16 relative.
const INV_LEN_BOUND: f64 = 3e-16;

struct Lcg(u64);

impl Lcg {
    /// Uniform in [-1, 1).
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// A row of `n` springs of the float type `R`: ends a few units apart and moving, every fifth
/// spring with coincident ends, every seventh stretched far past the limit below; `torn`:
/// every third spring's mask 0.
struct Row<R> {
    x: [Vec<R>; 6],
    v: [Vec<R>; 6],
    mask: Vec<R>,
}

fn row<R: Real>(rng: &mut Lcg, n: usize, torn: bool) -> Row<R> {
    let mut col = |s: f64| -> Vec<R> { (0..n).map(|_| R::of(s * rng.next())).collect() };
    let mut x: [Vec<R>; 6] = std::array::from_fn(|_| col(3.0));
    let v: [Vec<R>; 6] = std::array::from_fn(|_| col(2.0));
    for t in 0..n {
        for a in 0..3 {
            if t % 5 == 1 {
                x[3 + a][t] = x[a][t];
            } else if t % 7 == 2 {
                x[3 + a][t] = x[a][t] + R::of(40.0);
            }
        }
    }
    let mask = (0..n)
        .map(|t| if torn && t % 3 == 0 { R::ZERO } else { R::ONE })
        .collect();
    Row { x, v, mask }
}

const LAW: SpringLaw = SpringLaw {
    stiffness: 70.0,
    damping: 0.9,
    mode: DampingMode::Relative,
};

fn args<R>(r: &Row<R>) -> SpringRow<'_, R> {
    SpringRow {
        xp: std::array::from_fn(|a| &r.x[a][..]),
        xq: std::array::from_fn(|a| &r.x[3 + a][..]),
        vp: std::array::from_fn(|a| &r.v[a][..]),
        vq: std::array::from_fn(|a| &r.v[3 + a][..]),
        mask: &r.mask,
        law: LAW,
        rest: 1.7,
        // k (l − L) over 50 only for the stretched springs (l ≥ 40 − 6√3 > 1.7 + 50 / 70).
        limit: 50.0,
    }
}

/// Six arrays of `n` entries each, filled with what a sink held before the row's forces.
fn prefilled<R: Real>(rng: &mut Lcg, n: usize) -> [Vec<R>; 6] {
    std::array::from_fn(|_| (0..n).map(|_| R::of(5.0 * rng.next())).collect())
}

/// Which sink a loop writes into.
#[derive(Clone, Copy, Debug)]
enum Kind {
    Both,
    Tgt,
    Put,
}

/// Runs `lp` with a sink of `kind` over `out` (the source end's arrays first).
fn with_sink<R>(
    kind: Kind,
    out: &mut [Vec<R>; 6],
    lp: &mut dyn FnMut(AnySink<'_, R>) -> bool,
) -> bool {
    let [a, b, c, d, e, f] = out;
    let src = [&mut a[..], &mut b[..], &mut c[..]];
    let tgt = [&mut d[..], &mut e[..], &mut f[..]];
    match kind {
        Kind::Both => lp(AnySink::Both(Both(src, tgt))),
        Kind::Tgt => lp(AnySink::Tgt(Tgt(tgt))),
        Kind::Put => lp(AnySink::Put(Put(src))),
    }
}

enum AnySink<'a, R> {
    Both(Both<'a, R>),
    Tgt(Tgt<'a, R>),
    Put(Put<'a, R>),
}

/// The portable loop over `a` into `sink` (`MASKED` where the row is torn).
fn portable<R: Real>(a: &SpringRow<R>, torn: bool, sink: AnySink<'_, R>) -> bool {
    fn go<R: Real, S: Sink<R>>(a: &SpringRow<R>, torn: bool, s: S) -> bool {
        if torn {
            spring_row::<R, true, false, S>(a, s)
        } else {
            spring_row::<R, false, false, S>(a, s)
        }
    }
    match sink {
        AnySink::Both(s) => go(a, torn, s),
        AnySink::Tgt(s) => go(a, torn, s),
        AnySink::Put(s) => go(a, torn, s),
    }
}

/// The vector loop over `a` into `sink`: [`springs`] for `Both` and `Tgt`, the flat sweep's
/// [`springs`] with `IN_MASK` for `Put`.
fn vector<V: Simd>(a: &SpringRow<V::S>, torn: bool, sink: AnySink<'_, V::S>) -> bool {
    match (sink, torn) {
        (AnySink::Both(s), false) => springs::<V, _, false, false>(a, s),
        (AnySink::Both(s), true) => springs::<V, _, false, true>(a, s),
        (AnySink::Tgt(s), false) => springs::<V, _, false, false>(a, s),
        (AnySink::Tgt(s), true) => springs::<V, _, false, true>(a, s),
        (AnySink::Put(s), false) => springs::<V, _, true, false>(a, s),
        (AnySink::Put(s), true) => springs::<V, _, true, true>(a, s),
    }
}

#[test]
fn the_f32_vector_loop_is_the_portable_loop_bit_for_bit() {
    let mut rng = Lcg(11);
    // 0 to 3 vectors of 16 and every tail: whole pairs, a single vector, the masked rest.
    for n in 0..=70 {
        for torn in [false, true] {
            let r = row::<f32>(&mut rng, n, torn);
            let a = args(&r);
            for kind in [Kind::Both, Kind::Tgt, Kind::Put] {
                let start = prefilled::<f32>(&mut rng, n);
                let (mut want, mut got) = (start.clone(), start.clone());
                // The flat sweep's loop always takes the mask (0 at its wrap-around pairs).
                let masked = torn || matches!(kind, Kind::Put);
                let o_want = with_sink(kind, &mut want, &mut |s| portable(&a, masked, s));
                let o_got = with_sink(kind, &mut got, &mut |s| vector::<F32x16>(&a, masked, s));
                assert_eq!(
                    o_got, o_want,
                    "n {n} torn {torn} {kind:?}: the tension flag"
                );
                for (c, (g, w)) in got.iter().zip(&want).enumerate() {
                    for t in 0..n {
                        assert_eq!(
                            g[t].to_bits(),
                            w[t].to_bits(),
                            "n {n} torn {torn} {kind:?}: array {c}, spring {t}: {} against {}",
                            g[t],
                            w[t]
                        );
                    }
                }
            }
        }
    }
}

/// Whether the loop's tension flag is raised on an `n`-spring row whose springs are all far
/// under the limit but the one at `at`, stretched far over it: as the row is, and with that
/// spring's mask 0.
fn flags<V: Simd>(n: usize, at: usize, kind: Kind, masked: bool) -> (bool, bool) {
    let mut rng = Lcg(at as u64 + 1);
    let mut r = row::<V::S>(&mut rng, n, false);
    for t in 0..n {
        for a in 0..3 {
            let reach = if t == at { 40.0 } else { 1.0 };
            r.x[3 + a][t] = r.x[a][t] + V::S::of(if a == 0 { reach } else { 0.0 });
        }
    }
    let mut out = prefilled::<V::S>(&mut rng, n);
    let raised = with_sink(kind, &mut out, &mut |s| vector::<V>(&args(&r), masked, s));
    r.mask[at] = V::S::ZERO;
    let still = with_sink(kind, &mut out, &mut |s| vector::<V>(&args(&r), masked, s));
    (raised, still)
}

#[test]
fn the_tension_flag_is_raised_by_a_stretched_spring_alone_and_only_where_counted() {
    // Lengths 37, 45, 53, 69: pairs of vectors and a masked tail of 5, with no, one or two
    // whole vectors between, for 8 and 16 lanes; the stretched spring at every position. Its
    // tension, 70 (40 − 1.7), is over the limit of 50; every other's, 70 |1 − 1.7|, under it.
    // A mask of 0 hides it where the mask counts: the flat sweep's stored loop (`Put`) and a
    // masked (torn) row.
    for n in [37, 45, 53, 69] {
        for at in 0..n {
            for kind in [Kind::Both, Kind::Tgt, Kind::Put] {
                for masked in [false, true] {
                    let counts = masked || matches!(kind, Kind::Put);
                    for (lanes, (raised, still)) in [
                        (8, flags::<F64x8>(n, at, kind, masked)),
                        (16, flags::<F32x16>(n, at, kind, masked)),
                    ] {
                        let case = format!("{lanes} lanes, n {n}, at {at}, {kind:?}, {masked}");
                        assert!(raised, "{case}: the stretched spring not flagged");
                        assert_eq!(still, !counts, "{case}: with its mask 0");
                    }
                }
            }
        }
    }
}

#[test]
fn the_f64_vector_loop_is_the_exact_law_within_the_stated_bound() {
    let mut rng = Lcg(5);
    let mut worst = 0.0f64;
    for n in 0..=40 {
        let r = row::<f64>(&mut rng, n, false);
        let a = args(&r);
        for kind in [Kind::Both, Kind::Tgt, Kind::Put] {
            let start = prefilled::<f64>(&mut rng, n);
            let (mut want, mut got) = (start.clone(), start.clone());
            let o_want = with_sink(kind, &mut want, &mut |s| portable(&a, false, s));
            let o_got = with_sink(kind, &mut got, &mut |s| vector::<F64x8>(&a, false, s));
            assert_eq!(o_got, o_want, "n {n} {kind:?}: the tension flag");
            for t in 0..n {
                let d: [f64; 3] = std::array::from_fn(|c| r.x[3 + c][t] - r.x[c][t]);
                let dv: [f64; 3] = std::array::from_fn(|c| r.v[3 + c][t] - r.v[c][t]);
                let l = d.iter().map(|c| c * c).sum::<f64>().sqrt();
                let (k, kd, rest) = (LAW.stiffness, LAW.damping, 1.7);
                for c in 0..3 {
                    // e = k − k L y with y within INV_LEN_BOUND of 1/l, the exact law's within
                    // 2u of it; then e d + kd dv, each rounded once: the two differ by at most
                    // k L (bound + 2u) |d| / l + 4u (|e d| + |kd dv|) plus the sink's sum.
                    let e = if l > 0.0 { (k - k * rest / l).abs() } else { k };
                    let term = e * d[c].abs() + kd * dv[c].abs();
                    let within = if l > 0.0 { d[c].abs() / l } else { 0.0 };
                    let tol = k * rest * (INV_LEN_BOUND + 2.0 * U64) * within
                        + 4.0 * U64 * term
                        + 2.0 * U64 * start[c][t].abs().max(start[3 + c][t].abs());
                    for side in [c, 3 + c] {
                        let err = (got[side][t] - want[side][t]).abs();
                        worst = worst.max(err / (k * rest));
                        assert!(
                            err <= tol,
                            "n {n} {kind:?} spring {t} array {side}: {err:e} over {tol:e}"
                        );
                    }
                }
            }
        }
    }
    assert!(
        worst > 0.0,
        "the two loops agreed to the bit: the vector loop was not taken"
    );
}

/// 1/√l² − y relative to 1/√l², from y² l² − 1 evaluated without its own rounding error
/// mattering (|y² l² − 1| ≈ 2 |δ| for y = (1 + δ)/√l²).
fn relative_error(y: f64, l2: f64) -> f64 {
    let hi = y * y;
    let lo = y.mul_add(y, -hi);
    let s = hi.mul_add(l2, -1.0) + lo * l2;
    (s / 2.0).abs()
}

#[test]
fn one_over_the_length_is_within_three_parts_in_ten_to_the_sixteen() {
    // l² over 580 decades (rsqrt14 has the exponent's whole range), eight lanes at a time.
    let mut rng = Lcg(7);
    let mut worst = 0.0f64;
    for _ in 0..20_000 {
        let l2: [f64; 8] = std::array::from_fn(|_| {
            let e = 290.0 * rng.next();
            (1.0 + rng.next().abs()) * 10f64.powf(e)
        });
        let mut y = [0.0; 8];
        // SAFETY: 8-element arrays, read and written whole; AVX-512F as in the module.
        unsafe {
            let v = F64x8::ld(l2.as_ptr(), 0);
            F64x8::st(y.as_mut_ptr(), 0, F64x8::inv_len(v, 0xFF));
        }
        for (&y, &l2) in y.iter().zip(&l2) {
            worst = worst.max(relative_error(y, l2));
        }
    }
    assert!(worst <= INV_LEN_BOUND, "worst {worst:e}");
    // The reference sees the refined estimate's error (it is not exactly 1/√l²).
    assert!(
        worst > 1e-17,
        "worst {worst:e}: the reference is not measuring"
    );
}

#[test]
fn coincident_or_tiny_or_masked_out_lanes_get_no_inverse_length() {
    let l2 = [0.0, 1e-300, 0.5e-300, f64::NAN, 1e-299, 4.0, 9.0, 16.0];
    let mut y = [f64::NAN; 8];
    // SAFETY: as above.
    unsafe {
        let v = F64x8::ld(l2.as_ptr(), 0);
        // Lanes 0..7 selected, the last left out.
        F64x8::st(y.as_mut_ptr(), 0, F64x8::inv_len(v, 0x7F));
    }
    assert_eq!(&y[..3], &[0.0; 3], "l² ≤ 1e-300");
    // A NaN l² (from a NaN position: that spring's force is NaN whatever 1/l is) stays NaN
    // through the Newton steps, so the finite check sees it.
    assert!(y[3].is_nan());
    assert!(relative_error(y[4], 1e-299) <= INV_LEN_BOUND);
    assert!((y[5] - 0.5).abs() <= 0.5 * INV_LEN_BOUND && (y[6] - 1.0 / 3.0).abs() < 1e-16);
    assert_eq!(y[7], 0.0, "a lane the mask leaves out");
    let l2 = [
        0.0f32,
        -0.0,
        1e-45,
        f32::NAN,
        4.0,
        2.0,
        9.0,
        1e30,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
    ];
    let mut y = [f32::NAN; 16];
    // SAFETY: 16-element arrays.
    unsafe {
        let v = F32x16::ld(l2.as_ptr(), 0);
        F32x16::st(y.as_mut_ptr(), 0, F32x16::inv_len(v, 0x7FFF));
    }
    assert_eq!(&y[..2], &[0.0, 0.0]);
    assert_eq!(
        y[2],
        1.0 / 1e-45f32.sqrt(),
        "a subnormal l²: exact, as the portable loop"
    );
    assert_eq!(y[3], 0.0);
    for (t, &l2) in l2.iter().enumerate().take(8).skip(4) {
        assert_eq!(y[t].to_bits(), (1.0 / l2.sqrt()).to_bits(), "lane {t}");
    }
    assert_eq!(y[15], 0.0, "a lane the mask leaves out");
}

#[test]
fn the_streamed_write_back_is_the_exact_widening_and_touches_nothing_else() {
    // Every start within a cache line and lengths around whole lines: the head before the
    // first aligned line, the streamed lines and the tail.
    let mut rng = Lcg(13);
    let src: Vec<f32> = (0..200).map(|_| (1e3 * rng.next()) as f32).collect();
    for start in 0..8 {
        for n in [0, 1, 7, 8, 9, 15, 16, 17, 31, 64, 100, 150] {
            let mut dst = vec![f64::NAN; 200];
            widen_streaming(&mut dst[start..start + n], &src[..n]);
            for (i, d) in dst.iter().enumerate() {
                if (start..start + n).contains(&i) {
                    assert_eq!(*d, f64::from(src[i - start]), "start {start} n {n} at {i}");
                } else {
                    assert!(d.is_nan(), "start {start} n {n}: {i} written");
                }
            }
        }
    }
}

/// The loop over a 20-spring row with one array `short` (sink arrays 0..6, then the inputs'
/// x and v at 6 and 7) one entry too short: it must refuse, not read or write past it.
fn with_one_short(kind: Kind, short: usize) {
    let mut rng = Lcg(17);
    let n = 20;
    let mut r = row::<f64>(&mut rng, n, false);
    if short == 6 {
        r.x[4].pop();
    } else if short == 7 {
        r.v[2].pop();
    }
    let a = args(&r);
    let mut out = prefilled::<f64>(&mut rng, n);
    if short < 6 {
        out[short].pop();
    }
    with_sink(kind, &mut out, &mut |s| vector::<F64x8>(&a, false, s));
}

#[test]
#[should_panic(expected = "a sink shorter than its row of springs")]
fn a_short_source_row_of_both_is_refused() {
    with_one_short(Kind::Both, 1);
}

#[test]
#[should_panic(expected = "a sink shorter than its row of springs")]
fn a_short_far_row_of_both_is_refused() {
    with_one_short(Kind::Both, 5);
}

#[test]
#[should_panic(expected = "a sink shorter than its row of springs")]
fn a_short_far_row_alone_is_refused() {
    with_one_short(Kind::Tgt, 4);
}

#[test]
#[should_panic(expected = "a sink shorter than its row of springs")]
fn a_short_stored_row_is_refused() {
    with_one_short(Kind::Put, 2);
}

#[test]
#[should_panic(expected = "an input array shorter than its row of springs")]
fn a_short_position_row_is_refused() {
    with_one_short(Kind::Both, 6);
}

#[test]
#[should_panic(expected = "an input array shorter than its row of springs")]
fn a_short_velocity_row_is_refused() {
    with_one_short(Kind::Put, 7);
}

/// The row sums' values for a test: mostly ordinary, with −0, values far apart in size (so
/// the order of the additions shows in the last bits) and, where asked, a NaN or an infinity.
fn sums_input<R: Real>(rng: &mut Lcg, n: usize, odd: Option<(usize, f64)>) -> [Vec<R>; 6] {
    let mut a: [Vec<R>; 6] = std::array::from_fn(|k| {
        (0..n)
            .map(|t| match (t + k) % 9 {
                0 => R::of(-0.0),
                1 => R::of(1e7 * rng.next()),
                _ => R::of(3.0 * rng.next()),
            })
            .collect()
    });
    if let Some((t, x)) = odd {
        if t < n {
            a[t % 6][t] = R::of(x);
        }
    }
    a
}

fn same_sums<R: Eight + Real>(n: usize, odd: Option<(usize, f64)>) {
    let mut rng = Lcg(n as u64 * 977 + 5);
    let a = sums_input::<R>(&mut rng, n, odd);
    let x = [&a[0][..], &a[1][..], &a[2][..]];
    let v = [&a[3][..], &a[4][..], &a[5][..]];
    let (vector, portable) = (row_sums(x, v), crate::net::lanes::portable_row_sums(x, v));
    assert_eq!(
        vector.map(f64::to_bits),
        portable.map(f64::to_bits),
        "row of {n} ({odd:?}): {vector:?} against {portable:?}"
    );
}

#[test]
fn the_vector_row_sums_are_the_portable_ones_bit_for_bit() {
    for n in 0..70 {
        same_sums::<f64>(n, None);
        same_sums::<f32>(n, None);
        for odd in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300] {
            for t in [0, n / 2, n.saturating_sub(1)] {
                same_sums::<f64>(n, Some((t, odd)));
                same_sums::<f32>(n, Some((t, odd)));
            }
        }
    }
    // A row of −0 alone: its Σx stays +0, as the portable lanes (started at +0) give.
    let z = vec![-0.0f64; 13];
    let s = row_sums([&z[..], &z, &z], [&z[..], &z, &z]);
    assert_eq!(s.map(f64::to_bits), [0.0f64.to_bits(); 4]);
}

#[test]
#[should_panic(expected = "shorter than its x")]
fn a_short_array_of_the_row_sums_is_refused() {
    let (a, b) = (vec![1.0f64; 9], vec![1.0f64; 8]);
    row_sums([&a[..], &a, &a], [&a[..], &b, &a]);
}

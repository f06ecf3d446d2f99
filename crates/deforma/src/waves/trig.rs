//! sin and cos together for the spectrum sea's phases, written to inline into the loop over a
//! row of modes: no call, no table, no branch but the quadrant's selects.
//!
//! x = q π/2 + r with q the nearest integer to x · 2/π and r = x − q π/2 computed in three
//! parts (Cody–Waite: each part of π/2 has 33 significant bits, so q · part is exact for
//! |q| < 2²⁰), |r| ≤ π/4 (a little more from rounding). On that interval sin and cos are
//! their Taylor series to r¹⁷ and r¹⁶: the first term left out is below
//! (π/4)¹⁹ / 19! < 1.2e-19 and (π/4)¹⁸ / 18! < 2.2e-18, far under the last bit of a result
//! near 1. The reduction's own error is below |q| · 1e-37 plus the rounding of q · P3, so over the domain
//! |x| ≤ [`FAST_LIMIT`] the results are within a few units in the last place of the exact
//! ones (the test pins them to the standard library's within 4e-16); beyond it callers use
//! `f64::sin_cos`.

/// Largest |x| for [`sin_cos`]: q stays below 2¹⁷, far inside the exact-product range.
pub const FAST_LIMIT: f64 = 1.0e5;

// π/2 = P1 + P2 + P3 + 1.0e-37; P1 and P2 have 33 significant bits.
const P1: f64 = 1.570_796_326_734_125_6; // 0x3FF921FB54400000
const P2: f64 = 6.077_100_506_303_966e-11; // 0x3DD0B4611A600000
const P3: f64 = 2.022_266_248_795_950_6e-21; // 0x3BA3198A2E037073

/// (sin x, cos x) for |x| ≤ [`FAST_LIMIT`] (see the module's docs for the error); outside
/// it the result is unspecified (callers check the range first).
#[inline(always)]
#[must_use]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let q = (x * std::f64::consts::FRAC_2_PI).round();
    let r = ((x - q * P1) - q * P2) - q * P3;
    let r2 = r * r;
    // sin r = r (1 − r²/3! + r⁴/5! − … + r¹⁶/17!), Horner in r².
    let mut s: f64 = 1.0 / 355_687_428_096_000.0; // 1/17!
    s = s.mul_add(r2, -1.0 / 1_307_674_368_000.0); // 1/15!
    s = s.mul_add(r2, 1.0 / 6_227_020_800.0); // 1/13!
    s = s.mul_add(r2, -1.0 / 39_916_800.0); // 1/11!
    s = s.mul_add(r2, 1.0 / 362_880.0); // 1/9!
    s = s.mul_add(r2, -1.0 / 5_040.0); // 1/7!
    s = s.mul_add(r2, 1.0 / 120.0); // 1/5!
    s = s.mul_add(r2, -1.0 / 6.0); // 1/3!
    let sin = (s * r2).mul_add(r, r);
    // cos r = 1 − r²/2! + r⁴/4! − … + r¹⁶/16!.
    let mut c: f64 = 1.0 / 20_922_789_888_000.0; // 1/16!
    c = c.mul_add(r2, -1.0 / 87_178_291_200.0); // 1/14!
    c = c.mul_add(r2, 1.0 / 479_001_600.0); // 1/12!
    c = c.mul_add(r2, -1.0 / 3_628_800.0); // 1/10!
    c = c.mul_add(r2, 1.0 / 40_320.0); // 1/8!
    c = c.mul_add(r2, -1.0 / 720.0); // 1/6!
    c = c.mul_add(r2, 1.0 / 24.0); // 1/4!
    c = c.mul_add(r2, -0.5); // 1/2!
    let cos = c.mul_add(r2, 1.0);
    // Quadrant q mod 4: (sin, cos) of x = (s, c), (c, −s), (−s, −c), (−c, s).
    let quadrant = (q as i64) & 3;
    let (a, b) = if quadrant & 1 == 0 {
        (sin, cos)
    } else {
        (cos, sin)
    };
    let sa = if quadrant == 0 || quadrant == 1 {
        a
    } else {
        -a
    };
    let sb = if quadrant == 0 || quadrant == 3 {
        b
    } else {
        -b
    };
    (sa, sb)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest |error| against the standard library's sin_cos over `xs`.
    fn worst(xs: impl Iterator<Item = f64>) -> f64 {
        let mut e: f64 = 0.0;
        for x in xs {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            e = e.max((s - s0).abs()).max((c - c0).abs());
        }
        e
    }

    #[test]
    fn it_matches_the_standard_library_to_the_last_bits_over_its_domain() {
        // Dense near 0 and across quadrant boundaries, then spread out to FAST_LIMIT.
        let near = worst((-20_000..=20_000).map(|i| i as f64 * 1e-3));
        let far = worst((0..200_000).map(|i| {
            let u = i as f64 / 200_000.0;
            (2.0 * u - 1.0) * FAST_LIMIT + 0.123_456_789 * i as f64 % 1.0
        }));
        let edges = worst((-64..=64).flat_map(|q| {
            let x = q as f64 * std::f64::consts::FRAC_PI_2;
            [x, x.next_up(), x.next_down(), x + 1e-9, x - 1e-9]
        }));
        assert!(near < 4e-16, "near 0: {near:e}");
        assert!(far < 4e-16, "out to 1e5: {far:e}");
        assert!(edges < 4e-16, "at multiples of pi/2: {edges:e}");
    }

    #[test]
    fn near_a_multiple_of_half_pi_far_out_the_small_one_keeps_its_digits() {
        // x the double nearest q π/2 for large q: sin or cos of it is the tiny r = x − q π/2
        // (below 1e-11), which the reduction's third part of π/2 (q P3, up to 1.3e-16) must
        // not swamp. Relative to r, the standard library is right to its last bits.
        for q in [1_000i64, 12_345, 33_333, 60_001, 63_661] {
            let x0 = q as f64 * std::f64::consts::FRAC_PI_2;
            for x in [x0, x0.next_up(), x0.next_down(), -x0] {
                let (s, c) = sin_cos(x);
                let (s0, c0) = x.sin_cos();
                let (small, want) = if s0.abs() < c0.abs() {
                    (s, s0)
                } else {
                    (c, c0)
                };
                assert!(want.abs() < 1e-10, "{x}: {want}");
                let rel = ((small - want) / want).abs();
                assert!(
                    rel < 1e-9,
                    "x = {x} (q = {q}): {small:e} against {want:e}, {rel:e}"
                );
            }
        }
    }

    #[test]
    fn each_quadrant_has_its_signs() {
        for (x, s, c) in [
            (0.3, 0.3f64.sin(), 0.3f64.cos()),
            (2.0, 2.0f64.sin(), 2.0f64.cos()),
            (3.5, 3.5f64.sin(), 3.5f64.cos()),
            (5.0, 5.0f64.sin(), 5.0f64.cos()),
            (-2.0, (-2.0f64).sin(), (-2.0f64).cos()),
        ] {
            let (a, b) = sin_cos(x);
            assert!(
                (a - s).abs() < 1e-15 && (b - c).abs() < 1e-15,
                "{x}: {a} {b}"
            );
        }
    }
}

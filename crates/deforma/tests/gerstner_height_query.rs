//! The height query lands on the surface: for Gerstner seas of steepness up to 1, one wave or
//! several superposed, the rest point it finds is displaced to within its tolerance of the
//! query's (x, z), and the height it gives is that rest point's (not the height evaluated at
//! (x, z) itself, which is another point of the surface).

use deforma::waves::{find_rest_point, steepness_sum, sum_displacement, surface_height, Wave};

struct Points(u64);
impl Points {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Checks 400 random queries; returns the largest number of iterations used.
fn lands(waves: &[Wave], seed: u64) -> u32 {
    let mut r = Points(seed);
    let mut most = 0;
    for _ in 0..400 {
        let (x, z, t) = (
            r.next(-2000.0, 2000.0),
            r.next(-2000.0, 2000.0),
            r.next(0.0, 30.0),
        );
        let found = find_rest_point(waves, x, z, t);
        assert!(
            found.converged,
            "({x}, {z}, {t}): residual {} > {}",
            found.residual, found.tolerance
        );
        // Check independently of the solver's own residual: displace the rest point found.
        let d = sum_displacement(waves, found.rest[0], found.rest[1], t);
        let miss = (found.rest[0] + d[0] - x).hypot(found.rest[1] + d[2] - z);
        assert!(miss <= found.tolerance, "({x}, {z}): lands {miss} away");
        // The tolerance is tight: 1e-11 of the scale of the numbers.
        assert!(found.tolerance < 1e-7);
        let h = surface_height(waves, x, z, t);
        assert_eq!(h.to_bits(), d[1].to_bits());
        most = most.max(found.iterations);
    }
    most
}

#[test]
fn one_gerstner_wave_of_every_steepness_up_to_1() {
    // A W = 50 · 2π / 500 = 0.63 (the steepest rough-sea wave): K = Q A W ≤ 0.63 < 1.
    for q in [0.0, 0.25, 0.5, 0.75, 0.9, 1.0] {
        let waves = [Wave::gerstner(50.0, 500.0, 250.0, [1.0, 0.4], q)];
        let most = lands(&waves, 7);
        // Newton converges quadratically on a contraction: a handful of iterations.
        assert!(most <= 12, "Q = {q}: {most} iterations");
    }
}

#[test]
fn a_single_wave_at_the_cusp_limit() {
    // Q A W = 1: the crest is a cusp (the Jacobian is singular there), still solvable.
    let l = 2.0 * std::f64::consts::PI * 50.0;
    let waves = [Wave::gerstner(50.0, l, 100.0, [0.0, 1.0], 1.0)];
    assert!((steepness_sum(&waves) - 1.0).abs() < 1e-12);
    lands(&waves, 8);
}

#[test]
fn several_superposed_waves_at_steepness_1() {
    // Four waves at Q = 1 in four directions, with Σ Q A W = 0.88 < 1: the map is a
    // contraction, the rest point is unique.
    let waves = [
        Wave::gerstner(40.0, 1100.0, 300.0, [1.0, 0.0], 1.0),
        Wave::gerstner(30.0, 800.0, 250.0, [0.6, 0.8], 1.0),
        Wave::gerstner(20.0, 600.0, 200.0, [-0.3, 1.0], 1.0),
        Wave::gerstner(15.0, 450.0, 150.0, [1.0, -1.0], 1.0),
    ];
    let k = steepness_sum(&waves);
    assert!(k < 1.0 && k > 0.85, "K = {k}");
    lands(&waves, 9);
    // and a radial and a directional wave on top change nothing horizontally.
    let mut more = waves.to_vec();
    more.push(Wave::radial(30.0, 300.0, 100.0, [100.0, 50.0]));
    more.push(Wave::directional(25.0, 700.0, 100.0, [0.0, 1.0]));
    lands(&more, 10);
}

#[test]
fn steep_superposed_waves_beyond_the_contraction_bound() {
    // Three waves at Q = 1 with Σ Q A W ≈ 1.6 > 1: the surface may fold, yet the query still
    // has to land on it (on one of the sheets) within tolerance.
    let waves = [
        Wave::gerstner(50.0, 500.0, 250.0, [1.0, 0.0], 1.0),
        Wave::gerstner(45.0, 560.0, 200.0, [0.8, 0.6], 1.0),
        Wave::gerstner(40.0, 600.0, 180.0, [0.2, 1.0], 1.0),
    ];
    assert!(steepness_sum(&waves) > 1.0);
    lands(&waves, 11);
}

#[test]
fn the_height_above_xz_is_not_the_height_at_xz() {
    // A steep wave moves surface points far sideways (Q A = 50): the naive height at (x, z)
    // is another point's, wrong by up to A · A W ≈ 30 units.
    let waves = [Wave::gerstner(50.0, 500.0, 250.0, [1.0, 0.0], 1.0)];
    let mut worst: f64 = 0.0;
    let mut r = Points(12);
    for _ in 0..200 {
        let (x, z) = (r.next(-1000.0, 1000.0), r.next(-1000.0, 1000.0));
        let naive = sum_displacement(&waves, x, z, 0.0)[1];
        worst = worst.max((surface_height(&waves, x, z, 0.0) - naive).abs());
    }
    assert!(worst > 10.0, "worst difference {worst}");
}

#[test]
fn the_rest_point_is_the_unique_fixed_point_when_k_below_1() {
    // For K < 1 the plain fixed-point iteration p ← (x, z) − h(p) converges from anywhere
    // to the unique solution (rate K = 0.63 here: 100 iterations shrink the error by 1e-20).
    let waves = [Wave::gerstner(50.0, 500.0, 250.0, [1.0, 0.4], 1.0)];
    let (x, z, t) = (123.0, -456.0, 3.3);
    let mut p = [900.0, 900.0];
    for _ in 0..100 {
        let d = sum_displacement(&waves, p[0], p[1], t);
        p = [x - d[0], z - d[2]];
    }
    let found = find_rest_point(&waves, x, z, t);
    assert!((found.rest[0] - p[0]).abs() < 1e-8 && (found.rest[1] - p[1]).abs() < 1e-8);
}

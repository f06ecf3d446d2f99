//! The height query lands on the surface: for Gerstner seas of steepness up to 1, one wave or
//! several superposed, the rest point it finds is displaced to within its tolerance of the
//! query's (x, z), and the height it gives is that rest point's (not the height evaluated at
//! (x, z) itself, which is another point of the surface).

use deforma::waves::{
    find_rest_point, sample_surface, steepness_sum, sum_displacement, surface_height, Wave,
};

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
        // The sampled surface point is that one: over (x, z), at that height.
        let s = sample_surface(waves, x, z, t);
        assert_eq!(s.rest, found);
        let p = s.point;
        assert!(
            (p[0] - x).hypot(p[2] - z) <= found.tolerance && p[1] == h,
            "{p:?}"
        );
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
        // Newton converges quadratically on a contraction: a handful of iterations (at most
        // 5 measured; the plain fixed-point step, at rate K, would take dozens).
        assert!(most <= 6, "Q = {q}: {most} iterations");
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
    // Newton's quadratic convergence on a contraction: a handful of iterations (4 measured).
    let most = lands(&waves, 9);
    assert!((1..=6).contains(&most), "{most} iterations");
    // and a radial and a directional wave on top change nothing horizontally.
    let mut more = waves.to_vec();
    more.push(Wave::radial(30.0, 300.0, 100.0, [100.0, 50.0]));
    more.push(Wave::directional(25.0, 700.0, 100.0, [0.0, 1.0]));
    let most = lands(&more, 10);
    assert!((1..=6).contains(&most), "{most} iterations");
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

/// The rest points p (along x, z = 0) that land on x for a wave travelling along x, and their
/// heights, by brute force: the sign changes of p + h(p) − x on a fine grid, each bisected.
fn sheets(waves: &[Wave], x: f64, reach: f64) -> Vec<(f64, f64)> {
    let f = |p: f64| p + sum_displacement(waves, p, 0.0, 0.0)[0] - x;
    let n = 20_000;
    let (lo, hi) = (x - reach - 1.0, x + reach + 1.0);
    let at = |i: usize| lo + (hi - lo) * i as f64 / n as f64;
    let mut out = Vec::new();
    for i in 0..n {
        let (mut a, mut b) = (at(i), at(i + 1));
        if f(a).signum() == f(b).signum() {
            continue;
        }
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if f(m).signum() == f(a).signum() {
                a = m;
            } else {
                b = m;
            }
        }
        out.push((a, sum_displacement(waves, a, 0.0, 0.0)[1]));
    }
    out
}

/// A folded surface (one wave with Q A W = 1.5 > 1): where three sheets lie over one x, the
/// query lands on one of them, and where Newton's method from x itself fails and the search
/// restarts from its grid of starts, on the highest (the surface seen from above), its
/// iterations counting every start's. Newton's own iterations elsewhere stay few.
#[test]
fn a_folded_surface_gives_its_highest_sheet() {
    let l = 2.0 * std::f64::consts::PI * 100.0;
    let waves = [Wave::gerstner(150.0, l, 50.0, [1.0, 0.0], 1.0)];
    assert!((steepness_sum(&waves) - 1.5).abs() < 1e-12);
    let (mut folds, mut searched) = (0, 0);
    for i in 0..400 {
        let x = -0.5 * l + l * i as f64 / 400.0;
        let roots = sheets(&waves, x, 150.0);
        assert!(
            !roots.is_empty() && roots.len() % 2 == 1,
            "x = {x}: {roots:?}"
        );
        let found = find_rest_point(&waves, x, 0.0, 0.0);
        assert!(found.converged, "x = {x}: residual {}", found.residual);
        let h = sum_displacement(&waves, found.rest[0], found.rest[1], 0.0)[1];
        let on_a_sheet = roots.iter().any(|&(_, hr)| (hr - h).abs() < 1e-6);
        assert!(on_a_sheet, "x = {x}: height {h} is on none of {roots:?}");
        if roots.len() > 1 {
            folds += 1;
        }
        if found.iterations > deforma::waves::MAX_ITERATIONS {
            // The first try's iterations and each of the 81 starts', each at most the cap.
            assert!(
                found.iterations <= 82 * deforma::waves::MAX_ITERATIONS,
                "x = {x}"
            );
            searched += 1;
            let top = roots.iter().map(|r| r.1).fold(f64::NEG_INFINITY, f64::max);
            assert!(
                (h - top).abs() < 1e-6,
                "x = {x}: height {h}, the top sheet's {top}"
            );
        }
    }
    assert!(
        folds > 20 && searched > 5,
        "{folds} folds, {searched} searched"
    );
}

//! The height map, updated in place, holds every rest point displaced by the sum of the waves
//! (the formula, evaluated point by point), with the analytic unit normal of the displaced
//! surface; serial (small maps) and parallel (large maps) updates agree with the formula alike.

use deforma::waves::{
    partials, sum_displacement, HeightMap, SpectralSea, Spectrum, SpectrumKind, Wave,
    PARALLEL_THRESHOLD,
};
use std::sync::Arc;

fn sea() -> Vec<Wave> {
    vec![
        Wave::directional(30.0, 700.0, 200.0, [1.0, 2.0]),
        Wave::radial(20.0, 300.0, -150.0, [400.0, -250.0]),
        Wave::gerstner(50.0, 900.0, 350.0, [-1.0, 0.5], 0.8),
        Wave::gerstner(10.0, 250.0, 120.0, [0.3, -1.0], 1.0),
    ]
}

fn check_map(nx: usize, nz: usize) {
    let waves = sea();
    let mut map = HeightMap::new(nx, nz, [3000.0, 2000.0]);
    for &t in &[0.0, 0.37, 5.0, 123.456] {
        let (lo, hi) = map.update(&waves, t);
        let mut want_lo = f64::INFINITY;
        let mut want_hi = f64::NEG_INFINITY;
        for k in 0..nz {
            for i in 0..nx {
                let p = k * nx + i;
                let [x, z] = map.rest_point(i, k);
                let d = sum_displacement(&waves, x, z, t);
                let want = [x + d[0], d[1], z + d[2]];
                // The map gets sin θ and cos θ from angle-sum tables: the same value to a few
                // ulps of the phase (|θ| ≲ 1e5 rad at t = 123 s: ~1e-11 rad, times ΣA = 110).
                for a in 0..3 {
                    assert!(
                        (map.pos[a][p] - want[a]).abs() < 1e-8,
                        "point ({i}, {k}) axis {a} at t = {t}: {} vs {}",
                        map.pos[a][p],
                        want[a]
                    );
                }
                want_lo = want_lo.min(d[1]);
                want_hi = want_hi.max(d[1]);
                // Normal: unit, up, and perpendicular to both analytic tangents.
                let n = [map.normal[0][p], map.normal[1][p], map.normal[2][p]];
                let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-12);
                assert!(n[1] > 0.0);
                let (tx, tz) = partials(&waves, x, z, t);
                let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
                let unit = |a: [f64; 3]| {
                    let l = dot(a, a).sqrt();
                    [a[0] / l, a[1] / l, a[2] / l]
                };
                assert!(
                    dot(n, unit(tx)).abs() < 1e-9,
                    "normal not ⟂ ∂P/∂x at ({i}, {k})"
                );
                assert!(
                    dot(n, unit(tz)).abs() < 1e-9,
                    "normal not ⟂ ∂P/∂z at ({i}, {k})"
                );
            }
        }
        assert!((lo - want_lo).abs() < 1e-8 && (hi - want_hi).abs() < 1e-8);
    }
}

#[test]
fn small_map_serial_matches_the_formula() {
    const { assert!(17 * 13 < PARALLEL_THRESHOLD) };
    check_map(17, 13);
}

#[test]
fn large_map_parallel_matches_the_formula() {
    const { assert!(160 * 130 >= PARALLEL_THRESHOLD) };
    check_map(160, 130);
}

#[test]
fn analytic_tangents_match_finite_differences() {
    // Central differences of the displaced point P(x, z): error h² |P'''| / 6 with
    // |P'''| ≤ Σ A W³ (1 + Q) ≈ 50 · (2π/250)³ · 2 ≈ 1.6e-3 for the shortest wave; with
    // h = 1e-2 that is ~3e-8, plus rounding ε |P| / h ≈ 1e-16 · 3e3 / 1e-2 = 3e-11. (The radial
    // wave's cone adds terms in A W / r² and A / r³, which stay below 1e-3 for the points here,
    // at r ≥ 300 from its epicentre; near the epicentre itself finite differences are no test.)
    let waves = sea();
    let h = 1e-2;
    for &(x, z, t) in &[
        (10.0, 20.0, 0.3),
        (-1234.5, 876.0, 7.0),
        (700.0, -100.0, 2.2),
    ] {
        let p = |x: f64, z: f64| {
            let d = sum_displacement(&waves, x, z, t);
            [x + d[0], d[1], z + d[2]]
        };
        let (tx, tz) = partials(&waves, x, z, t);
        for a in 0..3 {
            let fx = (p(x + h, z)[a] - p(x - h, z)[a]) / (2.0 * h);
            let fz = (p(x, z + h)[a] - p(x, z - h)[a]) / (2.0 * h);
            assert!((fx - tx[a]).abs() < 1e-6, "∂P/∂x[{a}] {} vs {fx}", tx[a]);
            assert!((fz - tz[a]).abs() < 1e-6, "∂P/∂z[{a}] {} vs {fz}", tz[a]);
        }
    }
}

#[test]
fn changing_the_waves_rebuilds_the_tables() {
    let mut map = HeightMap::new(33, 33, [1000.0, 1000.0]);
    let a = vec![Wave::gerstner(40.0, 400.0, 100.0, [1.0, 0.0], 0.5)];
    let b = vec![Wave::directional(10.0, 200.0, 50.0, [0.0, 1.0])];
    map.update(&a, 1.0);
    map.update(&b, 1.0);
    let [x, z] = map.rest_point(5, 7);
    let d = sum_displacement(&b, x, z, 1.0);
    let p = 7 * 33 + 5;
    assert!((map.pos[1][p] - d[1]).abs() < 1e-10);
    assert!((map.pos[0][p] - x).abs() < 1e-12);
}

#[test]
fn triangles_cover_the_grid_counter_clockwise_from_above() {
    let map = HeightMap::new(5, 4, [4.0, 3.0]);
    let tris: Vec<[usize; 3]> = map.triangles().collect();
    assert_eq!(tris.len(), 2 * 4 * 3);
    assert_eq!(tris.len(), map.triangle_count());
    for t in &tris {
        let p: Vec<[f64; 3]> = t.iter().map(|&i| map.position(i)).collect();
        let e1 = [p[1][0] - p[0][0], p[1][2] - p[0][2]];
        let e2 = [p[2][0] - p[0][0], p[2][2] - p[0][2]];
        // y component of (e1 × e2) for vectors in the xz plane: e1.z e2.x − e1.x e2.z
        let up = e1[1] * e2[0] - e1[0] * e2[1];
        assert!(up > 0.0, "triangle {t:?} faces down");
    }
    // They tile the grid: cell (i, k)'s two triangles come in row order, each half a cell
    // (dx dz / 2 = 0.5), and every point is in as many as its place says: a corner 1 or 2, an
    // edge 3, an inner point 6.
    let (nx, nz) = (5, 4);
    let mut count = vec![0; nx * nz];
    for (c, pair) in tris.chunks(2).enumerate() {
        let (i, k) = (c % (nx - 1), c / (nx - 1));
        assert_eq!(pair[0][0], k * nx + i, "cell ({i}, {k})");
        for t in pair {
            let p: Vec<[f64; 3]> = t.iter().map(|&i| map.position(i)).collect();
            let area = 0.5
                * ((p[1][0] - p[0][0]) * (p[2][2] - p[0][2])
                    - (p[1][2] - p[0][2]) * (p[2][0] - p[0][0]))
                    .abs();
            assert!((area - 0.5).abs() < 1e-12, "{t:?}: area {area}");
            t.iter().for_each(|&q| count[q] += 1);
        }
    }
    for k in 0..nz {
        for i in 0..nx {
            let edge = |j: usize, n: usize| j == 0 || j == n - 1;
            let want = match (edge(i, nx), edge(k, nz)) {
                (true, true) if (i == 0) == (k == 0) => 1,
                (true, true) => 2,
                (true, false) | (false, true) => 3,
                (false, false) => 6,
            };
            assert_eq!(count[k * nx + i], want, "point ({i}, {k})");
        }
    }
}

/// A map's size: nx × nz points (never none), and a wave map is no spectrum sea's.
#[test]
fn a_map_counts_its_points() {
    for (nx, nz) in [(2, 2), (5, 4), (33, 17)] {
        let map = HeightMap::new(nx, nz, [100.0, 50.0]);
        assert_eq!(map.len(), nx * nz);
        assert_eq!(map.pos[1].len(), map.len());
        assert!(!map.is_empty());
        assert!(map.spectral_sea().is_none());
    }
    // A spectrum sea's map: its FFT grid closed into a tile, one more point a side.
    let spectrum = Spectrum::new(
        SpectrumKind::Jonswap,
        981.0,
        1000.0,
        [1.0, 0.0],
        1e7,
        None,
        10.0,
    );
    let sea = Arc::new(SpectralSea::new(
        spectrum,
        [16, 8],
        [4000.0, 2000.0],
        0.0,
        1,
    ));
    let map = HeightMap::spectral(Arc::clone(&sea));
    assert_eq!((map.nx, map.nz, map.len()), (17, 9, 17 * 9));
    assert!(Arc::ptr_eq(
        map.spectral_sea().expect("a spectrum sea's map"),
        &sea
    ));
}

#[test]
fn the_same_bits_with_one_thread_or_several() {
    // Each point is computed on its own from the same tables: the thread count cannot matter.
    let waves = sea();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut map = HeightMap::new(200, 150, [3000.0, 2000.0]);
            map.update(&waves, 3.25);
            map
        })
    };
    let (a, b) = (run(1), run(4));
    for axis in 0..3 {
        assert!(a.pos[axis]
            .iter()
            .zip(&b.pos[axis])
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        assert!(a.normal[axis]
            .iter()
            .zip(&b.normal[axis])
            .all(|(x, y)| x.to_bits() == y.to_bits()));
    }
}

/// A grid point exactly at a radial wave's epicentre, where the slope's direction r̂ is not
/// defined: the wave's height there (A sin φt) and no slope from it (the surface is level at
/// the centre of the rings): alone, the normal points straight up; with a directional wave
/// beside it, the normal is that wave's alone. Every point's normal is a unit vector.
#[test]
fn the_epicentre_is_level() {
    // 5 × 5 points over 100 × 100: x, z in {−50, −25, 0, 25, 50}, the centre point at (0, 0).
    let mut map = HeightMap::new(5, 5, [100.0, 100.0]);
    let ring = Wave::radial(3.0, 40.0, 10.0, [0.0, 0.0]);
    let t = 0.7;
    map.update(&[ring], t);
    let c = 2 * 5 + 2;
    assert_eq!(map.rest_point(2, 2), [0.0, 0.0]);
    let want = sum_displacement(&[ring], 0.0, 0.0, t);
    assert!(
        (map.pos[1][c] - want[1]).abs() < 1e-12,
        "{} vs {}",
        map.pos[1][c],
        want[1]
    );
    let normal = |map: &HeightMap| [map.normal[0][c], map.normal[1][c], map.normal[2][c]];
    assert_eq!(normal(&map), [0.0, 1.0, 0.0]);
    let slope = Wave::directional(2.0, 70.0, 10.0, [1.0, 0.5]);
    map.update(&[ring, slope], t);
    let mut alone = HeightMap::new(5, 5, [100.0, 100.0]);
    alone.update(&[slope], t);
    let (n, m) = (normal(&map), normal(&alone));
    assert!(
        m[0].abs() > 0.01,
        "the directional wave should tilt the normal: {m:?}"
    );
    assert!(
        (0..3).all(|a| (n[a] - m[a]).abs() < 1e-12),
        "{n:?} vs {m:?}"
    );
    for p in 0..map.len() {
        let n = [map.normal[0][p], map.normal[1][p], map.normal[2][p]];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((l - 1.0).abs() < 1e-12 && n[1] > 0.0, "point {p}: {n:?}");
    }
}

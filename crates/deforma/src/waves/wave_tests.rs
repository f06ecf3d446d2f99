//! A wave's derived quantities against what they are the derivatives of: the velocity as the
//! displacement's time derivative, the partials as the displaced point's derivatives along the
//! rest grid, the normal as the unit up-facing perpendicular of the partials, and the sums as
//! sums. (The displacement formulas themselves are in `tests/wave_formulas.rs`, the checks of
//! the values in `tests/bad_waves_refused.rs`.)

use super::*;

/// One of each kind, directions not unit and with no zero component, speeds of either sign.
fn waves() -> [Wave; 3] {
    [
        Wave::directional(0.7, 5.0, 1.3, [1.2, -1.6]),
        Wave::radial(0.4, 3.0, -0.9, [1.5, -2.0]),
        Wave::gerstner(0.5, 4.0, 2.1, [-0.9, 1.2], 0.7),
    ]
}

const POINTS: [[f64; 3]; 4] = [
    [0.3, -0.2, 0.0],
    [2.7, 1.1, 1.7],
    [-4.0, 3.5, 12.25],
    [0.9, -3.3, -2.0],
];

fn close(got: [f64; 3], want: [f64; 3], tol: f64) -> bool {
    (0..3).all(|a| (got[a] - want[a]).abs() <= tol)
}

#[test]
fn the_velocity_is_the_time_derivative_of_the_displacement() {
    let all = waves();
    for [x, z, t] in POINTS {
        let e = 1e-5;
        let fd = |f: &dyn Fn(f64) -> [f64; 3]| {
            let (a, b) = (f(t + e), f(t - e));
            [0, 1, 2].map(|i| (a[i] - b[i]) / (2.0 * e))
        };
        for w in &all {
            let want = fd(&|t| w.displacement(x, z, t));
            let got = w.velocity(x, z, t);
            assert!(close(got, want, 1e-8), "{:?}: {got:?} vs {want:?}", w.kind);
        }
        let want = fd(&|t| sum_displacement(&all, x, z, t));
        let got = sum_velocity(&all, x, z, t);
        assert!(close(got, want, 1e-8), "sum: {got:?} vs {want:?}");
        assert!(
            got.iter().all(|v| v.abs() > 1e-3),
            "every axis moves: {got:?}"
        );
    }
}

#[test]
fn the_partials_are_the_displaced_points_derivatives_along_the_rest_grid() {
    let all = waves();
    // P(x, z) = (x, 0, z) + D(x, z): ∂P/∂x and ∂P/∂z by central differences.
    let p = |ws: &[Wave], x: f64, z: f64, t: f64| {
        let d = sum_displacement(ws, x, z, t);
        [x + d[0], d[1], z + d[2]]
    };
    for [x, z, t] in POINTS {
        let e = 1e-5;
        for ws in [&all[..1], &all[1..2], &all[2..], &all[..]] {
            let (a, b) = (p(ws, x + e, z, t), p(ws, x - e, z, t));
            let want_dx = [0, 1, 2].map(|i| (a[i] - b[i]) / (2.0 * e));
            let (a, b) = (p(ws, x, z + e, t), p(ws, x, z - e, t));
            let want_dz = [0, 1, 2].map(|i| (a[i] - b[i]) / (2.0 * e));
            let (dx, dz) = partials(ws, x, z, t);
            assert!(close(dx, want_dx, 1e-8), "∂x: {dx:?} vs {want_dx:?}");
            assert!(close(dz, want_dz, 1e-8), "∂z: {dz:?} vs {want_dz:?}");
        }
    }
    // The radial cone has no slope at its epicentre: 0 is used there, not a NaN.
    let (dx, dz) = partials(&all[1..2], 1.5, -2.0, 0.4);
    assert_eq!((dx, dz), ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]));
}

#[test]
fn the_normal_is_the_unit_up_facing_perpendicular_of_the_partials() {
    // A height field y = h(x, z): ∂P/∂x = (1, a, 0), ∂P/∂z = (0, b, 1), n = (−a, 1, −b) / √(1 + a² + b²).
    let (a, b) = (0.6, -1.7);
    let n = normal_from_partials([1.0, a, 0.0], [0.0, b, 1.0]);
    let l = (1.0 + a * a + b * b).sqrt();
    assert!(close(n, [-a / l, 1.0 / l, -b / l], 1e-15), "{n:?}");
    let all = waves();
    for [x, z, t] in POINTS {
        let (dx, dz) = partials(&all, x, z, t);
        let n = normal_from_partials(dx, dz);
        let dot = |u: [f64; 3], v: [f64; 3]| u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
        assert!((dot(n, n) - 1.0).abs() < 1e-15);
        assert!(dot(n, dx).abs() < 1e-14 && dot(n, dz).abs() < 1e-14);
        assert!(n[1] > 0.0, "up: {n:?}");
    }
    // Partials that span no plane, or are not finite, give the flat normal.
    let up = [0.0, 1.0, 0.0];
    assert_eq!(normal_from_partials([1.0, 2.0, 0.5], [2.0, 4.0, 1.0]), up);
    assert_eq!(
        normal_from_partials([f64::INFINITY, 0.0, 0.0], [0.0, 0.0, 1.0]),
        up
    );
    assert_eq!(normal_from_partials([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]), up);
    // Finite partials whose normal's length overflows (|n|² ≈ 2e400): flat, not a zero vector.
    assert_eq!(
        normal_from_partials([1.0, 1e200, 0.0], [0.0, 1e200, 1.0]),
        up
    );
}

#[test]
fn the_sums_are_the_sums_of_each_wave() {
    let all = waves();
    for [x, z, t] in POINTS {
        let mut d = [0.0; 3];
        let mut v = [0.0; 3];
        for w in &all {
            let (dw, vw) = (w.displacement(x, z, t), w.velocity(x, z, t));
            for a in 0..3 {
                d[a] += dw[a];
                v[a] += vw[a];
            }
        }
        assert_eq!(sum_displacement(&all, x, z, t), d);
        assert_eq!(sum_velocity(&all, x, z, t), v);
    }
    assert_eq!(sum_displacement(&[], 1.0, 2.0, 3.0), [0.0; 3]);
}

#[test]
fn the_steepness_sum_counts_the_gerstner_waves_alone() {
    // A directional wave that carries a steepness value ignores it.
    let mut all = waves().to_vec();
    all[0].steepness = 0.9;
    all.push(Wave::gerstner(0.2, 9.0, 1.0, [1.0, 0.0], 0.4));
    let want = 0.7 * 0.5 * TAU / 4.0 + 0.4 * 0.2 * TAU / 9.0;
    assert!((steepness_sum(&all) - want).abs() < 1e-15);
    assert_eq!(all[0].effective_steepness(), 0.0);
    assert_eq!(all[2].effective_steepness(), 0.7);
    // The empty sum is +0 (a sum of no floats is −0 in Rust).
    assert!(steepness_sum(&[]) == 0.0 && steepness_sum(&[]).is_sign_positive());
}

#[test]
fn the_phase_is_the_wavenumber_times_the_distance_plus_the_phase_rate_times_t() {
    let [d, r, g] = waves();
    let (x, z, t) = (2.5, -1.5, 0.75);
    // Directional: D̂ = (0.6, −0.8); radial: the distance to the epicentre (1.5, −2).
    let w = TAU / 5.0;
    assert!((d.phase(x, z, t) - (w * (0.6 * x - 0.8 * z) + 1.3 * w * t)).abs() < 1e-14);
    let w = TAU / 3.0;
    let dist = f64::hypot(x - 1.5, z + 2.0);
    assert!((r.phase(x, z, t) - (w * dist - 0.9 * w * t)).abs() < 1e-14);
    assert!((g.phase_rate() - 2.1 * TAU / 4.0).abs() < 1e-15);
    assert_eq!(g.unit_direction(), [-0.9 / 1.5, 1.2 / 1.5]);
    assert!(d.is_plane() && g.is_plane() && !r.is_plane());
    let names: Vec<&str> = WaveKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(names, ["directional", "radial", "gerstner"]);
}

//! The spectrum sea's own pieces against what they are defined to be, apart from the FFT
//! synthesis (which `tests/spectrum_sea.rs` checks against the direct sum of the modes): the
//! normal draws, the grid's wavenumbers, ĥ(k, t) summed by hand at a point off the grid, the
//! point modes' velocity as the time derivative of their displacement, their sums, and a single
//! mode as the travelling wave it is made to be.

use super::*;
use crate::waves::spectrum::SpectrumKind;
use crate::waves::HeightMap;

fn spectrum() -> Spectrum {
    Spectrum::new(
        SpectrumKind::PiersonMoskowitz,
        981.0,
        1000.0,
        [1.0, 0.3],
        1e7,
        None,
        10.0,
    )
}

/// A small sea: every mode kept for point queries; sides not alike (10 × 7, one odd).
fn sea(choppiness: f64) -> SpectralSea {
    let size = 6.0 * TAU / spectrum().peak_wavenumber();
    SpectralSea::new(spectrum(), [10, 7], [size, 0.8 * size], choppiness, 3)
}

#[test]
fn the_draws_are_standard_normal() {
    // Mean 0, variance 1, fourth moment 3, each within about 4 standard errors of 200 000.
    let mut rng = SplitMix64::new(11);
    let n = 200_000;
    let draws: Vec<f64> = (0..n).map(|_| normal(&mut rng)).collect();
    let moment = |k: i32| draws.iter().map(|x| x.powi(k)).sum::<f64>() / n as f64;
    let (m1, m2, m4) = (moment(1), moment(2), moment(4));
    assert!(m1.abs() < 0.01, "mean {m1}");
    assert!((m2 - 1.0).abs() < 0.013, "variance {m2}");
    assert!((m4 - 3.0).abs() < 0.06, "fourth moment {m4}");
}

#[test]
fn each_grid_index_has_the_wavenumber_of_its_signed_mode() {
    let s = sea(1.0);
    let [nx, nz] = s.n;
    let [lx, lz] = s.size;
    for ix in 0..nx {
        for iz in 0..nz {
            // Signed mode numbers: 0..N/2 then −N/2.. (the Nyquist index, N even, is 0).
            let m = |i: usize, n: usize| match mode_number(i, n) {
                Some(m) => m as f64,
                None => 0.0,
            };
            let want = [TAU * m(ix, nx) / lx, TAU * m(iz, nz) / lz];
            let got = s.wavenumber(ix, iz);
            for a in 0..2 {
                assert!(
                    (got[a] - want[a]).abs() <= 1e-15 * want[a].abs(),
                    "({ix}, {iz})"
                );
            }
        }
    }
    assert_eq!(
        mode_number(nx / 2, nx),
        None,
        "an even side's Nyquist index"
    );
    assert_eq!(mode_number(4, 7), Some(-3));
}

#[test]
fn the_height_anywhere_is_the_sum_of_the_coefficients() {
    // η(x, z, t) = Σ ĥ(k, t) e^{i k·x} over the grid, at points off the grid's nodes, against
    // the point query's direct sum over its modes (a different store of the same modes).
    let s = sea(0.0);
    let [nx, nz] = s.n;
    for (x, z, t) in [(13.7, -41.2, 0.0), (-250.0, 77.7, 3.25), (1e3, 2e3, 41.0)] {
        let mut eta = Complex64::new(0.0, 0.0);
        for ix in 0..nx {
            for iz in 0..nz {
                let (h, w) = s.coefficient(ix, iz, t);
                let [kx, kz] = s.wavenumber(ix, iz);
                if mode_number(ix, nx).is_some() && mode_number(iz, nz).is_some() {
                    let g = s.spectrum.gravity;
                    assert_eq!(w, dispersion(kx.hypot(kz), g, s.spectrum.depth));
                }
                eta += h * Complex64::from_polar(1.0, kx * x + kz * z);
            }
        }
        let want = s.displacement(x, z, t)[1];
        let scale = s.amplitude_sum();
        assert!(eta.im.abs() < 1e-12 * scale, "a real field: {eta}");
        assert!(
            (eta.re - want).abs() < 1e-12 * scale,
            "at ({x}, {z}, {t}): {} vs {want}",
            eta.re
        );
    }
}

#[test]
fn the_point_velocity_is_the_time_derivative_of_the_displacement() {
    let s = sea(1.2);
    let (x, z) = (37.0, -12.5);
    for t in [0.0, 1.7, 20.0] {
        let eps = 1e-5;
        let (a, b) = (s.displacement(x, z, t - eps), s.displacement(x, z, t + eps));
        let v = s.velocity(x, z, t);
        let scale = s.amplitude_sum() * s.point_modes[0].omega.max(1.0);
        for k in 0..3 {
            let fd = (b[k] - a[k]) / (2.0 * eps);
            // Central difference: error ~ ε² ω³ A, and rounding ~ 1e-16 A / ε.
            assert!(
                (v[k] - fd).abs() < 1e-6 * scale,
                "axis {k} at {t}: {} vs {fd}",
                v[k]
            );
        }
        assert!(v.iter().any(|u| u.abs() > 1e-3 * scale), "moving: {v:?}");
    }
}

#[test]
fn the_point_modes_sums_are_their_definitions() {
    let s = sea(0.7);
    assert!(s.point_modes.len() > 10);
    let amp: f64 = s.point_modes.iter().map(|m| m.amplitude).sum();
    let steep: f64 = s
        .point_modes
        .iter()
        .map(|m| 0.7 * m.amplitude * m.k[0].hypot(m.k[1]))
        .sum();
    assert!((s.amplitude_sum() - amp).abs() < 1e-12 * amp);
    assert!((s.reach() - 0.7 * amp).abs() < 1e-12 * amp);
    assert!((s.steepness_sum() - steep).abs() < 1e-12 * steep);
    assert!(steep > 0.0);
}

#[test]
fn a_single_mode_is_a_wave_travelling_along_its_wavenumber() {
    // Mode (mx, mz) alone, amplitude A: η = A cos(k·x − ω t) on every node of the map, with its
    // partner −k making it real, and with choppiness λ each node moved by −λ k̂ A sin(k·x − ω t)
    // across; Parseval: the mean of η² over the grid is A² / 2. Modes with a negative number on
    // either axis, and (0, m) and (m, 0); λ = 0 and λ ≠ 0.
    for (mx, mz, lambda) in [
        (2, 1, 0.0),
        (-3, 2, 0.6),
        (1, -3, 1.3),
        (0, 2, 0.6),
        (-4, 0, 0.0),
        (-1, 3, 0.9),
    ] {
        let a = 0.75;
        let s = sea(lambda).single_mode(mx, mz, a);
        let [lx, lz] = s.size;
        let k = [TAU * mx as f64 / lx, TAU * mz as f64 / lz];
        let w = s.point_modes[0].omega;
        let want_w = dispersion(k[0].hypot(k[1]), s.spectrum.gravity, s.spectrum.depth);
        assert!((w - want_w).abs() < 1e-14 * want_w);
        assert_eq!(s.point_modes.len(), 1);
        for a in 0..2 {
            assert!((s.point_modes[0].k[a] - k[a]).abs() <= 1e-15 * k[a].abs());
        }
        assert!(
            (s.energy - a * a / 2.0).abs() < 1e-12,
            "({mx}, {mz}): energy {}",
            s.energy
        );
        assert_eq!((s.amplitude_sum(), s.reach()), (a, lambda * a));
        let khat = [k[0] / k[0].hypot(k[1]), k[1] / k[0].hypot(k[1])];
        for (c, kh) in s.point_modes[0].chop.iter().zip(khat) {
            assert!(
                (c - lambda * kh * a).abs() < 1e-15,
                "({mx}, {mz}): chop {c}"
            );
        }
        let t = 2.3;
        let mut map = HeightMap::spectral(Arc::new(s));
        map.update(&[], t);
        let [nx, nz] = [map.nx, map.nz];
        for kz in 0..nz {
            for ix in 0..nx {
                let [x, z] = map.rest_point(ix, kz);
                let (sin, cos) = (k[0] * x + k[1] * z - w * t).sin_cos();
                let want = [
                    x - lambda * khat[0] * a * sin,
                    a * cos,
                    z - lambda * khat[1] * a * sin,
                ];
                let got = map.position(kz * nx + ix);
                for c in 0..3 {
                    assert!(
                        (got[c] - want[c]).abs() < 1e-12,
                        "({mx}, {mz}) at ({x}, {z}), axis {c}: {got:?} vs {want:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_energy_is_the_sum_of_the_squared_coefficients_at_the_start() {
    // Σ |ĥ(k, 0)|² over the grid, with every mode (and its partner) drawn: a sea whose modes
    // pair h₀(k) with conj h₀(−k) at one index, where |a + b|² and |a − b|² differ.
    for choppiness in [0.0, 0.8] {
        let s = sea(choppiness);
        let [nx, nz] = s.n;
        let mut sum = 0.0;
        for ix in 0..nx {
            for iz in 0..nz {
                sum += s.coefficient(ix, iz, 0.0).0.norm_sqr();
            }
        }
        assert!(sum > 0.0);
        assert!(
            (s.energy - sum).abs() < 1e-13 * sum,
            "{} vs {sum}",
            s.energy
        );
    }
}

#[test]
fn a_field_debugs_as_its_grid() {
    // The FFT plans and the spectra buffer are left out; the grid names the field.
    let field = SpectralField::new(Arc::new(sea(0.5)));
    let shown = format!("{field:?}");
    assert!(
        shown.starts_with("SpectralField { n: [10, 7], size: ["),
        "{shown}"
    );
    assert!(shown.ends_with(", .. }"), "{shown}");
}

#[test]
fn the_surface_stays_within_its_amplitudes_at_any_time() {
    // |η| ≤ Σ (|h₀| + |h₀₋|) whatever the phases: past the fast sin/cos's domain (ω_max t up
    // to 1e19, where its reduction would leave |r| far above π/4) the standard library's is
    // used, so the heights stay finite and bounded.
    let s = sea(0.6);
    let bound: f64 =
        s.h0.iter()
            .zip(&s.h0m)
            .map(|(a, b)| a.norm() + b.norm())
            .sum();
    let w = s.omega_max;
    let mut map = HeightMap::spectral(Arc::new(s));
    for wt in [3.0, 9e4, 1e12, 1e17, 1e19] {
        map.update(&[], wt / w);
        for i in 0..map.nx * map.nz {
            let y = map.position(i)[1];
            assert!(y.abs() <= bound, "ω_max t = {wt}: η = {y}, bound {bound}");
        }
    }
}

//! The spectra's pieces against their definitions and the analytic facts they must satisfy: the
//! dispersion and its inverse, the group speed as dω/dk, the depth factor's limits, each
//! spectrum's peak where its derivative vanishes, JONSWAP's two peak widths, the spreading's
//! turn and normalisation, and the directional density as F(k) D(θ) / k. The integrals (the
//! variance, N(s)'s closed form) are in `tests/spectrum_sea.rs`.

use super::*;
use std::f64::consts::{FRAC_PI_2, TAU};

const G: f64 = 981.0;

fn spectrum(kind: SpectrumKind, depth: Option<f64>, spread: f64) -> Spectrum {
    // Wind towards (0.6, 0.8): θw = atan2(0.8, 0.6), neither axis.
    Spectrum::new(kind, G, 700.0, [0.3, 0.4], 3e6, depth, spread)
}

fn close(got: f64, want: f64, rel: f64) -> bool {
    (got - want).abs() <= rel * want.abs()
}

#[test]
fn the_dispersion_is_g_k_tanh_kh_and_its_limits() {
    for (k, h) in [(0.01, 37.0), (0.3, 2.5), (2.0, 0.1)] {
        let want = (G * k * (k * h).tanh()).sqrt();
        assert!(
            close(dispersion(k, G, Some(h)), want, 1e-15),
            "k {k}, h {h}"
        );
        assert!(close(dispersion(k, G, None), (G * k).sqrt(), 1e-15));
    }
    // Shallow water: ω → k √(g h); deep: ω → √(g k).
    let (k, h) = (1e-4, 1.0);
    assert!(close(dispersion(k, G, Some(h)), k * (G * h).sqrt(), 1e-8));
    assert!(close(
        dispersion(0.5, G, Some(1e3)),
        (G * 0.5f64).sqrt(),
        1e-15
    ));
}

#[test]
fn the_group_speed_is_the_derivative_of_the_dispersion() {
    for depth in [None, Some(3.0), Some(40.0)] {
        for k in [0.02, 0.4, 1.5] {
            let e = 1e-5 * k;
            let fd = (dispersion(k + e, G, depth) - dispersion(k - e, G, depth)) / (2.0 * e);
            let got = group_speed(k, G, depth);
            assert!(close(got, fd, 1e-8), "{depth:?}, k {k}: {got} vs {fd}");
        }
    }
    // Deep water: half the phase speed; at k = 0 the shallow-water speed √(g h), or unbounded.
    let k = 0.7;
    assert!(close(
        group_speed(k, G, None),
        0.5 * dispersion(k, G, None) / k,
        1e-15
    ));
    assert_eq!(group_speed(0.0, G, Some(4.0)), (G * 4.0f64).sqrt());
    assert_eq!(group_speed(0.0, G, None), f64::INFINITY);
}

#[test]
fn wavenumber_of_inverts_the_dispersion() {
    for depth in [Some(0.05), Some(2.0), Some(30.0), Some(1e4)] {
        for w in [0.5, 3.0, 20.0, 90.0] {
            let k = wavenumber_of(w, G, depth);
            let back = dispersion(k, G, depth);
            assert!(
                close(back, w, 4e-16),
                "{depth:?}, ω {w}: k {k} gives {back}"
            );
        }
    }
    assert_eq!(wavenumber_of(3.0, G, None), 9.0 / G);
}

#[test]
fn the_depth_factor_is_tma_and_one_in_deep_water() {
    for (k, h) in [(0.1f64, 3.0), (0.9, 1.7), (0.02, 200.0)] {
        let kh = k * h;
        let want = kh.tanh().powi(2) / (1.0 + 2.0 * kh / (2.0 * kh).sinh());
        assert!(close(tma_factor(k, Some(h)), want, 1e-15), "kh {kh}");
    }
    // Φ → (k h)² / 2 in shallow water, 1 in deep water or past k h = 20, 0 at k = 0.
    assert!(close(tma_factor(1e-4, Some(2.0)), 0.5 * 4e-8, 1e-6));
    assert_eq!(tma_factor(3.0, None), 1.0);
    assert_eq!(tma_factor(25.0, Some(1.0)), 1.0);
    assert_eq!(tma_factor(0.0, Some(1.0)), 0.0);
}

#[test]
fn each_spectrum_peaks_at_its_peak_frequency_and_wavenumber() {
    for kind in SpectrumKind::ALL {
        for depth in [None, Some(30.0)] {
            let s = spectrum(kind, depth, 4.0);
            let (wp, kp) = (s.peak_omega(), s.peak_wavenumber());
            assert!(close(dispersion(kp, G, depth), wp, 1e-14), "{kind:?}");
            match kind {
                SpectrumKind::Phillips => {
                    // (α / 2) k⁻³ exp(−1 / (k L)²) is largest at k = √(2/3) / L.
                    let at = |k: f64| s.omnidirectional(k);
                    assert!(at(kp) > at(0.999 * kp) && at(kp) > at(1.001 * kp));
                    let l = 700.0 * 700.0 / G;
                    assert!(close(kp, (2.0f64 / 3.0).sqrt() / l, 1e-15));
                }
                _ => {
                    let at = |w: f64| s.frequency_spectrum(w);
                    assert!(
                        at(wp) > at(0.999 * wp) && at(wp) > at(1.001 * wp),
                        "{kind:?}"
                    );
                }
            }
        }
    }
    // Pierson–Moskowitz: dS/dω = 0 at ω⁴ = (4/5) β ω₀⁴, ω₀ = g / U.
    let s = spectrum(SpectrumKind::PiersonMoskowitz, None, 1.0);
    assert!(close(
        s.peak_omega(),
        (0.8 * PM_BETA).powf(0.25) * G / 700.0,
        1e-15
    ));
    // JONSWAP's fetch χ = g X / U².
    let s = spectrum(SpectrumKind::Jonswap, None, 1.0);
    assert!(close(
        s.dimensionless_fetch(),
        G * 3e6 / (700.0 * 700.0),
        1e-15
    ));
}

#[test]
fn the_frequency_spectra_are_their_formulas() {
    let pm = spectrum(SpectrumKind::PiersonMoskowitz, None, 1.0);
    let w0 = G / 700.0;
    for w in [0.7 * w0, 1.3 * w0, 4.0 * w0] {
        let want = PM_ALPHA * G * G / w.powi(5) * (-PM_BETA * (w0 / w).powi(4)).exp();
        assert!(close(pm.frequency_spectrum(w), want, 1e-14));
    }
    // JONSWAP: the Pierson–Moskowitz shape of its own α and ωp times γ^r, the peak's width
    // σ = 0.07 below ωp and 0.09 above it.
    let j = spectrum(SpectrumKind::Jonswap, None, 1.0);
    let wp = j.peak_omega();
    let alpha = 0.076 * j.dimensionless_fetch().powf(-0.22);
    for (f, sigma) in [(0.9, 0.07), (1.0, 0.07), (1.15, 0.09)] {
        let w: f64 = f * wp;
        let shape = alpha * G * G / w.powi(5) * (-1.25 * (wp / w).powi(4)).exp();
        let r = (-(f - 1.0f64).powi(2) / (2.0 * sigma * sigma)).exp();
        let got = j.frequency_spectrum(w);
        assert!(
            close(got, shape * JONSWAP_GAMMA.powf(r), 1e-13),
            "ω = {f} ωp: {got} vs {}",
            shape * JONSWAP_GAMMA.powf(r)
        );
    }
    // Nothing at ω ≤ 0, and Phillips has no frequency spectrum.
    for kind in SpectrumKind::ALL {
        let s = spectrum(kind, None, 1.0);
        assert_eq!(s.frequency_spectrum(0.0), 0.0);
        assert_eq!(s.frequency_spectrum(-1.0), 0.0);
    }
    assert_eq!(
        spectrum(SpectrumKind::Phillips, None, 1.0).frequency_spectrum(1.0),
        0.0
    );
}

#[test]
fn the_wavenumber_spectrum_is_s_of_omega_times_the_depth_factor_and_dw_dk() {
    for kind in [SpectrumKind::Jonswap, SpectrumKind::PiersonMoskowitz] {
        for depth in [None, Some(6.0)] {
            let s = spectrum(kind, depth, 1.0);
            for k in [0.5, 1.0, 2.0].map(|f| f * s.peak_wavenumber()) {
                let w = dispersion(k, G, depth);
                let want =
                    s.frequency_spectrum(w) * tma_factor(k, depth) * group_speed(k, G, depth);
                assert!(
                    close(s.omnidirectional(k), want, 1e-15),
                    "{kind:?} {depth:?}"
                );
                assert!(want > 0.0);
            }
        }
    }
    let ph = spectrum(SpectrumKind::Phillips, None, 1.0);
    let l = 700.0 * 700.0 / G;
    for k in [0.5 / l, 2.0 / l, 9.0 / l] {
        let want = 0.5 * PM_ALPHA / (k * k * k) * (-1.0 / (k * l).powi(2)).exp();
        assert!(close(ph.omnidirectional(k), want, 1e-15));
    }
    for kind in SpectrumKind::ALL {
        let s = spectrum(kind, None, 1.0);
        assert_eq!(s.omnidirectional(0.0), 0.0);
        assert_eq!(s.omnidirectional(-0.1), 0.0);
    }
}

#[test]
fn the_spreading_turns_with_the_wind_and_integrates_to_one() {
    let theta_w = 0.8f64.atan2(0.6);
    for spread in [0.5, 1.0, 6.0] {
        let s = spectrum(SpectrumKind::Jonswap, None, spread);
        assert!(close(s.wind_angle, theta_w, 1e-15));
        // N(s) cos^{2s}(Δθ / 2), Δθ wrapped into (−π, π]; a turn either way is the same.
        for d in [0.3f64, -1.1, 2.9] {
            let want = spreading_norm(spread) * (0.5 * d).cos().abs().powf(2.0 * spread);
            for turns in [-2.0, 0.0, 1.0, 3.0] {
                let got = s.spreading(theta_w + d + turns * TAU);
                assert!(close(got, want, 1e-12), "s {spread}, Δθ {d}, {turns} turns");
            }
        }
        assert!(s.spreading(theta_w) > s.spreading(theta_w + 0.1));
        assert!(s.spreading(theta_w + PI) < 1e-12 * s.spreading(theta_w));
        // ∫ D dθ = 1 over a turn, by the midpoint rule.
        let n = 20_000;
        let integral: f64 = (0..n)
            .map(|i| s.spreading(-PI + (i as f64 + 0.5) * TAU / n as f64) * TAU / n as f64)
            .sum();
        assert!(
            (integral - 1.0).abs() < 1e-9,
            "s {spread}: ∫ D = {integral}"
        );
    }
}

#[test]
fn wrap_angle_lands_in_the_half_open_turn() {
    for (a, want) in [
        (0.5, 0.5),
        (PI, PI),
        (-PI, PI),
        (3.0 * PI, PI),
        (1.5 * PI, -FRAC_PI_2),
        (-1.5 * PI, FRAC_PI_2),
        (-0.25 * PI, -0.25 * PI),
        (7.0 * TAU + 1.0, 1.0),
    ] {
        let got = wrap_angle(a);
        assert!((got - want).abs() < 1e-13, "{a}: {got} vs {want}");
        assert!(got > -PI && got <= PI);
    }
}

#[test]
fn the_density_is_the_omnidirectional_spectrum_spread_over_the_circle() {
    let s = spectrum(SpectrumKind::PiersonMoskowitz, Some(20.0), 3.0);
    for (kx, kz) in [(0.4, 0.1), (-0.2, 0.5), (0.05, -0.3)] {
        let k = f64::hypot(kx, kz);
        let want = s.omnidirectional(k) * s.spreading(f64::atan2(kz, kx)) / k;
        assert!(close(s.density(kx, kz), want, 1e-15), "({kx}, {kz})");
        assert!(want > 0.0);
    }
    assert_eq!(s.density(0.0, 0.0), 0.0);
}

#[test]
fn each_spectrum_has_its_scene_file_name() {
    let names: Vec<&str> = SpectrumKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(names, ["jonswap", "pierson-moskowitz", "phillips"]);
}

//! The spectrum sea (issue 19) against physics and statistics that do not come from its own
//! code: the significant height of each spectrum over several seeds, the periodogram of the
//! surface (a forward FFT, taken here) against the spectrum, the dispersion of a single mode
//! measured from the surface at two times, Parseval's identity, the FFT field against the
//! direct sum of its modes, the spectra's own closed forms, and Archimedes' draft of a buoyant
//! ball riding a calm spectrum sea.

use std::f64::consts::{PI, TAU};
use std::sync::Arc;

use deforma::scene::Scene;
use deforma::sea::SeaSim;
use deforma::waves::fft::SpectralSea;
use deforma::waves::spectrum::{
    dispersion, spreading_norm, Spectrum, SpectrumKind, PM_ALPHA, PM_BETA,
};
use deforma::waves::{equilibrium_draft, normal_from_partials, HeightMap, Surface};
use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;

const G: f64 = 981.0;

/// A spectrum for a 10 m/s wind (centimetres), 100 km of fetch, deep water, s = 10.
fn spectrum(kind: SpectrumKind) -> Spectrum {
    Spectrum::new(kind, G, 1000.0, [1.0, 0.3], 1e7, None, 10.0)
}

/// η on the FFT grid (the map less its closing row and column), row-major in z.
fn heights(map: &HeightMap) -> Vec<f64> {
    let (nx, nz) = (map.nx - 1, map.nz - 1);
    let mut out = Vec::with_capacity(nx * nz);
    for k in 0..nz {
        for i in 0..nx {
            out.push(map.pos[1][k * map.nx + i]);
        }
    }
    out
}

/// The surface of `sea` at time t.
fn surface(sea: &Arc<SpectralSea>, t: f64) -> HeightMap {
    let mut map = HeightMap::spectral(Arc::clone(sea));
    map.update(&[], t);
    map
}

fn variance(v: &[f64]) -> f64 {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / v.len() as f64
}

/// The forward 2-D DFT of a real field (z rows of nx), divided by the point count: the
/// coefficients c(mx, mz) with field = Σ c e^{2πi (i mx / nx + k mz / nz)}, index mz * nx + mx.
fn forward(field: &[f64], nx: usize, nz: usize) -> Vec<Complex64> {
    let mut planner = FftPlanner::new();
    let fx = planner.plan_fft_forward(nx);
    let fz = planner.plan_fft_forward(nz);
    let mut a: Vec<Complex64> = field.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    for row in a.chunks_mut(nx) {
        fx.process(row);
    }
    let mut col = vec![Complex64::new(0.0, 0.0); nz];
    for i in 0..nx {
        for k in 0..nz {
            col[k] = a[k * nx + i];
        }
        fz.process(&mut col);
        for k in 0..nz {
            a[k * nx + i] = col[k];
        }
    }
    let n = (nx * nz) as f64;
    a.iter().map(|c| c / n).collect()
}

fn signed(i: usize, n: usize) -> i64 {
    if 2 * i < n {
        i as i64
    } else {
        i as i64 - n as i64
    }
}

#[test]
fn spreading_is_normalised_like_its_closed_form() {
    // N(s) = Γ(s + 1) / (2 √π Γ(s + 1/2)): 1/π at s = 1, 4 / (3π) at s = 2, and at s = 10
    // Γ(11) = 3628800, Γ(10.5) = 654729075 / 1024 √π.
    let closed = [
        (0.0, 1.0 / TAU),
        (1.0, 1.0 / PI),
        (2.0, 4.0 / (3.0 * PI)),
        (10.0, 3628800.0 / (2.0 * PI * 654729075.0 / 1024.0)),
    ];
    for (s, want) in closed {
        let got = spreading_norm(s);
        assert!(
            (got - want).abs() < 1e-10 * want,
            "s = {s}: {got} vs {want}"
        );
    }
}

#[test]
fn pierson_moskowitz_holds_its_closed_form_variance() {
    // m₀ = α g² / (4 β ω₀⁴), ω₀ = g / U, so Hs = 2 √(α / β) U² / g ≈ 0.21 U² / g.
    let s = spectrum(SpectrumKind::PiersonMoskowitz);
    let w0 = G / 1000.0;
    let m0 = PM_ALPHA * G * G / (4.0 * PM_BETA * w0.powi(4));
    // ∫ F(k) dk over k, by the midpoint rule on a fine log grid (the spectrum's own S(ω) dω/dk).
    let (k0, k1, n) = (1e-6f64, 1.0f64, 200_000);
    let r = (k1 / k0).ln() / n as f64;
    let got: f64 = (0..n)
        .map(|i| {
            let k = k0 * ((i as f64 + 0.5) * r).exp();
            s.omnidirectional(k) * k * r
        })
        .sum();
    assert!(
        (got - m0).abs() < 1e-4 * m0,
        "∫F dk = {got}, closed form {m0}"
    );
    // And the directional spectrum integrates to the same over a large fine grid (the
    // spreading's normalisation and the 1/k of the polar Jacobian).
    let kp = s.peak_wavenumber();
    let size = 20.0 * TAU / kp;
    let sea = SpectralSea::new(s, [512, 512], [size, size], 0.0, 1);
    assert!(
        (sea.m0 - m0).abs() < 0.03 * m0,
        "grid m₀ {} vs closed form {m0}",
        sea.m0
    );
}

#[test]
fn jonswap_peaks_where_its_formula_says_and_integrates_to_its_variance() {
    let s = spectrum(SpectrumKind::Jonswap);
    // ωp = 22 (g / U) χ^(-1/3), χ = g X / U²: about 1.008 rad/s, a 61 m peak wavelength.
    let chi = G * 1e7 / 1e6;
    let wp = 22.0 * (G / 1000.0) * chi.powf(-1.0 / 3.0);
    assert!((s.peak_omega() - wp).abs() < 1e-12 * wp);
    // The frequency spectrum's maximum is at ωp (the peak enhancement is centred there).
    let at = |w: f64| s.frequency_spectrum(w);
    assert!(at(wp) > at(wp * 0.99) && at(wp) > at(wp * 1.01));
    // ∫ S dω (by quadrature in ω) equals ∫ F dk (in k): the change of variable dω/dk.
    let n = 400_000;
    let (w0, w1) = (0.2 * wp, 40.0 * wp);
    let dw = (w1 - w0) / n as f64;
    let by_w: f64 = (0..n).map(|i| at(w0 + (i as f64 + 0.5) * dw) * dw).sum();
    let (k0, k1) = (w0 * w0 / G, w1 * w1 / G);
    let dk = (k1 - k0) / n as f64;
    let by_k: f64 = (0..n)
        .map(|i| s.omnidirectional(k0 + (i as f64 + 0.5) * dk) * dk)
        .sum();
    assert!((by_w - by_k).abs() < 1e-4 * by_w, "{by_w} vs {by_k}");
    // At ωp the spectrum is γ = 3.3 times the Pierson–Moskowitz shape of the same α and ωp
    // (the peak enhancement γ^r, r = 1 there).
    let alpha = 0.076 * chi.powf(-0.22);
    let pm_shape = alpha * G * G / wp.powi(5) * (-1.25f64).exp();
    assert!((at(wp) / pm_shape - 3.3).abs() < 1e-12);
}

/// 4 std(η) over `seeds` seeds, each against the target 4 √m₀ of its grid.
fn hs_ratios(kind: SpectrumKind, seeds: u64) -> Vec<f64> {
    let s = spectrum(kind);
    let size = 12.0 * TAU / s.peak_wavenumber();
    (1..=seeds)
        .map(|seed| {
            let sea = Arc::new(SpectralSea::new(s, [128, 128], [size, size], 0.8, seed));
            let map = surface(&sea, 3.7);
            4.0 * variance(&heights(&map)).sqrt() / (4.0 * sea.m0.sqrt())
        })
        .collect()
}

#[test]
fn significant_height_matches_the_spectrum_for_each_spectrum() {
    for kind in SpectrumKind::ALL {
        let r = hs_ratios(kind, 8);
        let mean = r.iter().sum::<f64>() / r.len() as f64;
        assert!(
            (mean - 1.0).abs() < 0.10,
            "{}: 4 std(η) / Hs over 8 seeds = {r:?}, mean {mean}",
            kind.name()
        );
        for x in &r {
            assert!((x - 1.0).abs() < 0.25, "{}: one seed at {x}", kind.name());
        }
    }
}

#[test]
fn periodogram_matches_the_spectrum_from_half_to_four_peak_wavenumbers() {
    for kind in SpectrumKind::ALL {
        let s = spectrum(kind);
        let kp = s.peak_wavenumber();
        let size = 16.0 * TAU / kp; // kp at 16 Δk; 4 kp = 64 Δk below the Nyquist 128 Δk
        let n = 256;
        let dk = TAU / size;
        let nbins = 28;
        let edge = |b: usize| 0.5 * kp * (8.0f64).powf(b as f64 / nbins as f64);
        let mut obs = vec![0.0; nbins];
        let mut exp = vec![0.0; nbins];
        let mut count = vec![0usize; nbins];
        let seeds = 4;
        for seed in 0..seeds {
            let sea = Arc::new(SpectralSea::new(s, [n, n], [size, size], 0.0, 100 + seed));
            let c = forward(&heights(&surface(&sea, 0.0)), n, n);
            for iz in 0..n {
                for ix in 0..n {
                    let (mx, mz) = (signed(ix, n), signed(iz, n));
                    if 2 * ix == n || 2 * iz == n {
                        continue;
                    }
                    let (kx, kz) = (mx as f64 * dk, mz as f64 * dk);
                    let k = kx.hypot(kz);
                    let Some(b) = (0..nbins).find(|&b| k >= edge(b) && k < edge(b + 1)) else {
                        continue;
                    };
                    obs[b] += c[iz * n + ix].norm_sqr();
                    // E|η̂(k)|² = (F(k) + F(−k)) Δk² / 2
                    exp[b] += 0.5 * (s.density(kx, kz) + s.density(-kx, -kz)) * dk * dk;
                    count[b] += 1;
                }
            }
        }
        let mut pass = 0;
        let mut report = Vec::new();
        for b in 0..nbins {
            // |η̂|² is exponential about its mean; k and −k are one draw, so count / 2
            // independent values: the bin's mean has relative std √(2 / count).
            let ratio = obs[b] / exp[b];
            let bound = 3.0 * (2.0 / count[b] as f64).sqrt();
            if (ratio - 1.0).abs() <= bound {
                pass += 1;
            }
            report.push(format!("{:.2}kp {ratio:.3}±{bound:.3}", edge(b) / kp));
        }
        assert!(
            pass * 10 >= nbins * 9,
            "{}: {pass} of {nbins} bins within 3σ: {report:?}",
            kind.name()
        );
    }
}

/// ω measured from the surface: the forward FFT's coefficient of mode (mx, mz) at two times.
fn measured_omega(depth: Option<f64>, mx: i64, mz: i64, size: f64) -> (f64, f64) {
    let s = Spectrum::new(
        SpectrumKind::Jonswap,
        G,
        1000.0,
        [1.0, 0.0],
        1e7,
        depth,
        4.0,
    );
    let n = 64;
    let sea = Arc::new(SpectralSea::new(s, [n, n], [size, size], 1.0, 1).single_mode(mx, mz, 10.0));
    let dk = TAU / size;
    let k = (mx as f64 * dk).hypot(mz as f64 * dk);
    let expect = dispersion(k, G, depth);
    // A time short enough that ω t < π, so the phase needs no unwrapping.
    let t = 2.5 / expect;
    let at = |t: f64| {
        let c = forward(&heights(&surface(&sea, t)), n, n);
        c[mz.rem_euclid(n as i64) as usize * n + mx.rem_euclid(n as i64) as usize]
    };
    let (c0, c1) = (at(0.0), at(t));
    // c(t) = c(0) e^{−iωt}
    let w = -(c1 / c0).arg() / t;
    (w, k)
}

#[test]
fn a_single_mode_follows_the_dispersion_in_deep_and_shallow_water() {
    // deep: kh irrelevant; shallow: depth 50 with k = 2π·3/1000 gives kh ≈ 0.94, and with
    // depth 10, kh ≈ 0.19 (nearly √(g h) waves).
    for (depth, mx, mz) in [(None, 3, 2), (Some(50.0), 3, 0), (Some(10.0), 2, 2)] {
        let (w, k) = measured_omega(depth, mx, mz, 1000.0);
        let target = G * k * depth.map_or(1.0, |h| (k * h).tanh());
        let err = (w * w - target).abs() / (w * w);
        assert!(
            err < 1e-3,
            "depth {depth:?}: ω² = {} vs g k tanh(kh) = {target}: {err:e}",
            w * w
        );
    }
    // and the depth matters: the shallow mode is slower than the deep one of the same k
    let (deep, _) = measured_omega(None, 2, 2, 1000.0);
    let (shallow, _) = measured_omega(Some(10.0), 2, 2, 1000.0);
    assert!(shallow < 0.5 * deep, "{shallow} vs {deep}");
}

#[test]
fn parseval_the_field_energy_is_the_sum_over_modes() {
    let s = spectrum(SpectrumKind::Jonswap);
    let size = 8.0 * TAU / s.peak_wavenumber();
    let (nx, nz) = (64, 48);
    let sea = Arc::new(SpectralSea::new(s, [nx, nz], [size, 0.75 * size], 1.0, 5));
    for t in [0.0, 12.345, 1e4] {
        let eta = heights(&surface(&sea, t));
        let field: f64 = eta.iter().map(|v| v * v).sum::<f64>() / (nx * nz) as f64;
        let mut modes = 0.0;
        for ix in 0..nx {
            for iz in 0..nz {
                modes += sea.coefficient(ix, iz, t).0.norm_sqr();
            }
        }
        assert!(
            (field - modes).abs() < 1e-12 * modes,
            "t = {t}: Σ η² / N = {field}, Σ |ĥ|² = {modes}"
        );
    }
}

/// The FFT's positions, normals and Jacobian at every grid point of an `n` grid against the
/// direct sum of the modes there (a grid small enough that the point queries keep every
/// mode), at time t; positions within `tol` Hs, normals and Jacobian within `tol` × 10.
fn fft_against_modes(n: [usize; 2], choppiness: f64, t: f64, tol: f64) {
    let s = spectrum(SpectrumKind::PiersonMoskowitz);
    let size = 6.0 * TAU / s.peak_wavenumber();
    let size = [size, size * n[1] as f64 / n[0] as f64];
    let sea = Arc::new(SpectralSea::new(s, n, size, choppiness, 9));
    assert_eq!(
        sea.point_dropped,
        0.0,
        "all {} modes kept",
        sea.point_modes.len()
    );
    let map = surface(&sea, t);
    let scale = 4.0 * sea.m0.sqrt();
    let mut worst: f64 = 0.0;
    let case = format!("grid {n:?}, choppiness {choppiness}, t = {t}");
    for k in 0..=n[1] {
        for i in 0..=n[0] {
            let p = k * (n[0] + 1) + i;
            let [x, z] = map.rest_point(i, k);
            let d = sea.displacement(x, z, t);
            let got = map.position(p);
            let want = [x + d[0], d[1], z + d[2]];
            for a in 0..3 {
                worst = worst.max((got[a] - want[a]).abs() / scale);
            }
            let mut dx = [1.0, 0.0, 0.0];
            let mut dz = [0.0, 0.0, 1.0];
            sea.add_partials(x, z, t, &mut dx, &mut dz);
            let nrm = normal_from_partials(dx, dz);
            for a in 0..3 {
                let e = (map.normal[a][p] - nrm[a]).abs();
                assert!(e < 10.0 * tol, "{case}: normal at {p} off by {e:e}");
            }
            let jac = dx[0] * dz[2] - dz[0] * dx[2];
            let e = (map.jacobian[p] - jac).abs();
            assert!(e < 10.0 * tol, "{case}: Jacobian at {p} off by {e:e}");
        }
    }
    assert!(worst < tol, "{case}: positions differ by {worst:e} Hs");
    // The tile closes: the last column repeats the first one period on, and the last row.
    let last = n[1] * (n[0] + 1);
    assert!((map.pos[1][n[0]] - map.pos[1][0]).abs() < 1e-9 * scale);
    assert!((map.pos[0][n[0]] - map.pos[0][0] - size[0]).abs() < 1e-9 * size[0]);
    assert!((map.pos[1][last + 3] - map.pos[1][3]).abs() < 1e-9 * scale);
    assert!((map.pos[2][last] - map.pos[2][0] - size[1]).abs() < 1e-9 * size[1]);
}

#[test]
fn the_fft_surface_is_the_sum_of_its_modes() {
    // Square and not, even and odd sides (odd: no Nyquist row), with and without the choppy
    // displacement (four FFTs or two).
    for (n, chop) in [
        ([24, 24], 1.3),
        ([17, 30], 1.3),
        ([31, 9], 0.8),
        ([20, 13], 0.0),
    ] {
        fft_against_modes(n, chop, 7.25, 1e-10);
    }
}

#[test]
fn the_fft_surface_is_the_sum_of_its_modes_late_in_time() {
    // ω t past 1e5 for the fastest mode, where the synthesis leaves its own sin/cos for the
    // standard library's. Both sides round each phase ω t to its last bit, 2.2e-16 ω t, so
    // the sum of the modes may differ by that times Σ A (over four of Hs's scale).
    let s = spectrum(SpectrumKind::PiersonMoskowitz);
    let size = 6.0 * TAU / s.peak_wavenumber();
    let sea = SpectralSea::new(s, [24, 24], [size, size], 1.3, 9);
    let w_max = sea.point_modes.iter().fold(0.0f64, |a, m| a.max(m.omega));
    let t = 3.0e5 / w_max;
    let tol = 1e-10 + 4.0 * 2.2e-16 * 3.0e5 * sea.amplitude_sum() / (4.0 * sea.m0.sqrt());
    fft_against_modes([24, 24], 1.3, t, tol);
}

#[test]
fn the_ball_floats_at_archimedes_draft_on_a_calm_spectrum_sea() {
    // A calm sea: Pierson–Moskowitz for a 2 m/s wind (Hs ≈ 9 cm, peak 3.3 m) under a
    // beach ball of radius 50 at half the water's density, whose equilibrium draft is its
    // radius (where the cap volume's second derivative vanishes, so that the heave's mean
    // is the draft to second order).
    let toml = r#"
name = "calm-spectrum"
gravity = [0.0, -981.0, 0.0]
[sim]
dt = 0.004
duration = 40.0
[sea]
size = [2000.0, 2000.0]
resolution = [32, 32]
spectrum = "pierson-moskowitz"
wind_speed = 200.0
wind_direction = [1.0, 0.0]
choppiness = 0.5
spread = 8.0
seed = 4
[ball]
mode = "buoyant"
radius = 50.0
density = 0.0005
water_density = 0.001
position = [0.0, 0.0, 0.0]
"#;
    let scene = Scene::from_toml(toml).unwrap();
    let mut sim = SeaSim::new(&scene).unwrap();
    let hs = 4.0 * sim.spectrum.as_ref().unwrap().m0.sqrt();
    assert!(hs > 5.0 && hs < 15.0, "a calm sea: Hs = {hs}");
    let r = 50.0;
    let want = equilibrium_draft(r, 0.5);
    assert!((want - r).abs() < 1e-9);
    let steps = (40.0 / 0.004) as u64;
    let settle = (8.0 / 0.004) as u64;
    let (mut sum, mut n, mut spread) = (0.0, 0, 0.0f64);
    for s in 0..steps {
        sim.step().unwrap();
        if s >= settle {
            let b = sim.ball.unwrap();
            let under = sim.surface_height(b.position[0], b.position[2]);
            let draft = under - (b.position[1] - r);
            sum += draft;
            n += 1;
            spread = spread.max((draft - want).abs());
        }
    }
    let mean = sum / n as f64;
    assert!(
        spread > 0.5,
        "the ball does ride the waves (max |draft − h| = {spread})"
    );
    assert!(
        (mean - want).abs() < 0.01 * want,
        "mean draft {mean} vs Archimedes' {want} (max deviation {spread})"
    );
}

#[test]
fn the_point_surface_is_the_ball_surface() {
    // The height query inverts the choppy displacement: the rest point it finds lands on the
    // query point, and the surface the ball reads is that of its sea.
    let scene = Scene::builtin("ocean").unwrap();
    let sim = SeaSim::new(&scene).unwrap();
    let surf = sim.surface();
    for (x, z) in [(0.0, 0.0), (123.0, -456.0), (-3000.0, 2500.0)] {
        let s = sim.sample(x, z);
        assert!(s.rest.converged, "{s:?}");
        let d = surf.displacement(s.rest.rest[0], s.rest.rest[1], sim.time);
        assert!((s.rest.rest[0] + d[0] - x).abs() < 1e-6);
        assert!((s.rest.rest[1] + d[2] - z).abs() < 1e-6);
        assert!((s.point[1] - d[1]).abs() < 1e-12);
    }
}

//! Sea-state spectra: the directional wavenumber spectrum F(k) a spectrum sea (`sea.spectrum`)
//! draws its modes from, and the dispersion of water waves, deep or of finite depth.
//!
//! Every formula, with its source, is in docs/model.md ("The spectrum sea"); in short, with g
//! the scene's gravity, U = `sea.wind_speed`, X = `sea.fetch`, h = `sea.depth`:
//!
//! - dispersion ω² = g k tanh(k h) (deep water: ω² = g k), group speed dω/dk;
//! - Pierson–Moskowitz (1964): S(ω) = α g² ω⁻⁵ exp(−β (g / (U ω))⁴), α = 8.1e-3, β = 0.74;
//! - JONSWAP (Hasselmann et al. 1973): S(ω) = α g² ω⁻⁵ exp(−5/4 (ωp/ω)⁴) γ^r,
//!   r = exp(−(ω − ωp)² / (2 σ² ωp²)), γ = 3.3, σ = 0.07 (ω ≤ ωp) or 0.09, with
//!   α = 0.076 χ^−0.22 and ωp = 22 (g / U) χ^−1/3, χ = g X / U²;
//! - finite depth (TMA, Bouws et al. 1985): S(ω) Φ(k h), Φ = tanh²(k h) / (1 + 2 k h / sinh(2 k h));
//! - Phillips (Tessendorf 2001): the wavenumber spectrum (α / 2) k⁻³ exp(−1 / (k L)²),
//!   L = U² / g, scaled so that its tail is Pierson–Moskowitz's (α / 2) k⁻³;
//! - spreading D(θ) = N(s) cos^{2s}((θ − θw) / 2) (Longuet-Higgins et al. 1963), s = `sea.spread`,
//!   N(s) making ∫ D dθ = 1 over (−π, π], θw the wind's direction;
//! - F(kx, kz) = S(ω(k)) Φ(k h) (dω/dk) D(θ) / k (per unit area of the wavenumber plane; the
//!   Phillips spectrum: (α / 2) k⁻⁴ exp(−1 / (k L)²) D(θ)).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

/// Pierson–Moskowitz's (and the Phillips tail's) constant α.
pub const PM_ALPHA: f64 = 8.1e-3;
/// Pierson–Moskowitz's β.
pub const PM_BETA: f64 = 0.74;
/// JONSWAP's peak enhancement γ.
pub const JONSWAP_GAMMA: f64 = 3.3;

/// The three spectra of `sea.spectrum`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpectrumKind {
    /// JONSWAP: a fetch-limited wind sea (Hasselmann et al. 1973).
    Jonswap,
    /// Pierson–Moskowitz: a fully developed sea (Pierson & Moskowitz 1964).
    PiersonMoskowitz,
    /// Phillips: Tessendorf's wavenumber spectrum (Tessendorf 2001).
    Phillips,
}

impl SpectrumKind {
    /// All spectra.
    pub const ALL: [SpectrumKind; 3] = [
        SpectrumKind::Jonswap,
        SpectrumKind::PiersonMoskowitz,
        SpectrumKind::Phillips,
    ];

    /// The name in scene files.
    pub fn name(self) -> &'static str {
        match self {
            SpectrumKind::Jonswap => "jonswap",
            SpectrumKind::PiersonMoskowitz => "pierson-moskowitz",
            SpectrumKind::Phillips => "phillips",
        }
    }
}

/// ω(k) of water waves: √(g k tanh(k h)), or √(g k) in deep water (`depth` = None).
pub fn dispersion(k: f64, g: f64, depth: Option<f64>) -> f64 {
    match depth {
        Some(h) => (g * k * (k * h).tanh()).sqrt(),
        None => (g * k).sqrt(),
    }
}

/// dω/dk, the group speed.
pub fn group_speed(k: f64, g: f64, depth: Option<f64>) -> f64 {
    let w = dispersion(k, g, depth);
    if w == 0.0 {
        return match depth {
            Some(h) => (g * h).sqrt(),
            None => f64::INFINITY,
        };
    }
    match depth {
        Some(h) => {
            let kh = k * h;
            let sech = 1.0 / kh.cosh();
            g * (kh.tanh() + kh * sech * sech) / (2.0 * w)
        }
        None => g / (2.0 * w),
    }
}

/// The wavenumber of angular frequency ω: the root of ω² = g k tanh(k h) (Newton's iteration on
/// f(k) = g k tanh(k h) − ω² until a step changes nothing), or ω² / g in deep water.
pub fn wavenumber_of(omega: f64, g: f64, depth: Option<f64>) -> f64 {
    let deep = omega * omega / g;
    let Some(h) = depth else { return deep };
    let mut k = newton_start(deep, omega, g, h);
    for _ in 0..100 {
        let th = (k * h).tanh();
        let f = g * k * th - omega * omega;
        let df = g * th + g * k * h * (1.0 - th * th);
        let next = k - f / df;
        if next == k {
            break;
        }
        k = next;
    }
    k
}

/// Where [`wavenumber_of`]'s iteration starts: the larger of the deep-water root `deep` = ω² / g
/// and the shallow-water one ω / √(g h), both below the true root. f is increasing for k > 0,
/// and the iteration reaches the root from any positive start (below the root a step moves
/// right; far above it, where tanh(k h) is 1, one step lands on the deep root; the tests run it
/// from depth 0.05 to 10⁴ and ω from 0.5 to 90): the start only saves steps.
#[inline]
fn newton_start(deep: f64, omega: f64, g: f64, h: f64) -> f64 {
    deep.max(omega / (g * h).sqrt())
}

/// TMA's depth factor Φ(k h) = tanh²(k h) / (1 + 2 k h / sinh(2 k h)) (1 in deep water).
pub fn tma_factor(k: f64, depth: Option<f64>) -> f64 {
    let Some(h) = depth else { return 1.0 };
    let kh = k * h;
    if kh > 20.0 {
        return 1.0;
    }
    if kh <= 0.0 {
        return 0.0;
    }
    let th = kh.tanh();
    th * th / (1.0 + 2.0 * kh / (2.0 * kh).sinh())
}

/// A spectrum with its parameters, in the scene's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spectrum {
    /// Which spectrum.
    pub kind: SpectrumKind,
    /// Gravity g, units/s² (> 0).
    pub gravity: f64,
    /// Wind speed U, units/s (> 0).
    pub wind_speed: f64,
    /// Direction the wind blows towards, radians from +x towards +z.
    pub wind_angle: f64,
    /// Fetch X, units (JONSWAP).
    pub fetch: f64,
    /// Water depth h, units; None is deep water.
    pub depth: Option<f64>,
    /// Spreading exponent s ≥ 0 of cos^{2s}(Δθ / 2).
    pub spread: f64,
    /// N(s): the spreading function's normalisation.
    spread_norm: f64,
}

impl Spectrum {
    /// A spectrum; `wind_direction` `[x, z]` is normalised (not zero).
    pub fn new(
        kind: SpectrumKind,
        gravity: f64,
        wind_speed: f64,
        wind_direction: [f64; 2],
        fetch: f64,
        depth: Option<f64>,
        spread: f64,
    ) -> Spectrum {
        Spectrum {
            kind,
            gravity,
            wind_speed,
            wind_angle: wind_direction[1].atan2(wind_direction[0]),
            fetch,
            depth,
            spread,
            spread_norm: spreading_norm(spread),
        }
    }

    /// JONSWAP's dimensionless fetch χ = g X / U².
    pub fn dimensionless_fetch(&self) -> f64 {
        self.gravity * self.fetch / (self.wind_speed * self.wind_speed)
    }

    /// The peak angular frequency ωp of the deep-water frequency spectrum (JONSWAP,
    /// Pierson–Moskowitz); for Phillips, the frequency of its peak wavenumber.
    pub fn peak_omega(&self) -> f64 {
        let (g, u) = (self.gravity, self.wind_speed);
        match self.kind {
            SpectrumKind::Jonswap => 22.0 * (g / u) * self.dimensionless_fetch().powf(-1.0 / 3.0),
            SpectrumKind::PiersonMoskowitz => (0.8 * PM_BETA).powf(0.25) * g / u,
            SpectrumKind::Phillips => dispersion(self.peak_wavenumber(), g, self.depth),
        }
    }

    /// The peak wavenumber kp: of ωp by the dispersion (JONSWAP, Pierson–Moskowitz), or the
    /// maximum √(2/3) / L of the Phillips spectrum k⁻³ exp(−1 / (k L)²).
    pub fn peak_wavenumber(&self) -> f64 {
        match self.kind {
            SpectrumKind::Phillips => {
                let l = self.wind_speed * self.wind_speed / self.gravity;
                (2.0f64 / 3.0).sqrt() / l
            }
            _ => wavenumber_of(self.peak_omega(), self.gravity, self.depth),
        }
    }

    /// The deep-water frequency spectrum S(ω), units² s (JONSWAP, Pierson–Moskowitz; 0 for
    /// Phillips, which is a wavenumber spectrum).
    pub fn frequency_spectrum(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let g = self.gravity;
        match self.kind {
            SpectrumKind::PiersonMoskowitz => {
                let w0 = g / self.wind_speed;
                PM_ALPHA * g * g / omega.powi(5) * (-PM_BETA * (w0 / omega).powi(4)).exp()
            }
            SpectrumKind::Jonswap => {
                let wp = self.peak_omega();
                let alpha = 0.076 * self.dimensionless_fetch().powf(-0.22);
                let sigma = if omega <= wp { 0.07 } else { 0.09 };
                let r = (-(omega - wp).powi(2) / (2.0 * sigma * sigma * wp * wp)).exp();
                alpha * g * g / omega.powi(5)
                    * (-1.25 * (wp / omega).powi(4)).exp()
                    * JONSWAP_GAMMA.powf(r)
            }
            SpectrumKind::Phillips => 0.0,
        }
    }

    /// The omnidirectional wavenumber spectrum F(k), units³: S(ω(k)) Φ(k h) dω/dk, or the
    /// Phillips spectrum (α / 2) k⁻³ exp(−1 / (k L)²). ∫ F dk over k > 0 is the variance m₀.
    pub fn omnidirectional(&self, k: f64) -> f64 {
        if k <= 0.0 {
            return 0.0;
        }
        let g = self.gravity;
        match self.kind {
            SpectrumKind::Phillips => {
                let l = self.wind_speed * self.wind_speed / g;
                0.5 * PM_ALPHA / (k * k * k) * (-1.0 / (k * l).powi(2)).exp()
            }
            _ => {
                let w = dispersion(k, g, self.depth);
                self.frequency_spectrum(w)
                    * tma_factor(k, self.depth)
                    * group_speed(k, g, self.depth)
            }
        }
    }

    /// The spreading function D(θ) (∫ D dθ = 1 over a turn), θ the wave's direction of travel.
    pub fn spreading(&self, theta: f64) -> f64 {
        let d = wrap_angle(theta - self.wind_angle);
        self.spread_norm * (0.5 * d).cos().abs().powf(2.0 * self.spread)
    }

    /// The directional wavenumber spectrum F(kx, kz) = F(k) D(θ) / k, units⁴: the variance per
    /// unit area of the wavenumber plane. 0 at k = 0.
    pub fn density(&self, kx: f64, kz: f64) -> f64 {
        let k = kx.hypot(kz);
        if k == 0.0 {
            return 0.0;
        }
        self.omnidirectional(k) * self.spreading(kz.atan2(kx)) / k
    }
}

/// θ wrapped into (−π, π].
fn wrap_angle(a: f64) -> f64 {
    let mut d = a % (2.0 * PI);
    if d > PI {
        d -= 2.0 * PI;
    } else if d <= -PI {
        d += 2.0 * PI;
    }
    d
}

/// N(s) = 1 / ∫ cos^{2s}(θ / 2) dθ over (−π, π], by Simpson's rule on 8192 intervals (the
/// closed form is Γ(s + 1) / (2 √π Γ(s + ½)), which the tests compare against).
pub fn spreading_norm(s: f64) -> f64 {
    const N: usize = 8192;
    let h = 2.0 * PI / N as f64;
    let f = |i: usize| (0.5 * turn_angle(i, h)).cos().abs().powf(2.0 * s);
    let mut sum = f(0) + f(N);
    for i in 1..N {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i);
    }
    1.0 / (sum * h / 3.0)
}

/// The i-th of a turn's sample angles h apart, from −π.
#[inline]
fn turn_angle(i: usize, h: f64) -> f64 {
    -PI + i as f64 * h
}

#[cfg(test)]
#[path = "spectrum_tests.rs"]
mod tests;

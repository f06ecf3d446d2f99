//! A spectrum sea's keys on [`SeaConfig`]: their defaults ([`SpectrumParams`]), their checks
//! and the spectrum and realisation they give (docs/model.md, section 10b).

use serde::Serialize;

use super::fft::SpectralSea;
use super::spectrum::{Spectrum, SpectrumKind};
use super::SeaConfig;
use crate::error::SceneError;

/// A spectrum sea's parameters, defaults filled in (the `sea.*` spectrum keys).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpectrumParams {
    /// `sea.spectrum`.
    pub spectrum: SpectrumKind,
    /// `sea.wind_speed`, units/s.
    pub wind_speed: f64,
    /// `sea.wind_direction`.
    pub wind_direction: [f64; 2],
    /// `sea.fetch`, units.
    pub fetch: f64,
    /// `sea.depth`, units (None: deep).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
    /// `sea.choppiness`.
    pub choppiness: f64,
    /// `sea.spread`: the spreading exponent s.
    pub spread: f64,
    /// `sea.seed`.
    pub seed: u64,
}

/// Most `sea.spread` a spectrum sea takes.
pub const MAX_SPREAD_EXPONENT: f64 = 1000.0;

fn spectrum_error(key: &str, v: impl std::fmt::Display, what: &str) -> SceneError {
    SceneError::invalid(key, v, what)
}

impl SeaConfig {
    /// The checks of a spectrum sea's keys (`sea.spectrum` is set).
    pub(super) fn validate_spectrum(&self) -> Result<(), SceneError> {
        let name = self.spectrum.map_or("", |s| s.name());
        if !self.waves.is_empty() {
            return Err(spectrum_error(
                "sea.waves",
                format!("({} given)", self.waves.len()),
                &format!("a spectrum sea (sea.spectrum = \"{name}\") has no list of waves: remove sea.waves or sea.spectrum"),
            ));
        }
        if let Some(p) = self.preset {
            return Err(spectrum_error(
                "sea.preset",
                format!("{:?}", p.name()),
                &format!("a spectrum sea (sea.spectrum = \"{name}\") draws its own waves: remove sea.preset or sea.spectrum"),
            ));
        }
        for (k, given) in [
            ("sea.count", self.count.is_some()),
            ("sea.kind", self.kind.is_some()),
            ("sea.steepness", self.steepness.is_some()),
            ("sea.direction", self.direction.is_some()),
        ] {
            if given {
                return Err(spectrum_error(
                    k,
                    "(given)",
                    "only a preset uses it; a spectrum sea has sea.wind_speed, sea.wind_direction, sea.fetch, sea.depth, sea.choppiness, sea.spread and sea.seed",
                ));
            }
        }
        let p = self.spectrum_params();
        if !(p.wind_speed.is_finite() && p.wind_speed > 0.0) {
            return Err(spectrum_error(
                "sea.wind_speed",
                crate::check::num(p.wind_speed),
                "must be a finite number > 0 (units/s: 1000 is 10 m/s when units are centimetres)",
            ));
        }
        let d = p.wind_direction;
        if !(d.iter().all(|c| c.is_finite()) && (d[0] != 0.0 || d[1] != 0.0)) {
            return Err(spectrum_error(
                "sea.wind_direction",
                format!("{d:?}"),
                "must be a finite, non-zero [x, z] (the direction the wind blows towards)",
            ));
        }
        if self.fetch.is_some() && p.spectrum != SpectrumKind::Jonswap {
            return Err(spectrum_error(
                "sea.fetch",
                crate::check::num(p.fetch),
                &format!("only the jonswap spectrum has a fetch (sea.spectrum = \"{name}\" is fully developed)"),
            ));
        }
        if !(p.fetch.is_finite() && p.fetch > 0.0) {
            return Err(spectrum_error(
                "sea.fetch",
                crate::check::num(p.fetch),
                "must be a finite number > 0 (units: 1e7 is 100 km when units are centimetres)",
            ));
        }
        if let Some(h) = p.depth {
            if !(h.is_finite() && h > 0.0) {
                return Err(spectrum_error(
                    "sea.depth",
                    crate::check::num(h),
                    "must be a finite number > 0 (units); leave it out for deep water",
                ));
            }
        }
        if !(p.choppiness.is_finite() && p.choppiness >= 0.0) {
            return Err(spectrum_error(
                "sea.choppiness",
                crate::check::num(p.choppiness),
                "must be a finite number >= 0 (0 = heights only; about 1 is Tessendorf's)",
            ));
        }
        if !(p.spread.is_finite() && (0.0..=MAX_SPREAD_EXPONENT).contains(&p.spread)) {
            return Err(spectrum_error(
                "sea.spread",
                crate::check::num(p.spread),
                "a spectrum sea's spread is the exponent s of cos^2s(Δθ/2), in [0, 1000] (0: all directions alike; larger: narrower about the wind)",
            ));
        }
        Ok(())
    }

    /// A spectrum sea's parameters, defaults filled in (whether or not a spectrum is set).
    pub fn spectrum_params(&self) -> SpectrumParams {
        SpectrumParams {
            spectrum: self.spectrum.unwrap_or(SpectrumKind::Jonswap),
            wind_speed: self.wind_speed.unwrap_or(1000.0),
            wind_direction: self.wind_direction.unwrap_or([1.0, 0.0]),
            fetch: self.fetch.unwrap_or(1e7),
            depth: self.depth,
            choppiness: self.choppiness.unwrap_or(1.0),
            spread: self.spread.unwrap_or(10.0),
            seed: self.seed.unwrap_or(1),
        }
    }

    /// The spectrum of a validated spectrum sea under gravity of size `g` (units/s²), or None
    /// when the sea has no `sea.spectrum`.
    pub fn spectrum_of(&self, g: f64) -> Option<Spectrum> {
        self.spectrum?;
        let p = self.spectrum_params();
        Some(Spectrum::new(
            p.spectrum,
            g,
            p.wind_speed,
            p.wind_direction,
            p.fetch,
            p.depth,
            p.spread,
        ))
    }

    /// The realisation of a validated spectrum sea (None without `sea.spectrum`).
    pub fn spectral_sea(&self, g: f64) -> Option<SpectralSea> {
        let s = self.spectrum_of(g)?;
        let p = self.spectrum_params();
        Some(SpectralSea::new(
            s,
            [self.resolution[0] as usize, self.resolution[1] as usize],
            self.size,
            p.choppiness,
            p.seed,
        ))
    }
}

//! Waves on a height map (Part 2): directional, radial and Gerstner waves ([`Wave`]), a sea that
//! sums any list of them on a grid updated in place ([`HeightMap`]), the report's calm and rough
//! sea presets ([`preset`]), the floating beach ball ([`FloatingBall`]) and [`crate::sea::SeaSim`], which
//! steps them all.
//!
//! The formulas are docs/SPEC.md's, Y up: with W = 2π / L, φ = C · W and D̂ = D / |D|,
//!
//! | kind | phase θ | displacement |
//! |---|---|---|
//! | directional | W (D̂ · P) + φ t | (0, A sin θ, 0) |
//! | radial | W ‖P − E‖ + φ t | (0, A sin θ, 0) |
//! | gerstner | W (D̂ · P) + φ t | (Q A D̂x cos θ, A sin θ, Q A D̂z cos θ) |
//!
//! A constant phase moves with dP = −(φ / W) dt along D̂, so with a positive speed the crests
//! travel towards −D̂ (and towards the epicentre of a radial wave); a negative speed reverses
//! them.
//!
//! The beach ball ([`FloatingBall`], `[ball]` of a sea scene):
//! - `mode = "kinematic"` (the report's): the ball rides one surface particle, the rest point
//!   under its starting (x, z); its centre sits [`FloatingBall::float_offset`] above that
//!   particle's displaced point (the radius less the draft at which the submerged cap carries
//!   its weight), so it is carried by the surface's horizontal motion, and it rolls: about the
//!   horizontal axis ŷ × Δ̂ perpendicular to its horizontal travel Δ, by |Δ| / radius.
//! - `mode = "buoyant"`: gravity (the scene's `gravity`, which must point down −y), Archimedes'
//!   force −ρ_w V_sub g with V_sub the exact spherical cap under the tangent plane of the surface
//!   at the point under the centre, and drag −drag · ρ_w V_sub · (v − u) relative to the water's
//!   own velocity u there; symplectic Euler, with the step size checked against its stability
//!   limit when the simulator is built. On still water it settles at its density's draft. On
//!   the report's preset seas the surface accelerates at several g (their speeds are not those
//!   of real water waves, which keep A φ² = A g W < g), so a buoyant ball is tossed off the
//!   crests: that is what the physics gives, and the reason the report's ball is kinematic.
//!
//! Units: the report's pixels read well as centimetres (a ball of radius 50 is a 1 m beach ball,
//! `ball.water_density = 0.001` is 1000 kg/m³ in kg/cm³), hence the built-in sea scenes'
//! `gravity = [0, -981, 0]`.
//!
//! ```
//! use deforma::scene::Scene;
//! use deforma::sea::SeaSim;
//!
//! let scene = Scene::builtin("calm-sea").unwrap();
//! let mut sea = SeaSim::new(&scene).unwrap();
//! for _ in 0..10 {
//!     sea.step().unwrap();
//! }
//! let ball = sea.ball.as_ref().unwrap();
//! let under = sea.surface_height(ball.position[0], ball.position[2]);
//! assert!((ball.position[1] - ball.float_offset - under).abs() < 1e-6);
//! ```

mod ball;
pub mod fft;
mod heightmap;
pub mod preset;
pub mod spectrum;
mod spectrum_config;
mod stream;
mod surface;
mod trig;
mod wave;

pub use ball::{
    cap_volume, equilibrium_draft, rotate, FloatingBall, DEFAULT_DENSITY_RATIO, DEFAULT_DRAG,
};
pub use fft::{SpectralField, SpectralSea};
pub use heightmap::{HeightMap, PARALLEL_THRESHOLD};
pub use preset::{Preset, SplitMix64};
pub use spectrum::{Spectrum, SpectrumKind};
pub use spectrum_config::{SpectrumParams, MAX_SPREAD_EXPONENT};
pub use surface::{
    find_rest_point, sample_surface, surface_height, RestPoint, Sea, Surface, SurfaceSample,
    MAX_ITERATIONS,
};
pub use wave::{
    normal_from_partials, partials, steepness_sum, sum_displacement, sum_velocity, Wave, WaveKind,
};

use serde::{Deserialize, Serialize};

use crate::body::{BallConfig, BallMode};
use crate::error::SceneError;

/// `sea.seed` as TOML: an integer, or a string of digits for seeds past TOML's i64.
mod seed_serde {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn ser<S: Serializer>(v: &Option<u64>, s: S) -> Result<S::Ok, S::Error> {
        match v {
            Some(x) if *x > i64::MAX as u64 => s.serialize_str(&x.to_string()),
            Some(x) => s.serialize_i64(*x as i64),
            None => s.serialize_none(),
        }
    }

    pub fn de<'de, D: Deserializer<'de>>(d: D) -> Result<Option<u64>, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Seed {
            Int(i64),
            Text(String),
        }
        match Seed::deserialize(d)? {
            Seed::Int(i) if i >= 0 => Ok(Some(i as u64)),
            Seed::Int(i) => Err(serde::de::Error::custom(format!(
                "{i}: a seed is a whole number in 0..=18446744073709551615"
            ))),
            Seed::Text(t) => t.trim().parse::<u64>().map(Some).map_err(|_| {
                serde::de::Error::custom(format!(
                    "{t:?}: a seed is a whole number in 0..=18446744073709551615"
                ))
            }),
        }
    }
}

/// The keys of one entry of `sea.waves`.
pub const WAVE_KEYS: &[&str] = &[
    "kind",
    "amplitude",
    "wavelength",
    "speed",
    "direction",
    "epicentre",
    "steepness",
];

/// Most grid points a height map may have (4096 × 4096).
pub const MAX_POINTS: u64 = 4096 * 4096;

/// Most waves a preset may draw.
pub const MAX_PRESET_WAVES: u32 = 1024;

/// One entry of `[[sea.waves]]`, as written in a scene. [`WaveSpec::resolve`] checks it and
/// turns it into a [`Wave`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    /// `"directional"`, `"radial"` or `"gerstner"`.
    pub kind: WaveKind,
    /// Amplitude A, units (≥ 0).
    pub amplitude: f64,
    /// Wavelength L, units (> 0).
    pub wavelength: f64,
    /// Speed C, units/s (any finite value; with C > 0 the crests travel towards −D̂).
    pub speed: f64,
    /// Directional and Gerstner waves: the direction D `[x, z]` (normalised by the formula; not
    /// zero).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 2]>,
    /// Radial waves: the epicentre E `[x, z]`, units (a point, not normalised).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub epicentre: Option<[f64; 2]>,
    /// Gerstner waves: the crest steepness Q, in [0, 1]. Directional and radial waves accept
    /// only 0 here (they have no horizontal motion).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steepness: Option<f64>,
}

impl WaveSpec {
    /// The spec a wave reads back from (its kind's fields given, the others absent): the
    /// inverse of [`WaveSpec::resolve`], for the waves a run reports.
    #[must_use]
    pub fn of(w: &Wave) -> WaveSpec {
        let plane = w.is_plane();
        WaveSpec {
            kind: w.kind,
            amplitude: w.amplitude,
            wavelength: w.wavelength,
            speed: w.speed,
            direction: plane.then_some(w.direction),
            epicentre: (!plane).then_some(w.epicentre),
            steepness: Some(w.effective_steepness()),
        }
    }

    /// Checks entry `index` of `sea.waves` and gives its [`Wave`]. Errors name the key, e.g.
    /// `sea.waves.2.steepness = 1.5: must be in [0, 1]`.
    pub fn resolve(&self, index: usize) -> Result<Wave, SceneError> {
        let key = |k: &str| format!("sea.waves.{index}.{k}");
        let missing = |k: &str, what: &str| SceneError::invalid(&key(k), "(missing)", what);
        let wave = match self.kind {
            WaveKind::Directional | WaveKind::Gerstner => {
                if let Some(e) = self.epicentre {
                    return Err(SceneError::invalid(
                        &key("epicentre"),
                        format!("{e:?}"),
                        &format!(
                            "a {} wave has a direction, not an epicentre (only a radial wave has one)",
                            self.kind.name()
                        ),
                    ));
                }
                let d = self.direction.ok_or_else(|| {
                    missing(
                        "direction",
                        &format!(
                            "a {} wave needs direction = [x, z], not zero",
                            self.kind.name()
                        ),
                    )
                })?;
                let q = match (self.kind, self.steepness) {
                    (WaveKind::Gerstner, Some(q)) => q,
                    (WaveKind::Gerstner, None) => {
                        return Err(missing(
                            "steepness",
                            "a gerstner wave needs steepness in [0, 1]",
                        ))
                    }
                    (_, Some(q)) if q != 0.0 => return Err(SceneError::invalid(
                        &key("steepness"),
                        q,
                        "only a gerstner wave has a steepness (a directional wave accepts only 0)",
                    )),
                    _ => 0.0,
                };
                Wave {
                    kind: self.kind,
                    amplitude: self.amplitude,
                    wavelength: self.wavelength,
                    speed: self.speed,
                    direction: d,
                    epicentre: [0.0, 0.0],
                    steepness: q,
                }
            }
            WaveKind::Radial => {
                if let Some(d) = self.direction {
                    return Err(SceneError::invalid(
                        &key("direction"),
                        format!("{d:?}"),
                        "a radial wave has an epicentre, not a direction",
                    ));
                }
                if let Some(q) = self.steepness {
                    if q != 0.0 {
                        return Err(SceneError::invalid(
                            &key("steepness"),
                            q,
                            "only a gerstner wave has a steepness (a radial wave accepts only 0)",
                        ));
                    }
                }
                let e = self.epicentre.ok_or_else(|| {
                    missing("epicentre", "a radial wave needs epicentre = [x, z]")
                })?;
                Wave {
                    kind: WaveKind::Radial,
                    amplitude: self.amplitude,
                    wavelength: self.wavelength,
                    speed: self.speed,
                    direction: [0.0, 0.0],
                    epicentre: e,
                    steepness: 0.0,
                }
            }
        };
        wave.validate(&format!("sea.waves.{index}"))?;
        Ok(wave)
    }
}

/// `[sea]`: the height map and its waves: an explicit list `[[sea.waves]]`, a preset
/// (`sea.preset` with `sea.count` waves drawn from `sea.seed`), or both (the list first, then
/// the preset's draws). No waves at all is still water.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SeaConfig {
    /// Size of the height map `[x, z]`, units, centred on the origin. Default `[4000, 4000]`.
    pub size: [f64; 2],
    /// Grid points `[nx, nz]`, each ≥ 2, at most 4096 × 4096 in all. Default `[128, 128]`.
    pub resolution: [u32; 2],
    /// The waves, each `kind`, `amplitude`, `wavelength`, `speed`, `direction` | `epicentre`,
    /// `steepness`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub waves: Vec<WaveSpec>,
    /// `"calm"` or `"rough"`: draw `sea.count` waves from the report's table.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub preset: Option<Preset>,
    /// Preset: number of waves drawn, 1..=1024. Default 8.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<u32>,
    /// Preset: seed of the draws, any u64 (above 2⁶³ − 1, which TOML integers cannot hold,
    /// written as a string of digits: `seed = "18446744073709551615"`).
    #[serde(
        skip_serializing_if = "Option::is_none",
        serialize_with = "seed_serde::ser",
        deserialize_with = "seed_serde::de"
    )]
    pub seed: Option<u64>,
    /// Preset: kind of the waves drawn. Default `"gerstner"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<WaveKind>,
    /// Preset, Gerstner: total steepness S in [0, 1] (only Gerstner waves have one, so other
    /// kinds leave it unused); wave i gets
    /// Q_i = min(1, S / (N A_i W_i)), so that Σ Q_i A_i W_i ≤ S ≤ 1 and the surface never loops.
    /// Default 0.5.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steepness: Option<f64>,
    /// Preset: mean direction D `[x, z]` of the waves drawn (directional, Gerstner), not zero.
    /// Default `[1, 0]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 2]>,
    /// Preset: half-angle, degrees in [0, 180], of the cone about `sea.direction` in which the
    /// directions are drawn uniformly. Default 30. Spectrum: the exponent s in [0, 1000] of the
    /// spreading function cos^{2s}(Δθ / 2). Default 10.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spread: Option<f64>,
    /// `"jonswap"`, `"pierson-moskowitz"` or `"phillips"`: a spectrum sea, a random
    /// realisation of that sea-state spectrum summed by FFTs (absent: the waves and preset).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<SpectrumKind>,
    /// Spectrum: wind speed U, units/s (> 0). Default 1000 (10 m/s in centimetres).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_speed: Option<f64>,
    /// Spectrum: the direction `[x, z]` the wind blows towards, which the waves travel
    /// along (not zero). Default `[1, 0]`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wind_direction: Option<[f64; 2]>,
    /// Spectrum, JONSWAP: fetch X, units (> 0). Default 1e7 (100 km in centimetres).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fetch: Option<f64>,
    /// Spectrum: water depth h, units (> 0); absent = deep water. Finite: the TMA spectrum
    /// and the dispersion ω² = g k tanh(k h).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
    /// Spectrum: the choppy horizontal displacement's factor λ ≥ 0 (0 = heights only).
    /// Default 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub choppiness: Option<f64>,
}

impl Default for SeaConfig {
    fn default() -> Self {
        SeaConfig {
            size: [4000.0, 4000.0],
            resolution: [128, 128],
            waves: Vec::new(),
            preset: None,
            count: None,
            seed: None,
            kind: None,
            steepness: None,
            direction: None,
            spread: None,
            spectrum: None,
            wind_speed: None,
            wind_direction: None,
            fetch: None,
            depth: None,
            choppiness: None,
        }
    }
}

impl SeaConfig {
    /// Checks every value against its allowed range.
    pub fn validate(&self) -> Result<(), SceneError> {
        for &s in &self.size {
            if !(s.is_finite() && s > 0.0) {
                return Err(SceneError::invalid(
                    "sea.size",
                    format!("{:?}", self.size),
                    "each size must be a finite number > 0",
                ));
            }
        }
        for (axis, &n) in ["x", "z"].iter().zip(&self.resolution) {
            if n < 2 {
                return Err(SceneError::invalid(
                    "sea.resolution",
                    format!("{:?}", self.resolution),
                    &format!("each count must be >= 2 (the {axis} count is {n})"),
                ));
            }
        }
        if self.resolution[0] as u64 * self.resolution[1] as u64 > MAX_POINTS {
            return Err(SceneError::invalid(
                "sea.resolution",
                format!("{:?}", self.resolution),
                "at most 4096 x 4096 = 16777216 points in all",
            ));
        }
        if self.spectrum.is_some() {
            return self.validate_spectrum();
        }
        let spectral: Vec<&str> = [
            ("sea.wind_speed", self.wind_speed.is_some()),
            ("sea.wind_direction", self.wind_direction.is_some()),
            ("sea.fetch", self.fetch.is_some()),
            ("sea.depth", self.depth.is_some()),
            ("sea.choppiness", self.choppiness.is_some()),
        ]
        .iter()
        .filter(|(_, g)| *g)
        .map(|(k, _)| *k)
        .collect();
        if let Some(k) = spectral.first() {
            return Err(SceneError::invalid(
                k,
                "(given)",
                "only a spectrum sea uses it: set sea.spectrum = \"jonswap\", \"pierson-moskowitz\" or \"phillips\" too",
            ));
        }
        for (i, w) in self.waves.iter().enumerate() {
            w.resolve(i)?;
        }
        if self.preset.is_none() {
            let given: Vec<&str> = [
                ("sea.count", self.count.is_some()),
                ("sea.seed", self.seed.is_some()),
                ("sea.kind", self.kind.is_some()),
                ("sea.steepness", self.steepness.is_some()),
                ("sea.direction", self.direction.is_some()),
                ("sea.spread", self.spread.is_some()),
            ]
            .iter()
            .filter(|(_, g)| *g)
            .map(|(k, _)| *k)
            .collect();
            if let Some(k) = given.first() {
                return Err(SceneError::invalid(
                    k,
                    "(given)",
                    "only a preset uses it: set sea.preset = \"calm\" or \"rough\" too",
                ));
            }
            return Ok(());
        }
        let p = self.preset_params();
        if !(1..=MAX_PRESET_WAVES).contains(&p.count) {
            return Err(SceneError::invalid(
                "sea.count",
                p.count,
                "must be in 1..=1024",
            ));
        }
        if !(0.0..=1.0).contains(&p.steepness) {
            return Err(SceneError::invalid(
                "sea.steepness",
                p.steepness,
                "must be in [0, 1]",
            ));
        }
        let d = p.direction;
        if !(d.iter().all(|c| c.is_finite()) && (d[0] != 0.0 || d[1] != 0.0)) {
            return Err(SceneError::invalid(
                "sea.direction",
                format!("{d:?}"),
                "must be a finite, non-zero [x, z]",
            ));
        }
        if !(p.spread.is_finite() && (0.0..=180.0).contains(&p.spread)) {
            return Err(SceneError::invalid(
                "sea.spread",
                p.spread,
                "must be in [0, 180] degrees",
            ));
        }
        Ok(())
    }

    /// Checks the section against the scene's `gravity` too: a spectrum sea needs gravity
    /// pointing down −y (its waves' dispersion and the spectra are written in g).
    pub fn validate_in(&self, gravity: [f64; 3]) -> Result<(), SceneError> {
        self.validate()?;
        if self.spectrum.is_some()
            && (gravity[0] != 0.0 || gravity[2] != 0.0 || gravity[1].is_nan() || gravity[1] >= 0.0)
        {
            return Err(SceneError::invalid(
                "gravity",
                format!("{gravity:?}"),
                "a spectrum sea needs gravity pointing down -y, e.g. gravity = [0, -981, 0] \
                 (units/s²; 981 when units are centimetres): its waves' speeds follow from it",
            ));
        }
        Ok(())
    }

    /// The preset's parameters, defaults filled in (whether or not a preset is set).
    pub fn preset_params(&self) -> preset::PresetParams {
        preset::PresetParams {
            preset: self.preset.unwrap_or(Preset::Calm),
            count: self.count.unwrap_or(8),
            seed: self.seed.unwrap_or(1),
            kind: self.kind.unwrap_or(WaveKind::Gerstner),
            steepness: self.steepness.unwrap_or(0.5),
            direction: self.direction.unwrap_or([1.0, 0.0]),
            spread: self.spread.unwrap_or(30.0),
            size: self.size,
        }
    }

    /// The waves this sea simulates: the explicit list, then the preset's draws. Checks the
    /// section first ([`SeaConfig::validate`]); a caller that has validated the whole scene
    /// builds from `SeaConfig::validated_waves` instead.
    pub fn resolve_waves(&self) -> Result<Vec<Wave>, SceneError> {
        self.validate()?;
        Ok(self.validated_waves())
    }

    /// The waves of a section that [`SeaConfig::validate`] accepted (so no check runs twice).
    pub(crate) fn validated_waves(&self) -> Vec<Wave> {
        let mut out: Vec<Wave> = self
            .waves
            .iter()
            .enumerate()
            .filter_map(|(i, w)| w.resolve(i).ok())
            .collect();
        if self.preset.is_some() {
            out.extend(preset::draw(&self.preset_params()));
        }
        out
    }
}

/// Checks the `[ball]` of a sea scene (`given`: whether the scene has a `[ball]`), against the
/// scene's `gravity`.
pub fn validate_sea_ball(
    ball: &BallConfig,
    given: bool,
    gravity: [f64; 3],
) -> Result<(), SceneError> {
    if !given {
        return Ok(());
    }
    let goal = BallConfig::default();
    if ball.velocity != goal.velocity {
        return Err(SceneError::invalid(
            "ball.velocity",
            format!("{:?}", ball.velocity),
            "only a goal scene's ball has an initial velocity; a sea ball starts with the surface's",
        ));
    }
    if ball.distance != goal.distance {
        return Err(SceneError::invalid(
            "ball.distance",
            ball.distance,
            "only a goal scene's ball has a distance; place a sea ball with ball.position",
        ));
    }
    if !(ball.radius.is_finite() && ball.radius > 0.0) {
        return Err(SceneError::invalid(
            "ball.radius",
            ball.radius,
            "must be a finite number > 0",
        ));
    }
    if !(ball.water_density.is_finite() && ball.water_density > 0.0) {
        return Err(SceneError::invalid(
            "ball.water_density",
            ball.water_density,
            "must be a finite number > 0",
        ));
    }
    match (ball.mass, ball.density) {
        (Some(_), Some(_)) => {
            return Err(SceneError::invalid(
                "ball.density",
                ball.density.unwrap_or_default(),
                "give ball.mass or ball.density, not both",
            ))
        }
        (Some(m), None) if !(m.is_finite() && m > 0.0) => {
            return Err(SceneError::invalid(
                "ball.mass",
                m,
                "must be a finite number > 0",
            ))
        }
        (None, Some(d)) if !(d.is_finite() && d > 0.0) => {
            return Err(SceneError::invalid(
                "ball.density",
                d,
                "must be a finite number > 0",
            ))
        }
        _ => {}
    }
    if !ball.position.iter().all(|c| c.is_finite()) {
        return Err(SceneError::invalid(
            "ball.position",
            format!("{:?}", ball.position),
            "every component must be finite",
        ));
    }
    if let Some(d) = ball.drag {
        if !(d.is_finite() && d >= 0.0) {
            return Err(SceneError::invalid(
                "ball.drag",
                d,
                "must be a finite number >= 0 (1/s)",
            ));
        }
    }
    if ball.mode == BallMode::Buoyant {
        if gravity[0] != 0.0 || gravity[2] != 0.0 || gravity[1].is_nan() || gravity[1] >= 0.0 {
            return Err(SceneError::invalid(
                "gravity",
                format!("{gravity:?}"),
                "a buoyant ball needs gravity pointing down -y, e.g. gravity = [0, -981, 0] \
                 (units/s²; 981 when units are centimetres)",
            ));
        }
        let density = FloatingBall::density_of(ball);
        if density >= ball.water_density {
            return Err(SceneError::invalid(
                if ball.density.is_some() {
                    "ball.density"
                } else {
                    "ball.mass"
                },
                if let Some(m) = ball.mass { m } else { density },
                &format!(
                    "a buoyant ball must be less dense than the water (ball.water_density = {}), \
                     or it sinks for ever; its density is {density}",
                    ball.water_density
                ),
            ));
        }
    }
    // A ball so small (or so heavy or light) that its volume, mass or density under- or
    // overflows has no meaningful motion: say which key, rather than let a NaN reach a
    // stability check of another key.
    let volume = 4.0 / 3.0 * std::f64::consts::PI * ball.radius.powi(3);
    if !(volume.is_normal() && volume.is_finite()) {
        return Err(SceneError::invalid(
            "ball.radius",
            crate::check::num(ball.radius),
            &format!("its volume 4/3 π r³ = {volume:e} is not a normal finite number: use a radius between about 1e-100 and 1e100"),
        ));
    }
    let density = FloatingBall::density_of(ball);
    let mass = density * volume;
    if !(density.is_normal() && mass.is_normal() && mass.is_finite()) {
        let key = if ball.density.is_some() {
            "ball.density"
        } else {
            "ball.mass"
        };
        return Err(SceneError::invalid(
            key,
            crate::check::num(ball.mass.unwrap_or(density)),
            &format!("the ball's density {density:e} and mass {mass:e} must both be normal finite numbers for a ball of radius {}", crate::check::num(ball.radius)),
        ));
    }
    Ok(())
}

/// The keys of `[sea]` (dotted name, what it is and its unit; the default comes from `Default`, see
/// [`crate::scene::keys`]).
pub const SEA_KEYS: &[(&str, &str)] = &[
    ("sea.size", "size of the height map [x, z], units, centred on the origin"),
    ("sea.resolution", "grid points [nx, nz], each >= 2, at most 4096 x 4096 in all"),
    ("sea.preset", "calm | rough: draw sea.count waves from the report's table (with sea.waves too, both are simulated: the list, then the draws)"),
    ("sea.count", "preset: number of waves drawn, 1..=1024"),
    ("sea.seed", "preset or spectrum: seed of the draws, 0..=18446744073709551615"),
    ("sea.kind", "preset: kind of the waves drawn: directional | radial | gerstner"),
    ("sea.steepness", "preset: total Gerstner steepness S in [0, 1], Q_i = min(1, S / (N A_i W_i)); gerstner only"),
    ("sea.direction", "preset: mean wave direction D [x, z]; crests travel towards -D"),
    ("sea.spread", "preset: half-angle of the cone of directions, degrees in [0, 180]; spectrum: the exponent s of the spreading cos^2s(dtheta/2), in [0, 1000], 10 when not given (the default below is the preset's)"),
    ("sea.spectrum", "jonswap | pierson-moskowitz | phillips: a spectrum sea summed by FFTs over the periodic sea.size, sea.resolution samples a side (absent: sea.waves and sea.preset)"),
    ("sea.wind_speed", "spectrum: wind speed, units/s (1000 = 10 m/s in centimetres)"),
    ("sea.wind_direction", "spectrum: direction [x, z] the wind blows towards; the waves travel along it"),
    ("sea.fetch", "spectrum, jonswap: fetch, units (1e7 = 100 km in centimetres)"),
    ("sea.depth", "spectrum: water depth, units (absent: deep water); finite: TMA spectrum and w^2 = g k tanh(k h)"),
    ("sea.choppiness", "spectrum: factor of the choppy horizontal displacement, >= 0 (0 = heights only)"),
    ("sea.waves", "list of waves: kind, amplitude, wavelength, speed, direction | epicentre, steepness"),
];

#[cfg(test)]
#[path = "config_tests.rs"]
mod config_tests;

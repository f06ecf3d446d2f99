//! One wave ([`Wave`]: docs/SPEC.md's three kinds) and the sea a list of them makes: the summed
//! displacement, its time derivative, the analytic tangents and normal of the displaced surface,
//! and the height query that finds the rest point landing under a given (x, z).

use std::f64::consts::TAU;

use serde::{Deserialize, Serialize};

use crate::error::SceneError;

/// The three kinds of wave of the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum WaveKind {
    /// Vertical motion only, phase W (D̂ · P) + φ t.
    Directional,
    /// Vertical motion only, phase W ‖P − E‖ + φ t about an epicentre E.
    Radial,
    /// Circular orbits: the directional phase, plus a horizontal displacement Q A D̂ cos θ.
    #[default]
    Gerstner,
}

impl WaveKind {
    /// All kinds.
    pub const ALL: [WaveKind; 3] = [WaveKind::Directional, WaveKind::Radial, WaveKind::Gerstner];

    /// The kebab-case name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            WaveKind::Directional => "directional",
            WaveKind::Radial => "radial",
            WaveKind::Gerstner => "gerstner",
        }
    }
}

/// One wave. Which fields matter depends on [`Wave::kind`]: `direction` for directional and
/// Gerstner waves, `epicentre` for radial ones, `steepness` for Gerstner ones (the others
/// ignore it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wave {
    /// The kind.
    pub kind: WaveKind,
    /// Amplitude A, units.
    pub amplitude: f64,
    /// Wavelength L, units.
    pub wavelength: f64,
    /// Speed C, units/s. With C > 0 the crests travel towards −D̂ (towards the epicentre).
    pub speed: f64,
    /// Direction D `[x, z]` (directional, Gerstner); normalised by the formula.
    pub direction: [f64; 2],
    /// Epicentre E `[x, z]`, units (radial); a point, not normalised.
    pub epicentre: [f64; 2],
    /// Crest steepness Q in [0, 1] (Gerstner).
    pub steepness: f64,
}

impl Wave {
    /// Whether the wave is a plane wave (directional or Gerstner): its phase is a sum of a
    /// function of x and one of z, which the height map's separable update uses. A radial
    /// wave's is not.
    #[must_use]
    pub fn is_plane(&self) -> bool {
        match self.kind {
            WaveKind::Directional | WaveKind::Gerstner => true,
            WaveKind::Radial => false,
        }
    }

    /// A directional wave.
    pub fn directional(amplitude: f64, wavelength: f64, speed: f64, direction: [f64; 2]) -> Wave {
        Wave {
            kind: WaveKind::Directional,
            amplitude,
            wavelength,
            speed,
            direction,
            epicentre: [0.0, 0.0],
            steepness: 0.0,
        }
    }

    /// A radial wave about `epicentre`.
    pub fn radial(amplitude: f64, wavelength: f64, speed: f64, epicentre: [f64; 2]) -> Wave {
        Wave {
            kind: WaveKind::Radial,
            amplitude,
            wavelength,
            speed,
            direction: [0.0, 0.0],
            epicentre,
            steepness: 0.0,
        }
    }

    /// A Gerstner wave of steepness Q.
    pub fn gerstner(
        amplitude: f64,
        wavelength: f64,
        speed: f64,
        direction: [f64; 2],
        steepness: f64,
    ) -> Wave {
        Wave {
            kind: WaveKind::Gerstner,
            amplitude,
            wavelength,
            speed,
            direction,
            epicentre: [0.0, 0.0],
            steepness,
        }
    }

    /// Checks the values; `key` is the scene key of the wave (`sea.waves.2`) for the message.
    pub fn validate(&self, key: &str) -> Result<(), SceneError> {
        let k = |f: &str| format!("{key}.{f}");
        if !(self.amplitude.is_finite() && self.amplitude >= 0.0) {
            return Err(SceneError::invalid(
                &k("amplitude"),
                self.amplitude,
                "must be a finite number >= 0",
            ));
        }
        if !(self.wavelength.is_finite() && self.wavelength > 0.0) {
            return Err(SceneError::invalid(
                &k("wavelength"),
                self.wavelength,
                "must be a finite number > 0",
            ));
        }
        if !self.speed.is_finite() {
            return Err(SceneError::invalid(
                &k("speed"),
                self.speed,
                "must be a finite number (negative reverses the travel)",
            ));
        }
        match self.kind {
            WaveKind::Directional | WaveKind::Gerstner => {
                let d = self.direction;
                if !d.iter().all(|c| c.is_finite()) || d[0].hypot(d[1]) == 0.0 {
                    return Err(SceneError::invalid(
                        &k("direction"),
                        format!("{d:?}"),
                        "must be a finite, non-zero [x, z]",
                    ));
                }
            }
            WaveKind::Radial => {
                if !self.epicentre.iter().all(|c| c.is_finite()) {
                    return Err(SceneError::invalid(
                        &k("epicentre"),
                        format!("{:?}", self.epicentre),
                        "must be a finite point [x, z]",
                    ));
                }
            }
        }
        if self.kind == WaveKind::Gerstner && !(0.0..=1.0).contains(&self.steepness) {
            return Err(SceneError::invalid(
                &k("steepness"),
                self.steepness,
                "must be in [0, 1]",
            ));
        }
        Ok(())
    }

    /// W = 2π / L, the angular wavenumber (the report's "frecuencia angular").
    pub fn wavenumber(&self) -> f64 {
        TAU / self.wavelength
    }

    /// φ = C · W, the phase rate, rad/s.
    pub fn phase_rate(&self) -> f64 {
        self.speed * self.wavenumber()
    }

    /// D̂ = D / |D| (directional, Gerstner).
    pub fn unit_direction(&self) -> [f64; 2] {
        let n = self.direction[0].hypot(self.direction[1]);
        [self.direction[0] / n, self.direction[1] / n]
    }

    /// The steepness the formula uses: Q for a Gerstner wave, 0 for the others.
    pub fn effective_steepness(&self) -> f64 {
        if self.kind == WaveKind::Gerstner {
            self.steepness
        } else {
            0.0
        }
    }

    /// The phase θ at rest point (x, z) and time t.
    pub fn phase(&self, x: f64, z: f64, t: f64) -> f64 {
        let w = self.wavenumber();
        match self.kind {
            WaveKind::Radial => {
                w * (x - self.epicentre[0]).hypot(z - self.epicentre[1]) + self.phase_rate() * t
            }
            _ => {
                let d = self.unit_direction();
                w * (d[0] * x + d[1] * z) + self.phase_rate() * t
            }
        }
    }

    /// The displacement (dx, dy, dz) of rest point (x, z) at time t: docs/SPEC.md's formula.
    pub fn displacement(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        let (s, c) = self.phase(x, z, t).sin_cos();
        let a = self.amplitude;
        match self.kind {
            WaveKind::Directional | WaveKind::Radial => [0.0, a * s, 0.0],
            WaveKind::Gerstner => {
                let d = self.unit_direction();
                let qa = self.steepness * a;
                [qa * d[0] * c, a * s, qa * d[1] * c]
            }
        }
    }

    /// The time derivative of [`Wave::displacement`]: the velocity of the water at the surface
    /// point that rest point (x, z) moves to.
    pub fn velocity(&self, x: f64, z: f64, t: f64) -> [f64; 3] {
        let (s, c) = self.phase(x, z, t).sin_cos();
        let a = self.amplitude;
        let phi = self.phase_rate();
        match self.kind {
            WaveKind::Directional | WaveKind::Radial => [0.0, a * phi * c, 0.0],
            WaveKind::Gerstner => {
                let d = self.unit_direction();
                let qa = self.steepness * a;
                [-qa * d[0] * phi * s, a * phi * c, -qa * d[1] * phi * s]
            }
        }
    }

    /// Adds this wave's share of ∂P/∂x and ∂P/∂z (P the displaced point, as a function of the
    /// rest point) to `dx` and `dz`. At a radial wave's epicentre the cone has no slope; 0 is
    /// used there.
    pub fn add_partials(&self, x: f64, z: f64, t: f64, dx: &mut [f64; 3], dz: &mut [f64; 3]) {
        let (s, c) = self.phase(x, z, t).sin_cos();
        let a = self.amplitude;
        let w = self.wavenumber();
        match self.kind {
            WaveKind::Radial => {
                let (rx, rz) = (x - self.epicentre[0], z - self.epicentre[1]);
                let r = rx.hypot(rz);
                if r > 0.0 {
                    dx[1] += a * w * c * rx / r;
                    dz[1] += a * w * c * rz / r;
                }
            }
            _ => {
                let d = self.unit_direction();
                let q = self.effective_steepness();
                let qaw = q * a * w;
                dx[0] -= qaw * d[0] * d[0] * s;
                dx[1] += a * w * d[0] * c;
                dx[2] -= qaw * d[0] * d[1] * s;
                dz[0] -= qaw * d[1] * d[0] * s;
                dz[1] += a * w * d[1] * c;
                dz[2] -= qaw * d[1] * d[1] * s;
            }
        }
    }
}

/// The summed displacement of a list of waves at rest point (x, z), time t.
pub fn sum_displacement(waves: &[Wave], x: f64, z: f64, t: f64) -> [f64; 3] {
    let mut d = [0.0; 3];
    for w in waves {
        let e = w.displacement(x, z, t);
        for a in 0..3 {
            d[a] += e[a];
        }
    }
    d
}

/// The summed velocity (time derivative of the displacement) at rest point (x, z), time t.
pub fn sum_velocity(waves: &[Wave], x: f64, z: f64, t: f64) -> [f64; 3] {
    let mut d = [0.0; 3];
    for w in waves {
        let e = w.velocity(x, z, t);
        for a in 0..3 {
            d[a] += e[a];
        }
    }
    d
}

/// K = Σ Q_i A_i W_i over the Gerstner waves: a bound on the slope of the horizontal
/// displacement. The displaced surface cannot loop over itself while K < 1 (see
/// [`crate::waves::find_rest_point`]).
pub fn steepness_sum(waves: &[Wave]) -> f64 {
    // (+ 0.0: an empty sum of floats is −0.0)
    waves
        .iter()
        .map(|w| w.effective_steepness() * w.amplitude * w.wavenumber())
        .sum::<f64>()
        + 0.0
}

/// ∂P/∂x and ∂P/∂z of the displaced point P at rest point (x, z), time t.
pub fn partials(waves: &[Wave], x: f64, z: f64, t: f64) -> ([f64; 3], [f64; 3]) {
    let mut dx = [1.0, 0.0, 0.0];
    let mut dz = [0.0, 0.0, 1.0];
    for w in waves {
        w.add_partials(x, z, t, &mut dx, &mut dz);
    }
    (dx, dz)
}

/// The unit normal ∂P/∂z × ∂P/∂x (pointing up, +y, on a surface that does not fold).
#[inline]
pub fn normal_from_partials(dx: [f64; 3], dz: [f64; 3]) -> [f64; 3] {
    let n = [
        dz[1] * dx[2] - dz[2] * dx[1],
        dz[2] * dx[0] - dz[0] * dx[2],
        dz[0] * dx[1] - dz[1] * dx[0],
    ];
    unit_or_up(n)
}

/// `n` over its length; straight up where that length is 0, infinite or NaN (a slope that is
/// not defined). The height map's normals use it too.
#[inline(always)]
pub(super) fn unit_or_up(n: [f64; 3]) -> [f64; 3] {
    let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if l > 0.0 && l.is_finite() {
        [n[0] / l, n[1] / l, n[2] / l]
    } else {
        [0.0, 1.0, 0.0]
    }
}

#[cfg(test)]
#[path = "wave_tests.rs"]
mod tests;

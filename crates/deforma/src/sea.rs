//! [`SeaSim`]: the waves, their height map and the beach ball, stepped together, and
//! [`SeaSummary`], what a run reports.

use serde::Serialize;

use crate::body::BallMode;
use crate::error::{SceneError, SimError};
use crate::scene::{Scene, SceneKind};
use std::sync::Arc;

use crate::waves::{
    find_rest_point, sample_surface, steepness_sum, surface_height, FloatingBall, HeightMap, Sea,
    SpectralSea, SpectrumKind, SurfaceSample, Wave, WaveSpec,
};

/// A sea: waves on a height map, and maybe a floating ball.
#[derive(Debug, Clone)]
pub struct SeaSim {
    /// The waves simulated (a preset's draws resolved).
    pub waves: Vec<Wave>,
    /// The height map, displaced to [`SeaSim::time`].
    pub map: HeightMap,
    /// A spectrum sea's realisation (`sea.spectrum`), shared with the map's FFT synthesis.
    pub spectrum: Option<Arc<SpectralSea>>,
    /// The beach ball, if the scene has a `[ball]`.
    pub ball: Option<FloatingBall>,
    /// Simulated time, s.
    pub time: f64,
    /// Time step, s.
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Uniform gravity, units/s² (the buoyant ball's).
    pub gravity: [f64; 3],
    /// Lowest height of the map over the run so far.
    pub height_min: f64,
    /// Highest height of the map over the run so far.
    pub height_max: f64,
    /// Largest [`SeaSim::surface_gap`] over the run so far (at every step).
    pub max_surface_gap: f64,
}

impl SeaSim {
    /// Builds the simulator of a sea scene: resolves the waves, displaces the map to t = 0 and
    /// puts the ball in place (a kinematic ball on the surface point above `ball.position`'s
    /// x and z).
    pub fn new(scene: &Scene) -> Result<SeaSim, SceneError> {
        if scene.kind() != SceneKind::Sea {
            return Err(SceneError::invalid(
                "sea",
                "(missing)",
                "this is a goal-net scene, not a sea scene: it has no [sea]",
            ));
        }
        scene.validate()?;
        let cfg = scene.sea.as_ref().expect("sea scene");
        let waves = cfg.validated_waves();
        let spectrum = cfg.spectral_sea(-scene.gravity[1]).map(Arc::new);
        let mut map = match &spectrum {
            Some(s) => HeightMap::spectral(Arc::clone(s)),
            None => HeightMap::new(
                cfg.resolution[0] as usize,
                cfg.resolution[1] as usize,
                cfg.size,
            ),
        };
        let (lo, hi) = map.update(&waves, 0.0);
        let surf = Sea {
            waves: &waves,
            spectrum: spectrum.as_deref(),
        };
        let ball = scene.ball.as_ref().map(|b| {
            let mut ball = FloatingBall::from_config(b);
            if ball.mode == BallMode::Kinematic {
                ball.anchor = find_rest_point(&surf, b.position[0], b.position[2], 0.0).rest;
                ball.place_kinematic(&surf, 0.0);
                ball.rotation = [1.0, 0.0, 0.0, 0.0];
            }
            ball
        });
        if let Some(b) = &ball {
            check_buoyant_step(b, scene.sim.dt, scene.gravity)?;
        }
        let mut sim = SeaSim {
            waves,
            map,
            spectrum,
            ball,
            time: 0.0,
            dt: scene.sim.dt,
            steps: 0,
            gravity: scene.gravity,
            height_min: lo,
            height_max: hi,
            max_surface_gap: 0.0,
        };
        if let Some(b) = &sim.ball {
            sim.max_surface_gap = sim.surface_gap(b, 0.0);
        }
        Ok(sim)
    }

    /// One step of `dt`:
    /// 1. advance the ball to t + dt (kinematic: onto its surface particle at t + dt; buoyant:
    ///    one symplectic-Euler step with the forces at t);
    /// 2. displace the height map to t + dt, in place;
    /// 3. record the height range and the ball's surface gap;
    /// 4. check: a non-finite ball stops the run with an error.
    pub fn step(&mut self) -> Result<(), SimError> {
        let t0 = self.time;
        let t1 = (self.steps + 1) as f64 * self.dt;
        let surf = Sea {
            waves: &self.waves,
            spectrum: self.spectrum.as_deref(),
        };
        if let Some(b) = &mut self.ball {
            advance(b, &surf, t0, t1, self.gravity);
        }
        let (lo, hi) = self.map.update(&self.waves, t1);
        self.steps += 1;
        self.time = t1;
        self.height_min = self.height_min.min(lo);
        self.height_max = self.height_max.max(hi);
        if let Some(b) = self.ball {
            self.check(&b)?;
            self.max_surface_gap = self.max_surface_gap.max(self.surface_gap(&b, t1));
        }
        Ok(())
    }

    /// Takes `steps` steps.
    pub fn run(&mut self, steps: u64) -> Result<(), SimError> {
        for _ in 0..steps {
            self.step()?;
        }
        Ok(())
    }

    fn check(&self, b: &FloatingBall) -> Result<(), SimError> {
        for (what, v) in [("position", b.position), ("velocity", b.velocity)] {
            if !v.iter().all(|c| c.is_finite()) {
                return Err(SimError::NonFinite {
                    step: self.steps,
                    time: self.time,
                    what: format!("the beach ball's {what}"),
                    value: format!("{v:?}"),
                    dt: self.dt,
                    integrator: "symplectic-euler".to_string(),
                });
            }
        }
        Ok(())
    }

    /// The whole surface the ball and the point queries read: the waves, and the spectrum's
    /// strongest modes (see [`crate::waves::fft::SpectralSea::point_modes`]).
    pub fn surface(&self) -> Sea<'_> {
        Sea {
            waves: &self.waves,
            spectrum: self.spectrum.as_deref(),
        }
    }

    /// The height of the displaced surface above (x, z) now (see [`crate::waves::find_rest_point`]).
    pub fn surface_height(&self, x: f64, z: f64) -> f64 {
        surface_height(&self.surface(), x, z, self.time)
    }

    /// The height of the displaced surface above (x, z) at time `t`.
    pub fn surface_height_at(&self, x: f64, z: f64, t: f64) -> f64 {
        surface_height(&self.surface(), x, z, t)
    }

    /// The surface above (x, z) now: rest point, point, normal, water velocity.
    pub fn sample(&self, x: f64, z: f64) -> SurfaceSample {
        sample_surface(&self.surface(), x, z, self.time)
    }

    /// Vertical distance between where `ball` floats (its centre less
    /// [`FloatingBall::float_offset`]) and the surface under its centre at time `t`. About 0 for
    /// a kinematic ball (the height query's tolerance); for a buoyant one, how far it bobs from
    /// its resting draft.
    pub fn surface_gap(&self, ball: &FloatingBall, t: f64) -> f64 {
        let p = ball.position;
        (p[1] - ball.float_offset - surface_height(&self.surface(), p[0], p[2], t)).abs()
    }

    /// The ball at time `t` ≥ [`SeaSim::time`] without changing the simulation: a kinematic
    /// ball exactly on its surface particle at `t`; a buoyant one advanced from the current
    /// state by one step of length `t − time` (the same scheme as [`SeaSim::step`]). For
    /// output frames at times between steps.
    pub fn ball_at(&self, t: f64) -> Option<FloatingBall> {
        let mut b = self.ball?;
        advance(
            &mut b,
            &self.surface(),
            self.time,
            t.max(self.time),
            self.gravity,
        );
        Some(b)
    }

    /// `[nx, nz]` of the height map.
    pub fn resolution(&self) -> [usize; 2] {
        [self.map.nx, self.map.nz]
    }

    /// What the run so far reports.
    pub fn summary(&self, scene: &str) -> SeaSummary {
        SeaSummary {
            scene: scene.to_string(),
            steps: self.steps,
            time: self.time,
            sea: SeaInfo {
                waves: self.waves.iter().map(WaveSpec::of).collect(),
                resolution: self.resolution(),
                size: self.map.size,
                height_min: self.height_min,
                height_max: self.height_max,
                steepness_sum: steepness_sum(&self.waves),
                spectrum: self.spectrum.as_ref().map(|s| SpectrumInfo {
                    kind: s.spectrum.kind,
                    significant_height: 4.0 * s.m0.sqrt(),
                    surface_height: 4.0 * (s.energy.max(0.0)).sqrt(),
                    peak_wavelength: std::f64::consts::TAU / s.spectrum.peak_wavenumber(),
                    peak_period: std::f64::consts::TAU / s.spectrum.peak_omega(),
                    choppy_steepness: s.steepness_sum(),
                    point_modes: s.point_modes.len(),
                    point_dropped: s.point_dropped,
                }),
            },
            ball: self.ball.map(|b| BallSummary {
                mode: b.mode,
                radius: b.radius,
                mass: b.mass,
                float_offset: b.float_offset,
                position: b.position,
                velocity: b.velocity,
                rotation: b.rotation,
                max_surface_gap: self.max_surface_gap,
            }),
        }
    }
}

/// The buoyant ball's explicit step must be stable: linearised, its heave is
/// y'' = −ω² y − c y', and symplectic Euler with the drag at the start of the step is stable
/// exactly while (ω dt)² + 2 c dt < 4. The worst case is ω² = ρ_w g π R² / m (the largest
/// waterplane, at the equator) and c = drag ρ_w V / m (fully under).
fn check_buoyant_step(b: &FloatingBall, dt: f64, gravity: [f64; 3]) -> Result<(), SceneError> {
    if b.mode != BallMode::Buoyant {
        return Ok(());
    }
    let g = gravity[1].abs();
    let w2 = b.water_density * g * std::f64::consts::PI * b.radius * b.radius / b.mass;
    let c = b.drag * b.water_density * b.volume() / b.mass;
    let q = w2 * dt * dt + 2.0 * c * dt;
    if q < 4.0 {
        return Ok(());
    }
    let limit = (-c + (c * c + 4.0 * w2).sqrt()) / w2;
    Err(SceneError::invalid(
        "sim.dt",
        dt,
        &format!(
            "too large for this buoyant ball: its step is stable only while (ω dt)² + 2 c dt < 4, \
             with ω² = {w2:.4} /s² (heave) and c = {c:.4} /s (ball.drag = {} over the ball's \
             density): here {q:.3}; use sim.dt < {limit:.3e}, or a smaller ball.drag",
            b.drag
        ),
    ))
}

fn advance(b: &mut FloatingBall, waves: &Sea<'_>, t0: f64, t1: f64, gravity: [f64; 3]) {
    match b.mode {
        BallMode::Kinematic => b.place_kinematic(waves, t1),
        BallMode::Buoyant => {
            if t1 > t0 {
                b.step_buoyant(waves, t0, t1 - t0, gravity)
            }
        }
    }
}

/// What a sea run reports (`deforma run SEA --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeaSummary {
    /// Scene name.
    pub scene: String,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time, s.
    pub time: f64,
    /// The sea.
    pub sea: SeaInfo,
    /// The ball, or null.
    pub ball: Option<BallSummary>,
}

/// The sea part of a [`SeaSummary`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeaInfo {
    /// The waves simulated, as `[[sea.waves]]` entries (a preset's draws resolved).
    pub waves: Vec<WaveSpec>,
    /// `[nx, nz]`.
    pub resolution: [usize; 2],
    /// `[x, z]`, units.
    pub size: [f64; 2],
    /// Lowest height of the map over the run.
    pub height_min: f64,
    /// Highest height of the map over the run.
    pub height_max: f64,
    /// Σ Q_i A_i W_i (below 1: the surface does not loop).
    pub steepness_sum: f64,
    /// A spectrum sea's figures (absent for the report's waves).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spectrum: Option<SpectrumInfo>,
}

/// A spectrum sea in a [`SeaSummary`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpectrumInfo {
    /// Which spectrum.
    pub kind: SpectrumKind,
    /// The target significant height Hs = 4 √m₀ over the grid's modes, units.
    pub significant_height: f64,
    /// 4 √(Σ |ĥ|²): the realisation's own, units.
    pub surface_height: f64,
    /// 2π / kp, units.
    pub peak_wavelength: f64,
    /// 2π / ωp, s.
    pub peak_period: f64,
    /// Σ λ k A over the point modes (above 1 the surface may fold: foam).
    pub choppy_steepness: f64,
    /// Modes the point queries (the ball) sum.
    pub point_modes: usize,
    /// The share of η's variance they leave out.
    pub point_dropped: f64,
}

/// The ball part of a [`SeaSummary`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BallSummary {
    /// `"kinematic"` or `"buoyant"`.
    pub mode: BallMode,
    /// Radius, units.
    pub radius: f64,
    /// Mass.
    pub mass: f64,
    /// Height of the centre above the waterline when floating at rest, units.
    pub float_offset: f64,
    /// Final centre.
    pub position: [f64; 3],
    /// Final velocity.
    pub velocity: [f64; 3],
    /// Final orientation `[w, x, y, z]`.
    pub rotation: [f64; 4],
    /// Largest gap between where the ball floats and the surface under it, over the run.
    pub max_surface_gap: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sea(name: &str, sets: &[&str]) -> SeaSim {
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let scene = Scene::from_toml_with(Scene::builtin_text(name).unwrap(), &sets).unwrap();
        SeaSim::new(&scene).unwrap()
    }

    /// The built-in directional wave: height 50 sin(2π x / 1000 + 2π · 500 t / 1000) (no
    /// horizontal motion, so the query is exact), read at any time; the ball between steps
    /// on the surface at that time; the gap measured from where the ball floats.
    #[test]
    fn the_surface_and_the_ball_are_read_at_any_time() {
        let mut s = sea("directional-wave", &[]);
        assert_eq!(s.resolution(), [121, 121]);
        let tau = std::f64::consts::TAU;
        let h = |x: f64, t: f64| 50.0 * (tau * x / 1000.0 + tau * 500.0 * t / 1000.0).sin();
        s.run(7).unwrap();
        for (x, z, t) in [
            (120.0, -40.0, 0.1),
            (-333.0, 250.0, 0.37),
            (10.0, 0.0, s.time),
        ] {
            assert!(
                (s.surface_height_at(x, z, t) - h(x, t)).abs() < 1e-9,
                "{x} {t}"
            );
        }
        assert!((s.surface_height(120.0, -40.0) - h(120.0, s.time)).abs() < 1e-9);
        let now = s.ball.unwrap();
        for t in [s.time, s.time + 0.4 * s.dt, s.time + 0.125] {
            let b = s.ball_at(t).unwrap();
            let on = s.surface_height_at(b.position[0], b.position[2], t);
            assert!((b.position[1] - b.float_offset - on).abs() < 1e-9, "t {t}");
            assert!(s.surface_gap(&b, t) < 1e-9);
        }
        assert!((s.ball_at(s.time + 0.125).unwrap().position[1] - now.position[1]).abs() > 1.0);
        let mut up = now;
        up.position[1] += 10.0;
        assert!((s.surface_gap(&up, s.time) - 10.0).abs() < 1e-9);
        up.position[1] -= 20.0;
        assert!((s.surface_gap(&up, s.time) - 10.0).abs() < 1e-9);
        // No ball, no ball at any time.
        s.ball = None;
        assert!(s.ball_at(s.time).is_none());
    }

    /// A buoyant ball whose state is not finite stops the run with the quantity named.
    #[test]
    fn a_non_finite_ball_stops_the_run_naming_it() {
        let mut s = sea("directional-wave", &["ball.mode=buoyant"]);
        s.step().unwrap();
        s.ball.as_mut().unwrap().velocity[1] = f64::NAN;
        let e = s.step().unwrap_err().to_string();
        assert!(e.contains("the beach ball's"), "{e}");
    }

    /// A spectrum sea's summary: the significant height 4 √m0 of its spectrum and 4 √E of its
    /// realised surface; the peak's wavelength and period, which in deep water (the built-in
    /// ocean) satisfy the dispersion relation L = g T² / 2π.
    #[test]
    fn a_spectrum_sea_reports_its_significant_heights_and_peak() {
        let s = sea("ocean", &["sea.resolution=[32, 32]"]);
        let sp = s.spectrum.clone().unwrap();
        let info = s.summary("ocean").sea.spectrum.unwrap();
        assert_eq!(info.significant_height, 4.0 * sp.m0.sqrt());
        assert_eq!(info.surface_height, 4.0 * sp.energy.sqrt());
        assert!(info.significant_height > 0.0 && info.surface_height > 0.0);
        let (l, t, g) = (info.peak_wavelength, info.peak_period, -s.gravity[1]);
        let tau = std::f64::consts::TAU;
        assert!((l - g * t * t / tau).abs() < 1e-9 * l, "L {l}, T {t}");
        assert!((l * sp.spectrum.peak_wavenumber() - tau).abs() < 1e-12);
    }

    /// The buoyant ball's step is stable while (ω dt)² + 2 c dt < 4 (ω² = ρ_w g π R² / m,
    /// c = drag ρ_w V / m): the linearised heave y'' = −ω² y − c y' stepped by symplectic Euler
    /// with the drag at the step's start stays bounded just below the limit dt* and grows just
    /// above it, and the scene is taken at 0.99 dt* and refused at 1.01 dt*, naming sim.dt and
    /// dt*.
    #[test]
    fn the_buoyant_step_limit_is_the_heave_s_stability_limit() {
        let s = sea("directional-wave", &["ball.mode=buoyant"]);
        let b = s.ball.unwrap();
        let g = -s.gravity[1];
        let pi = std::f64::consts::PI;
        let w2 = b.water_density * g * pi * b.radius * b.radius / b.mass;
        let volume = 4.0 / 3.0 * pi * b.radius.powi(3);
        let c = b.drag * b.water_density * volume / b.mass;
        let limit = (-c + (c * c + 4.0 * w2).sqrt()) / w2;
        let heave = |dt: f64| {
            let (mut y, mut v) = (1.0f64, 0.0f64);
            for _ in 0..20_000 {
                v += dt * (-w2 * y - c * v);
                y += dt * v;
            }
            y.abs().max(v.abs() * dt)
        };
        assert!(heave(0.99 * limit) < 10.0, "{}", heave(0.99 * limit));
        assert!(heave(1.01 * limit) > 1e6, "{}", heave(1.01 * limit));
        let at = |dt: f64| {
            let sets = [format!("sim.dt={dt:e}"), "ball.mode=buoyant".to_string()];
            let scene =
                Scene::from_toml_with(Scene::builtin_text("directional-wave").unwrap(), &sets)
                    .unwrap();
            SeaSim::new(&scene).map(|_| ()).map_err(|e| e.to_string())
        };
        assert_eq!(at(0.99 * limit), Ok(()));
        let e = at(1.01 * limit).unwrap_err();
        assert!(e.starts_with("sim.dt"), "{e}");
        assert!(e.contains(&format!("sim.dt < {limit:.3e}")), "{e}");
        // A kinematic ball has no such limit.
        let sets = ["sim.dt=0.5".to_string()];
        let scene =
            Scene::from_toml_with(Scene::builtin_text("directional-wave").unwrap(), &sets).unwrap();
        assert!(SeaSim::new(&scene).is_ok());
    }

    /// A buoyant ball asked for at the present time is the ball as it is.
    #[test]
    fn the_buoyant_ball_now_is_the_ball() {
        let mut s = sea("directional-wave", &["ball.mode=buoyant"]);
        s.run(3).unwrap();
        assert_eq!(s.ball_at(s.time), s.ball);
        assert_ne!(s.ball_at(s.time + s.dt), s.ball);
    }
}

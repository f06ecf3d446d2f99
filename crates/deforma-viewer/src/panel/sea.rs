//! The sea scene's section of the panel: the map, the preset, the wave list, the beach ball.

use deforma::scene::{BallMode, Scene};
use deforma::waves::{Preset, SeaConfig, SpectrumKind, WaveKind, WaveSpec};
use three_d::egui;

use super::widgets::{combo, drag, pair_row, slider, vec3_row, ON_RESET};

fn wave_kind_name(k: WaveKind) -> &'static str {
    k.name()
}

/// A new wave of a kind, with parameters that show on a default sea.
pub fn new_wave(kind: WaveKind) -> WaveSpec {
    let mut w = WaveSpec {
        kind,
        amplitude: 30.0,
        wavelength: 800.0,
        speed: 300.0,
        direction: None,
        epicentre: None,
        steepness: None,
    };
    fit_wave_kind(&mut w);
    w
}

/// Gives a wave the keys its kind needs, and drops the ones it may not have.
fn fit_wave_kind(w: &mut WaveSpec) {
    match w.kind {
        WaveKind::Directional => {
            w.direction = w.direction.or(Some([1.0, 0.0]));
            w.epicentre = None;
            w.steepness = None;
        }
        WaveKind::Radial => {
            w.epicentre = w.epicentre.or(Some([0.0, 0.0]));
            w.direction = None;
            w.steepness = None;
        }
        WaveKind::Gerstner => {
            w.direction = w.direction.or(Some([1.0, 0.0]));
            w.epicentre = None;
            w.steepness = w.steepness.or(Some(0.5));
        }
    }
}

fn spectrum_name(k: Option<SpectrumKind>) -> &'static str {
    k.map_or("none", SpectrumKind::name)
}

/// The spectrum sea's keys (`sea.spectrum` and the wind, fetch, depth, choppiness, spreading
/// and seed), all applied on reset. Choosing a spectrum clears the preset and the list (a
/// scene has one or the other). Returns whether anything changed.
fn spectrum_keys(ui: &mut egui::Ui, sea: &mut SeaConfig) -> bool {
    let mut ch = false;
    egui::CollapsingHeader::new("Spectrum")
        .default_open(true)
        .show(ui, |ui| {
            let mut kind = sea.spectrum;
            let all = [
                None,
                Some(SpectrumKind::Jonswap),
                Some(SpectrumKind::PiersonMoskowitz),
                Some(SpectrumKind::Phillips),
            ];
            if combo(ui, "spectrum", &mut kind, &all, spectrum_name, true) {
                sea.spectrum = kind;
                if kind.is_some() {
                    sea.preset = None;
                    sea.waves.clear();
                    sea.count = None;
                    sea.kind = None;
                    sea.steepness = None;
                    sea.direction = None;
                    sea.spread = None;
                } else {
                    sea.wind_speed = None;
                    sea.wind_direction = None;
                    sea.fetch = None;
                    sea.depth = None;
                    sea.choppiness = None;
                    sea.spread = None;
                }
                ch = true;
            }
            let Some(kind) = sea.spectrum else { return };
            let p = sea.spectrum_params();
            let mut u = p.wind_speed;
            if slider(
                ui,
                "wind speed (units/s)",
                &mut u,
                100.0..=3000.0,
                true,
                true,
            ) {
                sea.wind_speed = Some(u);
                ch = true;
            }
            let mut d = p.wind_direction;
            if pair_row(
                ui,
                &format!("wind direction [x, z]{ON_RESET}"),
                &mut d,
                0.01,
            ) {
                sea.wind_direction = Some(d);
                ch = true;
            }
            if kind == SpectrumKind::Jonswap {
                let mut x = p.fetch;
                if slider(ui, "fetch (units)", &mut x, 1e4..=1e8, true, true) {
                    sea.fetch = Some(x);
                    ch = true;
                }
            }
            let mut deep = p.depth.is_none();
            if ui
                .checkbox(&mut deep, format!("deep water{ON_RESET}"))
                .changed()
            {
                sea.depth = if deep { None } else { Some(500.0) };
                ch = true;
            }
            if let Some(mut h) = p.depth {
                if slider(ui, "depth (units)", &mut h, 10.0..=1e5, true, true) {
                    sea.depth = Some(h);
                    ch = true;
                }
            }
            let mut lam = p.choppiness;
            if slider(ui, "choppiness", &mut lam, 0.0..=2.0, false, true) {
                sea.choppiness = Some(lam);
                ch = true;
            }
            let mut sp = p.spread;
            if slider(ui, "spread s (cos^2s)", &mut sp, 0.0..=100.0, false, true) {
                sea.spread = Some(sp);
                ch = true;
            }
            let mut seed = p.seed;
            ui.horizontal(|ui| {
                if ui.add(egui::DragValue::new(&mut seed)).changed() {
                    sea.seed = Some(seed);
                    ch = true;
                }
                ui.label(format!("seed{ON_RESET}"));
            });
        });
    ch
}

/// The label of the preset's wave count (`sea.count`).
pub const COUNT_LABEL: &str = "count (waves drawn)";

/// The heading of the wave list: how many waves the sea simulates and where they come from
/// (the list, then the preset's draws: `SeaConfig::resolve_waves`), e.g. "Waves: 8 from the
/// calm preset".
pub fn waves_heading(sea: &SeaConfig) -> String {
    let listed = sea.waves.len();
    match sea.preset {
        Some(p) => {
            let drawn = sea.preset_params().count as usize;
            if listed == 0 {
                format!("Waves: {drawn} from the {} preset", p.name())
            } else {
                format!(
                    "Waves: {} ({listed} listed + {drawn} from the {} preset)",
                    listed + drawn,
                    p.name()
                )
            }
        }
        None if listed == 0 => "Waves: none".to_string(),
        None => format!("Waves: {listed} listed"),
    }
}

/// The sea scene's keys: the map, the preset, the wave list, the beach ball. Returns whether
/// anything changed.
pub fn sea_keys(ui: &mut egui::Ui, s: &mut Scene) -> bool {
    let mut ch = false;
    let Some(mut sea) = s.sea.clone() else {
        return false;
    };
    egui::CollapsingHeader::new("Sea")
        .default_open(true)
        .show(ui, |ui| {
            ui.horizontal(|ui| {
                for c in sea.size.iter_mut() {
                    ch |= drag(ui, c, 10.0);
                }
                ui.label(format!("size [x, z]{ON_RESET}"));
            });
            ui.horizontal(|ui| {
                for c in sea.resolution.iter_mut() {
                    ch |= ui.add(egui::DragValue::new(c).range(2..=1024)).changed();
                }
                ui.label(format!("resolution [nx, nz]{ON_RESET}"));
            });
        });
    ch |= spectrum_keys(ui, &mut sea);
    // A spectrum sea draws its own waves: no preset, no list.
    let spectral = sea.spectrum.is_some();
    egui::CollapsingHeader::new("Preset")
        .default_open(true)
        .show(ui, |ui| {
            if spectral {
                ui.label("(a spectrum sea has no preset)");
                return;
            }
            let before = sea.preset;
            egui::ComboBox::from_label("preset")
                .selected_text(sea.preset.map(Preset::name).unwrap_or("none"))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut sea.preset, None, "none");
                    ui.selectable_value(&mut sea.preset, Some(Preset::Calm), "calm");
                    ui.selectable_value(&mut sea.preset, Some(Preset::Rough), "rough");
                });
            ch |= sea.preset != before;
            if sea.preset.is_some() {
                let p = sea.preset_params();
                let mut count = p.count;
                ui.horizontal(|ui| {
                    if ui
                        .add(egui::DragValue::new(&mut count).range(1..=1024))
                        .on_hover_text("sea.count")
                        .changed()
                    {
                        sea.count = Some(count);
                        ch = true;
                    }
                    ui.label(COUNT_LABEL);
                });
                let mut seed = p.seed;
                ui.horizontal(|ui| {
                    if ui.add(egui::DragValue::new(&mut seed)).changed() {
                        sea.seed = Some(seed);
                        ch = true;
                    }
                    ui.label("seed");
                    if ui.button("new seed").clicked() {
                        sea.seed = Some(
                            seed.wrapping_mul(6364136223846793005)
                                .wrapping_add(1442695040888963407)
                                >> 16,
                        );
                        ch = true;
                    }
                });
                let mut kind = p.kind;
                if combo(ui, "kind", &mut kind, &WaveKind::ALL, wave_kind_name, false) {
                    sea.kind = Some(kind);
                    ch = true;
                }
                let mut st = p.steepness;
                if slider(ui, "steepness", &mut st, 0.0..=1.0, false, false) {
                    sea.steepness = Some(st);
                    ch = true;
                }
                let mut d = p.direction;
                if pair_row(ui, "direction [x, z]", &mut d, 0.01) {
                    sea.direction = Some(d);
                    ch = true;
                }
                let mut spread = p.spread;
                if slider(ui, "spread (°)", &mut spread, 0.0..=180.0, false, false) {
                    sea.spread = Some(spread);
                    ch = true;
                }
            }
        });
    egui::CollapsingHeader::new(waves_heading(&sea))
        .id_salt("waves")
        .default_open(true)
        .show(ui, |ui| {
            if spectral {
                ui.label("(a spectrum sea draws its own waves)");
                return;
            }
            let mut remove = None;
            for (i, w) in sea.waves.iter_mut().enumerate() {
                ui.push_id(i, |ui| {
                    ui.horizontal(|ui| {
                        ui.label(format!("wave {i}"));
                        let before = w.kind;
                        egui::ComboBox::from_id_salt("kind")
                            .selected_text(w.kind.name())
                            .show_ui(ui, |ui| {
                                for k in WaveKind::ALL {
                                    ui.selectable_value(&mut w.kind, k, k.name());
                                }
                            });
                        if w.kind != before {
                            fit_wave_kind(w);
                            ch = true;
                        }
                        if ui.button("remove").clicked() {
                            remove = Some(i);
                        }
                    });
                    ch |= slider(ui, "amplitude", &mut w.amplitude, 0.0..=500.0, false, false);
                    ch |= slider(
                        ui,
                        "wavelength",
                        &mut w.wavelength,
                        1.0..=20000.0,
                        true,
                        false,
                    );
                    ch |= slider(ui, "speed", &mut w.speed, -5000.0..=5000.0, false, false);
                    if let Some(d) = &mut w.direction {
                        ch |= pair_row(ui, "direction [x, z]", d, 0.01);
                    }
                    if let Some(e) = &mut w.epicentre {
                        ch |= pair_row(ui, "epicentre [x, z]", e, 10.0);
                    }
                    if let Some(q) = &mut w.steepness {
                        ch |= slider(ui, "steepness Q", q, 0.0..=1.0, false, false);
                    }
                    ui.separator();
                });
            }
            if let Some(i) = remove {
                sea.waves.remove(i);
                ch = true;
            }
            ui.horizontal(|ui| {
                for k in WaveKind::ALL {
                    if ui.button(format!("+ {}", k.name())).clicked() {
                        sea.waves.push(new_wave(k));
                        ch = true;
                    }
                }
            });
        });
    let mut ball = s.ball.clone();
    egui::CollapsingHeader::new("Beach ball")
        .default_open(true)
        .show(ui, |ui| {
            let mut has = ball.is_some();
            if ui
                .checkbox(&mut has, format!("a beach ball{ON_RESET}"))
                .changed()
            {
                ball = has.then(|| deforma::scene::BallConfig {
                    density: Some(0.0001),
                    ..Default::default()
                });
                ch = true;
            }
            if let Some(b) = &mut ball {
                ch |= combo(
                    ui,
                    "mode",
                    &mut b.mode,
                    &[BallMode::Kinematic, BallMode::Buoyant],
                    |m| match m {
                        BallMode::Kinematic => "kinematic",
                        BallMode::Buoyant => "buoyant",
                    },
                    true,
                );
                ch |= slider(ui, "radius", &mut b.radius, 1.0..=500.0, true, true);
                if let Some(d) = &mut b.density {
                    ch |= slider(ui, "density", d, 1e-6..=0.01, true, true);
                } else if let Some(m) = &mut b.mass {
                    ch |= slider(ui, "mass", m, 1e-3..=1e4, true, true);
                }
                ch |= slider(
                    ui,
                    "water density",
                    &mut b.water_density,
                    1e-5..=0.1,
                    true,
                    true,
                );
                ch |= vec3_row(ui, "position", &mut b.position, 5.0, true);
            }
        });
    if ch {
        s.sea = Some(sea);
        s.ball = ball;
    }
    ch
}

#[cfg(test)]
mod tests {
    use super::*;
    use deforma::scene::Scene;

    fn sea_of(name: &str, set: &[&str]) -> SeaConfig {
        let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
        Scene::from_toml_with(Scene::builtin_text(name).unwrap(), &set)
            .unwrap()
            .sea
            .unwrap()
    }

    #[test]
    fn the_waves_heading_counts_the_waves_simulated() {
        let calm = sea_of("calm-sea", &[]);
        assert_eq!(waves_heading(&calm), "Waves: 8 from the calm preset");
        assert_eq!(calm.resolve_waves().unwrap().len(), 8);
        let rough = sea_of("rough-sea", &["sea.count=5"]);
        assert_eq!(waves_heading(&rough), "Waves: 5 from the rough preset");
        // A list and a preset: both are simulated, the list first.
        let mut both = rough.clone();
        both.waves = vec![new_wave(WaveKind::Radial), new_wave(WaveKind::Directional)];
        assert_eq!(both.resolve_waves().unwrap().len(), 7);
        assert_eq!(
            waves_heading(&both),
            "Waves: 7 (2 listed + 5 from the rough preset)"
        );
        both.preset = None;
        assert_eq!(waves_heading(&both), "Waves: 2 listed");
        both.waves.clear();
        assert_eq!(waves_heading(&both), "Waves: none");
    }
}

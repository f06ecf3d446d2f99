//! A sea run's summary: one JSON object or the human text (the waves, the surface's range,
//! the beach ball).

use std::fmt::Write as _;

use deforma::scene::Scene;
use deforma::sea::{SeaSim, SeaSummary};
use deforma::waves::WaveKind;

use super::report::{triple, Report};

/// The run's summary.
pub fn report(scene: &Scene, sim: &SeaSim) -> Report {
    let summary = sim.summary(&scene.name);
    let mut text = String::new();
    sea_text(&mut text, scene, sim, &summary);
    Report {
        json: serde_json::to_string(&summary).expect("summary serialises"),
        text,
    }
}

fn describe_waves(sim: &SeaSim) -> String {
    if let Some(sp) = &sim.spectrum {
        return format!(
            "a {} spectrum sea ({}x{} FFT, tiling with period {} x {})",
            sp.spectrum.kind.name(),
            sp.n[0],
            sp.n[1],
            deforma::scene::num(sp.size[0]),
            deforma::scene::num(sp.size[1])
        );
    }
    let mut parts = Vec::new();
    for kind in WaveKind::ALL {
        let n = sim.waves.iter().filter(|w| w.kind == kind).count();
        if n > 0 {
            parts.push(format!(
                "{n} {} wave{}",
                kind.name(),
                if n == 1 { "" } else { "s" }
            ));
        }
    }
    if parts.is_empty() {
        "still water (no waves)".to_string()
    } else {
        parts.join(" + ")
    }
}

fn sea_text(out: &mut String, scene: &Scene, sim: &SeaSim, s: &SeaSummary) {
    let cfg = scene.sea.as_ref().expect("sea scene");
    let preset = match cfg.preset {
        Some(p) => {
            let pp = cfg.preset_params();
            format!(" (preset {}, seed {})", p.name(), pp.seed)
        }
        None => String::new(),
    };
    let _ = writeln!(
        out,
        "{}: {}{preset} on a {} x {} map of {} x {}, {} steps of {} s = {:.3} s",
        deforma::error::printable(&s.scene),
        describe_waves(sim),
        s.sea.resolution[0],
        s.sea.resolution[1],
        s.sea.size[0],
        s.sea.size[1],
        s.steps,
        deforma::scene::num(sim.dt),
        s.time
    );
    if let Some(sp) = &s.sea.spectrum {
        let _ = writeln!(
            out,
            "spectrum: Hs = 4 sqrt(m0) = {:.2} (this draw: {:.2}), peak wavelength {:.1}, peak period {:.2} s; \
             choppy sum of lambda k A = {:.2} ({}); the ball sums the strongest {} modes (leaving out {:.1e} of the variance)",
            sp.significant_height,
            sp.surface_height,
            sp.peak_wavelength,
            sp.peak_period,
            sp.choppy_steepness,
            if sp.choppy_steepness < 1.0 { "below 1: no folds" } else { "1 or more: the crests may fold, foam" },
            sp.point_modes,
            sp.point_dropped
        );
    }
    let k = s.sea.steepness_sum;
    let loops = if k < 1.0 {
        "below 1: the surface cannot loop"
    } else {
        "1 or more: the surface may fold over itself"
    };
    if s.sea.spectrum.is_some() {
        let _ = writeln!(
            out,
            "surface: heights {:.2} .. {:.2} over the run",
            s.sea.height_min, s.sea.height_max
        );
    } else {
        let _ = writeln!(
            out,
            "surface: heights {:.2} .. {:.2} over the run; sum of Q A W = {k:.3} ({loops})",
            s.sea.height_min, s.sea.height_max
        );
    }
    for (i, w) in s.sea.waves.iter().enumerate().take(16) {
        let dir = match (w.direction, w.epicentre) {
            (Some(d), _) => format!("direction [{:.3}, {:.3}]", d[0], d[1]),
            (_, Some(e)) => format!("epicentre [{:.1}, {:.1}]", e[0], e[1]),
            _ => String::new(),
        };
        let _ = writeln!(
            out,
            "  wave {i}: {} A {:.3} L {:.1} C {:.1} {dir} Q {:.3}",
            w.kind.name(),
            w.amplitude,
            w.wavelength,
            w.speed,
            w.steepness.unwrap_or(0.0)
        );
    }
    if s.sea.waves.len() > 16 {
        let _ = writeln!(
            out,
            "  ... and {} more (see --json)",
            s.sea.waves.len() - 16
        );
    }
    match &s.ball {
        Some(b) => {
            let _ = writeln!(
                out,
                "ball ({}, radius {}, mass {:.4}, centre {:.2} above its waterline): ends at {} \
                 moving {}; max surface gap {:.3e}",
                match b.mode {
                    deforma::scene::BallMode::Kinematic => "kinematic",
                    deforma::scene::BallMode::Buoyant => "buoyant",
                },
                b.radius,
                b.mass,
                b.float_offset,
                triple(b.position, 2),
                triple(b.velocity, 2),
                b.max_surface_gap
            );
        }
        None => {
            let _ = writeln!(out, "no ball");
        }
    }
}

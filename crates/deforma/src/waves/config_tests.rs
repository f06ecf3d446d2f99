//! Tests of `[sea]` and a sea scene's `[ball]` as checked values (`mod.rs`): each range's
//! edges on both sides, the key each refusal names, the seed's TOML form, a wave spec read back.

use super::*;

/// The key of a refusal, or `None` for an accepted value.
fn refused<T>(r: Result<T, SceneError>) -> Option<String> {
    match r {
        Ok(_) => None,
        Err(SceneError::Invalid { key, .. }) => Some(key),
        Err(e) => panic!("not a range error: {e}"),
    }
}

/// The message of a refusal (`key = value: allowed`).
fn message<T: std::fmt::Debug>(r: Result<T, SceneError>) -> String {
    r.expect_err("should be refused").to_string()
}

fn sea(toml_text: &str) -> SeaConfig {
    toml::from_str(toml_text).expect("a [sea] section")
}

/// A seed is written as a TOML integer up to 2⁶³ − 1 and as a string of digits above it, and
/// reads back either way; a negative integer is refused.
#[test]
fn the_seed_round_trips_through_toml() {
    for (seed, written) in [
        (0, "seed = 0"),
        (i64::MAX as u64, "seed = 9223372036854775807"),
        (i64::MAX as u64 + 1, "seed = \"9223372036854775808\""),
        (u64::MAX, "seed = \"18446744073709551615\""),
    ] {
        let cfg = SeaConfig {
            seed: Some(seed),
            preset: Some(Preset::Calm),
            ..SeaConfig::default()
        };
        let text = toml::to_string(&cfg).unwrap();
        assert!(text.lines().any(|l| l == written), "{seed}: {text}");
        assert_eq!(sea(&text).seed, Some(seed), "{text}");
    }
    assert_eq!(sea("seed = \" 42 \"").seed, Some(42));
    for bad in ["seed = -1", "seed = \"-1\"", "seed = \"4x\""] {
        let e = toml::from_str::<SeaConfig>(bad).expect_err(bad).to_string();
        assert!(e.contains("a seed is a whole number in 0..="), "{bad}: {e}");
    }
}

/// A wave read back as a spec has its own kind's fields only, and resolves to itself.
#[test]
fn a_wave_spec_reads_back_from_its_wave() {
    let specs = [
        "kind = \"directional\"\namplitude = 2\nwavelength = 300\nspeed = 40\ndirection = [1, 2]",
        "kind = \"gerstner\"\namplitude = 3\nwavelength = 200\nspeed = 30\ndirection = [0, 1]\nsteepness = 0.4",
        "kind = \"radial\"\namplitude = 1\nwavelength = 100\nspeed = 20\nepicentre = [5, -7]",
    ];
    for text in specs {
        let spec: WaveSpec = toml::from_str(text).unwrap();
        let wave = spec.resolve(0).unwrap();
        let back = WaveSpec::of(&wave);
        let plane = wave.kind != WaveKind::Radial;
        assert_eq!(back.direction.is_some(), plane, "{text}");
        assert_eq!(back.epicentre.is_some(), !plane, "{text}");
        assert_eq!(back.resolve(0).unwrap(), wave, "{text}");
    }
}

/// Only a Gerstner wave has a steepness: a directional or radial wave accepts 0 and nothing
/// else.
#[test]
fn a_steepness_other_than_zero_is_gerstner_only() {
    let base = |kind: &str, place: &str, q: &str| {
        toml::from_str::<WaveSpec>(&format!(
            "kind = \"{kind}\"\namplitude = 1\nwavelength = 100\nspeed = 20\n{place}\n{q}"
        ))
        .unwrap()
    };
    for (kind, place) in [
        ("directional", "direction = [1, 0]"),
        ("radial", "epicentre = [0, 0]"),
    ] {
        assert_eq!(refused(base(kind, place, "steepness = 0").resolve(3)), None);
        assert_eq!(refused(base(kind, place, "").resolve(3)), None);
        assert_eq!(
            refused(base(kind, place, "steepness = 0.3").resolve(3)).as_deref(),
            Some("sea.waves.3.steepness"),
            "{kind}"
        );
    }
}

/// `sea.resolution`: 2 a side is the least, 4096 × 4096 points in all the most.
#[test]
fn the_resolution_edges() {
    let at = |r: [u32; 2]| {
        refused(
            SeaConfig {
                resolution: r,
                ..SeaConfig::default()
            }
            .validate(),
        )
    };
    for ok in [[2, 2], [2, 4096], [4096, 4096], [1 << 16, 256]] {
        assert_eq!(at(ok), None, "{ok:?}");
    }
    for bad in [[1, 2], [2, 1], [0, 8], [4096, 4097], [1 << 16, 257]] {
        assert_eq!(at(bad).as_deref(), Some("sea.resolution"), "{bad:?}");
    }
}

/// A spectrum sea needs gravity along −y, any other direction or none refused.
#[test]
fn a_spectrum_sea_needs_gravity_down() {
    let cfg = sea("spectrum = \"jonswap\"");
    assert_eq!(refused(cfg.validate_in([0.0, -981.0, 0.0])), None);
    assert_eq!(refused(cfg.validate_in([0.0, -1e-300, 0.0])), None);
    for g in [
        [1.0, -981.0, 0.0],
        [0.0, -981.0, -1.0],
        [0.0, f64::NAN, 0.0],
        [0.0, 0.0, 0.0],
        [0.0, 981.0, 0.0],
    ] {
        assert_eq!(
            refused(cfg.validate_in(g)).as_deref(),
            Some("gravity"),
            "{g:?}"
        );
    }
    // A sea of waves has no such need.
    assert_eq!(refused(sea("").validate_in([1.0, 2.0, 3.0])), None);
}

/// The waves of a section: the list, then the preset's draws; a bad section refused.
#[test]
fn resolve_waves_gives_the_list_then_the_draws() {
    let cfg = sea(
        "preset = \"rough\"\ncount = 5\n[[waves]]\nkind = \"radial\"\namplitude = 1\nwavelength = 100\nspeed = 20\nepicentre = [0, 0]",
    );
    let waves = cfg.resolve_waves().unwrap();
    assert_eq!(waves.len(), 6);
    assert_eq!(waves[0].kind, WaveKind::Radial);
    assert_eq!(&waves[1..], &preset::draw(&cfg.preset_params())[..]);
    let bad = SeaConfig {
        resolution: [1, 8],
        ..cfg
    };
    assert_eq!(
        refused(bad.resolve_waves()).as_deref(),
        Some("sea.resolution")
    );
}

fn sea_ball(toml_text: &str) -> BallConfig {
    toml::from_str(toml_text).expect("a [ball] section")
}

const DOWN: [f64; 3] = [0.0, -981.0, 0.0];

/// A sea ball's mass and density: each a finite number > 0, and never both.
#[test]
fn a_sea_ball_has_a_positive_mass_or_density() {
    for key in ["mass", "density"] {
        for ok in ["1e-4", "3", "1e-300"] {
            let b = sea_ball(&format!("{key} = {ok}\nradius = 1"));
            // 1e-300 at radius 1 is a normal mass and density.
            assert_eq!(
                refused(validate_sea_ball(&b, true, DOWN)),
                None,
                "{key} {ok}"
            );
        }
        for bad in ["0", "-1", "nan", "inf", "-0.0"] {
            let b = sea_ball(&format!("{key} = {bad}"));
            let m = message(validate_sea_ball(&b, true, DOWN));
            assert!(
                m.starts_with(&format!("ball.{key} = "))
                    && m.ends_with("must be a finite number > 0"),
                "{key} {bad}: {m}"
            );
        }
    }
    let both = sea_ball("mass = 1\ndensity = 1");
    assert!(message(validate_sea_ball(&both, true, DOWN)).contains("not both"));
    // A ball the scene does not give is not checked (the default sea ball).
    assert_eq!(refused(validate_sea_ball(&both, false, DOWN)), None);
}

/// The radius: finite and > 0 (0 told as such, not as a volume that underflows), and a
/// volume 4/3 π r³ that is a normal finite number: the edges where 4/3 π r³ overflows and
/// underflows, on each side.
#[test]
fn a_sea_ball_radius_and_its_volume() {
    let at = |r: f64| {
        validate_sea_ball(
            &BallConfig {
                radius: r,
                ..BallConfig::default()
            },
            true,
            DOWN,
        )
    };
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let m = message(at(bad));
        assert!(m.ends_with("must be a finite number > 0"), "{bad}: {m}");
    }
    // r³ = 1e307: the volume 4.19e307, finite (the mass at the default density, 5e-4 of it,
    // too); r³ = 5e307: 2.09e308, over f64's largest (1.80e308), though π r³ (1.57e308) and
    // (4/3) r³ are not.
    assert_eq!(refused(at(1e307f64.cbrt())), None);
    let big = 5e307f64.cbrt();
    assert!(4.0 / 3.0 * std::f64::consts::PI * big.powi(3) == f64::INFINITY);
    assert!(message(at(big)).starts_with("ball.radius = "));
    // r = 1e-100: volume 4.19e-300, normal, and its mass 2.1e-303 too; r = 1e-105: the
    // volume 4.19e-315 is subnormal, refused as the radius's (not as the mass it makes).
    assert_eq!(refused(at(1e-100)), None);
    assert_eq!(refused(at(1e-105)).as_deref(), Some("ball.radius"));
    assert_eq!(refused(at(1e-110)).as_deref(), Some("ball.radius"));
}

/// Density and mass must both be normal numbers: a density of 1e-300 at radius 1e-10 gives a
/// mass of 4.2e-330 (subnormal), refused as the density's; a mass of 1e-300 there a density of
/// 2.4e-271 (normal: accepted).
#[test]
fn a_sea_ball_mass_and_density_are_normal_numbers() {
    let at = |text: &str| validate_sea_ball(&sea_ball(text), true, DOWN);
    assert_eq!(
        refused(at("density = 1e-300\nradius = 1e-10")).as_deref(),
        Some("ball.density")
    );
    assert_eq!(refused(at("density = 1e-300\nradius = 1e-2")), None);
    assert_eq!(refused(at("mass = 1e-300\nradius = 1e-10")), None);
    assert_eq!(
        refused(at("mass = 1e-300\nradius = 1e10")).as_deref(),
        Some("ball.mass")
    );
}

/// A buoyant ball needs gravity along −y.
#[test]
fn a_buoyant_ball_needs_gravity_down() {
    let b = sea_ball("mode = \"buoyant\"");
    assert_eq!(refused(validate_sea_ball(&b, true, DOWN)), None);
    for g in [
        [1.0, -981.0, 0.0],
        [0.0, -981.0, 2.0],
        [0.0, f64::NAN, 0.0],
        [0.0, 0.0, 0.0],
    ] {
        assert_eq!(
            refused(validate_sea_ball(&b, true, g)).as_deref(),
            Some("gravity"),
            "{g:?}"
        );
    }
    // A kinematic ball rides the surface whatever gravity is.
    let k = sea_ball("mode = \"kinematic\"");
    assert_eq!(refused(validate_sea_ball(&k, true, [1.0, 0.0, 0.0])), None);
}

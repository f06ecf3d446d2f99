//! A spectrum sea's bad keys are refused with an error that names the key, the value and what
//! is allowed (issue 19); never a panic, never a silent clamp.

use deforma::scene::Scene;

const BASE: &str = "name = \"t\"\ngravity = [0.0, -981.0, 0.0]\n[sea]\nsize = [1000.0, 1000.0]\nresolution = [16, 16]\n";

fn refused(extra: &str) -> String {
    let text = format!("{BASE}{extra}\n");
    match Scene::from_toml(&text) {
        Ok(_) => panic!("accepted: {extra}"),
        Err(e) => e.to_string(),
    }
}

fn spectrum(extra: &str) -> String {
    refused(&format!("spectrum = \"jonswap\"\n{extra}"))
}

#[test]
fn good_spectrum_seas_are_accepted_at_any_resolution() {
    for kind in ["jonswap", "pierson-moskowitz", "phillips"] {
        Scene::from_toml(&format!("{BASE}spectrum = \"{kind}\"\n")).unwrap();
    }
    // Not a power of two: rustfft takes any size.
    let odd = BASE.replace("[16, 16]", "[30, 17]");
    let s = Scene::from_toml(&format!("{odd}spectrum = \"phillips\"\ndepth = 200.0\n")).unwrap();
    let sim = deforma::sea::SeaSim::new(&s).unwrap();
    assert_eq!((sim.map.nx, sim.map.nz), (31, 18), "the tile closed");
}

#[test]
fn a_bad_spectrum_name_lists_the_three() {
    let e = refused("spectrum = \"bretschneider\"");
    assert!(e.contains("bretschneider"), "{e}");
    for k in ["jonswap", "pierson-moskowitz", "phillips"] {
        assert!(e.contains(k), "{e}");
    }
}

#[test]
fn bad_values_name_their_key() {
    let cases = [
        (
            "wind_speed = -3.0",
            "sea.wind_speed = -3: must be a finite number > 0",
        ),
        (
            "wind_speed = 0.0",
            "sea.wind_speed = 0: must be a finite number > 0",
        ),
        ("wind_speed = nan", "sea.wind_speed = NaN"),
        (
            "wind_direction = [0.0, 0.0]",
            "sea.wind_direction = [0.0, 0.0]: must be a finite, non-zero",
        ),
        ("depth = 0.0", "sea.depth = 0: must be a finite number > 0"),
        (
            "depth = -10.0",
            "sea.depth = -10: must be a finite number > 0",
        ),
        (
            "fetch = -1.0",
            "sea.fetch = -1: must be a finite number > 0",
        ),
        (
            "choppiness = -0.5",
            "sea.choppiness = -0.5: must be a finite number >= 0",
        ),
        (
            "spread = 2000.0",
            "sea.spread = 2000: a spectrum sea's spread is the exponent s",
        ),
        ("count = 8", "sea.count = (given): only a preset uses it"),
        ("preset = \"calm\"", "sea.preset = \"calm\": a spectrum sea"),
    ];
    for (extra, want) in cases {
        let e = spectrum(extra);
        assert!(e.starts_with(want), "{extra}: {e}");
    }
}

#[test]
fn keys_that_belong_to_one_spectrum_or_to_none() {
    let e = refused("spectrum = \"phillips\"\nfetch = 1e6");
    assert!(
        e.starts_with("sea.fetch = 1000000: only the jonswap spectrum has a fetch"),
        "{e}"
    );
    let e = refused("wind_speed = 500.0");
    assert!(
        e.starts_with("sea.wind_speed = (given): only a spectrum sea uses it"),
        "{e}"
    );
    let e = refused(
        "spectrum = \"jonswap\"\n[[sea.waves]]\nkind = \"directional\"\namplitude = 1.0\nwavelength = 100.0\nspeed = 10.0\ndirection = [1.0, 0.0]",
    );
    assert!(
        e.starts_with("sea.waves = (1 given): a spectrum sea"),
        "{e}"
    );
}

#[test]
fn a_spectrum_sea_needs_gravity_down() {
    let text = format!(
        "{}spectrum = \"jonswap\"\n",
        BASE.replace("[0.0, -981.0, 0.0]", "[0.0, 0.0, 0.0]")
    );
    let e = Scene::from_toml(&text).unwrap_err().to_string();
    assert!(
        e.starts_with("gravity = [0.0, 0.0, 0.0]: a spectrum sea needs gravity pointing down -y"),
        "{e}"
    );
}

//! Every built-in sea scene builds, does not loop, and its ball starts and stays on the surface.

use deforma::scene::{Scene, SceneKind};
use deforma::sea::SeaSim;

#[test]
fn built_in_sea_scenes_build_and_step() {
    for name in Scene::builtin_names() {
        let scene = Scene::builtin(name).unwrap();
        if scene.kind() != SceneKind::Sea {
            continue;
        }
        let mut sim = SeaSim::new(&scene).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            !sim.waves.is_empty() || sim.spectrum.is_some(),
            "{name} has waves"
        );
        // Gerstner seas must not loop: Σ Q A W < 1.
        assert!(deforma::waves::steepness_sum(&sim.waves) < 1.0, "{name}");
        sim.run(20).unwrap();
        let b = sim.ball.expect("every built-in sea has a ball");
        if b.mode == deforma::scene::BallMode::Buoyant {
            // A buoyant ball (the spectrum seas') bobs about its draft; its physics is tested in
            // buoyant_ball_settles.rs and spectrum_sea.rs.
            assert!(sim.height_max > sim.height_min, "{name}");
            continue;
        }
        // The kinematic ball rides its surface particle; the gap comes from the height query's
        // tolerance (1e-11 of the scale, ~1e-8 units) times the slope over 1 − K (see
        // kinematic_ball_on_surface.rs): well below 1e-5.
        let gap = sim.surface_gap(&b, sim.time);
        assert!(gap < 1e-5, "{name}: gap {gap}");
        assert!(
            sim.max_surface_gap < 1e-5,
            "{name}: max gap {}",
            sim.max_surface_gap
        );
        assert!(sim.height_max > sim.height_min, "{name}");
    }
}

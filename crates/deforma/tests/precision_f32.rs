//! `sim.precision = "f32"` (issue 18): the report's runs give the report's behaviour in f32
//! (outcome, springs torn, rest time; the deflection to a few parts in a million, the drift
//! measured on every layout), the state holds f32 values, and what f32 cannot do is refused
//! naming the key.

mod common;
use common::{run_seed, seed_with};
use deforma::goal::GoalSim;
use deforma::scene::{ContactConfig, ContactMode, Integrator, Layout, Precision, Scene};

#[test]
fn the_reports_runs_behave_alike_in_f32() {
    for layout in Layout::ALL.map(Layout::name) {
        let l = format!("net.layout={layout}");
        let a = run_seed(&[&l]);
        let b = run_seed(&[&l, "sim.precision=f32"]);
        assert_eq!(a.ball.outcome, b.ball.outcome, "{layout}");
        assert_eq!(a.net.broken, b.net.broken, "{layout}");
        assert_eq!(a.net.rest_time, b.net.rest_time, "{layout}");
        assert_eq!(
            a.ball.first_contact_time, b.ball.first_contact_time,
            "{layout}"
        );
        // Measured: at most 2.5e-6 of the deflection (shear) over the seven layouts; f32's
        // roundoff is 6e-8 a step, over 3000 steps of a net the ball tears.
        let rel = (a.net.max_deflection - b.net.max_deflection).abs() / a.net.max_deflection;
        assert!(rel < 2e-5, "{layout}: {rel:e}");
        // But not the same bits: the f32 sweep ran.
        assert_ne!(a.ball.position, b.ball.position, "{layout}");
    }
}

#[test]
fn the_state_holds_f32_values_and_the_ball_f64() {
    let mut sim = GoalSim::new(&seed_with(&["sim.precision=f32"])).unwrap();
    assert_eq!(sim.precision(), Precision::F32);
    for _ in 0..400 {
        sim.step().unwrap();
    }
    let n = sim.net().len();
    let s = sim.state();
    let mut moving = 0;
    for a in 0..3 {
        for p in 0..n {
            for x in [s.x[a][p], s.v[a][p]] {
                assert_eq!(f64::from(x as f32), x, "particle {p} axis {a}");
            }
            moving += usize::from(s.v[a][p] != 0.0);
        }
    }
    assert!(moving > n, "the net moves: {moving}");
    // The ball is stepped in f64 from the summed contact force.
    assert!((0..3).any(|a| f64::from(s.x[a][n] as f32) != s.x[a][n]));
}

#[test]
fn an_edit_of_the_state_between_steps_is_stepped() {
    // The f32 sweep starts each sub-step from the f64 state, so an edit (the Python package's
    // set_state, a pin) is what it steps: the edit moves the particle as much as in f64.
    let moved = |precision: &str| {
        let scene = seed_with(&[precision]);
        let (mut a, mut b) = (GoalSim::new(&scene).unwrap(), GoalSim::new(&scene).unwrap());
        for _ in 0..50 {
            a.step().unwrap();
            b.step().unwrap();
        }
        b.edit_state(|s| s.v[2][210] += 30.0);
        a.step().unwrap();
        b.step().unwrap();
        b.state().x[2][210] - a.state().x[2][210]
    };
    let (d64, d32) = (moved("sim.precision=f64"), moved("sim.precision=f32"));
    // dt · 30 less what the springs' damping takes back within the step.
    assert!(d64 > 0.01 && d64 < 0.03, "{d64}");
    assert!((d32 - d64).abs() < 1e-5, "{d32} against {d64}");
    // A pin (velocity and inverse mass to 0) holds in f32, and an unpin lets go again.
    let mut sim = GoalSim::new(&seed_with(&["sim.precision=f32"])).unwrap();
    for _ in 0..350 {
        sim.step().unwrap();
    }
    let p = 10 * 20 + 10;
    assert!(sim.state().v[2][p].abs() > 1.0, "the middle moves");
    sim.pin([10, 10]).unwrap();
    let at = sim.state().x.get(p);
    for _ in 0..20 {
        sim.step().unwrap();
        assert_eq!(sim.state().x.get(p), at);
    }
    sim.unpin([10, 10]).unwrap();
    sim.step().unwrap();
    assert_ne!(sim.state().x.get(p), at);
}

#[test]
fn what_f32_cannot_do_is_refused_naming_the_key() {
    let text = Scene::builtin_text("goal").unwrap();
    for (set, names) in [
        ("sim.integrator=rk4", "rk4"),
        ("sim.integrator=implicit-euler", "implicit-euler"),
        ("contact.mode=swept", "swept"),
    ] {
        let o = vec!["sim.precision=f32".to_string(), set.to_string()];
        let e = Scene::from_toml_with(text, &o).unwrap_err().to_string();
        assert!(e.contains("sim.precision") && e.contains(names), "{e}");
    }
    let sea = Scene::builtin_text("ocean").unwrap();
    let e = Scene::from_toml_with(sea, &["sim.precision=f32".to_string()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("sim.precision") && e.contains("goal net"), "{e}");
    let e = Scene::from_toml_with(text, &["sim.precision=f16".to_string()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("sim.precision") && e.contains("f32"), "{e}");
    // And live: the setters refuse too, and leave the simulator as it was.
    let mut sim = GoalSim::new(&seed_with(&["sim.precision=f32"])).unwrap();
    let e = sim.set_integrator(Integrator::Rk4).unwrap_err().to_string();
    assert!(e.contains("sim.precision"), "{e}");
    assert_eq!(sim.integrator(), Integrator::SymplecticEuler);
    let swept = ContactConfig {
        mode: ContactMode::Swept,
        ..ContactConfig::default()
    };
    let e = sim.set_contact(&swept).unwrap_err().to_string();
    assert!(e.contains("contact.mode") && e.contains("f32"), "{e}");
    // f64 keeps every integrator.
    let mut sim = GoalSim::new(&seed_with(&[])).unwrap();
    assert_eq!(sim.precision(), Precision::F64);
    sim.set_integrator(Integrator::Rk4).unwrap();
}

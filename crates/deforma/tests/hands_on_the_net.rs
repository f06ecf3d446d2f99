//! Hands on the net (grab, cut, pin), as the viewer's tools and a scene's `[[events]]` do it.

use deforma::events::{Cut, Event, GrabAt, Hold};
use deforma::scene::Scene;
use deforma::GoalSim;

fn goal(sets: &[&str]) -> GoalSim {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let scene = Scene::from_toml_with(Scene::builtin_text("goal").unwrap(), &sets).unwrap();
    GoalSim::new(&scene).unwrap()
}

/// Steps until node `p` is within 1 % of `d0` from `target`, returning the time it took.
fn settle(sim: &mut GoalSim, p: usize, target: [f64; 3], d0: f64) -> f64 {
    let mut max_acc = 0.0f64;
    let mut v_prev = sim.state().velocity(p);
    for _ in 0..5000 {
        sim.step().unwrap();
        let x = sim.state().position(p);
        assert!(x.iter().all(|c| c.is_finite()));
        let v = sim.state().velocity(p);
        let a =
            ((v[0] - v_prev[0]).powi(2) + (v[1] - v_prev[1]).powi(2) + (v[2] - v_prev[2]).powi(2))
                .sqrt()
                / sim.dt();
        max_acc = max_acc.max(a);
        v_prev = v;
        let d =
            ((x[0] - target[0]).powi(2) + (x[1] - target[1]).powi(2) + (x[2] - target[2]).powi(2))
                .sqrt();
        if d < 0.01 * d0 {
            return sim.time();
        }
    }
    panic!("node {p} never came within 1 % of its target (max acceleration {max_acc:e})");
}

#[test]
fn a_grab_brings_a_light_and_a_heavy_net_to_the_target_in_the_same_time() {
    // A soft net (k = 0.01, so the springs barely resist) and a ball far away; grab the middle
    // node and pull it 100 units out of the plane.
    let mut times = Vec::new();
    for mass in ["0.1", "1.0"] {
        let mut s = goal(&[
            &format!("net.node_mass={mass}"),
            "net.stiffness=0.01",
            "net.damping=0.01",
            "ball.distance=1e6",
        ]);
        let p = 10 * 20 + 10;
        let start = s.state().position(p);
        let target = [start[0], start[1], 100.0];
        s.grab(vec![(p, 1.0)], target).unwrap();
        times.push(settle(&mut s, p, target, 100.0));
    }
    // The grab's stiffness and damping scale with the grabbed mass: the same motion, up to the
    // springs' pull on the grabbed node (relative to the grab, 10× stronger on the light net):
    // a few steps of difference at most. A grab of fixed stiffness would take √10 times longer
    // on the heavy net.
    assert!((times[0] - times[1]).abs() <= 0.005 + 1e-9, "{times:?}");
}

#[test]
fn the_grab_s_acceleration_cap_holds_however_far_the_target() {
    let mut s = goal(&[
        "net.stiffness=1",
        "ball.distance=1e6",
        "net.break_force=inf",
    ]);
    let p = 10 * 20 + 10;
    s.grab(vec![(p, 1.0)], [0.0, 0.0, 1e9]).unwrap();
    let cap = 2e5;
    let mut v_prev = s.state().velocity(p)[2];
    for _ in 0..200 {
        s.step().unwrap();
        let v = s.state().velocity(p)[2];
        // The net's springs add their own pull (k = 1: small next to the cap).
        assert!(
            ((v - v_prev) / s.dt()).abs() <= cap * (1.0 + 1e-6) + 1e4,
            "{v} {v_prev}"
        );
        v_prev = v;
    }
}

#[test]
fn a_cut_across_a_hanging_net_between_two_rows_drops_its_lower_half() {
    for (from, to) in [
        ([-1000.0, 5.0, 0.0], [1000.0, 5.0, 0.0]),
        ([1000.0, 5.0, 0.0], [-1000.0, 5.0, 0.0]),
    ] {
        // 20 × 20 structural net hung by its top row, rows at y = −190, −170, …, 190: y = 5
        // lies between rows j = 9 (y = −10) and j = 10 (y = 10).
        // Unbreakable, so the hung half does not tear under its own weight.
        let mut s = goal(&[
            "net.pinned=top",
            "gravity=[0,-981,0]",
            "ball.distance=1e6",
            "net.break_force=inf",
        ]);
        let cut = s.cut_along(from, to).unwrap();
        assert_eq!(cut, 20, "the 20 vertical springs between rows 9 and 10");
        assert_eq!(s.cuts(), 20);
        assert_eq!(s.net().detached(), 200, "the lower half");
        let com = |s: &GoalSim| (0..200).map(|p| s.state().x[1][p]).sum::<f64>() / 200.0;
        let y0 = com(&s);
        let summary = s.run(300).unwrap();
        assert_eq!(summary.net.springs_cut, 20);
        assert_eq!(summary.net.detached, 200);
        // It falls away freely: its own springs cannot move its centre of mass, which drops
        // by ½ g t² (symplectic Euler: ½ g t² (1 + 1/n) after n steps).
        let (g, t, n) = (981.0, 0.3, 300.0);
        let drop = y0 - com(&s);
        let expect = 0.5 * g * t * t * (1.0 + 1.0 / n);
        assert!(
            (drop - expect).abs() < 1e-9 * expect,
            "fell {drop}, free fall {expect}"
        );
    }
}

#[test]
fn a_pinned_particle_does_not_move_a_bit() {
    let mut s = goal(&[
        "gravity=[0,-981,0]",
        "net.pinned=none",
        "net.layout=structural-shear",
    ]);
    let p = 7 * 20 + 3;
    assert!(s.pin([3, 7]).unwrap());
    let x0 = s.state().position(p).map(f64::to_bits);
    for _ in 0..1500 {
        s.step().unwrap();
        assert_eq!(s.state().position(p).map(f64::to_bits), x0);
    }
    assert!(s.unpin([3, 7]).unwrap());
    for _ in 0..10 {
        s.step().unwrap();
    }
    assert_ne!(
        s.state().position(p).map(f64::to_bits),
        x0,
        "free again, it falls"
    );
}

#[test]
fn scene_events_do_what_the_calls_do() {
    // A cut at 0.2 s and a grab from 0.1 s to 0.4 s, from a scene file and by hand.
    let text = format!(
        "{}\n[[events]]\nat = 0.2\ncut = {{ from = [-1000.0, 5.0, 0.0], to = [1000.0, 5.0, 0.0] }}\n\
         [[events]]\nat = 0.1\ngrab = {{ node = [4, 3], to = [0.0, 0.0, 80.0] }}\n\
         [[events]]\nat = 0.4\nrelease = {{ node = [4, 3] }}\n",
        Scene::builtin_text("goal").unwrap()
    );
    let scene = Scene::from_toml(&text).unwrap();
    assert_eq!(scene.events.len(), 3);
    // It reads back from its own TOML.
    assert_eq!(Scene::from_toml(&scene.to_toml_string()).unwrap(), scene);
    let mut by_scene = GoalSim::new(&scene).unwrap();
    let plain = Scene::builtin("goal").unwrap();
    let mut by_hand = GoalSim::new(&plain).unwrap();
    for k in 0..600u64 {
        if k == 100 {
            by_hand
                .apply(&Event {
                    at: 0.1,
                    grab: Some(GrabAt::of(Hold::Node([4, 3]), [0.0, 0.0, 80.0])),
                    ..Event::default()
                })
                .unwrap();
        }
        if k == 200 {
            by_hand
                .cut_along([-1000.0, 5.0, 0.0], [1000.0, 5.0, 0.0])
                .unwrap();
        }
        if k == 400 {
            by_hand.release(3 * 20 + 4);
        }
        by_scene.step().unwrap();
        by_hand.step().unwrap();
    }
    assert_eq!(by_scene.cuts(), by_hand.cuts());
    assert!(by_scene.cuts() > 0);
    let bits = |s: &GoalSim| -> Vec<u64> {
        s.state()
            .x
            .iter()
            .flat_map(|a| a.iter().map(|x| x.to_bits()))
            .collect()
    };
    assert_eq!(bits(&by_scene), bits(&by_hand), "the same run, bit for bit");
    let _ = Cut {
        from: [0.0; 3],
        to: [0.0; 3],
    };
}

#[test]
fn bad_events_are_refused_naming_the_event_and_field() {
    let base = Scene::builtin_text("goal").unwrap();
    for (event, key) in [
        ("at = 9.0\npin = [1, 1]", "events.0.at"),
        ("at = 0.5\npin = [1, 1]\nunpin = [2, 2]", "events.0"),
        (
            "at = 0.5\ngrab = { node = [20, 1], to = [0.0, 0.0, 0.0] }",
            "events.0.grab.node",
        ),
        (
            "at = 0.5\ncut = { from = [0.0, 0.0, 0.0], to = [nan, 0.0, 0.0] }",
            "events.0.cut.to",
        ),
    ] {
        let text = format!("{base}\n[[events]]\n{event}\n");
        let e = Scene::from_toml(&text).unwrap_err().to_string();
        assert!(e.starts_with(key), "{event}: {e}");
    }
    let text = format!("{base}\n[[events]]\nat = 0.5\nshake = [1, 1]\n");
    let e = Scene::from_toml(&text).unwrap_err().to_string();
    assert!(e.contains("shake"), "{e}");
    // --set cannot add events.
    let e = Scene::from_toml_with(base, &["events.0.at=1".to_string()])
        .unwrap_err()
        .to_string();
    assert!(e.contains("--set cannot add them"), "{e}");
}

#[test]
fn a_hand_can_hold_the_ball_on_every_integrator_path() {
    // The ball, shot at 500 units/s, grabbed at its start and held there: on every path it
    // ends where the hand holds it (within 1 % of its 500 units/s · 0.05 s head start),
    // not at the net.
    for path in [
        "explicit-euler",
        "symplectic-euler",
        "rk4",
        "implicit-euler",
    ] {
        let mut s = goal(&[&format!("sim.integrator={path}")]);
        let b = s.ball_index();
        let start = s.ball_position();
        s.grab(vec![(b, 1.0)], start).unwrap();
        for _ in 0..600 {
            s.step().unwrap();
        }
        let z = s.ball_position()[2];
        assert!(
            (z - start[2]).abs() < 1.0,
            "{path}: the held ball is at z = {z}"
        );
        assert!(
            s.ball_velocity()[2].abs() < 5.0,
            "{path}: {}",
            s.ball_velocity()[2]
        );
        // Let go, 200 units from the net (out of the contact springs' reach): nothing acts
        // on it, so its velocity stays as it was, bit for bit.
        assert!(s.release(b));
        let v = s.ball_velocity().map(f64::to_bits);
        for _ in 0..10 {
            s.step().unwrap();
        }
        assert_eq!(s.ball_velocity().map(f64::to_bits), v, "{path}");
    }
}

#[test]
fn a_grabbed_ball_follows_the_critically_damped_pull() {
    // The ball alone (far from the net, no gravity, at rest), held 100 units below a target:
    // the grab is a spring of ω = 40 rad/s, critically damped, on the ball's mass, so its
    // offset is u(t) = u0 (1 + ω t) e^(−ω t). dt = 0.1 ms: ω dt = 0.004, and symplectic Euler's
    // error is of order ω dt u0 = 0.4 units; the tolerance is 2.5 times that.
    let mut s = goal(&[
        "ball.distance=1e4",
        "ball.velocity=[0,0,0]",
        "sim.dt=0.0001",
    ]);
    let b = s.ball_index();
    let start = s.ball_position();
    let target = [start[0], start[1] + 100.0, start[2]];
    let parts = s.held("grab", Hold::Ball).unwrap();
    assert_eq!(parts, vec![(b, 1.0)]);
    s.grab(parts, target).unwrap();
    let omega = 40.0f64;
    for (steps, t) in [(500u64, 0.05), (1000, 0.1), (2000, 0.2)] {
        while s.steps() < steps {
            s.step().unwrap();
        }
        let want = -100.0 * (1.0 + omega * t) * (-omega * t).exp();
        let got = s.ball_position()[1] - target[1];
        assert!(
            (got - want).abs() < 1.0,
            "t = {t}: offset {got:.3}, the critically damped spring's {want:.3}"
        );
        assert!(s.ball_position()[0] == start[0] && s.ball_position()[2] == start[2]);
    }
    // Let go: the ball keeps the velocity it has (no force on it any more).
    assert!(s.release(b));
    let v = s.ball_velocity();
    for _ in 0..100 {
        s.step().unwrap();
    }
    assert_eq!(s.ball_velocity(), v, "a released ball coasts");
}

#[test]
fn a_point_grab_pulls_the_weighted_point_to_its_target() {
    // A soft net, a point of the triangle (10, 10), (11, 10), (11, 11) at weights 0.2, 0.3,
    // 0.5, pulled 100 units out of the plane: the weighted point reaches the target, and each
    // corner moves out of the plane by a share that grows with its weight.
    let mut s = goal(&[
        "net.stiffness=0.01",
        "net.damping=0.01",
        "ball.distance=1e6",
    ]);
    let nodes = [[10, 10], [11, 10], [11, 11]];
    let weights = [0.2, 0.3, 0.5];
    let parts = s.held("grab", Hold::Point { nodes, weights }).unwrap();
    let ps: Vec<usize> = parts.iter().map(|p| p.0).collect();
    assert_eq!(ps, vec![210, 211, 231]);
    let point = |s: &GoalSim| {
        let mut g = [0.0; 3];
        for &(p, w) in &parts {
            let x = s.state().position(p);
            for a in 0..3 {
                g[a] += w * x[a];
            }
        }
        g
    };
    let g0 = point(&s);
    let target = [g0[0], g0[1], 100.0];
    s.grab(parts.clone(), target).unwrap();
    let mut reached = false;
    for _ in 0..3000 {
        s.step().unwrap();
        let g = point(&s);
        let d =
            ((g[0] - target[0]).powi(2) + (g[1] - target[1]).powi(2) + (g[2] - target[2]).powi(2))
                .sqrt();
        if d < 1.0 {
            reached = true;
            break;
        }
    }
    assert!(reached, "the weighted point comes within 1 % of its target");
    let z: Vec<f64> = ps.iter().map(|&p| s.state().position(p)[2]).collect();
    assert!(
        z[0] < z[1] && z[1] < z[2],
        "out of the plane by weight: {z:?}"
    );
}

#[test]
fn point_and_ball_grabs_as_events_are_the_calls() {
    // The same grabs written as events and made by calls give the same run, bit for bit.
    let text = format!(
        "{}\n[[events]]\nat = 0.1\ngrab = {{ nodes = [[4, 3], [5, 3], [5, 4]], weights = [0.25, 0.25, 0.5], to = [0.0, 0.0, 60.0] }}\n\
         [[events]]\nat = 0.05\ngrab = {{ ball = true, to = [0.0, 100.0, 150.0] }}\n\
         [[events]]\nat = 0.3\nrelease = {{ node = [5, 3] }}\n\
         [[events]]\nat = 0.4\nrelease = {{ ball = true }}\n",
        Scene::builtin_text("goal").unwrap()
    );
    let scene = Scene::from_toml(&text).unwrap();
    assert_eq!(scene.events.len(), 4);
    assert_eq!(Scene::from_toml(&scene.to_toml_string()).unwrap(), scene);
    let mut by_scene = GoalSim::new(&scene).unwrap();
    let mut by_hand = GoalSim::new(&Scene::builtin("goal").unwrap()).unwrap();
    let ball = by_hand.ball_index();
    for k in 0..600u64 {
        if k == 50 {
            by_hand
                .grab(vec![(ball, 1.0)], [0.0, 100.0, 150.0])
                .unwrap();
        }
        if k == 100 {
            by_hand
                .grab(vec![(64, 0.25), (65, 0.25), (85, 0.5)], [0.0, 0.0, 60.0])
                .unwrap();
        }
        if k == 300 {
            assert!(by_hand.release(65));
        }
        if k == 400 {
            assert!(by_hand.release(ball));
        }
        by_scene.step().unwrap();
        by_hand.step().unwrap();
        assert_eq!(by_scene.state(), by_hand.state(), "step {k}");
    }
    // The ball was held: it did not fly on at −500 units/s.
    assert!(by_scene.ball_position()[1] > 50.0);
}

#[test]
fn a_node_outside_the_net_is_refused_at_its_edge() {
    // The report's net is 20 × 20: i and j run 0..=19, each checked on its own.
    let mut s = goal(&[]);
    for (node, ok) in [
        ([19, 19], true),
        ([19, 0], true),
        ([20, 0], false),
        ([0, 20], false),
        ([20, 19], false),
        ([19, 20], false),
    ] {
        match s.pin(node) {
            Ok(_) => assert!(ok, "{node:?} taken"),
            Err(e) => {
                assert!(!ok, "{node:?} refused: {e}");
                let e = e.to_string();
                assert!(
                    e.starts_with("pin") && e.contains("i < 20 and j < 20"),
                    "{e}"
                );
            }
        }
    }
}

#[test]
fn a_node_pinned_and_freed_again_moves_as_if_never_pinned() {
    // Pinned and freed at the start (at rest, so the pin's velocity reset changes nothing):
    // its mass is the net's again, the run (through the ball's hit) the same bits as one never
    // touched, on every integrator path.
    for path in [
        "explicit-euler",
        "symplectic-euler",
        "rk4",
        "implicit-euler",
    ] {
        let set = format!("sim.integrator={path}");
        let mut touched = goal(&[&set]);
        let mut plain = goal(&[&set]);
        assert!(touched.pin([10, 10]).unwrap());
        assert!(touched.unpin([10, 10]).unwrap());
        assert!(!touched.unpin([10, 10]).unwrap());
        touched.run(600).unwrap();
        plain.run(600).unwrap();
        assert_eq!(touched.state().x, plain.state().x, "{path}");
        assert_eq!(touched.state().v, plain.state().v, "{path}");
    }
}

#[test]
fn a_grab_refuses_what_it_cannot_hold() {
    let mut s = goal(&[]);
    let n = s.ball_index() + 1;
    let to = [0.0, 0.0, 0.0];
    for (held, ok) in [
        (vec![], false),
        (vec![(n, 1.0)], false),
        (vec![(n - 1, 1.0)], true),
        (vec![(0, f64::NAN)], false),
        (vec![(0, f64::INFINITY)], false),
        (vec![(0, -0.25), (1, 1.25)], false),
        (vec![(0, 0.5), (1, 0.5 + 2e-9)], false),
        (vec![(0, 0.5), (1, 0.5 + 5e-10)], true),
        (vec![(2, 0.5)], false),
        (vec![(3, 1.5)], false),
    ] {
        match s.grab(held.clone(), to) {
            Ok(()) => assert!(ok, "{held:?} taken"),
            Err(e) => {
                assert!(!ok, "{held:?} refused: {e}");
                assert!(e.to_string().starts_with("grab"), "{e}");
            }
        }
    }
}

#[test]
fn a_drag_moves_the_grab_that_holds_the_particle() {
    // Two hands, each holding a node where it is; the second dragged 30 units out of the
    // plane: that node follows, the first stays held, a node no hand holds is not dragged.
    let mut s = goal(&["ball.distance=1e6"]);
    let (p, q) = (45, 250);
    let (xp, xq) = (s.state().position(p), s.state().position(q));
    s.grab(vec![(p, 1.0)], xp).unwrap();
    s.grab(vec![(q, 1.0)], xq).unwrap();
    assert!(!s.move_grab(7, [0.0; 3]).unwrap());
    let to = [xq[0], xq[1], xq[2] + 30.0];
    assert!(s.move_grab(q, to).unwrap());
    settle(&mut s, q, to, 30.0);
    let x = s.state().position(p);
    let d = ((x[0] - xp[0]).powi(2) + (x[1] - xp[1]).powi(2) + (x[2] - xp[2]).powi(2)).sqrt();
    assert!(d < 1.0, "the first hand's node moved {d}");
    assert!(s.release(p));
    assert!(!s.release(p));
    assert!(s.move_grab(q, xq).unwrap());
}

#[test]
fn a_cut_that_crosses_no_spring_changes_nothing() {
    // Mid-run, after the ball's hit, a stroke far from the net: no spring cut, and the
    // divergence watch keeps its reference (its budget is the run's, not re-measured from
    // now: 375 000 then, about 90 000 re-measured at step 600), the state its bits.
    let mut s = goal(&[]);
    let mut plain = goal(&[]);
    s.run(600).unwrap();
    plain.run(600).unwrap();
    let budget = s.energy_budget();
    assert_eq!(
        s.cut_along([5000.0, 5000.0, 0.0], [6000.0, 5000.0, 0.0])
            .unwrap(),
        0
    );
    assert_eq!(s.cuts(), 0);
    assert_eq!(s.energy_budget(), budget);
    s.run(100).unwrap();
    plain.run(100).unwrap();
    assert_eq!(s.state().x, plain.state().x);
    assert_eq!(s.energy_budget(), plain.energy_budget());
    // A stroke that does cut: the watch re-measures its reference from the state now (a
    // second re-measure changes nothing).
    assert!(
        s.cut_along([5.0, -1000.0, 0.0], [5.0, 1000.0, 0.0])
            .unwrap()
            > 0
    );
    let after = s.energy_budget();
    assert_ne!(after, budget);
    s.rebase();
    assert_eq!(s.energy_budget(), after);
}

#[test]
fn a_cut_down_between_two_columns_cuts_each_row_s_spring_there() {
    // x = 5 lies between columns i = 9 (x = −10) and i = 10 (x = 10): the structural net's
    // horizontal spring between them in each of the 20 rows, and no vertical one.
    let mut s = goal(&["ball.distance=1e6"]);
    let cut = s
        .cut_along([5.0, -1000.0, 0.0], [5.0, 1000.0, 0.0])
        .unwrap();
    assert_eq!(cut, 20);
    for j in 0..20 {
        for i in 0..20 {
            // Springs off the grid (the last column's, the top row's) are never alive.
            let h = s.net().families[0].is_alive(i, j);
            let v = s.net().families[1].is_alive(i, j);
            assert_eq!(h, i < 19 && i != 9, "horizontal ({i}, {j})");
            assert_eq!(v, j < 19, "vertical ({i}, {j})");
        }
    }
}

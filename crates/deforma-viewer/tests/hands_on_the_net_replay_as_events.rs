//! The viewer's hands on the net (issue 15), headless: the functions the mouse handler calls
//! ([`Hands::handle_events`] and what it calls), with strokes and clicks in screen pixels
//! through the viewer's default camera, and the scene Save writes of them replayed by the
//! library alone (`GoalSim::new(&saved)`), as `deforma run saved.toml` does.

use deforma::events::Hold;
use deforma::goal::GoalSim;
use deforma::net::Pinned;
use deforma::scene::Scene;
use deforma::Simulation;
use deforma_viewer::app::scene_viewport;
use deforma_viewer::hands::{self, Hands, Tool};
use three_d::{vec3, Camera, Event, Modifiers, MouseButton, PhysicalPoint, Vec3, Viewport};

/// The viewer's camera on `scene` at 1280 × 720 beside a 330-pixel panel (what it opens
/// with, the `c` camera).
fn default_camera(scene: &Scene, sim: &Simulation) -> Camera {
    let (pos, target, far) = deforma_viewer::camera::home(scene, sim);
    let vp = scene_viewport(Viewport::new_at_origo(1280, 720), 330);
    deforma_viewer::camera::camera(vp, pos, target, far)
}

fn goal(sim: &mut Simulation) -> &mut GoalSim {
    match sim {
        Simulation::Goal(g) => g,
        Simulation::Sea(_) => panic!("a goal scene"),
    }
}

fn run(sim: &mut Simulation, steps: usize) {
    for _ in 0..steps {
        sim.step().unwrap();
    }
}

/// Which springs are whole, family by family, node by node.
fn alive(g: &GoalSim) -> Vec<bool> {
    let n = g.net();
    let mut out = Vec::new();
    for f in &n.families {
        for j in 0..n.ny {
            for i in 0..n.nx {
                out.push(f.is_alive(i, j));
            }
        }
    }
    out
}

fn px_of(camera: &Camera, p: Vec3) -> PhysicalPoint {
    camera.pixel_at_position(p)
}

fn node_px(camera: &Camera, g: &GoalSim, [i, j]: [usize; 2]) -> PhysicalPoint {
    let p = j * g.net().nx + i;
    let x = &g.state().x;
    px_of(camera, vec3(x[0][p] as f32, x[1][p] as f32, x[2][p] as f32))
}

/// Saves as the panel does (the TOML text, read back as `deforma run` reads it).
fn saved(scene: &Scene, h: &Hands) -> Scene {
    let text = hands::saved_scene(scene, h).to_toml_string();
    Scene::from_toml(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn press(position: PhysicalPoint, modifiers: Modifiers) -> Event {
    Event::MousePress {
        button: MouseButton::Left,
        position,
        modifiers,
        handled: false,
    }
}

fn motion(button: MouseButton, position: PhysicalPoint) -> Event {
    Event::MouseMotion {
        button: Some(button),
        delta: (5.0, 0.0),
        position,
        modifiers: Modifiers::default(),
        handled: false,
    }
}

fn release(position: PhysicalPoint, modifiers: Modifiers) -> Event {
    Event::MouseRelease {
        button: MouseButton::Left,
        position,
        modifiers,
        handled: false,
    }
}

const SHIFT: Modifiers = Modifiers {
    alt: false,
    ctrl: false,
    shift: true,
    command: false,
};
const CTRL: Modifiers = Modifiers {
    alt: false,
    ctrl: true,
    shift: false,
    command: false,
};

#[test]
fn a_shift_stroke_cuts_the_springs_it_crosses_and_the_saved_events_cut_the_same() {
    let scene = Scene::builtin("goal").unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    let camera = default_camera(&scene, &sim);
    run(&mut sim, 150);
    // A stroke on screen across the whole net, between two rows (the net is 760 × 380 at
    // rest, rows 20 apart at y = 50 and 70 here), from beyond one side to beyond the other.
    let a = px_of(&camera, vec3(-450.0, 60.0, 0.0));
    let b = px_of(&camera, vec3(450.0, 60.0, 0.0));
    let mut h = Hands::default();
    let mut s1 = scene.clone();
    let mut s2 = scene.clone();
    let mut events = [
        press(a, SHIFT),
        motion(MouseButton::Left, b),
        release(b, SHIFT),
    ];
    let before = alive(goal(&mut sim));
    h.handle_events(&mut events, &mut sim, &camera, &mut [&mut s1, &mut s2]);
    let g = goal(&mut sim);
    let cut = g.cuts();
    // A structural 20 × 20 net: the stroke crosses the 20 vertical springs of one row gap.
    assert_eq!(cut, 20, "the stroke cut {cut} springs");
    assert_eq!(g.broken(), 0, "cut springs are counted apart from tears");
    let after_cut = alive(g);
    assert_eq!(
        before
            .iter()
            .zip(&after_cut)
            .filter(|(x, y)| x != y)
            .count(),
        20
    );
    assert_eq!(h.events.len(), 1, "{:?}", h.events);
    let c = h.events[0].cut.expect("a cut event");
    assert!(
        c.from[2] == 0.0 && c.to[2] == 0.0,
        "on the rest plane: {c:?}"
    );
    assert!(
        (c.from[1] - 60.0).abs() < 0.5 && (c.to[1] - 60.0).abs() < 0.5,
        "the stroke's world segment: {c:?}"
    );
    run(&mut sim, 350);
    let viewer = goal(&mut sim);

    // The saved scene, replayed by the library alone, cuts the same springs at the same
    // moment: the same springs are whole at the end, the same cut count, the same state.
    let saved = saved(&scene, &h);
    assert_eq!(saved.events.len(), 1);
    let mut replay = GoalSim::new(&saved).unwrap();
    for _ in 0..500 {
        replay.step().unwrap();
    }
    assert_eq!(replay.cuts(), 20);
    assert_eq!(alive(&replay), alive(viewer));
    assert_eq!(
        replay.state().x,
        viewer.state().x,
        "the replay is the same run"
    );
    // Without the event (the scene as it was) nothing is cut: the events are what replays it.
    let mut plain = GoalSim::new(&scene).unwrap();
    for _ in 0..500 {
        plain.step().unwrap();
    }
    assert_eq!(plain.cuts(), 0);
}

#[test]
fn ctrl_clicks_pin_nodes_into_the_saved_scene_and_they_stay_put_bit_for_bit() {
    let scene = Scene::builtin("goal").unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    let camera = default_camera(&scene, &sim);
    let mut edit = scene.clone();
    let mut running = scene.clone();
    let mut h = Hands::default();
    // Before the first step: a Ctrl click pins a node where the ball will hit, and it is the
    // scene's own pin (`net.pinned`, a list now that the border is not all of it).
    let early = [10usize, 10usize];
    let at = node_px(&camera, goal(&mut sim), early);
    let mut ev = [press(at, CTRL), release(at, CTRL)];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut edit, &mut running]);
    let Pinned::List(list) = &edit.net.as_ref().unwrap().pinned else {
        panic!("{:?}", edit.net.as_ref().unwrap().pinned)
    };
    assert!(list.contains(&early) && list.len() == 76 + 1, "{list:?}");
    assert_eq!(
        running.net, edit.net,
        "the running scene has it too: no reset pending"
    );
    assert!(
        h.events.is_empty(),
        "a pin at the start is the scene's, not an event"
    );
    let p_early = 10 * 20 + 10;
    let rest = |g: &GoalSim, p: usize| [g.state().x[0][p], g.state().x[1][p], g.state().x[2][p]];
    let x_early = rest(goal(&mut sim), p_early);

    // Mid-run, with the pin tool (no modifier): a node off the ball's path is pinned where it
    // is then (an event), and one of the border's is unpinned.
    run(&mut sim, 300);
    h.tool = Tool::Pin;
    let late = [5usize, 13usize];
    let at = node_px(&camera, goal(&mut sim), late);
    let mut ev = [
        press(at, Modifiers::default()),
        release(at, Modifiers::default()),
    ];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut edit, &mut running]);
    let corner = [0usize, 19usize];
    let at = node_px(&camera, goal(&mut sim), corner);
    let mut ev = [press(at, CTRL), release(at, CTRL)];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut edit, &mut running]);
    assert_eq!(h.events.len(), 2, "{:?}", h.events);
    assert_eq!(h.events[0].pin, Some(late));
    assert_eq!(h.events[1].unpin, Some(corner));
    let p_late = 13 * 20 + 5;
    let x_late = rest(goal(&mut sim), p_late);
    let g = goal(&mut sim);
    assert!(g.net().pinned[p_late] && !g.net().pinned[19 * 20]);

    let saved = saved(&edit, &h);
    let mut replay = GoalSim::new(&saved).unwrap();
    for step in 0..800 {
        replay.step().unwrap();
        assert_eq!(rest(&replay, p_early), x_early, "step {step}");
        if step >= 300 {
            assert_eq!(rest(&replay, p_late), x_late, "step {step}");
        }
        if step >= 300 {
            sim.step().unwrap();
        }
    }
    // The viewer's run (to 800 steps) and the replay agree, and the early pin held there too.
    let g = goal(&mut sim);
    assert_eq!(g.steps(), 800);
    assert_eq!(rest(g, p_early), x_early);
    assert_eq!(rest(g, p_late), x_late);
    assert_eq!(g.state().x, replay.state().x);
}

#[test]
fn a_left_drag_on_the_net_pulls_it_and_right_drags_orbit() {
    let scene = Scene::from_toml_with(
        Scene::builtin_text("goal").unwrap(),
        &["ball.velocity=[0,0,0]".to_string()],
    )
    .unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    let camera = default_camera(&scene, &sim);
    let mut s1 = scene.clone();
    let mut h = Hands::default();
    let node = [8usize, 12usize];
    let p = 12 * 20 + 8;
    let at = node_px(&camera, goal(&mut sim), node);
    let to = PhysicalPoint {
        x: at.x + 60.0,
        y: at.y + 80.0,
    };
    let mut ev = [
        press(at, Modifiers::default()),
        motion(MouseButton::Left, to),
    ];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    assert!(
        ev.iter().all(|e| matches!(
            e,
            Event::MousePress { handled: true, .. } | Event::MouseMotion { handled: true, .. }
        )),
        "the hands took the left button: the camera does not orbit"
    );
    assert_eq!(h.holding(), Some(p));
    run(&mut sim, 1000);
    let g = goal(&mut sim);
    let x = &g.state().x;
    let now = px_of(
        &camera,
        vec3(x[0][p] as f32, x[1][p] as f32, x[2][p] as f32),
    );
    // The grab's spring (sized to the node's mass) against the net's springs: the node goes
    // a good part of the way towards the cursor, along the drag.
    let (dx, dy) = (to.x - at.x, to.y - at.y);
    let along = ((now.x - at.x) * dx + (now.y - at.y) * dy) / dx.hypot(dy);
    assert!(
        along > 20.0,
        "the node followed the cursor {along} px: at {now:?}, the cursor at {to:?} (from {at:?})"
    );
    // Release: the grab lets go; recorded as a grab at press (target where the node was),
    // the drag's target, and the release.
    let mut ev = [release(to, Modifiers::default())];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    assert_eq!(h.holding(), None);
    assert!(h.events[0].grab.is_some_and(|g| g.node == Some(node)));
    assert!(h
        .events
        .last()
        .unwrap()
        .release
        .is_some_and(|r| r.node == Some(node)));
    // A right drag is the orbit control's (as its left drag): the hands leave it unhandled.
    let mut ev = [motion(MouseButton::Right, to)];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    assert!(matches!(
        ev[0],
        Event::MouseMotion {
            button: Some(MouseButton::Left),
            handled: false,
            ..
        }
    ));
    // On the net at rest, between two nodes (15 and 25 units from them, beyond the pick radius on screen): the hit
    // triangle's nearest corner is grabbed.
    let between = px_of(&camera, vec3(-85.0, 50.0, 0.0));
    let mut at_rest = Simulation::new(&scene).unwrap();
    let picked = hands::pick(&camera, goal(&mut at_rest), between);
    assert!(
        picked.is_some_and(|q| q == 12 * 20 + 7 || q == 12 * 20 + 8),
        "{picked:?}"
    );
    // A left press off the net grabs nothing (the drag orbits).
    let off = PhysicalPoint { x: 1270.0, y: 5.0 };
    let mut ev = [
        press(off, Modifiers::default()),
        motion(MouseButton::Left, to),
    ];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    assert_eq!(h.holding(), None);
    assert!(matches!(ev[1], Event::MouseMotion { handled: false, .. }));
}

#[test]
fn a_press_on_the_ball_grabs_the_ball_and_between_nodes_the_point_and_both_replay() {
    // The ball at rest 200 units in front of the net: a press on its image grabs it (not the
    // net behind), a drag pulls it, and the saved events replay the run bit for bit.
    let scene = Scene::from_toml_with(
        Scene::builtin_text("goal").unwrap(),
        &["ball.velocity=[0,0,0]".to_string()],
    )
    .unwrap();
    let mut sim = Simulation::new(&scene).unwrap();
    // From the ball's side of the net (the default camera looks from behind the goal, where
    // the net hides the ball: a press there grabs the net, as the next assertion shows).
    let behind = default_camera(&scene, &sim);
    let ball_px = px_of(&behind, vec3(0.0, 0.0, 200.0));
    assert!(matches!(
        hands::pick_hold(&behind, goal(&mut sim), ball_px),
        Some(Hold::Node(_) | Hold::Point { .. })
    ));
    let vp = scene_viewport(Viewport::new_at_origo(1280, 720), 330);
    let camera =
        deforma_viewer::camera::camera(vp, vec3(250.0, 150.0, 1100.0), vec3(0.0, 0.0, 0.0), 2e4);
    let mut s1 = scene.clone();
    let mut h = Hands::default();
    let ball_px = px_of(&camera, vec3(0.0, 0.0, 200.0));
    assert_eq!(
        hands::pick_hold(&camera, goal(&mut sim), ball_px),
        Some(Hold::Ball)
    );
    let to = PhysicalPoint {
        x: ball_px.x,
        y: ball_px.y + 60.0,
    };
    let mut ev = [
        press(ball_px, Modifiers::default()),
        motion(MouseButton::Left, to),
    ];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    let ball = goal(&mut sim).ball_index();
    assert_eq!(h.holding(), Some(ball));
    assert_eq!(h.held(), Some(Hold::Ball));
    run(&mut sim, 300);
    let y = goal(&mut sim).ball_position()[1];
    assert!(y > 20.0, "the ball followed the cursor up: y = {y}");
    let mut ev = [release(to, Modifiers::default())];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    assert!(h.events[0].grab.is_some_and(|g| g.ball));
    assert!(h.events.last().unwrap().release.is_some_and(|r| r.ball));
    run(&mut sim, 100);

    // In the middle of the cell of nodes (3..=4, 4..=5), over 20 pixels from each (beyond the
    // pick radius): the point of the triangle under the cursor, its three corners weighted.
    let between = px_of(&camera, vec3(-240.0, -100.0, 0.0));
    let hold = hands::pick_hold(&camera, goal(&mut sim), between);
    let Some(Hold::Point { nodes, weights }) = hold else {
        panic!("a point of the net: {hold:?}");
    };
    assert!(
        nodes
            .iter()
            .all(|&[i, j]| (3..=4).contains(&i) && (4..=5).contains(&j)),
        "{nodes:?}"
    );
    assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!(weights.iter().all(|&w| w > 0.0), "{weights:?}");
    let to = PhysicalPoint {
        x: between.x,
        y: between.y - 50.0,
    };
    let mut ev = [
        press(between, Modifiers::default()),
        motion(MouseButton::Left, to),
    ];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    assert_eq!(h.held(), hold);
    run(&mut sim, 200);
    let mut ev = [release(to, Modifiers::default())];
    h.handle_events(&mut ev, &mut sim, &camera, &mut [&mut s1]);
    assert!(h
        .events
        .iter()
        .any(|e| e.grab.is_some_and(|g| g.nodes == Some(nodes))));
    run(&mut sim, 100);

    // The saved scene, run headless, is the viewer's run.
    let saved = saved(&scene, &h);
    let mut replay = GoalSim::new(&saved).unwrap();
    let g = goal(&mut sim);
    while replay.steps() < g.steps() {
        replay.step().unwrap();
    }
    assert_eq!(replay.state(), g.state());
}

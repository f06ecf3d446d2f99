//! Issue 20: self-collision by a spatial hash, and wind with drag and lift.

use deforma::collide::{brute_force_pairs, neighbours, SpatialHash};
use deforma::forces::{ForceTerm, Row};
use deforma::goal::GoalSim;
use deforma::scene::Scene;
use deforma::wind::{Wind, WindConfig};
use deforma::Vec3s;

/// A small deterministic generator (xorshift64*), so the random sets are the same every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn zeros(n: usize) -> Vec3s {
    Vec3s::zeros(n)
}

#[test]
fn the_hash_finds_exactly_the_pairs_brute_force_finds() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut hash = SpatialHash::default();
    let mut out = Vec::new();
    let mut total = 0;
    for &n in &[2usize, 3, 17, 100, 500, 1000, 2000] {
        for &(extent, radius) in &[(100.0, 5.0), (10.0, 3.0), (1000.0, 40.0), (50.0, 0.7)] {
            // Points in a box offset to negative coordinates, half of them in a tight cluster
            // (many per cell).
            let x: Vec3s = Vec3s::from_axes(std::array::from_fn(|_| {
                (0..n)
                    .map(|p| {
                        let r = rng.next();
                        if p % 2 == 0 {
                            extent * (r - 0.7)
                        } else {
                            0.05 * extent * r
                        }
                    })
                    .collect()
            }));
            let xs: [&[f64]; 3] = std::array::from_fn(|a| &x[a][..]);
            let nx = 13;
            let skip = |p: usize, q: usize| neighbours(p, q, nx);
            hash.pairs_within(xs, radius, skip, &mut out);
            let want = brute_force_pairs(xs, radius, skip);
            assert_eq!(out, want, "{n} points in {extent}, radius {radius}");
            // And without the neighbour rule.
            hash.pairs_within(xs, radius, |_, _| false, &mut out);
            assert_eq!(out, brute_force_pairs(xs, radius, |_, _| false));
            total += out.len();
        }
    }
    assert!(
        total > 10_000,
        "the sets must have many close pairs ({total})"
    );
}

/// Brute force: the smallest distance between two particles not joined by a spring.
fn closest_non_neighbours(x: &Vec3s, n: usize, nx: usize) -> f64 {
    let mut best = f64::INFINITY;
    for p in 0..n {
        for q in p + 1..n {
            if neighbours(p, q, nx) {
                continue;
            }
            let d2: f64 = (0..3).map(|a| (x[a][q] - x[a][p]).powi(2)).sum();
            best = best.min(d2);
        }
    }
    best.sqrt()
}

fn drape(overrides: &[&str]) -> (Scene, GoalSim) {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scene = Scene::from_toml_with(Scene::builtin_text("drape").unwrap(), &o).unwrap();
    let sim = GoalSim::new(&scene).unwrap();
    (scene, sim)
}

#[test]
fn the_drape_never_ends_a_step_thinner_than_its_thickness() {
    let (scene, mut sim) = drape(&[]);
    let t = scene.net.as_ref().unwrap().thickness;
    let (n, nx) = (sim.net().len(), sim.net().nx);
    let mut hash = SpatialHash::default();
    let mut close = Vec::new();
    let mut contacts = 0;
    let mut min_seen = f64::INFINITY;
    for step in 0..scene.steps() {
        sim.step().unwrap();
        contacts += sim.self_contacts();
        // Every step by the hash (proved equal to brute force above), every 20th (10 ms, three
        // times as often as 30 frames/s) by brute force too.
        let x = &sim.state().x;
        let xs: [&[f64]; 3] = std::array::from_fn(|a| &x[a][..n]);
        hash.pairs_within(xs, 0.99 * t, |p, q| neighbours(p, q, nx), &mut close);
        assert!(
            close.is_empty(),
            "step {step}: {:?} closer than 0.99 t",
            &close[..1]
        );
        if step % 20 == 0 {
            let d = closest_non_neighbours(x, n, nx);
            assert!(d >= 0.99 * t, "step {step}: {d} < 0.99 x {t}");
            min_seen = min_seen.min(d);
        }
    }
    // Not vacuous: the net did fold onto itself (the projection met pairs in contact, and the
    // closest pair came near the thickness).
    assert!(contacts > 100, "{contacts} contacts");
    assert!(min_seen < 1.1 * t, "closest {min_seen}");
    // The ball caught it and it came to rest draped over the ball.
    let b = sim.ball_position();
    assert_eq!(b, [0.0, 0.0, 60.0], "the fixed ball stays put");
}

#[test]
fn without_self_collision_the_drape_passes_through_itself() {
    let (scene, mut sim) = drape(&["net.self_collision=false"]);
    let t = scene.net.as_ref().unwrap().thickness;
    let (n, nx) = (sim.net().len(), sim.net().nx);
    let mut min_seen = f64::INFINITY;
    for step in 0..scene.steps() {
        sim.step().unwrap();
        if step % 20 == 0 {
            min_seen = min_seen.min(closest_non_neighbours(&sim.state().x, n, nx));
        }
    }
    assert!(min_seen < 0.5 * t, "closest {min_seen}");
}

/// A 16 × 12 net, its upper half (rows 6..12) folded over the lower half 8 above it and
/// the two halves thrown at each other at 300 units/s each. Returns, for each step, the closest non-neighbours at its end
/// and the mean height of the folded particles over the ones under them (those at least three
/// rows apart, not joined by a spring), and the thickness. `precision`: `sim.precision`.
fn folded(self_collision: bool, precision: &str) -> (Vec<f64>, Vec<f64>, f64) {
    let text = format!(
        r#"
        gravity = [0.0, 0.0, 0.0]
        [sim]
        dt = 0.0005
        duration = 0.1
        precision = "{precision}"
        [net]
        nodes = [16, 12]
        spacing = [10.0, 10.0]
        stiffness = 400.0
        damping = 0.05
        node_mass = 0.01
        break_force = inf
        layout = "structural-shear-bend"
        pinned = "none"
        self_collision = {self_collision}
        thickness = 4.0
        [ball]
        fixed = true
        velocity = [0.0, 0.0, 0.0]
        distance = 5000.0
        "#
    );
    let scene = Scene::from_toml(&text).unwrap();
    let mut sim = GoalSim::new(&scene).unwrap();
    let (nx, ny) = (16, 12);
    sim.edit_state(|s| {
        for j in ny / 2..ny {
            let mirror = ny - 1 - j;
            for i in 0..nx {
                let (p, m) = (j * nx + i, mirror * nx + i);
                s.x[1][p] = s.x[1][m];
                s.x[2][p] = 8.0;
                s.v[2][p] = -300.0;
                s.v[2][m] = 300.0;
            }
        }
    });
    // The rows far from the fold, which it does not hold.
    let over: Vec<(usize, usize)> = (ny / 2 + 3..ny)
        .flat_map(|j| (0..nx).map(move |i| (j * nx + i, (ny - 1 - j) * nx + i)))
        .collect();
    let (mut closest, mut height) = (Vec::new(), Vec::new());
    for _ in 0..scene.steps() {
        sim.step().unwrap();
        let z = &sim.state().x[2];
        closest.push(closest_non_neighbours(&sim.state().x, nx * ny, nx));
        height.push(over.iter().map(|&(p, m)| z[p] - z[m]).sum::<f64>() / over.len() as f64);
    }
    (closest, height, scene.net.unwrap().thickness)
}

#[test]
fn a_folded_net_stays_apart_with_self_collision_and_passes_through_without() {
    // In f32 too (`sim.precision`): the projection moves the f64 state, which the f32 sweep
    // must take afresh.
    for precision in ["f64", "f32"] {
        let (closest, height, t) = folded(true, precision);
        for (s, d) in closest.iter().enumerate() {
            assert!(*d >= 0.99 * t, "{precision} step {s}: {d} < 0.99 x {t}");
        }
        assert!(closest.iter().any(|&d| d < 1.01 * t), "the layers met");
        assert!(
            height.iter().all(|&h| h > 0.99 * t),
            "{precision}: the folded half stays on top"
        );
    }
    let (closest, height, t) = folded(false, "f64");
    assert!(closest.iter().any(|&d| d < 0.99 * t));
    let lowest = height.iter().fold(f64::INFINITY, |a, &b| a.min(b));
    assert!(lowest < -t, "the folded half went through: lowest {lowest}");
}

fn wind(velocity: [f64; 3], drag: f64, lift: f64) -> Wind {
    let cfg = WindConfig {
        velocity,
        drag,
        lift,
        air_density: 1.2e-6,
        ..WindConfig::default()
    };
    Wind::new(&cfg, 2, 2, [30.0, 20.0])
}

/// A 2 × 2 net (one cell, two triangles), flat in z = 0, at velocity `v`; the total force on
/// its four particles through add_forces, and the same through prepare + add_row.
fn plate_force(w: &mut Wind, v: [f64; 3], tilt: f64) -> [f64; 3] {
    let x: Vec3s = Vec3s::from_axes([
        vec![0.0, 30.0, 0.0, 30.0],
        vec![0.0, 0.0, 20.0 * tilt.cos(), 20.0 * tilt.cos()],
        vec![0.0, 0.0, 20.0 * tilt.sin(), 20.0 * tilt.sin()],
    ]);
    let vel: Vec3s = Vec3s::from_axes(std::array::from_fn(|a| vec![v[a]; 4]));
    let mut f = zeros(4);
    assert_eq!(w.add_forces(&x, &vel, 4, &mut f), 0);
    w.prepare(&x, &vel);
    let (mut ax, mut ay, mut az, mut ball) = ([0.0; 4], [0.0; 4], [0.0; 4], [0.0; 3]);
    let row = Row {
        p0: 0,
        x: std::array::from_fn(|a| &x[a][..]),
        v: std::array::from_fn(|a| &vel[a][..]),
        ball: [1e9; 3],
    };
    w.add_row(&row, [&mut ax, &mut ay, &mut az], &mut ball);
    assert_eq!(
        (ax.to_vec(), ay.to_vec(), az.to_vec()),
        (f[0].to_vec(), f[1].to_vec(), f[2].to_vec())
    );
    assert_eq!(ball, [0.0; 3]);
    std::array::from_fn(|a| f[a].iter().sum())
}

#[test]
fn no_relative_velocity_no_wind_force() {
    let air = [120.0, -30.0, 400.0];
    let mut w = wind(air, 1.2, 0.8);
    // The net moving with the air, flat or tilted: nothing on any particle.
    for tilt in [0.0, 0.4, 1.2] {
        assert_eq!(plate_force(&mut w, air, tilt), [0.0; 3]);
    }
    // Still air on a still net.
    let mut w = wind([0.0; 3], 1.2, 0.8);
    assert_eq!(plate_force(&mut w, [0.0; 3], 0.3), [0.0; 3]);
}

#[test]
fn a_flat_plate_facing_the_wind_feels_half_rho_cd_a_v_squared() {
    let (rho, cd, area, speed) = (1.2e-6, 1.2, 30.0 * 20.0, 700.0);
    let want = 0.5 * rho * cd * area * speed * speed;
    for lift in [0.0, 0.9] {
        // Facing it from either side, and the net moving instead of the air: the same force.
        for (air, v, sign) in [
            ([0.0, 0.0, speed], [0.0; 3], 1.0),
            ([0.0, 0.0, -speed], [0.0; 3], -1.0),
            ([0.0; 3], [0.0, 0.0, -speed], 1.0),
        ] {
            let mut w = wind(air, cd, lift);
            let f = plate_force(&mut w, v, 0.0);
            assert!(
                (f[2] - sign * want).abs() <= 1e-12 * want,
                "{f:?} vs {want}"
            );
            assert!(f[0].abs() <= 1e-12 * want && f[1].abs() <= 1e-12 * want);
        }
    }
    // Edge on: nothing.
    let mut w = wind([speed, 0.0, 0.0], cd, 0.9);
    assert_eq!(plate_force(&mut w, [0.0; 3], 0.0), [0.0; 3]);
    // At 45° the drag is along the normal, cos 45° of the facing force, and the lift across
    // the flow, C_L ½ ρ A |v|² cos 45° sin 45°.
    let mut w = wind([0.0, 0.0, speed], cd, 0.9);
    let tilt = std::f64::consts::FRAC_PI_4;
    let f = plate_force(&mut w, [0.0; 3], tilt);
    let n = [0.0, -tilt.sin(), tilt.cos()];
    let drag = 0.5 * rho * cd * area * speed * speed * tilt.cos();
    let lift = 0.5 * rho * 0.9 * area * speed * speed * 0.5;
    // Lift: c n̂ − c² ŵ with c = cos 45°: along (0, −½, 0).
    let expect = [0.0, drag * n[1] - lift, drag * n[2]];
    for a in 0..3 {
        assert!(
            (f[a] - expect[a]).abs() <= 1e-9 * want,
            "{f:?} vs {expect:?}"
        );
    }
}

/// The angle from the vertical of the top segment of the middle column of a pinned-top net in
/// a steady horizontal wind, after it has settled, and the angle the balance predicts.
fn settled_angle(integrator: &str) -> (f64, f64) {
    let (nx, ny, s, m, g, w, rho, cd) = (11, 21, 20.0, 0.1, 981.0, 500.0, 1.2e-6, 1.0);
    let text = format!(
        r#"
        gravity = [0.0, -{g}, 0.0]
        [sim]
        dt = 0.001
        duration = 8.0
        integrator = "{integrator}"
        [net]
        nodes = [{nx}, {ny}]
        spacing = [{s}, {s}]
        stiffness = 20000.0
        damping = 2.0
        node_mass = {m}
        break_force = inf
        layout = "structural"
        pinned = "top"
        [ball]
        fixed = true
        velocity = [0.0, 0.0, 0.0]
        distance = 5000.0
        [wind]
        velocity = [0.0, 0.0, {w}]
        drag = {cd}
        lift = 0.0
        air_density = {rho}
        "#
    );
    let scene = Scene::from_toml(&text).unwrap();
    let mut sim = GoalSim::new(&scene).unwrap();
    let i = nx / 2;
    let (top, below) = ((ny - 1) * nx + i, (ny - 2) * nx + i);
    let angle = |sim: &GoalSim| {
        let x = &sim.state().x;
        (x[2][below] - x[2][top]).atan2(x[1][top] - x[1][below])
    };
    // Settle for 4 s, then average over 4 s more (a slow swing left over averages out).
    sim.run(4000).unwrap();
    let mut sum = 0.0;
    for _ in 0..400 {
        sim.run(10).unwrap();
        sum += angle(&sim);
    }
    let angle = sum / 400.0;
    // Along a straight net at angle θ the drag on a face is ½ ρ C_D A w² cos θ along its
    // normal, and the top segment lines up with the sum of the forces on everything below it:
    // tan θ = ½ ρ C_D A w² / (M g), both over the free particles. Their share of the area is
    // (nx − 1) s² (N − ½) with N = ny − 1 free rows (the top row of cells gives half its
    // triangles' corners to the pinned row), their mass nx N m. (The columns move as one: the
    // springs across them resist any difference in their swing, so the edge columns, with
    // half the area of the others, do not hang apart.)
    let nf = (ny - 1) as f64;
    let area = (nx - 1) as f64 * s * s * (nf - 0.5);
    let predicted = (0.5 * rho * cd * area * w * w / (nx as f64 * nf * m * g)).atan();
    (angle, predicted)
}

#[test]
fn a_pinned_top_net_in_a_steady_wind_settles_at_the_balance_angle() {
    for integrator in ["symplectic-euler", "implicit-euler"] {
        let (angle, predicted) = settled_angle(integrator);
        assert!(
            (angle / predicted - 1.0).abs() < 0.03,
            "{integrator}: {:.3}° vs {:.3}° predicted",
            angle.to_degrees(),
            predicted.to_degrees()
        );
    }
}

/// Runs a built-in scene with overrides for `steps` and returns its state's bits and the
/// energy budget's.
fn scene_bits(name: &str, overrides: &[&str], steps: u64) -> Vec<u64> {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let scene = Scene::from_toml_with(Scene::builtin_text(name).unwrap(), &o).unwrap();
    let mut sim = GoalSim::new(&scene).unwrap();
    let mut out = Vec::new();
    for _ in 0..steps {
        sim.step().unwrap();
        out.push(sim.energy_budget().to_bits());
    }
    let s = sim.state();
    out.extend(
        s.x[0]
            .iter()
            .chain(&s.x[1])
            .chain(&s.x[2])
            .map(|v| v.to_bits()),
    );
    out.extend(
        s.v[0]
            .iter()
            .chain(&s.v[1])
            .chain(&s.v[2])
            .map(|v| v.to_bits()),
    );
    out
}

#[test]
fn flag_and_drape_are_bit_identical_at_any_thread_count() {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    // The scenes as they are, and nets above the parallel threshold (8192 particles), so the
    // fused sweep runs in bands around the terms' prepared forces.
    let big_drape = [
        "net.nodes=[121,121]",
        "net.spacing=[2,2]",
        "net.thickness=1",
    ];
    let big_flag = ["net.nodes=[150,100]", "net.spacing=[2,2]"];
    let cases: [(&str, &[&str], u64); 4] = [
        ("flag", &[], 600),
        ("drape", &[], 600),
        ("flag", &big_flag, 60),
        ("drape", &big_drape, 60),
    ];
    for (name, o, steps) in cases {
        let a = pool(1).install(|| scene_bits(name, o, steps));
        let b = pool(4).install(|| scene_bits(name, o, steps));
        assert!(
            a == b,
            "{name} {o:?}: results differ between 1 and 4 threads"
        );
        assert_eq!(a, scene_bits(name, o, steps), "{name} {o:?}: twice");
    }
}

#[test]
fn the_watch_lets_a_windy_flag_flap_and_still_catches_a_blow_up() {
    for integrator in ["symplectic-euler", "rk4", "implicit-euler"] {
        let o = vec![format!("sim.integrator={integrator}")];
        let scene = Scene::from_toml_with(Scene::builtin_text("flag").unwrap(), &o).unwrap();
        let mut sim = GoalSim::new(&scene).unwrap();
        let sum = sim.run(scene.steps());
        assert!(sum.is_ok(), "{integrator}: {:?}", sum.err());
        // It does flap: it ends moving, with its energy from the wind.
        assert!(
            sim.energy_budget() > 100.0,
            "{integrator}: {}",
            sim.energy_budget()
        );
    }
    // Far above the stability limit, the same flag is stopped with an error.
    let o = vec!["sim.dt=0.004".to_string(), "sim.substeps=1".to_string()];
    let scene = Scene::from_toml_with(Scene::builtin_text("flag").unwrap(), &o).unwrap();
    let mut sim = GoalSim::new(&scene).unwrap();
    let err = sim.run(scene.steps()).unwrap_err().to_string();
    assert!(err.contains("step"), "{err}");
}

#[test]
fn bad_wind_and_thickness_values_are_refused_by_name() {
    let bad = [
        ("wind.gust_period=0", "wind.gust_period"),
        ("wind.drag=-1", "wind.drag"),
        ("wind.air_density=nan", "wind.air_density"),
        ("wind.velocity=[1,2]", "wind.velocity"),
        ("net.thickness=14", "net.thickness"),
        ("net.thickness=0", "net.thickness"),
        ("ball.velocity=[0,0,-5]", "ball.velocity"),
    ];
    for (set, key) in bad {
        let e = Scene::from_toml_with(Scene::builtin_text("drape").unwrap(), &[set.to_string()])
            .unwrap_err()
            .to_string();
        assert!(e.contains(key), "{set}: {e}");
    }
    // The same thickness is fine without self-collision, and wind keys need a goal scene.
    let ok = [
        "net.self_collision=false".to_string(),
        "net.thickness=14".to_string(),
    ];
    assert!(Scene::from_toml_with(Scene::builtin_text("drape").unwrap(), &ok).is_ok());
    let e = Scene::from_toml_with(
        Scene::builtin_text("calm-sea").unwrap(),
        &["wind.drag=1".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("wind"), "{e}");
    let e = Scene::from_toml_with(
        Scene::builtin_text("calm-sea").unwrap(),
        &["ball.fixed=true".to_string()],
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("ball.fixed"), "{e}");
}

#[test]
fn wind_and_self_collision_are_set_live_through_the_setters() {
    let scene = Scene::builtin("flag").unwrap();
    let mut sim = GoalSim::new(&scene).unwrap();
    let cfg = sim.wind().unwrap();
    assert_eq!(Some(&cfg), scene.wind.as_ref());
    // A stronger wind, live: the next steps feel it (the net ends elsewhere than without).
    let mut other = GoalSim::new(&scene).unwrap();
    let strong = WindConfig {
        velocity: [0.0, 0.0, -2000.0],
        ..cfg.clone()
    };
    other.set_wind(Some(&strong)).unwrap();
    assert_eq!(other.wind(), Some(strong));
    sim.run(200).unwrap();
    other.run(200).unwrap();
    assert!(other.state().x[2][599] < sim.state().x[2][599] - 10.0);
    // Refused by name, and taken away.
    let bad = WindConfig {
        gust_period: -1.0,
        ..cfg
    };
    let e = other.set_wind(Some(&bad)).unwrap_err().to_string();
    assert!(e.contains("wind.gust_period"), "{e}");
    other.set_wind(None).unwrap();
    assert_eq!(other.wind(), None);
    // Self-collision on and off, its thickness checked against the spacing (10 × 10 here).
    assert_eq!(other.self_collision(), None);
    let e = other
        .set_self_collision(Some(30.0))
        .unwrap_err()
        .to_string();
    assert!(e.contains("net.thickness"), "{e}");
    other.set_self_collision(Some(2.0)).unwrap();
    assert_eq!(other.self_collision(), Some(2.0));
    other.run(10).unwrap();
    other.set_self_collision(None).unwrap();
    assert_eq!(other.self_collision(), None);
}

#[test]
fn particles_joined_by_a_spring_are_never_pushed_apart() {
    // The drape's net squeezed in its plane to 0.4 of its size: its structural neighbours
    // (spacing 6 -> 2.4) are closer than the thickness 3, the nearest particles not joined by
    // a spring (13.4 -> 5.4) are not. Self-collision must leave the neighbours alone: no
    // contact, no projection, the same motion as with self-collision off.
    let squeeze = |sim: &mut GoalSim| {
        sim.edit_state(|s| {
            let n = s.x[0].len() - 1;
            for a in 0..2 {
                for p in 0..n {
                    s.x[a][p] *= 0.4;
                }
            }
        })
    };
    let (_, mut on) = drape(&["sim.substeps=1"]);
    let (_, mut off) = drape(&["sim.substeps=1", "net.self_collision=false"]);
    squeeze(&mut on);
    squeeze(&mut off);
    for _ in 0..5 {
        on.step().unwrap();
        off.step().unwrap();
        assert_eq!(on.self_contacts(), 0);
    }
    assert_eq!(on.state().x, off.state().x);
}

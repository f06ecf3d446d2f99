//! The goal simulator's own stages against independent references: the divergence watch's
//! readings against the state summed by hand, its checks at their bounds, and one step of each
//! integrator path against its scheme written out on brute-force forces (every live spring, every
//! particle's contact spring, gravity), tearing included.

use super::*;
use crate::net::spring::length;

/// A goal scene with the built-in one's values and `sets` on top.
fn sim_with(sets: &[&str]) -> GoalSim {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let scene = Scene::from_toml_with(Scene::builtin_text("goal").unwrap(), &sets).unwrap();
    GoalSim::new(&scene).unwrap()
}

/// A fixed value in [−½, ½) for body p and slot k: no two alike, none 0 or ±1.
fn wobble(p: usize, k: usize) -> f64 {
    (((p * 7919 + k * 104_729 + 13) % 997) as f64 + 0.5) / 997.0 - 0.5
}

fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol * (1.0 + want.abs()),
        "{what}: {got} against {want}"
    );
}

/// The simulator's state against a reference, body by body: positions within `tol_x`,
/// velocities within `tol_v` (relative, see `close`).
fn assert_state(sim: &GoalSim, x: &Vec3s, v: &Vec3s, tol_x: f64, tol_v: f64, case: &str) {
    for k in 0..3 {
        for p in 0..=sim.net.len() {
            let what = format!("{case}body {p}, axis {k}");
            close(
                sim.state.x[k][p],
                x[k][p],
                tol_x,
                &format!("{what}, position"),
            );
            close(
                sim.state.v[k][p],
                v[k][p],
                tol_v,
                &format!("{what}, velocity"),
            );
        }
    }
}

/// A gravity with three components, none ±1.
const G: [f64; 3] = [0.4, -0.7, -9.81];

// ---- The watch's readings (monitor.rs) ----

/// The kinetic energy, gravity's work since the rebase and its lead, all bodies by hand.
fn watch_by_hand(sim: &GoalSim, x0: &Vec3s, lead_from_net: bool) -> (f64, f64, f64) {
    let n = sim.net.len();
    let (m, big_m) = (sim.net.node_mass, sim.ball.mass);
    let (mut ke, mut work, mut mom) = (0.0, 0.0, [0.0; 3]);
    for p in 0..=n {
        let mass = if p == n { big_m } else { m };
        for a in 0..3 {
            let (x, v) = (sim.state.x[a][p], sim.state.v[a][p]);
            ke += 0.5 * mass * v * v;
            work += mass * G[a] * (x - x0[a][p]);
            if p == n || lead_from_net {
                mom[a] += mass * v;
            }
        }
    }
    let lead = (0..3).map(|a| G[a] * mom[a]).sum::<f64>().abs() * sim.dt;
    (ke, work, lead)
}

#[test]
fn the_watch_reads_the_kinetic_energy_and_gravity_s_work_of_every_body() {
    // 6 × 5: one chunk on one thread; 100 × 90: three chunks (the last short), in parallel.
    for nodes in ["[6,5]", "[100,90]"] {
        let sets = format!("net.nodes={nodes}");
        let mut sim = sim_with(&[
            &sets,
            "net.node_mass=0.3",
            "ball.mass=2.5",
            "ball.velocity=[0,0,0]",
            "sim.dt=0.003",
        ]);
        sim.forces.gravity.acceleration = G;
        sim.rebase();
        let x0 = sim.state.x.clone();
        let n = sim.net.len();
        for p in 0..=n {
            for a in 0..3 {
                sim.state.x[a][p] += 7.0 * wobble(p, a);
                sim.state.v[a][p] = 30.0 * wobble(p, a + 3);
            }
        }
        let mon = sim.scan();
        let (ke, work, lead) = watch_by_hand(&sim, &x0, true);
        assert!(
            ke > 0.0 && work.abs() > 1.0 && lead > 0.0,
            "{ke} {work} {lead}"
        );
        close(mon.kinetic, ke, 1e-12, "kinetic energy");
        // Σx − Σx_start over 9 000 positions of ~100 cancels to ~30: rounding ~1e-10.
        close(mon.gravity_work, work, 1e-9, "gravity's work");
        close(mon.gravity_lead, lead, 1e-12, "gravity's lead");
        assert!(!mon.nonfinite);
        // The budget is the energy at the rebase (the rest state, the ball still: none) plus
        // the work.
        sim.monitor = mon;
        close(sim.energy_budget(), work, 1e-9, "energy budget");
        sim.extra_work = 4.5;
        close(
            sim.energy_budget(),
            work + 4.5,
            1e-9,
            "energy budget with the wind's work",
        );
    }
}

#[test]
fn after_a_fused_step_the_watch_reads_the_state_the_sweep_left() {
    // The fused sweep's own sums stand in for the pass: the same readings, the lead from the
    // ball alone (the sweep's positions lead its velocities; see `Monitor::gravity_lead`).
    let mut sim = sim_with(&["net.nodes=[6,5]", "ball.velocity=[30,-20,-400]"]);
    sim.forces.gravity.acceleration = G;
    let x0 = sim.state.x.clone();
    sim.step().unwrap();
    assert!(sim.fused_path());
    let (ke, work, lead) = watch_by_hand(&sim, &x0, false);
    close(sim.monitor.kinetic, ke, 1e-12, "kinetic energy");
    close(sim.monitor.gravity_work, work, 1e-9, "gravity's work");
    close(sim.monitor.gravity_lead, lead, 1e-12, "gravity's lead");
}

#[test]
fn any_non_finite_position_or_velocity_of_any_body_is_seen() {
    let base = sim_with(&["net.nodes=[6,5]"]);
    let n = base.net.len();
    assert!(!base.clone().scan().nonfinite);
    for (p, x_or_v, value) in [
        (7, 0, f64::NAN),
        (7, 1, f64::INFINITY),
        (n, 0, f64::NAN),
        (n, 1, f64::NEG_INFINITY),
    ] {
        for a in 0..3 {
            let mut sim = base.clone();
            let s = if x_or_v == 0 {
                &mut sim.state.x
            } else {
                &mut sim.state.v
            };
            s[a][p] = value;
            assert!(sim.scan().nonfinite, "body {p}, {x_or_v}, axis {a}");
        }
    }
}

/// The check's verdict on `sim` as it stands (its monitor taken afresh), at sub-step h.
fn check_now(sim: &mut GoalSim, h: f64) -> Result<(), SimError> {
    sim.fused_sums = None;
    sim.monitor = sim.scan();
    sim.check(h)
}

#[test]
fn the_check_names_the_first_non_finite_body_and_what_of_it() {
    let base = sim_with(&["net.nodes=[6,5]"]);
    let n = base.net.len();
    let what = |edit: &dyn Fn(&mut State)| {
        let mut sim = base.clone();
        edit(&mut sim.state);
        match check_now(&mut sim, base.dt) {
            Err(SimError::NonFinite { what, value, .. }) => (what, value),
            other => panic!("expected a non-finite error, got {other:?}"),
        }
    };
    // Particle 13 is (i 1, j 2) on a 6-wide net; particle 20 comes later.
    let (w, v) = what(&|s| {
        s.v[2][13] = f64::NAN;
        s.x[0][20] = f64::INFINITY;
    });
    assert_eq!(w, "particle 13 (i 1, j 2) velocity");
    assert!(v.contains("NaN"), "{v}");
    let (w, v) = what(&|s| {
        s.x[1][8] = f64::INFINITY;
        s.v[0][8] = f64::NAN;
        s.v[0][3] = 0.5;
    });
    assert_eq!(w, "particle 8 (i 2, j 1) position");
    assert!(v.contains("inf"), "{v}");
    let (w, _) = what(&|s| s.v[1][n] = f64::NAN);
    assert_eq!(w, "the ball velocity");
    assert!(check_now(&mut base.clone(), base.dt).is_ok());
}

/// A 6 × 5 net at rest under g = (0, 0, −10), the ball still, rebased there; then the ball
/// lowered by `drop` (gravity's work 10 M · drop).
fn at_rest_lowered(drop: f64) -> GoalSim {
    let mut sim = sim_with(&["net.nodes=[6,5]", "ball.velocity=[0,0,0]", "sim.dt=0.01"]);
    sim.forces.gravity.acceleration = [0.0, 0.0, -10.0];
    sim.rebase();
    let n = sim.net.len();
    sim.state.x[2][n] -= drop;
    sim
}

/// Sets the given velocities, then particle `first` along x so the kinetic energy of every
/// body is `ke`; the check's verdict at h = dt.
fn with_energy(
    base: &GoalSim,
    ke: f64,
    first: usize,
    v: &[(usize, [f64; 3])],
) -> Result<(), SimError> {
    let mut sim = base.clone();
    for &(p, u) in v {
        for a in 0..3 {
            sim.state.v[a][p] = u[a];
        }
    }
    let m = sim.net.node_mass;
    let now = sim.net_kinetic_energy() + sim.ball_kinetic_energy();
    assert!(ke > now, "asked {ke}, the others have {now}");
    sim.state.v[0][first] = (2.0 * (ke - now) / m).sqrt();
    let h = sim.dt;
    check_now(&mut sim, h)
}

fn diverged(r: Result<(), SimError>) -> String {
    match r {
        Err(SimError::Diverged { what, .. }) => what,
        other => panic!("expected divergence, got {other:?}"),
    }
}

#[test]
fn the_energy_bound_is_twice_the_energy_at_the_rebase_plus_gravity_s_work() {
    let base = at_rest_lowered(10.0);
    let big_m = base.ball.mass;
    let bound = 2.0 * 10.0 * big_m * 10.0 + base.energy_floor;
    // Particle 9 (i 3, j 1) moving along x carries it; 15 moves slower.
    let slow = [(15, [3.0, 4.0, 4.0])];
    assert!(with_energy(&base, 0.99 * bound, 9, &slow).is_ok());
    let what = diverged(with_energy(&base, 1.01 * bound, 9, &slow));
    assert!(what.contains("kinetic energy"), "{what}");
    assert!(
        what.contains("the fastest, particle 9 (i 3, j 1)"),
        "{what}"
    );
    // Particle 9's speed: the energy asked less particle 15's, ½ m |(3, 4, 4)|².
    let m = base.net.node_mass;
    let v9 = (2.0 * (1.01 * bound - 0.5 * m * 41.0) / m).sqrt();
    assert!(
        what.contains(&format!("moves at {v9:.4e} units/s")),
        "{v9:.4e}: {what}"
    );
    // The speed the energy allows one particle: √(2 bound / m), the bound with particle 15's
    // lead (it moves along g at 4: |g m v| dt).
    let lead = 10.0 * base.net.node_mass * 4.0 * base.dt;
    let vlim = (2.0 * (bound + 2.0 * lead) / base.net.node_mass).sqrt();
    assert!(
        what.contains(&format!("energy allows at most {vlim:.4e})")),
        "{what}"
    );
    // Exactly at the bound is not over it: a particle of mass ½ at speed 2 has energy 1, and
    // the bound of a still scene (nothing at the rebase, no work) is its floor, here set to 1.
    let mut exact = sim_with(&[
        "net.nodes=[6,5]",
        "ball.velocity=[0,0,0]",
        "net.node_mass=0.5",
    ]);
    exact.energy_floor = 1.0;
    exact.rebase();
    exact.state.v[1][9] = 2.0;
    let h = exact.dt;
    assert!(check_now(&mut exact, h).is_ok());
    exact.state.v[1][9] = 2.0f64.next_up();
    assert!(check_now(&mut exact, h).is_err());
    // Particle 15 (i 3, j 2) the fastest by |v|², among others each of which would be the
    // fastest by a wrong measure: 16 by 2 vx + vy² + vz² or 1 + vy² + vz², 20 by vx² + 2 vy +
    // vz² (or with vz, or vy² − vz², or vx² − vy² + vz²), 8 by vx² vy² + vz², 10 by
    // vx² + vy² vz². The ball lowered so far that their energy is under the bound's.
    let fast = at_rest_lowered(2500.0);
    let bound = 2.0 * 10.0 * big_m * 2500.0 + fast.energy_floor;
    let many = [
        (15, [800.0, 200.0, 200.0]),
        (16, [0.0, 400.0, 500.0]),
        (20, [840.0, 20.0, 20.0]),
        (8, [600.0, 400.0, 0.0]),
        (10, [0.0, 500.0, 500.0]),
    ];
    let what = diverged(with_energy(&fast, 1.01 * bound, 9, &many));
    assert!(
        what.contains("the fastest, particle 15 (i 3, j 2)"),
        "{what}"
    );
    // The elastic and kinetic energy at the rebase count: from a plucked net, twice as much.
    let mut plucked = sim_with(&["net.nodes=[6,5]", "ball.velocity=[0,0,0]", "sim.dt=0.01"]);
    plucked.forces.gravity.acceleration = [0.0, 0.0, -10.0];
    plucked.state.x[2][14] += 3.0;
    plucked.state.v[1][20] = 7.0;
    plucked.rebase();
    let e0 = plucked.spring_energy() + plucked.net_kinetic_energy();
    assert!(e0 > 1.0, "{e0}");
    let bound = 2.0 * e0 + plucked.energy_floor;
    assert!(with_energy(&plucked, 0.99 * bound, 9, &[]).is_ok());
    assert!(with_energy(&plucked, 1.01 * bound, 9, &[]).is_err());
    // The work of the wind counts as gravity's does.
    let mut windy = base.clone();
    windy.extra_work = 50.0;
    let bound = 2.0 * (10.0 * big_m * 10.0 + 50.0) + base.energy_floor;
    assert!(with_energy(&windy, 0.99 * bound, 9, &[]).is_ok());
    assert!(with_energy(&windy, 1.01 * bound, 9, &[]).is_err());
}

#[test]
fn gravity_s_lead_over_the_next_step_counts_in_the_energy_bound() {
    // Nothing lowered: the bound is the floor plus twice the lead |g · M v_ball| dt. The ball
    // slow enough that its lead is larger than its own kinetic energy (u < 2 g dt).
    let base = at_rest_lowered(0.0);
    let (big_m, dt, u) = (base.ball.mass, base.dt, 0.05);
    let n = base.net.len();
    let lead = 10.0 * big_m * u * dt;
    let bound = base.energy_floor + 2.0 * lead;
    assert!(lead > 0.2 * bound, "the test needs the lead to matter");
    let falling = [(n, [0.0, 0.0, -u])];
    let sideways = [(n, [u, 0.0, 0.0])];
    assert!(with_energy(&base, 0.99 * bound, 9, &falling).is_ok());
    assert!(with_energy(&base, 1.01 * bound, 9, &falling).is_err());
    // The same speed across g does no work: no lead.
    assert!(with_energy(&base, 0.99 * bound, 9, &sideways).is_err());
}

#[test]
fn runaway_tearing_is_the_window_s_count_with_the_step_above_the_limit() {
    // 20 × 20: 760 springs, of which 2 % (16) is more than the least count, 8.
    let mut base = sim_with(&["net.nodes=[20,20]", "sim.integrator=explicit-euler"]);
    // Unknown until a step or a check asks.
    base.stability_limit = f64::NAN;
    let limit = base.limit();
    assert!(limit.is_finite() && limit > 0.0);
    let many = ((TEAR_FRACTION * base.initial_springs as f64).ceil() as usize).max(TEAR_MIN);
    let with = |sum: usize, h: f64| {
        let mut sim = base.clone();
        sim.tear_sum = sum;
        sim.steps = 40;
        check_now(&mut sim, h)
    };
    match with(many, 1.5 * limit) {
        Err(SimError::Diverged { what, .. }) => {
            assert!(what.contains("runaway tearing"), "{what}");
            assert!(what.contains(&format!("{many} springs broke")), "{what}");
            // The window is 40 steps of dt, the run so far.
            assert!(what.contains(&format!("{:.3} s", 40.0 * base.dt)), "{what}");
        }
        other => panic!("expected runaway tearing, got {other:?}"),
    }
    assert!(with(many - 1, 1.5 * limit).is_ok());
    assert_eq!(many, 16);
    assert!(with(many, 0.9 * limit).is_ok());
    assert!(with(many, limit).is_ok(), "at the limit is not above it");
    assert!(with(10 * many, 0.9 * limit).is_ok());
    // The energy message tells whether the sub-step was above the limit.
    let energy = |h: f64| {
        let mut sim = base.clone();
        sim.state.v[0][9] = 1e4;
        match check_now(&mut sim, h) {
            Err(SimError::Diverged { what, .. }) => what,
            other => panic!("expected divergence, got {other:?}"),
        }
    };
    let what = energy(1.5 * limit);
    assert!(
        what.contains(&format!(
            "above the estimated stability limit {limit:.3e} s"
        )),
        "{what}"
    );
    assert!(!energy(0.9 * limit).contains("stability limit"));
    assert!(
        !energy(limit).contains("stability limit"),
        "at the limit is not above it"
    );
}

// ---- One step against its scheme (mod.rs) ----

/// The goal's accelerations at (x, v) by brute force: every live spring's law, each particle's
/// contact spring with its reaction on the ball, gravity; none for a body of inverse mass 0.
fn accelerations(sim: &GoalSim, x: &Vec3s, v: &Vec3s) -> Vec3s {
    let n = sim.net.len();
    let mut f = integrate::zeros3(n + 1);
    let law = sim.net.law();
    sim.net.for_each_spring(|a, b, fam| {
        let d = [0, 1, 2].map(|k| x[k][b] - x[k][a]);
        let dv = [0, 1, 2].map(|k| v[k][b] - v[k][a]);
        let fa = law.force(d, dv, fam.rest_length, 1.0);
        for k in 0..3 {
            f[k][a] += fa[k];
            f[k][b] -= fa[k];
        }
    });
    for p in 0..n {
        let d = [0, 1, 2].map(|k| x[k][p] - x[k][n]);
        if let Some(fc) = sim.forces.contact.force(d, length(d)) {
            for k in 0..3 {
                f[k][p] += fc[k];
                f[k][n] -= fc[k];
            }
        }
    }
    let g = sim.forces.gravity.acceleration;
    for p in 0..=n {
        let w = sim.inv_mass[p];
        for k in 0..3 {
            f[k][p] = if w > 0.0 { f[k][p] * w + g[k] } else { 0.0 };
        }
    }
    f
}

fn axpy(x: &Vec3s, h: f64, d: &Vec3s) -> Vec3s {
    let mut out = x.clone();
    for k in 0..3 {
        for (o, &di) in out[k].iter_mut().zip(&d[k]) {
            *o += h * di;
        }
    }
    out
}

/// One sub-step of `h` of the integrator's scheme on the brute-force accelerations.
fn scheme(sim: &GoalSim, integrator: Integrator, x: &Vec3s, v: &Vec3s, h: f64) -> (Vec3s, Vec3s) {
    scheme_of(
        |x: &Vec3s, v: &Vec3s| accelerations(sim, x, v),
        integrator,
        x,
        v,
        h,
    )
}

/// One sub-step of `h` of the integrator's scheme on the accelerations `acc`.
fn scheme_of(
    acc: impl Fn(&Vec3s, &Vec3s) -> Vec3s,
    integrator: Integrator,
    x: &Vec3s,
    v: &Vec3s,
    h: f64,
) -> (Vec3s, Vec3s) {
    match integrator {
        Integrator::ExplicitEuler => (axpy(x, h, v), axpy(v, h, &acc(x, v))),
        Integrator::SymplecticEuler => {
            let v1 = axpy(v, h, &acc(x, v));
            (axpy(x, h, &v1), v1)
        }
        Integrator::Rk4 => {
            let (k1x, k1v) = (v.clone(), acc(x, v));
            let (x2, v2) = (axpy(x, h / 2.0, &k1x), axpy(v, h / 2.0, &k1v));
            let (k2x, k2v) = (v2.clone(), acc(&x2, &v2));
            let (x3, v3) = (axpy(x, h / 2.0, &k2x), axpy(v, h / 2.0, &k2v));
            let (k3x, k3v) = (v3.clone(), acc(&x3, &v3));
            let (x4, v4) = (axpy(x, h, &k3x), axpy(v, h, &k3v));
            let (k4x, k4v) = (v4.clone(), acc(&x4, &v4));
            let comb = |y: &Vec3s, k1: &Vec3s, k2: &Vec3s, k3: &Vec3s, k4: &Vec3s| {
                let mut out = y.clone();
                for k in 0..3 {
                    for p in 0..out[k].len() {
                        out[k][p] +=
                            h / 6.0 * (k1[k][p] + 2.0 * k2[k][p] + 2.0 * k3[k][p] + k4[k][p]);
                    }
                }
                out
            };
            (
                comb(x, &k1x, &k2x, &k3x, &k4x),
                comb(v, &k1v, &k2v, &k3v, &k4v),
            )
        }
        Integrator::ImplicitEuler => unreachable!("not a closed-form scheme"),
    }
}

/// A 6 × 5 net of every family, damped, under a gravity of three components, with the ball
/// pressed into it off-centre and moving: contact springs on several particles from the start,
/// and springs stretched past the break force by a few displaced particles.
fn pressed(integrator: &str, extra: &[&str]) -> GoalSim {
    let i = format!("sim.integrator={integrator}");
    let mut sets = vec![
        "net.nodes=[6,5]",
        "net.layout=structural-shear-bend",
        "net.break_force=150",
        "sim.substeps=2",
        "sim.dt=0.0005",
        &i,
    ];
    sets.extend_from_slice(extra);
    let mut sim = sim_with(&sets);
    sim.forces.gravity.acceleration = G;
    let n = sim.net.len();
    for (a, c) in [10.0, 5.0, 30.0].into_iter().enumerate() {
        sim.state.x[a][n] = c;
    }
    for (a, u) in [40.0, -25.0, -300.0].into_iter().enumerate() {
        sim.state.v[a][n] = u;
    }
    for p in 0..n {
        for a in 0..3 {
            sim.state.v[a][p] = 20.0 * wobble(p, a);
        }
    }
    // Springs from these particles are stretched 2–3 units: past 150 / k = 1.5.
    for (p, d) in [(14, [2.5, 0.0, 0.4]), (21, [0.0, -2.8, 1.0])] {
        for a in 0..3 {
            sim.state.x[a][p] += d[a];
        }
    }
    sim
}

/// The live springs of the net, as (family, source particle).
fn live(net: &Net) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (f, fam) in net.families.iter().enumerate() {
        for j in 0..net.ny {
            for i in 0..net.nx {
                if fam.is_alive(i, j) {
                    out.push((f, j * net.nx + i));
                }
            }
        }
    }
    out
}

/// The springs whose elastic tension exceeds the break force at positions x, by brute force.
fn over(net: &Net, x: &Vec3s) -> Vec<(usize, usize)> {
    let law = net.law();
    live(net)
        .into_iter()
        .filter(|&(f, a)| {
            let fam = &net.families[f];
            let (i, j) = ((a % net.nx) as isize, (a / net.nx) as isize);
            let b = ((j + fam.dj) * net.nx as isize + i + fam.di) as usize;
            let d = [0, 1, 2].map(|k| x[k][b] - x[k][a]);
            law.tears(length(d), fam.rest_length, net.break_force)
        })
        .collect()
}

#[test]
fn each_explicit_step_is_its_scheme_on_the_brute_force_forces_and_tears_what_was_over() {
    for (name, integrator) in [
        ("explicit-euler", Integrator::ExplicitEuler),
        ("symplectic-euler", Integrator::SymplecticEuler),
        ("rk4", Integrator::Rk4),
    ] {
        for damping in ["net.damping_mode=relative", "net.damping_mode=axial"] {
            let mut sim = pressed(name, &[damping]);
            // The step's first act measures the state it starts from.
            sim.step().unwrap();
            let mut sim = pressed(name, &[damping]);
            let h = sim.dt / 2.0;
            let (mut x, mut v) = (sim.state.x.clone(), sim.state.v.clone());
            // Tearing acts at the end of each sub-step, on the springs over at its start; the
            // stretched ones tear in the first.
            let torn = over(&sim.net, &x);
            assert!(
                torn.len() >= 2,
                "the set-up should stretch springs: {torn:?}"
            );
            let mut reference = sim.clone();
            for s in 0..2 {
                (x, v) = scheme(&reference, integrator, &x, &v, h);
                if s == 0 {
                    reference.net.cut_marked(&torn);
                }
            }
            let before = live(&sim.net).len();
            let info = sim.step().unwrap();
            assert!(
                info.contacts > 0,
                "{name}: the ball should press on the net"
            );
            assert_eq!(sim.contacts(), info.contacts);
            assert!(sim.touched());
            let tol = 1e-10;
            assert_state(&sim, &x, &v, tol, tol, &format!("{name}, {damping}: "));
            // The second sub-step may tear more; the first sub-step's are among the dead.
            let now = live(&sim.net);
            assert!(
                torn.iter().all(|t| !now.contains(t)),
                "{name}: {torn:?} still whole"
            );
            assert_eq!(info.broken, before - now.len(), "{name}");
            assert_eq!(sim.broken(), info.broken);

            assert_eq!(sim.substeps_taken(), 2);
            assert_eq!(sim.steps(), 1);
            assert_eq!(sim.time(), sim.dt);
        }
    }
}

#[test]
fn the_f32_sweep_is_the_symplectic_scheme_to_f32_rounding() {
    let mut sim = pressed(
        "symplectic-euler",
        &["sim.precision=f32", "net.break_force=inf"],
    );
    let mut reference = sim.clone();
    // The f32 sweep starts from the state rounded to f32.
    for s in [&mut reference.state.x, &mut reference.state.v] {
        for k in 0..3 {
            for u in s[k][..sim.net.len()].iter_mut() {
                *u = *u as f32 as f64;
            }
        }
    }
    let (mut x, mut v) = (reference.state.x.clone(), reference.state.v.clone());
    for _ in 0..2 {
        (x, v) = scheme(
            &reference,
            Integrator::SymplecticEuler,
            &x,
            &v,
            sim.dt / 2.0,
        );
    }
    let info = sim.step().unwrap();
    assert!(info.contacts > 0);
    assert_state(&sim, &x, &v, 1e-5, 1e-4, "");
}

#[test]
fn the_implicit_step_tears_what_was_over_at_its_start_and_reports_its_solve() {
    let mut sim = pressed("implicit-euler", &["sim.cg_tolerance=1e-10"]);
    let torn = over(&sim.net, &sim.state.x);
    assert!(torn.len() >= 2);
    let before = live(&sim.net).len();
    let info = sim.step().unwrap();
    let now = live(&sim.net);
    assert!(
        torn.iter().all(|t| !now.contains(t)),
        "{torn:?} still whole"
    );
    assert_eq!(info.broken, before - now.len());
    assert!(info.contacts > 0);
    // Two sub-steps, each solved: at least one CG iteration each, the worst residual kept.
    assert!(sim.cg_iterations() >= 2, "{}", sim.cg_iterations());
    assert!(sim.cg_residual() > 0.0 && sim.cg_residual() <= 1e-10);
}

#[test]
fn the_watch_measures_the_state_the_run_starts_from_and_not_later_edits_behind_its_back() {
    // A state changed before the first step (a plucked net) is the run's start: no alarm.
    let mut sim = sim_with(&["net.nodes=[6,5]", "ball.velocity=[0,0,0]"]);
    sim.state.v[0][9] = 3000.0;
    assert!(sim.step().is_ok());
    // The same change between steps, not rebased, is energy from nowhere: divergence.
    sim.state.v[0][14] = 30_000.0;
    assert!(matches!(sim.step(), Err(SimError::Diverged { .. })));
}

#[test]
fn the_tearing_window_counts_the_springs_broken_in_its_last_steps() {
    // The stretched springs, the ball far away and the net still: they tear at once, and
    // nothing after them.
    let mut sim = pressed("symplectic-euler", &["sim.substeps=1"]);
    let n = sim.net.len();
    sim.edit_state(|s| {
        for a in 0..3 {
            s.v[a].fill(0.0);
        }
        s.x[2][n] = 1e6;
    });
    let window = sim.tear_ring.len();
    assert_eq!(window, (TEAR_WINDOW / sim.dt).ceil() as usize);
    let mut broke = Vec::new();
    for _ in 0..window + 3 {
        // While springs broke within the window the step takes the stability limit at its
        // start (the tearing check's gate); otherwise it is left unknown (NaN).
        let start = sim.clone();
        broke.push(sim.step().unwrap().broken);
        if start.tear_sum > 0 {
            let want = integrate::stable_step(start.integrator, &start.stiffness_bounds());
            assert_eq!(sim.stability_limit(), want, "step {}", broke.len());
        } else {
            assert!(sim.stability_limit().is_nan(), "step {}", broke.len());
        }
        let last: usize = broke.iter().rev().take(window).sum();
        assert_eq!(sim.tear_sum, last, "after step {}", broke.len());
    }
    assert!(broke[0] > 0, "the stretched springs tear at once");
    assert!(
        broke[1..].iter().all(|&b| b == 0),
        "and only then: {broke:?}"
    );
}

#[test]
fn the_f32_sweep_takes_an_edit_of_the_state_between_steps() {
    // After a step the f32 copy is the state; an edit (here a push of one particle) must reach
    // the next sweep, which then is the scheme from the edited state.
    let mut sim = pressed(
        "symplectic-euler",
        &["sim.precision=f32", "net.break_force=inf"],
    );
    sim.step().unwrap();
    sim.edit_state(|s| {
        s.v[2][14] += 50.0;
        s.x[0][15] += 0.5;
    });
    let reference = sim.clone();
    let (mut x, mut v) = (reference.state.x.clone(), reference.state.v.clone());
    for _ in 0..2 {
        (x, v) = scheme(
            &reference,
            Integrator::SymplecticEuler,
            &x,
            &v,
            sim.dt / 2.0,
        );
    }
    sim.step().unwrap();
    assert_state(&sim, &x, &v, 1e-5, 1e-4, "");
}

#[test]
fn auto_sub_steps_plan_explicit_euler_s_growth_over_the_horizon_set() {
    // Undamped, explicit Euler gains energy each step; "auto" keeps the gain over the horizon
    // within its budget, so a horizon 100 times longer needs about 100 times the sub-steps.
    let sets = [
        "net.nodes=[6,5]",
        "net.damping=0",
        "sim.integrator=explicit-euler",
    ];
    let mut sim = sim_with(&[&sets[..], &["sim.substeps=auto"]].concat());
    sim.set_horizon(0.05);
    assert_eq!(sim.horizon(), 0.05);
    let mut short = sim.clone();
    short.step().unwrap();
    sim.set_horizon(5.0);
    sim.step().unwrap();
    let (a, b) = (short.substeps_taken(), sim.substeps_taken());
    assert!(
        a >= 1 && b >= 50 * a,
        "{a} sub-steps for 0.05 s, {b} for 5 s"
    );
}

#[test]
fn a_fixed_ball_stays_where_it_is_on_every_path() {
    let paths = [
        ("explicit-euler", "f64"),
        ("symplectic-euler", "f64"),
        ("symplectic-euler", "f32"),
        ("rk4", "f64"),
        ("implicit-euler", "f64"),
    ];
    for (integrator, precision) in paths {
        let p = format!("sim.precision={precision}");
        let mut sim = pressed(
            integrator,
            &["ball.fixed=true", "ball.velocity=[0,0,0]", &p],
        );
        let n = sim.net.len();
        // (`pressed` moves the ball; a fixed one is still.)
        for a in 0..3 {
            sim.state.v[a][n] = 0.0;
        }
        let at = sim.ball_position();
        sim.step().unwrap();
        let what = format!("{integrator} in {precision}");
        assert!(
            sim.contacts() > 0,
            "{what}: the net should press on the ball"
        );
        assert_eq!(sim.ball_position(), at, "{what}");
        assert_eq!(sim.ball_velocity(), [0.0; 3], "{what}");
        assert_eq!(sim.inv_mass[n], 0.0);
    }
}

#[test]
fn a_hand_on_the_ball_moves_it_on_every_explicit_path() {
    // An anchor pulling the ball (and two net particles) towards points off to the side: the
    // ball's acceleration is its contact reactions plus the anchor's pull over its mass.
    use crate::forces::Anchor;
    for (name, integrator) in [
        ("explicit-euler", Integrator::ExplicitEuler),
        ("symplectic-euler", Integrator::SymplecticEuler),
        ("rk4", Integrator::Rk4),
    ] {
        let mut sim = pressed(name, &["net.break_force=inf"]);
        let n = sim.net.len();
        let anchor = Anchor {
            particles: vec![n, 14, 21],
            targets: vec![[300.0, -40.0, 90.0], [0.0, 0.0, 30.0], [-20.0, 5.0, 0.0]],
            stiffness: 40.0,
            damping: 0.3,
        };
        sim.add_term(Extra::Anchor(anchor.clone()));
        let with_hand = |x: &Vec3s, v: &Vec3s| {
            let mut a = accelerations(&sim, x, v);
            for (&p, &t) in anchor.particles.iter().zip(&anchor.targets) {
                let f = anchor.force([0, 1, 2].map(|k| x[k][p]), [0, 1, 2].map(|k| v[k][p]), t);
                for k in 0..3 {
                    a[k][p] += f[k] * sim.inv_mass[p];
                }
            }
            a
        };
        let h = sim.dt / 2.0;
        let (mut x, mut v) = (sim.state.x.clone(), sim.state.v.clone());
        for _ in 0..2 {
            (x, v) = scheme_of(with_hand, integrator, &x, &v, h);
        }
        sim.step().unwrap();
        assert_state(&sim, &x, &v, 1e-10, 1e-10, &format!("{name}: "));
    }
}

/// A wind with a gust of period 7 dt along +z and a little across, on the pressed net.
fn windy(integrator: &str, substeps: &str) -> GoalSim {
    let mut sim = pressed(integrator, &["net.break_force=inf", substeps]);
    let wind = crate::wind::WindConfig {
        velocity: [30.0, -10.0, 400.0],
        air_density: 1e-4,
        lift: 0.4,
        gust_amplitude: 0.6,
        gust_period: 7.0 * sim.dt,
        ..Default::default()
    };
    sim.set_wind(Some(&wind)).unwrap();
    sim
}

#[test]
fn the_wind_blows_at_each_sub_step_s_time() {
    for integrator in ["explicit-euler", "symplectic-euler", "implicit-euler"] {
        let mut sim = windy(integrator, "sim.substeps=3");
        sim.step().unwrap();
        sim.step().unwrap();
        // The last sub-step of the second step starts at dt + 2 h.
        let mut at = sim.forces.wind().unwrap().clone();
        at.set_time(sim.dt + 2.0 * sim.dt / 3.0);
        let got = sim.forces.wind().unwrap().air();
        let want = at.air();
        for a in 0..3 {
            close(
                got[a],
                want[a],
                1e-12,
                &format!("{integrator}: air axis {a}"),
            );
        }
    }
}

#[test]
fn the_wind_is_taken_at_the_sub_step_s_start_and_its_work_counted() {
    // Explicit paths take the wind's forces at the sub-step's state; implicit Euler at the
    // positions with the net at rest (its right-hand side). The watch adds h max(0, P) with
    // P the power of those forces at the new velocities.
    for (integrator, moving) in [
        ("explicit-euler", true),
        ("rk4", true),
        ("symplectic-euler", true),
        ("implicit-euler", false),
    ] {
        let mut sim = windy(integrator, "sim.substeps=1");
        let mut at = sim.forces.wind().unwrap().clone();
        at.set_time(0.0);
        at.prepare_at(&sim.state.x, moving.then_some(&sim.state.v));
        sim.step().unwrap();
        let wind = sim.forces.wind().unwrap();
        let u = &sim.state.v;
        let (got, want) = (wind.power(u), at.power(u));
        assert!(
            want.abs() > 1e-3,
            "{integrator}: the wind should do work: {want}"
        );
        close(
            got,
            want,
            1e-12,
            &format!("{integrator}: the prepared wind's power"),
        );
        close(sim.extra_work, sim.dt * want.max(0.0), 1e-12, integrator);
    }
    // The wind does negative work on a net moving against it faster than it blows: none is
    // counted.
    let mut sim = windy("explicit-euler", "sim.substeps=1");
    let n = sim.net.len();
    for p in 0..n {
        sim.state.v[2][p] = -3000.0;
    }
    sim.step().unwrap();
    assert!(sim.forces.wind().unwrap().power(&sim.state.v) < 0.0);
    assert_eq!(sim.extra_work, 0.0);
}

#[test]
fn a_step_reports_its_solver_s_work_and_whether_the_ball_touched() {
    let mut sim = pressed("implicit-euler", &["sim.cg_max_iterations=40"]);
    sim.step().unwrap();
    let it = sim.cg_iterations();
    assert!(
        (2..=80).contains(&it),
        "two sub-steps of at most 40 iterations: {it}"
    );
    // Far from the net the ball touches nothing.
    let mut far = sim_with(&["net.nodes=[6,5]", "ball.distance=1e6"]);
    far.step().unwrap();
    assert!(!far.touched() && far.contacts() == 0 && far.impulses() == 0);
}

#[test]
fn swept_contact_stops_a_ball_that_travels_more_than_its_radius_in_a_sub_step() {
    // In free flight (far from the net, no gravity) the ball travels |v| h a sub-step.
    let base = sim_with(&[
        "net.nodes=[6,5]",
        "contact.mode=swept",
        "ball.distance=1e5",
        "sim.substeps=2",
    ]);
    let (r, h) = (base.ball.radius, base.dt / 2.0);
    let at = |speed: f64| {
        let mut sim = base.clone();
        let n = sim.net.len();
        sim.state.v[0][n] = 0.6 * speed;
        sim.state.v[1][n] = 0.0;
        sim.state.v[2][n] = -0.8 * speed;
        sim.step()
    };
    assert!(at(0.99 * r / h).is_ok());
    // Exactly one radius is allowed: with h = 2⁻¹⁰ s, a speed of 1024 r along z moves the
    // ball by r exactly.
    let mut exact = sim_with(&[
        "net.nodes=[6,5]",
        "contact.mode=swept",
        "ball.distance=1e5",
        "sim.dt=0.0009765625",
    ]);
    let n = exact.net.len();
    exact.state.v[2][n] = -1024.0 * r;
    let z = exact.state.x[2][n];
    assert!(exact.step().is_ok());
    assert_eq!(exact.state.x[2][n], z - r);
    match at(1.01 * r / h) {
        Err(SimError::Diverged {
            step, time, what, ..
        }) => {
            assert_eq!((step, time), (1, base.dt), "the step that found it");
            assert!(what.contains("travels at most its radius"), "{what}");
        }
        other => panic!("expected the swept bound's error, got {other:?}"),
    }
}

#[test]
fn swept_hits_are_counted_and_the_ball_has_touched() {
    // The ball flies along −z at particle (i 3, j 2), at (20, 0, 0), and reaches it within
    // the step: the sweep strikes it.
    let mut sim = sim_with(&[
        "net.nodes=[6,5]",
        "contact.mode=swept",
        "ball.distance=51",
        "ball.velocity=[0,0,-2000]",
    ]);
    let n = sim.net.len();
    sim.edit_state(|s| s.x[0][n] = 20.0);
    sim.step().unwrap();
    let hits = sim.impulses();
    assert!((1..=n).contains(&hits), "{hits} impulses");
    assert!(sim.touched());
}

#[test]
fn self_collision_separates_the_net_and_counts_the_pairs() {
    let mut sim = sim_with(&["net.nodes=[6,5]", "ball.distance=1e6"]);
    sim.set_self_collision(Some(5.0)).unwrap();
    let n = sim.net.len();
    // Fold particle 7 (i 1, j 1) onto particle 22's place (i 4, j 3), 1 unit off it.
    sim.edit_state(|s| {
        for a in 0..3 {
            s.x[a][7] = s.x[a][22];
        }
        s.x[2][7] += 1.0;
    });
    sim.step().unwrap();
    let pairs = sim.self_contacts();
    assert!((1..=n * (n - 1) / 2).contains(&pairs), "{pairs} pairs");
    let d: f64 = (0..3)
        .map(|a| (sim.state.x[a][7] - sim.state.x[a][22]).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(d > 1.0, "the pair should be pushed apart: {d}");
}

#[test]
fn a_step_that_tears_leaves_the_spring_counts_of_the_torn_net() {
    // Structural, border pinned: every free particle has 4 springs. Particle 14 pulled 2.5
    // along +x stretches the spring from 13 past 150 / k (and compresses the one to 15): it
    // tears in the step, and 13 and 14 are left with 3 — the fewest, which the stability
    // bounds read.
    let mut sim = sim_with(&[
        "net.nodes=[6,5]",
        "net.break_force=150",
        "ball.distance=1e6",
    ]);
    assert_eq!((sim.deg_min, sim.deg_max), (4, 4));
    sim.edit_state(|s| s.x[0][14] += 2.5);
    let info = sim.step().unwrap();
    assert_eq!(info.broken, 1);
    assert_eq!((sim.deg_min, sim.deg_max), (3, 4));
    let mut fresh = sim.clone();
    fresh.update_degrees();
    assert_eq!(sim.stiffness_bounds(), fresh.stiffness_bounds());
}

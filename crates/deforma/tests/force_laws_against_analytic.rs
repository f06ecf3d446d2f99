//! The force laws against their analytic answers, through the simulator, on the integrator
//! paths that apply them: a contact spring's push `k_c (rest − d)` on ball and particle, a ball
//! in free fall under gravity, the tear threshold just below and just above the break force,
//! and a spring's damping rate, relative and axial.

use deforma::scene::Scene;
use deforma::GoalSim;

const PATHS: [&str; 4] = [
    "explicit-euler",
    "symplectic-euler",
    "rk4",
    "implicit-euler",
];

fn sim(sets: &[String]) -> GoalSim {
    let scene = Scene::from_toml_with(Scene::builtin_text("goal").unwrap(), sets).unwrap();
    GoalSim::new(&scene).unwrap()
}

fn s(v: &[&str]) -> Vec<String> {
    v.iter().map(|x| x.to_string()).collect()
}

#[test]
fn a_contact_spring_pushes_ball_and_particle_apart_by_k_c_rest_minus_d() {
    // A 2 × 2 net pinned but for node (0, 0), the ball's centre 30 in front of it (the other
    // nodes 100 away: out of reach): one contact spring, compressed by 51 − 30 = 21. After one
    // step from rest, both velocities are h F / m exactly for the explicit integrators (each
    // reads the force at the start), h F / m to O(h²) for the others.
    let (k_c, rest, d, h, m, big_m) = (500.0, 51.0, 30.0, 1e-4, 0.1, 3.0);
    for path in PATHS {
        let mut g = sim(&s(&[
            "net.nodes=[2,2]",
            "net.spacing=[100,100]",
            "net.pinned=[[1,0],[0,1],[1,1]]",
            "net.stiffness=0",
            "net.damping=0",
            "ball.velocity=[0,0,0]",
            &format!("ball.distance={d}"),
            &format!("sim.dt={h}"),
            &format!("sim.integrator={path}"),
            "sim.cg_tolerance=1e-14",
        ]));
        // Put the ball in front of node (0, 0) (at (−50, −50, 0)).
        g.set_ball_state([-50.0, -50.0, d], [0.0; 3]).unwrap();
        g.step().unwrap();
        let f = k_c * (rest - d);
        let (vp, vb) = (g.state().velocity(0)[2], g.ball_velocity()[2]);
        let tol = if path.contains("explicit") || path.contains("symplectic") {
            1e-12
        } else {
            // RK4 and backward Euler see the spring shorten within the step: O(h ω) relative.
            5e-3
        };
        assert!(
            (vp - (-h * f / m)).abs() <= tol * h * f / m,
            "{path}: particle {vp}"
        );
        assert!(
            (vb - h * f / big_m).abs() <= tol * h * f / big_m,
            "{path}: ball {vb}"
        );
        assert_eq!(g.contacts(), 1, "{path}");
    }
}

#[test]
fn a_contact_spring_only_pushes() {
    // Activation at 80, rest length 51: a particle 60 from the ball's centre has a contact
    // spring (it counts) that is stretched, and a push-only spring pulls nothing: after a step
    // from rest, particle and ball are still at rest, on every path. At 40 it pushes.
    for path in PATHS {
        for (d, pushes) in [(60.0, false), (40.0, true)] {
            let mut g = sim(&s(&[
                "net.nodes=[2,2]",
                "net.spacing=[200,200]",
                "net.pinned=[[1,0],[0,1],[1,1]]",
                "net.stiffness=0",
                "net.damping=0",
                "ball.velocity=[0,0,0]",
                "ball.distance=500",
                "contact.activation_distance=80",
                "sim.dt=1e-4",
                &format!("sim.integrator={path}"),
            ]));
            g.set_ball_state([-100.0, -100.0, d], [0.0; 3]).unwrap();
            g.step().unwrap();
            assert_eq!(g.contacts(), 1, "{path} at {d}");
            let (vp, vb) = (g.state().velocity(0)[2], g.ball_velocity()[2]);
            if pushes {
                assert!(vp < 0.0 && vb > 0.0, "{path} at {d}: {vp}, {vb}");
            } else {
                assert_eq!(
                    (vp, vb),
                    (0.0, 0.0),
                    "{path} at {d}: a stretched contact pulls"
                );
            }
        }
    }
}

#[test]
fn a_ball_in_free_fall_falls_as_each_scheme_says() {
    // The net far away: v = g t exactly on every path; x = ½ g t² times (1 − 1/n) for
    // explicit Euler (velocity lags), (1 + 1/n) for symplectic and backward Euler (velocity
    // leads), exactly 1 for RK4.
    let (g, h, n) = (-981.0, 1e-3, 200u32);
    for path in PATHS {
        let mut sim = sim(&s(&[
            "gravity=[0,-981,0]",
            "ball.distance=1e6",
            "ball.velocity=[0,0,0]",
            &format!("sim.integrator={path}"),
            "sim.cg_tolerance=1e-14",
        ]));
        let y0 = sim.ball_position()[1];
        for _ in 0..n {
            sim.step().unwrap();
        }
        let t = n as f64 * h;
        let v = sim.ball_velocity()[1];
        assert!((v - g * t).abs() < 1e-9 * (g * t).abs(), "{path}: v {v}");
        let factor = match path {
            "explicit-euler" => 1.0 - 1.0 / n as f64,
            "rk4" => 1.0,
            _ => 1.0 + 1.0 / n as f64,
        };
        let dy = sim.ball_position()[1] - y0;
        let expect = 0.5 * g * t * t * factor;
        assert!(
            (dy - expect).abs() < 1e-9 * expect.abs(),
            "{path}: fell {dy}, expected {expect}"
        );
    }
}

#[test]
fn a_spring_tears_just_above_the_break_force_and_not_just_below() {
    // A 2 × 2 structural net, nothing pinned, stretched along x so each horizontal spring's
    // elastic tension k (l − L) is the break force × (1 ± 1e-9); the vertical ones stay at rest.
    let (k, limit, spacing) = (100.0, 200.0, 40.0);
    for path in ["symplectic-euler", "explicit-euler", "implicit-euler"] {
        for (factor, torn) in [(1.0 + 1e-9, 2usize), (1.0 - 1e-9, 0)] {
            let mut g = sim(&s(&[
                "net.nodes=[2,2]",
                "net.spacing=[40,20]",
                "net.pinned=none",
                "net.damping=0",
                &format!("net.stiffness={k}"),
                &format!("net.break_force={limit}"),
                "ball.distance=1e6",
                &format!("sim.integrator={path}"),
            ]));
            let stretch = limit / k * factor;
            g.edit_state(|st| {
                for p in [1, 3] {
                    st.x[0][p] = st.x[0][p - 1] + spacing + stretch;
                }
            });
            g.step().unwrap();
            assert_eq!(g.broken(), torn, "{path} at {factor}");
        }
    }
}

#[test]
fn a_spring_damps_at_the_analytic_rate_relative_and_axial() {
    // Node column i = 1 of a 2 × 2 net free, column 0 pinned: each free node hangs on one
    // horizontal spring (k, kd) to a pinned one, and the two move together (their vertical
    // spring neither stretches nor damps). Moved along the spring, each is m x'' = −k x − kd x'
    // for both damping modes: peaks decay as e^{−γ t}, γ = kd / 2m, every damped period
    // 2π / √(k/m − γ²). Symplectic Euler at ω h = 0.003 is off by O(ω h): 1 % bounds it.
    let (k, kd, m, h): (f64, f64, f64, f64) = (100.0, 0.5, 0.1, 1e-4);
    let gamma = kd / (2.0 * m);
    let omega_d = (k / m - gamma * gamma).sqrt();
    for mode in ["relative", "axial"] {
        let mut g = sim(&s(&[
            "net.nodes=[2,2]",
            "net.spacing=[40,20]",
            "net.pinned=[[0,0],[0,1]]",
            &format!("net.stiffness={k}"),
            &format!("net.damping={kd}"),
            &format!("net.node_mass={m}"),
            &format!("net.damping_mode={mode}"),
            "net.break_force=inf",
            "ball.distance=1e6",
            &format!("sim.dt={h}"),
        ]));
        let x_rest = g.state().x[0][1];
        g.edit_state(|st| {
            st.x[0][1] += 5.0;
            st.x[0][3] += 5.0;
        });
        // Peaks of x − x_rest over about 4 periods.
        let mut peaks = Vec::new();
        let (mut prev, mut prev2) = (5.0f64, 5.0f64);
        for _ in 0..(4.5 * std::f64::consts::TAU / omega_d / h) as usize {
            g.step().unwrap();
            let x = g.state().x[0][1] - x_rest;
            if prev > prev2 && prev > x && prev > 0.0 {
                peaks.push((g.time() - h, prev));
            }
            (prev2, prev) = (prev, x);
        }
        assert!(peaks.len() >= 3, "{mode}: {peaks:?}");
        for w in peaks.windows(2) {
            let (t0, a0) = w[0];
            let (t1, a1) = w[1];
            let rate = (a0 / a1).ln() / (t1 - t0);
            assert!(
                (rate - gamma).abs() < 0.01 * gamma,
                "{mode}: decay rate {rate}, analytic {gamma}"
            );
            let period = t1 - t0;
            let expect = std::f64::consts::TAU / omega_d;
            assert!(
                (period - expect).abs() < 0.01 * expect,
                "{mode}: period {period}, analytic {expect}"
            );
        }
    }
}

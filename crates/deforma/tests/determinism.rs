//! The same scene gives bit-identical results run twice, and with one thread or several.

mod common;
use common::seed_with;
use deforma::goal::GoalSim;

fn bits(sim: &GoalSim) -> Vec<u64> {
    sim.state()
        .x
        .iter()
        .chain(sim.state().v.iter())
        .flat_map(|a| a.iter().map(|v| v.to_bits()))
        .collect()
}

fn run(overrides: &[&str], steps: u64) -> Vec<u64> {
    let scene = seed_with(overrides);
    let mut sim = GoalSim::new(&scene).unwrap();
    // The divergence watch's energy budget too: it comes from sums the parallel sweep forms.
    let mut budget = Vec::new();
    for _ in 0..steps {
        sim.step().unwrap();
        budget.push(sim.energy_budget().to_bits());
    }
    let mut b = bits(&sim);
    b.extend(budget);
    b
}

/// Runs the scene on a pool of 1 thread and one of 4 and asserts the same bits.
fn assert_same_with_1_and_4_threads(overrides: &[&str], steps: u64) {
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let a = pool(1).install(|| run(overrides, steps));
    let b = pool(4).install(|| run(overrides, steps));
    assert!(a == b, "results differ between 1 and 4 threads");
}

#[test]
fn twice_is_bit_identical() {
    for integ in ["symplectic-euler", "explicit-euler", "rk4"] {
        let o = [
            &format!("sim.integrator={integ}") as &str,
            "net.layout=structural-shear-bend",
        ];
        assert_eq!(run(&o, 700), run(&o, 700), "{integ}");
    }
}

#[test]
fn one_thread_or_many_is_bit_identical() {
    // 120 × 120 particles: above the parallel threshold, so the parallel paths run.
    let o = [
        "net.nodes=[120,120]",
        "net.spacing=[6,3]",
        "net.layout=structural-shear-bend",
        "ball.radius=30",
        "ball.velocity=[0,0,-900]",
        "ball.distance=60",
        "contact.activation_distance=31",
        "contact.rest_length=31",
    ];
    assert_same_with_1_and_4_threads(&o, 150);
}

#[test]
fn a_wide_short_net_splits_and_agrees_across_threads() {
    // 9000 × 3: past the parallel threshold with fewer rows than the smallest band.
    let o = [
        "net.nodes=[9000,3]",
        "net.spacing=[1,1]",
        "net.layout=structural-shear-bend",
        "net.pinned=top",
    ];
    assert_same_with_1_and_4_threads(&o, 20);
}

#[test]
fn f32_is_bit_identical_across_threads_and_runs() {
    // sim.precision = "f32": the same sweep in f32, banded and parallel above the threshold
    // (a low break force: the hit tears), and on the report's small net (the flat sweep, one
    // thread whatever the pool: the check is that the pool changes nothing) with axial damping.
    let big = [
        "sim.precision=f32",
        "net.nodes=[120,120]",
        "net.spacing=[6,3]",
        "net.layout=structural-shear-bend",
        "net.break_force=400",
        "ball.radius=30",
        "ball.velocity=[0,0,-900]",
        "ball.distance=60",
        "contact.activation_distance=31",
        "contact.rest_length=31",
    ];
    assert_same_with_1_and_4_threads(&big, 150);
    let small = [
        "sim.precision=f32",
        "net.layout=structural-shear-bend",
        "net.damping_mode=axial",
    ];
    assert_eq!(run(&small, 700), run(&small, 700));
    assert_same_with_1_and_4_threads(&small, 400);
    // And f32 is not f64: the sweep really ran in the other precision.
    assert_ne!(run(&small[1..], 400), run(&small, 400));
}

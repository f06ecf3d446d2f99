//! The peer-comparison net (bench/peers/README.md), stepped through the library and timed.
//!
//! An N × N structural-shear-bend grid, spacing [1, 1], k = 100, relative damping kd = 0.05,
//! node mass 0.1, symplectic Euler at dt = 1e-3, gravity [0, -9.81, 0], top row pinned, no
//! tearing, the ball parked 1e9 units away at rest. Prints one JSON line with the same fields
//! as the Python peers in bench/peers/.
//!
//! ```text
//! cargo run --release -p deforma --example peer_net -- --n 316 [--steps S] [--warmup W] [--repeats R]
//! ```

use std::time::Instant;

use deforma::goal::GoalSim;
use deforma::net::spring_count;
use deforma::scene::{Layout, Scene};

struct Args {
    n: usize,
    steps: Option<u64>,
    warmup: u64,
    repeats: usize,
    /// `sim.precision = "f32"` (`--f32`).
    f32: bool,
}

const USAGE: &str =
    "usage: peer_net [--n N (>= 3)] [--steps S (>= 1)] [--warmup W (>= 0)] [--repeats R (>= 1)] [--f32]";

fn usage(msg: &str) -> ! {
    eprintln!("peer_net: {msg}");
    eprintln!("{USAGE}");
    std::process::exit(2);
}

fn parse_args() -> Args {
    let mut a = Args {
        n: 100,
        steps: None,
        warmup: 100,
        repeats: 3,
        f32: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        if flag == "--f32" {
            a.f32 = true;
            continue;
        }
        let mut value = |what: &str| -> u64 {
            let v = it
                .next()
                .unwrap_or_else(|| usage(&format!("{flag} needs a value ({what})")));
            v.parse::<u64>()
                .unwrap_or_else(|_| usage(&format!("{flag} = {v:?}: must be an integer ({what})")))
        };
        match flag.as_str() {
            "--n" => a.n = value("particles per side, >= 3") as usize,
            "--steps" => a.steps = Some(value("timed steps per repeat, >= 1")),
            "--warmup" => a.warmup = value("untimed steps first, >= 0"),
            "--repeats" => a.repeats = value("timed repeats, >= 1") as usize,
            "-h" | "--help" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            other => usage(&format!("unknown flag {other:?}")),
        }
    }
    if a.n < 3 {
        usage(&format!("--n = {}: must be >= 3", a.n));
    }
    if a.steps == Some(0) {
        usage("--steps = 0: must be >= 1");
    }
    if a.repeats == 0 {
        usage("--repeats = 0: must be >= 1");
    }
    a
}

/// Lowest y, mean y, mean y of the row just below the pinned one, and the largest distance of
/// a pinned particle from its start.
fn figures(sim: &GoalSim, start_top_y: f64) -> (f64, f64, f64, f64) {
    let (nx, ny) = (sim.net().nx, sim.net().ny);
    let n = nx * ny;
    let (x, y) = (&sim.state().x[0][..n], &sim.state().x[1][..n]);
    let z = &sim.state().x[2][..n];
    let lowest = y.iter().copied().fold(f64::INFINITY, f64::min);
    let mean = y.iter().sum::<f64>() / n as f64;
    let row = &y[(ny - 2) * nx..(ny - 1) * nx];
    let row_mean = row.iter().sum::<f64>() / nx as f64;
    let mut moved: f64 = 0.0;
    for i in 0..nx {
        let p = (ny - 1) * nx + i;
        let x0 = sim.rest()[0][p];
        let d = ((x[p] - x0).powi(2) + (y[p] - start_top_y).powi(2) + z[p].powi(2)).sqrt();
        moved = moved.max(d);
    }
    (lowest, mean, row_mean, moved)
}

/// CPU time of this process (every thread), s, from /proc/self/stat (utime + stime, in
/// USER_HZ = 100 ticks on Linux); `None` elsewhere.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name, which is in parentheses and may hold spaces.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

fn main() {
    let args = parse_args();
    let n = args.n;
    let mut overrides: Vec<String> = [
        format!("net.nodes=[{n}, {n}]"),
        "net.layout=\"structural-shear-bend\"".into(),
        "net.pinned=\"top\"".into(),
        "net.spacing=[1.0, 1.0]".into(),
        "net.stiffness=100.0".into(),
        "net.damping=0.05".into(),
        "net.damping_mode=\"relative\"".into(),
        "net.node_mass=0.1".into(),
        "net.break_force=inf".into(),
        "gravity=[0.0, -9.81, 0.0]".into(),
        "sim.dt=0.001".into(),
        "sim.integrator=\"symplectic-euler\"".into(),
        "sim.substeps=1".into(),
        "ball.distance=1e9".into(),
        "ball.velocity=[0.0, 0.0, 0.0]".into(),
    ]
    .into();
    let precision = if args.f32 { "f32" } else { "f64" };
    overrides.push(format!("sim.precision=\"{precision}\""));
    let text = Scene::builtin_text("goal").unwrap_or_else(|e| {
        eprintln!("peer_net: {e}");
        std::process::exit(1)
    });
    let scene = Scene::from_toml_with(text, &overrides).unwrap_or_else(|e| {
        eprintln!("peer_net: {e}");
        std::process::exit(1)
    });
    let mut sim = GoalSim::new(&scene).unwrap_or_else(|e| {
        eprintln!("peer_net: {e}");
        std::process::exit(1)
    });
    let springs = spring_count(Layout::StructuralShearBend, n, n);
    assert_eq!(
        springs,
        sim.net().live_springs(),
        "closed-form spring count"
    );
    // About 2 s at 1e8 spring updates per second, the order of the fastest peers here.
    let steps = args
        .steps
        .unwrap_or_else(|| ((2.0e8 / springs as f64).round() as u64).clamp(5, 20000));
    let top_y = sim.rest()[1][(n - 1) * n];
    let step = |sim: &mut GoalSim| {
        sim.step().unwrap_or_else(|e| {
            eprintln!("peer_net: {e}");
            std::process::exit(1)
        });
    };
    for _ in 0..args.warmup {
        step(&mut sim);
    }
    let (check_lowest, check_mean, check_row, _) = figures(&sim, top_y);
    let mut times = Vec::with_capacity(args.repeats);
    let mut cpus = Vec::with_capacity(args.repeats);
    for _ in 0..args.repeats {
        let c0 = cpu_seconds();
        let t0 = Instant::now();
        for _ in 0..steps {
            step(&mut sim);
        }
        times.push(t0.elapsed().as_secs_f64());
        if let (Some(a), Some(b)) = (c0, cpu_seconds()) {
            cpus.push(b - a);
        }
    }
    let all: Vec<String> = times.iter().map(|t| format!("{t:.6}")).collect();
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        // The median (the mean of the two middle ones for an even count), as Python's.
        let m = v.len() / 2;
        if v.len() % 2 == 1 {
            v[m]
        } else {
            0.5 * (v[m - 1] + v[m])
        }
    };
    let seconds = median(&mut times);
    let min_seconds = times[0];
    let cpu = if cpus.len() == times.len() {
        format!("{:.6}", median(&mut cpus))
    } else {
        "null".to_string()
    };
    let (lowest, _, _, moved) = figures(&sim, top_y);
    let rest_lowest = sim.rest()[1][0];
    let ok = moved == 0.0 && lowest < rest_lowest && lowest.is_finite();
    let peer = if args.f32 { "deforma-f32" } else { "deforma" };
    println!(
        "{{\"peer\": \"{peer}\", \"n\": {n}, \"springs\": {springs}, \"steps\": {steps}, \"seconds\": {seconds:.6}, \
         \"spring_updates_per_s\": {:.6e}, \"threads\": {}, \"version\": \"{}\", \"precision\": \"{precision}\", \
         \"repeats\": [{}], \"min_seconds\": {min_seconds:.6}, \"cpu_seconds\": {cpu}, \"warmup\": {}, \"check\": {{\"lowest_y\": {check_lowest:.12}, \"mean_y\": {check_mean:.12}, \
         \"row_below_top_y\": {check_row:.12}}}, \"final_lowest_y\": {lowest:.9}, \"pinned_moved\": {moved:e}, \
         \"physics_ok\": {ok}, \"model\": \"deforma GoalSim::step (the fused sweep, rayon)\"}}",
        springs as f64 * steps as f64 / seconds,
        rayon::current_num_threads(),
        env!("CARGO_PKG_VERSION"),
        all.join(", "),
        args.warmup,
    );
}

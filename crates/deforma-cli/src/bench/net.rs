//! `deforma bench` of the net: the report's cost study ("Coste computacional de las diferentes
//! disposiciones"). For each layout and grid size it counts the springs and times
//! [`GoalSim::step`], and prints the report's two tables (time and springs, layouts × particle
//! counts) with the report's own figures beside ours where the sizes match.

use std::fmt::Write as _;

use deforma::goal::GoalSim;
use deforma::integrate::Integrator;
use deforma::net::spring_count;
use deforma::scene::{Layout, Scene};
use serde::Serialize;

use super::common::{in_pool, sample, BenchArgs};
use crate::error::Failure;
use crate::load::load_scene;
use crate::progress::Bar;

/// The report's sizes and its two tables, in the order of [`Layout::ALL`].
const REPORT_SIZES: [usize; 3] = [860, 3480, 7860];
/// "TIEMPO COMPUTACIONAL" (the report gives no unit).
const REPORT_TIME: [[Option<f64>; 3]; 7] = [
    [Some(0.62628035), Some(2.10945155), Some(5.19696183)],
    [Some(0.43056113), Some(2.08350862), Some(5.47542135)],
    [Some(0.46146242), Some(2.10411542), Some(5.2934735)],
    [Some(0.76304267), Some(4.08222115), Some(79.090465)],
    [Some(0.69336718), Some(3.96077457), Some(57.7663443)],
    [Some(0.6550887), Some(3.82030541), Some(45.8365383)],
    [Some(1.04373362), Some(5.49336451), None],
];
/// "NÚMERO DE MUELLES".
const REPORT_SPRINGS: [[Option<usize>; 3]; 7] = [
    [Some(1597), Some(6713), Some(15340)],
    [Some(1482), Some(6474), Some(14986)],
    [Some(1474), Some(6466), Some(14878)],
    [Some(3079), Some(13187), Some(30335)],
    [Some(3071), Some(13179), Some(30327)],
    [Some(2956), Some(12940), Some(29964)],
    [Some(4553), Some(19653), None],
];

const DEFAULT_SIZES: [usize; 6] = [860, 3480, 7860, 62_500, 250_000, 1_000_000];
const MAX_PARTICLES: usize = 16_000_000;

/// What exactly is timed.
pub const TIMED: &str = "GoalSim::step() alone (forces: springs, damping, contact search over every particle; \
integration; tear check; finiteness check) on the seed scene `goal` with net.layout and net.nodes swapped in \
(spacing 40 x 20, border pinned, symplectic Euler, dt 1 ms unless --set), the ball parked 1e9 units away so \
no contact spring forms, the net plucked (free particles start with small z velocities) so it moves; \
after one warm-up sample, the median over samples of (sample time / steps)";

/// One (layout, size) cell.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// Layout name.
    pub layout: String,
    /// Particles, nx × ny.
    pub particles: usize,
    /// Grid shape.
    pub nx: usize,
    /// Grid shape.
    pub ny: usize,
    /// Springs of the built net.
    pub springs: usize,
    /// SPEC.md's formula for the layout and grid.
    pub springs_formula: usize,
    /// Median time per step, s.
    pub time_per_step_s: f64,
    /// Fastest sample's time per step, s.
    pub min_time_per_step_s: f64,
    /// springs / time per step.
    pub spring_updates_per_s: f64,
    /// Nanoseconds per spring per step.
    pub ns_per_spring: f64,
    /// Timed steps per sample.
    pub steps_per_sample: u64,
    /// Samples.
    pub samples: usize,
    /// The report's time at this size, if it has one (no unit given).
    pub report_time: Option<f64>,
    /// The report's spring count at this size, if it has one.
    pub report_springs: Option<usize>,
    /// With `net.self_collision`: the share of a step the collision search takes (the
    /// spatial hash's rebuilds of the pair list, per step, times one rebuild's time, over the
    /// time per step), and the rebuilds per step.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub collision_search: Option<CollisionShare>,
    /// For an integrator other than symplectic Euler: the median time per step of the same
    /// cell with symplectic Euler (the explicit step), s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub explicit_time_per_step_s: Option<f64>,
    /// time_per_step_s / explicit_time_per_step_s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_over_explicit: Option<f64>,
    /// With implicit Euler: conjugate-gradient iterations per step, over the timed and warm-up
    /// steps.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cg_iterations_per_step: Option<f64>,
}

/// The share of a step self-collision's search takes (see [`Cell::collision_search`]).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct CollisionShare {
    /// Pair-list rebuilds per step over the timed and warm-up steps.
    pub rebuilds_per_step: f64,
    /// Median time of one rebuild (the hash over the net's final positions), s.
    pub rebuild_s: f64,
    /// rebuilds_per_step × rebuild_s / time per step.
    pub share: f64,
}

/// Times the collision search of `sim`'s self-collision, if it has one, given the rebuilds and
/// steps at the start of the timing and the time per step.
fn collision_share(
    sim: &GoalSim,
    start: Option<(u64, u64)>,
    time_per_step: f64,
) -> Option<CollisionShare> {
    let c = sim.forces().self_collision()?;
    let (r0, s0) = start?;
    let steps = (sim.steps() - s0).max(1) as f64;
    let rebuilds_per_step = (c.rebuilds() - r0) as f64 / steps;
    let n = sim.net().len();
    let nx = sim.net().nx;
    let x = &sim.state().x;
    let xs: [&[f64]; 3] = std::array::from_fn(|a| &x[a][..n]);
    let mut hash = deforma::collide::SpatialHash::default();
    let mut out = Vec::new();
    let mut times: Vec<f64> = (0..7)
        .map(|_| {
            let t = std::time::Instant::now();
            hash.pairs_within(
                xs,
                c.search_radius(),
                |p, q| deforma::collide::neighbours(p, q, nx),
                &mut out,
            );
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let rebuild_s = times[times.len() / 2];
    Some(CollisionShare {
        rebuilds_per_step,
        rebuild_s,
        share: rebuilds_per_step * rebuild_s / time_per_step,
    })
}

/// The whole benchmark.
#[derive(Debug, Clone, Serialize)]
pub struct BenchResult {
    /// What is timed.
    pub timed: &'static str,
    /// Threads of the machine (available parallelism).
    pub machine_threads: usize,
    /// Threads of the pool the benchmark ran on.
    pub threads: usize,
    /// `debug` or `release`.
    pub profile: &'static str,
    /// Integrator of the timed scene.
    pub integrator: String,
    /// The float type of the timed step (`sim.precision`: `f64` or `f32`).
    pub precision: &'static str,
    /// Every cell, by size then layout.
    pub cells: Vec<Cell>,
    /// Least-squares exponent p of time per step ∝ springs^p over all cells.
    pub growth_exponent: Option<f64>,
    /// The same exponent for each layout alone, over its sizes.
    pub growth_by_layout: Vec<(String, Option<f64>)>,
}

/// A grid shape for a particle count, and whether it was asked for explicitly.
fn shape_for(n: usize) -> (usize, usize) {
    if n <= 10_000 && n.is_multiple_of(15) && n / 15 >= 15 {
        return (n / 15, 15);
    }
    let r = (n as f64).sqrt() as usize;
    for ny in (2..=r.max(2)).rev() {
        if n.is_multiple_of(ny) {
            let nx = n / ny;
            if nx <= 4 * ny {
                return (nx, ny);
            }
            break;
        }
    }
    let s = ((n as f64).sqrt().round() as usize).max(2);
    (s, s)
}

fn parse_sizes(text: Option<&str>) -> Result<Vec<(usize, usize)>, Failure> {
    let Some(text) = text else {
        return Ok(DEFAULT_SIZES.iter().map(|&n| shape_for(n)).collect());
    };
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim) {
        let bad = || {
            Failure::Input(format!(
                "--particles {text}: `{part}` is not a particle count (a whole number from 4 to {MAX_PARTICLES}) \
                 or a grid shape NXxNY (each side >= 2)"
            ))
        };
        let (nx, ny) = if let Some((a, b)) = part.split_once(['x', 'X']) {
            let nx: usize = a.trim().parse().map_err(|_| bad())?;
            let ny: usize = b.trim().parse().map_err(|_| bad())?;
            if nx < 2 || ny < 2 {
                return Err(bad());
            }
            (nx, ny)
        } else {
            let n: usize = part.parse().map_err(|_| bad())?;
            if n < 4 {
                return Err(bad());
            }
            shape_for(n)
        };
        if nx.saturating_mul(ny) > MAX_PARTICLES {
            return Err(bad());
        }
        out.push((nx, ny));
    }
    Ok(out)
}

fn parse_layouts(text: &str) -> Result<Vec<Layout>, Failure> {
    if text.trim() == "all" {
        return Ok(Layout::ALL.to_vec());
    }
    text.split(',')
        .map(str::trim)
        .map(|l| {
            Layout::from_name(l).ok_or_else(|| {
                let all: Vec<&str> = Layout::ALL.iter().map(|l| l.name()).collect();
                Failure::Input(format!(
                    "--layouts {text}: no layout `{l}`; use all or some of {}",
                    all.join(", ")
                ))
            })
        })
        .collect()
}

fn time_cell(
    base: &Scene,
    layout: Layout,
    nx: usize,
    ny: usize,
    args: &BenchArgs,
) -> Result<Cell, Failure> {
    let mut scene = base.clone();
    let mut net = scene.net_or_default();
    net.layout = layout;
    net.nodes = [nx as u32, ny as u32];
    scene.net = Some(net);
    let mut ball = scene.ball_or_default();
    ball.distance = 1e9;
    scene.ball = Some(ball);
    let mut sim = GoalSim::new(&scene)?;
    // Pluck the net: a smooth, deterministic z velocity on every free particle.
    let n = sim.net().len();
    let w = sim.inv_mass().to_vec();
    sim.edit_state(|s| {
        for p in 0..n {
            if w[p] > 0.0 {
                let (i, j) = ((p % nx) as f64, (p / nx) as f64);
                s.v[2][p] = (0.37 * i).sin() * (0.53 * j).cos();
            }
        }
    });
    let springs = sim.net().live_springs();
    let steps = args
        .steps
        .unwrap_or_else(|| (4_000_000 / springs.max(1)).clamp(2, 1000) as u64);
    let start = sim
        .forces()
        .self_collision()
        .map(|c| (c.rebuilds(), sim.steps()));
    let (mut cg, mut stepped) = (0u64, 0u64);
    let (t, min) = sample(steps, args.samples, |k| {
        for _ in 0..k {
            sim.step()?;
            cg += u64::from(sim.cg_iterations());
        }
        stepped += k;
        Ok(())
    })?;
    let implicit = sim.integrator() == Integrator::ImplicitEuler;
    let particles = nx * ny;
    let li = Layout::ALL.iter().position(|&l| l == layout).unwrap_or(0);
    let ri = REPORT_SIZES.iter().position(|&s| s == particles);
    Ok(Cell {
        layout: layout.name().to_string(),
        particles,
        nx,
        ny,
        springs,
        springs_formula: spring_count(layout, nx, ny),
        time_per_step_s: t,
        min_time_per_step_s: min,
        spring_updates_per_s: springs as f64 / t,
        ns_per_spring: t * 1e9 / springs as f64,
        steps_per_sample: steps,
        samples: args.samples,
        report_time: ri.and_then(|r| REPORT_TIME[li][r]),
        report_springs: ri.and_then(|r| REPORT_SPRINGS[li][r]),
        collision_search: collision_share(&sim, start, t),
        explicit_time_per_step_s: None,
        time_over_explicit: None,
        cg_iterations_per_step: implicit.then(|| cg as f64 / stepped.max(1) as f64),
    })
}

/// `cell` with its time against `explicit`'s (the same cell with symplectic Euler).
fn beside(mut cell: Cell, explicit: &Cell) -> Cell {
    cell.explicit_time_per_step_s = Some(explicit.time_per_step_s);
    cell.time_over_explicit = Some(cell.time_per_step_s / explicit.time_per_step_s);
    cell
}

/// Least-squares slope of log(time) against log(springs).
fn growth(cells: &[Cell]) -> Option<f64> {
    if cells.len() < 2 {
        return None;
    }
    let pts: Vec<(f64, f64)> = cells
        .iter()
        .map(|c| ((c.springs as f64).ln(), c.time_per_step_s.ln()))
        .collect();
    let n = pts.len() as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// `deforma bench` of the net: every layout and size asked for, timed on the caller's thread
/// pool or one of `--threads`, printed as the report's tables (or one JSON object).
pub fn bench(args: &BenchArgs) -> Result<(), Failure> {
    let layouts = parse_layouts(&args.layouts)?;
    let sizes = parse_sizes(args.particles.as_deref())?;
    let mut set = args.set.clone();
    if let Some(name) = &args.integrator {
        if let Some(s) = set
            .iter()
            .find(|s| s.trim_start().starts_with("sim.integrator"))
        {
            return Err(Failure::Input(format!(
                "--integrator {name} and --set {s} both name the integrator; give it once"
            )));
        }
        set.push(format!("sim.integrator={name}"));
    }
    let base = load_scene("goal", &set)?;
    // The explicit step to compare with: the same scene with symplectic Euler.
    let explicit = (base.sim.integrator != Integrator::SymplecticEuler).then(|| {
        let mut e = base.clone();
        e.sim.integrator = Integrator::SymplecticEuler;
        e
    });
    let go = || -> Result<BenchResult, Failure> {
        let mut cells = Vec::new();
        let bar = Bar::new("bench", (sizes.len() * layouts.len()) as u64, "cells");
        for &(nx, ny) in &sizes {
            for &l in &layouts {
                bar.message(format!("{} {nx}x{ny}", l.name()));
                let mut cell = time_cell(&base, l, nx, ny, args)?;
                if let Some(e) = &explicit {
                    cell = beside(cell, &time_cell(e, l, nx, ny, args)?);
                }
                cells.push(cell);
                bar.inc(1);
            }
        }
        bar.finish();
        Ok(BenchResult {
            timed: TIMED,
            machine_threads: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            threads: rayon::current_num_threads(),
            profile: if cfg!(debug_assertions) {
                "debug"
            } else {
                "release"
            },
            integrator: base.sim.integrator.name().to_string(),
            precision: base.sim.precision.name(),
            growth_exponent: growth(&cells),
            growth_by_layout: layouts
                .iter()
                .map(|l| {
                    let mine: Vec<Cell> = cells
                        .iter()
                        .filter(|c| c.layout == l.name())
                        .cloned()
                        .collect();
                    (l.name().to_string(), growth(&mine))
                })
                .collect(),
            cells,
        })
    };
    let result = in_pool(args.threads, go)?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&result).expect("bench serialises")
        );
    } else {
        print!("{}", tables(&result, &layouts, &sizes));
        for c in &result.cells {
            if let Some(cs) = c.collision_search {
                println!(
                    "self-collision search, {} {}: {:.2} % of a step ({:.4} pair-list rebuilds \
                     per step of {:.3e} s each)",
                    c.layout,
                    c.particles,
                    100.0 * cs.share,
                    cs.rebuilds_per_step,
                    cs.rebuild_s
                );
            }
        }
    }
    Ok(())
}

fn tables(r: &BenchResult, layouts: &[Layout], sizes: &[(usize, usize)]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "deforma bench: {} build, {} threads (machine: {}), integrator {}, {}",
        r.profile, r.threads, r.machine_threads, r.integrator, r.precision
    );
    let _ = writeln!(s, "timed: {}", r.timed);
    let shapes: Vec<String> = sizes
        .iter()
        .map(|(x, y)| format!("{} = {x} x {y}", x * y))
        .collect();
    let _ = writeln!(
        s,
        "grids: {}\n  (spacing 40 x 20; ny = 15 where 15 divides a count up to 10000, as in the report's \
         3480 = 232 x 15, the only shape it gives, whose structural and bend counts match; otherwise the \
         most nearly square factor pair; the report's 860 and 7860 counts fit no grid exactly)",
        shapes.join(", ")
    );
    let cell = |l: Layout, (nx, ny): (usize, usize)| {
        r.cells
            .iter()
            .find(|c| c.layout == l.name() && c.nx == nx && c.ny == ny)
    };
    let has_report = sizes.iter().any(|(x, y)| REPORT_SIZES.contains(&(x * y)));
    let w = 22;
    let table = |s: &mut String, title: &str, f: &dyn Fn(&Cell) -> String| {
        let _ = writeln!(s, "\n{title}");
        let _ = write!(s, "{:<22}", "layout \\ particles");
        for (x, y) in sizes {
            let _ = write!(s, " {:>w$}", x * y);
        }
        s.push('\n');
        for &l in layouts {
            let _ = write!(s, "{:<22}", l.name());
            for &sz in sizes {
                let _ = write!(s, " {:>w$}", cell(l, sz).map(f).unwrap_or_default());
            }
            s.push('\n');
        }
    };
    let note = if has_report {
        " [the report's figure, no unit given]"
    } else {
        ""
    };
    table(&mut s, &format!("TIME PER STEP (ms){note}"), &|c| {
        let ours = format!("{:.4}", c.time_per_step_s * 1e3);
        match c.report_time {
            Some(t) => format!("{ours} [{t:.3}]"),
            None => ours,
        }
    });
    let note = if has_report {
        " [the report's count]"
    } else {
        ""
    };
    table(&mut s, &format!("NUMBER OF SPRINGS{note}"), &|c| {
        let mark = if c.springs == c.springs_formula {
            ""
        } else {
            " (!= formula)"
        };
        match c.report_springs {
            Some(n) => format!("{}{mark} [{n}]", c.springs),
            None => format!("{}{mark}", c.springs),
        }
    });
    table(&mut s, "SPRING UPDATES PER SECOND (millions)", &|c| {
        format!("{:.1}", c.spring_updates_per_s / 1e6)
    });
    table(&mut s, "NANOSECONDS PER SPRING PER STEP", &|c| {
        format!("{:.2}", c.ns_per_spring)
    });
    if r.cells.iter().any(|c| c.time_over_explicit.is_some()) {
        table(
            &mut s,
            &format!(
                "TIME PER STEP OVER SYMPLECTIC EULER'S (x) [symplectic Euler's, ms]: {} against the explicit step",
                r.integrator
            ),
            &|c| match (c.time_over_explicit, c.explicit_time_per_step_s) {
                (Some(q), Some(e)) => format!("{q:.2} [{:.4}]", e * 1e3),
                _ => String::new(),
            },
        );
    }
    if r.cells.iter().any(|c| c.cg_iterations_per_step.is_some()) {
        table(&mut s, "CONJUGATE-GRADIENT ITERATIONS PER STEP", &|c| {
            c.cg_iterations_per_step
                .map(|n| format!("{n:.1}"))
                .unwrap_or_default()
        });
    }
    if let Some(p) = r.growth_exponent {
        let lo = r
            .cells
            .iter()
            .map(|c| c.ns_per_spring)
            .fold(f64::INFINITY, f64::min);
        let hi = r.cells.iter().map(|c| c.ns_per_spring).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "\ngrowth: time per step ~ springs^{p:.3} (least squares over {} cells); {lo:.2} to {hi:.2} ns per \
             spring per step",
            r.cells.len()
        );
        let per: Vec<String> = r
            .growth_by_layout
            .iter()
            .filter_map(|(l, p)| p.map(|p| format!("{l} {p:.3}")))
            .collect();
        if !per.is_empty() {
            let _ = writeln!(s, "growth by layout, over its sizes: {}", per.join(", "));
        }
    }
    if has_report {
        let _ = writeln!(
            s,
            "the report's times grow much faster than its spring counts (structural-shear: 3079 -> 30335 springs, \
             x9.9; 0.763 -> 79.09, x104)"
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_shapes() {
        // The report's 3480 is 232 x 15; 7860 takes ny = 15 too; 860 is no multiple of 15.
        assert_eq!(shape_for(3480), (232, 15));
        assert_eq!(shape_for(7860), (524, 15));
        assert_eq!(shape_for(860), (43, 20));
        assert_eq!(shape_for(1_000_000), (1000, 1000));
        assert_eq!(shape_for(62_500), (250, 250));
        // A prime has no factor pair: the nearest square, whose count is printed.
        assert_eq!(shape_for(7919), (89, 89));
        // Too elongated a factor pair (2 x 4999): the nearest square instead.
        assert_eq!(shape_for(9998), (100, 100));
    }

    #[test]
    fn growth_exponent_of_a_power_law() {
        let cell = |springs: usize, t: f64| Cell {
            layout: "structural".into(),
            particles: 0,
            nx: 0,
            ny: 0,
            springs,
            springs_formula: springs,
            time_per_step_s: t,
            min_time_per_step_s: t,
            spring_updates_per_s: 0.0,
            ns_per_spring: 0.0,
            steps_per_sample: 1,
            samples: 1,
            report_time: None,
            report_springs: None,
            collision_search: None,
            explicit_time_per_step_s: None,
            time_over_explicit: None,
            cg_iterations_per_step: None,
        };
        let cells: Vec<Cell> = [1000, 4000, 16000]
            .iter()
            .map(|&s| cell(s, 1e-9 * (s as f64).powf(1.5)))
            .collect();
        assert!((growth(&cells).unwrap() - 1.5).abs() < 1e-12);
    }

    #[test]
    fn the_collision_share_counts_the_rebuilds_of_the_timed_steps() {
        let scene = Scene::builtin("drape").unwrap();
        let mut sim = GoalSim::new(&scene).unwrap();
        let start = sim
            .forces()
            .self_collision()
            .map(|c| (c.rebuilds(), sim.steps()));
        let t = std::time::Instant::now();
        for _ in 0..400 {
            sim.step().unwrap();
        }
        let per_step = t.elapsed().as_secs_f64() / 400.0;
        let rebuilt = sim.forces().self_collision().unwrap().rebuilds() - start.unwrap().0;
        let cs = collision_share(&sim, start, per_step).unwrap();
        assert!(rebuilt > 0, "the falling net rebuilds its list");
        assert_eq!(cs.rebuilds_per_step, rebuilt as f64 / 400.0);
        assert!(cs.share > 0.0 && cs.share < 1.0, "{cs:?}");
        // Without self-collision there is no share to report.
        let goal = GoalSim::new(&Scene::builtin("goal").unwrap()).unwrap();
        assert!(collision_share(&goal, Some((0, 0)), per_step).is_none());
    }
}

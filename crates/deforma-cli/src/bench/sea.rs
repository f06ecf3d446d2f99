//! `deforma bench --sea`: the sea's cost. For each map resolution and wave count it times
//! [`SeaSim::step`] on the built-in `rough-sea` scene (the height map displaced by the
//! preset's Gerstner waves, its normals, and the beach ball) and prints updates per second;
//! then, for each resolution, the spectrum sea of the built-in `ocean` scene: its height map's
//! FFT synthesis ([`HeightMap::update`] on a spectral map) with the choppy displacement and
//! with heights only, normals and Jacobian included.

use std::fmt::Write as _;

use deforma::sea::SeaSim;
use deforma::waves::HeightMap;
use serde::Serialize;

use super::common::{in_pool, sample, BenchArgs};
use crate::error::Failure;
use crate::load::load_scene;
use crate::progress::Bar;

/// What exactly is timed.
pub const TIMED: &str = "SeaSim::step() on the built-in scene `rough-sea` (Gerstner preset, \
the beach ball riding it) with sea.resolution and sea.count swapped in: every node's displaced \
position and analytic normal, in place, and the ball; after one warm-up sample, the median over \
samples of (sample time / steps)";

/// What the spectrum rows time.
pub const TIMED_SPECTRUM: &str = "HeightMap::update() of the built-in scene `ocean`'s spectrum \
sea (JONSWAP) with sea.resolution swapped in: the spectrum advanced to t (one e^{iwt} per mode), \
the inverse 2-D FFTs (4 with the choppy displacement: height, slopes, horizontal displacement, \
its Jacobian; 2 with sea.choppiness = 0), every node's position, normal and Jacobian; the \
median over samples of (sample time / updates)";

const DEFAULT_RESOLUTIONS: [usize; 3] = [256, 512, 1024];
const DEFAULT_WAVES: [usize; 3] = [1, 4, 16];
/// The largest resolution accepted (a 4096 × 4096 map is 16.8 M nodes, about 800 MB).
const MAX_RESOLUTION: usize = 4096;

/// One (resolution, waves) cell.
#[derive(Debug, Clone, Serialize)]
pub struct SeaCell {
    /// Nodes along each side.
    pub resolution: usize,
    /// Waves summed at each node.
    pub waves: usize,
    /// Median wall time of one update, s.
    pub time_per_update_s: f64,
    /// Fastest sample's time of one update, s.
    pub min_time_per_update_s: f64,
    /// Updates per second (1 / the median).
    pub updates_per_s: f64,
    /// Nanoseconds per node and wave.
    pub ns_per_node_wave: f64,
    /// Steps per sample.
    pub steps_per_sample: u64,
}

/// One resolution of the spectrum sea.
#[derive(Debug, Clone, Serialize)]
pub struct SpectrumCell {
    /// FFT samples along each side.
    pub resolution: usize,
    /// Updates per second with the choppy displacement (sea.choppiness = 1).
    pub choppy_updates_per_s: f64,
    /// Updates per second with heights only (sea.choppiness = 0).
    pub heights_updates_per_s: f64,
    /// Median wall time of one choppy update, s.
    pub choppy_time_per_update_s: f64,
    /// Updates per sample.
    pub steps_per_sample: u64,
}

/// The whole result (the JSON of `--sea --json`).
#[derive(Debug, Clone, Serialize)]
pub struct SeaResult {
    /// What is timed.
    pub timed: &'static str,
    /// Threads of the pool that ran it.
    pub threads: usize,
    /// The cells, resolutions outer.
    pub cells: Vec<SeaCell>,
    /// What the spectrum rows time.
    pub timed_spectrum: &'static str,
    /// The spectrum sea, one row per resolution.
    pub spectrum: Vec<SpectrumCell>,
}

/// Median seconds per update of the `ocean` scene's map at `res` with choppiness `chop`.
fn time_spectrum(
    res: usize,
    chop: f64,
    steps: u64,
    args: &BenchArgs,
) -> Result<(f64, u64), Failure> {
    // The `--set` overrides are the Gerstner rows' (a preset's keys do not apply to a
    // spectrum sea).
    let set = vec![
        format!("sea.resolution=[{res},{res}]"),
        format!("sea.choppiness={chop}"),
    ];
    let scene = load_scene("ocean", &set)?;
    let sim = SeaSim::new(&scene)?;
    let mut map: HeightMap = sim.map.clone();
    let dt = sim.dt;
    let mut t = 0.0;
    let (med, _) = sample(steps, args.samples, |k| {
        for _ in 0..k {
            t += dt;
            std::hint::black_box(map.update(&[], t));
        }
        Ok(())
    })?;
    Ok((med, steps))
}

fn spectrum_cell(res: usize, args: &BenchArgs) -> Result<SpectrumCell, Failure> {
    let steps = args
        .steps
        .unwrap_or_else(|| (30_000_000 / (res * res).max(1)).clamp(2, 1000) as u64);
    let (choppy, steps) = time_spectrum(res, 1.0, steps, args)?;
    let (heights, _) = time_spectrum(res, 0.0, steps, args)?;
    Ok(SpectrumCell {
        resolution: res,
        choppy_updates_per_s: 1.0 / choppy,
        heights_updates_per_s: 1.0 / heights,
        choppy_time_per_update_s: choppy,
        steps_per_sample: steps,
    })
}

fn parse_list(
    text: Option<&str>,
    default: &[usize],
    flag: &str,
    lo: usize,
    hi: usize,
) -> Result<Vec<usize>, Failure> {
    let Some(text) = text else {
        return Ok(default.to_vec());
    };
    text.split(',')
        .map(|t| {
            t.trim()
                .parse::<usize>()
                .ok()
                .filter(|v| (lo..=hi).contains(v))
                .ok_or_else(|| {
                    Failure::Input(format!(
                        "{flag} {text}: `{t}` must be an integer in {lo}..={hi}"
                    ))
                })
        })
        .collect()
}

fn time_cell(res: usize, waves: usize, args: &BenchArgs) -> Result<SeaCell, Failure> {
    let mut set = args.set.clone();
    set.push(format!("sea.resolution=[{res},{res}]"));
    set.push(format!("sea.count={waves}"));
    let scene = load_scene("rough-sea", &set)?;
    let mut sim = SeaSim::new(&scene)?;
    let work = res * res * waves;
    let steps = args
        .steps
        .unwrap_or_else(|| (20_000_000 / work.max(1)).clamp(2, 1000) as u64);
    let (t, min) = sample(steps, args.samples, |k| Ok(sim.run(k)?))?;
    Ok(SeaCell {
        resolution: res,
        waves,
        time_per_update_s: t,
        min_time_per_update_s: min,
        updates_per_s: 1.0 / t,
        ns_per_node_wave: t * 1e9 / work as f64,
        steps_per_sample: steps,
    })
}

/// `deforma bench --sea`: every resolution and wave count asked for, timed on the caller's
/// thread pool or one of `--threads`, printed as tables (or one JSON object).
pub fn bench(args: &BenchArgs) -> Result<(), Failure> {
    let res = parse_list(
        args.resolutions.as_deref(),
        &DEFAULT_RESOLUTIONS,
        "--resolutions",
        2,
        MAX_RESOLUTION,
    )?;
    let waves = parse_list(args.waves.as_deref(), &DEFAULT_WAVES, "--waves", 1, 64)?;
    let result = in_pool(args.threads, || bench_sea(args, &res, &waves))?;
    if args.json {
        println!(
            "{}",
            serde_json::to_string(&result).expect("bench serialises")
        );
    } else {
        print!("{}", tables(&result));
    }
    Ok(())
}

/// Runs the sea benchmark on the caller's thread pool.
fn bench_sea(args: &BenchArgs, res: &[usize], waves: &[usize]) -> Result<SeaResult, Failure> {
    let mut cells = Vec::new();
    let bar = Bar::new(
        "bench --sea",
        (res.len() * waves.len() + res.len()) as u64,
        "cells",
    );
    for &r in res {
        for &w in waves {
            bar.message(format!(
                "{r}x{r} map, {w} wave{}",
                if w == 1 { "" } else { "s" }
            ));
            cells.push(time_cell(r, w, args)?);
            bar.inc(1);
        }
    }
    let mut spectrum = Vec::with_capacity(res.len());
    for &r in res {
        bar.message(format!("{r}x{r} spectrum sea"));
        spectrum.push(spectrum_cell(r, args)?);
        bar.inc(1);
    }
    bar.finish();
    Ok(SeaResult {
        timed: TIMED,
        threads: rayon::current_num_threads(),
        cells,
        timed_spectrum: TIMED_SPECTRUM,
        spectrum,
    })
}

/// The tables of `deforma bench --sea`.
fn tables(r: &SeaResult) -> String {
    let mut res: Vec<usize> = r.cells.iter().map(|c| c.resolution).collect();
    res.dedup();
    let mut waves: Vec<usize> = r.cells.iter().map(|c| c.waves).collect();
    waves.sort_unstable();
    waves.dedup();
    let mut s = String::new();
    let _ = writeln!(s, "timed: {}", r.timed);
    let _ = writeln!(s, "threads: {}", r.threads);
    let table = |s: &mut String, title: &str, f: &dyn Fn(&SeaCell) -> String| {
        let _ = writeln!(s, "\n{title}");
        let _ = write!(s, "{:<18}", "resolution \\ waves");
        for w in &waves {
            let _ = write!(s, "{w:>12}");
        }
        let _ = writeln!(s);
        for &n in &res {
            let _ = write!(s, "{:<18}", format!("{n} x {n}"));
            for &w in &waves {
                let c = r.cells.iter().find(|c| c.resolution == n && c.waves == w);
                let _ = write!(s, "{:>12}", c.map(f).unwrap_or_default());
            }
            let _ = writeln!(s);
        }
    };
    table(&mut s, "UPDATES PER SECOND", &|c| {
        format!("{:.1}", c.updates_per_s)
    });
    table(&mut s, "MILLISECONDS PER UPDATE", &|c| {
        format!("{:.3}", c.time_per_update_s * 1e3)
    });
    table(&mut s, "NANOSECONDS PER NODE AND WAVE", &|c| {
        format!("{:.2}", c.ns_per_node_wave)
    });
    if !r.spectrum.is_empty() {
        let _ = writeln!(s, "\nspectrum sea: {}", r.timed_spectrum);
        let _ = writeln!(s, "\nSPECTRUM SEA: UPDATES PER SECOND");
        let _ = writeln!(
            s,
            "{:<18}{:>18}{:>18}{:>14}",
            "resolution", "choppy + normals", "heights + normals", "ms (choppy)"
        );
        for c in &r.spectrum {
            let _ = writeln!(
                s,
                "{:<18}{:>18.1}{:>18.1}{:>14.3}",
                format!("{0} x {0}", c.resolution),
                c.choppy_updates_per_s,
                c.heights_updates_per_s,
                c.choppy_time_per_update_s * 1e3
            );
        }
    }
    s
}

//! What the net and sea benchmarks share: the arguments of `deforma bench`, the sampling of a
//! timed closure (a warm-up, then the median and the fastest of the samples), and the thread
//! pool a benchmark runs on.

use std::time::Instant;

use clap::Args;

use crate::error::Failure;

/// Arguments of `deforma bench`.
#[derive(Args, Debug, Clone)]
pub struct BenchArgs {
    /// `all`, or comma-separated layouts (structural, shear, bend, structural-shear, ...).
    #[arg(long, default_value = "all")]
    pub layouts: String,
    /// Comma-separated particle counts N (the grid shape is chosen and printed: 232 x 15 for the
    /// report's 3480, ny = 15 where it divides a count up to 10000, else the most nearly square
    /// factor pair), or explicit shapes NXxNY. Default: the report's 860, 3480, 7860, then
    /// 62500, 250000 and 1000000.
    #[arg(long, value_name = "N1,N2,...")]
    pub particles: Option<String>,
    /// Timed steps per sample, 1 to 1000000 (default: enough for about 4 million spring updates
    /// per sample, between 2 and 1000).
    #[arg(long)]
    pub steps: Option<u64>,
    /// Samples per cell, 1 to 1000; the median time per step is reported.
    #[arg(long, default_value_t = 5)]
    pub samples: usize,
    /// Run on a rayon pool of this many threads, 1 to 1024 (default: every core).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Time this integrator (symplectic-euler, explicit-euler, rk4, implicit-euler; the same as
    /// --set sim.integrator=NAME). For any but symplectic Euler, each cell is timed with
    /// symplectic Euler too (the explicit step the default runs) and the ratio is printed
    /// beside it; with implicit Euler, the conjugate-gradient iterations per step as well.
    #[arg(long, value_name = "NAME", conflicts_with = "sea")]
    pub integrator: Option<String>,
    /// Override a key of the benchmarked scene (the seed `goal`): --set sim.integrator=rk4.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print exactly one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
    /// Time the sea instead: the `rough-sea` scene's update for each map resolution and wave
    /// count (`--resolutions`, `--waves`); `--set` then applies to that scene.
    #[arg(long, conflicts_with_all = ["layouts", "particles"])]
    pub sea: bool,
    /// With --sea: comma-separated map resolutions (nodes along each side; default
    /// 256,512,1024).
    #[arg(long, value_name = "N1,N2,...", requires = "sea")]
    pub resolutions: Option<String>,
    /// With --sea: comma-separated wave counts (default 1,4,16).
    #[arg(long, value_name = "K1,K2,...", requires = "sea")]
    pub waves: Option<String>,
}

/// Times `go(steps)` once to warm up, then `samples` times: the median and the fastest time per
/// step, s.
pub fn sample(
    steps: u64,
    samples: usize,
    mut go: impl FnMut(u64) -> Result<(), Failure>,
) -> Result<(f64, f64), Failure> {
    let mut run = |k: u64| -> Result<f64, Failure> {
        let t = Instant::now();
        go(k)?;
        Ok(t.elapsed().as_secs_f64() / k as f64)
    };
    run(steps)?; // warm-up
    let mut times = Vec::with_capacity(samples);
    for _ in 0..samples {
        times.push(run(steps)?);
    }
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    Ok((median(times), min))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Runs `go` on a rayon pool of `threads` threads (default: the global pool, every core).
pub fn in_pool<T: Send>(
    threads: Option<usize>,
    go: impl FnOnce() -> Result<T, Failure> + Send,
) -> Result<T, Failure> {
    match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| {
                Failure::Runtime(format!("--threads {n}: cannot build the thread pool: {e}"))
            })?
            .install(go),
        None => go(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}

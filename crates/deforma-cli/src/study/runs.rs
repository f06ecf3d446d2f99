//! The runs of a study as the command line makes them: the library's runs
//! ([`deforma::study::run_all`]) under a memory budget of 3/4 of the memory available
//! (`MemAvailable` of `/proc/meminfo`, or a cgroup's limit where lower), with a progress bar on
//! stderr when it is a terminal.

use std::io::{IsTerminal, Write as _};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use deforma::scene::Scene;
use deforma::study::{at_once, net_bytes, Row, Value};

/// Progress over all runs, drawn on stderr when it is a terminal.
struct Progress {
    done: AtomicU64,
    total: u64,
    runs_done: AtomicU64,
    runs: usize,
    finished: AtomicBool,
}

impl Progress {
    fn draw(&self, start: Instant) {
        let done = self.done.load(Ordering::Relaxed).min(self.total);
        let frac = if self.total == 0 {
            1.0
        } else {
            done as f64 / self.total as f64
        };
        let width = 30;
        let filled = (frac * width as f64).round() as usize;
        let mut err = std::io::stderr().lock();
        let _ = write!(
            err,
            "\r[{}{}] {:3.0}%  {}/{} runs  {:.1} s ",
            "#".repeat(filled),
            "-".repeat(width - filled),
            100.0 * frac,
            self.runs_done.load(Ordering::Relaxed),
            self.runs,
            start.elapsed().as_secs_f64()
        );
        let _ = err.flush();
    }
}

/// The memory the study may hold at once: 3/4 of what is available (`MemAvailable`, or what is
/// left under the memory limit of this process's cgroup or any above it, v2 or v1, where that is
/// lower); none known, no bound.
pub fn memory_budget() -> u64 {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        t.lines()
            .find_map(|l| l.strip_prefix("MemAvailable:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
            .map(|kb| kb * 1024)
    });
    match (meminfo, cgroup_room()) {
        (Some(a), Some(b)) => a.min(b) / 4 * 3,
        (Some(a), None) | (None, Some(a)) => a / 4 * 3,
        (None, None) => u64::MAX,
    }
}

/// What is left under the tightest memory limit of this process's cgroup and its ancestors.
fn cgroup_room() -> Option<u64> {
    let own = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    // cgroup v2: `0::PATH`, files memory.max / memory.current; v1: `N:...memory...:PATH`, files
    // memory.limit_in_bytes / memory.usage_in_bytes under the memory hierarchy.
    let unified = std::path::Path::new("/sys/fs/cgroup/cgroup.controllers").exists();
    let (base, path, limit, usage) = own.lines().find_map(|l| {
        let mut f = l.splitn(3, ':');
        let (_, controllers, path) = (f.next()?, f.next()?, f.next()?);
        if unified && controllers.is_empty() {
            Some(("/sys/fs/cgroup", path, "memory.max", "memory.current"))
        } else if !unified && controllers.split(',').any(|c| c == "memory") {
            Some((
                "/sys/fs/cgroup/memory",
                path,
                "memory.limit_in_bytes",
                "memory.usage_in_bytes",
            ))
        } else {
            None
        }
    })?;
    let read = |dir: &std::path::Path, f: &str| -> Option<u64> {
        std::fs::read_to_string(dir.join(f))
            .ok()?
            .trim()
            .parse()
            .ok()
    };
    let mut dir = std::path::PathBuf::from(format!("{base}{path}"));
    let mut room: Option<u64> = None;
    loop {
        if let (Some(max), Some(used)) = (read(&dir, limit), read(&dir, usage)) {
            // v1 writes "no limit" as a huge number; v2 as `max` (not a number: skipped).
            if max < 1 << 60 {
                let left = max.saturating_sub(used);
                room = Some(room.map_or(left, |r| r.min(left)));
            }
        }
        if dir.as_os_str().len() <= base.len() || !dir.pop() {
            break;
        }
    }
    room
}

impl deforma::study::Progress for Progress {
    fn steps(&self, steps: u64) {
        self.done.fetch_add(steps, Ordering::Relaxed);
    }
    fn run_done(&self) {
        self.runs_done.fetch_add(1, Ordering::Relaxed);
    }
}

/// Runs every scene, as many at once as threads and memory allow, one row each (the
/// library's [`deforma::study::run_all`] under 3/4 of the memory available), with a progress
/// bar on stderr when it is a terminal.
pub fn run_all(items: &[(Value, Scene)]) -> Vec<Row> {
    let total: u64 = items.iter().map(|(_, s)| s.steps()).sum();
    let progress = Progress {
        done: AtomicU64::new(0),
        total,
        runs_done: AtomicU64::new(0),
        runs: items.len(),
        finished: AtomicBool::new(false),
    };
    let tty = std::io::stderr().is_terminal();
    let start = Instant::now();
    std::thread::scope(|scope| {
        if tty {
            let p = &progress;
            scope.spawn(move || {
                while !p.finished.load(Ordering::Relaxed) {
                    p.draw(start);
                    std::thread::sleep(Duration::from_millis(100));
                }
                p.draw(start);
                eprintln!();
            });
        }
        let threads = rayon::current_num_threads();
        let bytes: Vec<u64> = items.iter().map(|(_, s)| net_bytes(s)).collect();
        let budget = memory_budget();
        let most = at_once(&bytes, budget, threads);
        if most < threads.min(items.len()) {
            let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
            eprintln!(
                "study: at most {most} run{} at once (the largest net needs about {:.1} GiB; \
                 {:.1} GiB of memory may be used)",
                if most == 1 { "" } else { "s" },
                gib(bytes.iter().copied().max().unwrap_or(0)),
                gib(budget)
            );
        }
        let rows = deforma::study::run_all(items, budget, &progress);
        progress.finished.store(true, Ordering::Relaxed);
        rows
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_is_some_of_the_memory_available() {
        let b = memory_budget();
        if std::path::Path::new("/proc/meminfo").exists() {
            assert!(b > 0 && b < u64::MAX, "{b}");
        }
    }
}

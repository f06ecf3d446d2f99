//! The runs of a study: as many at once as the thread pool and a memory budget allow (each on
//! the rayon pool, so one big net alone still steps on every core), one row each. What the
//! runs have done is told to a [`Progress`] (the command line draws a bar from it; the library
//! draws nothing).
//!
//! Memory: each run's net is estimated ([`net_bytes`]) and the runs held at once are bounded so
//! that their estimates add up to at most the budget the caller gives (the CLI gives 3/4 of the
//! memory available) — a [`Gate`] the runs pass one by one.

use std::sync::{Condvar, Mutex};

use super::result::{Facts, Row, Value};
use crate::goal::{GoalRecorder, GoalSim};
use crate::net::Net;
use crate::scene::{Integrator, Scene};

/// Hears what a study's runs have done, from any of the pool's threads.
pub trait Progress: Sync {
    /// `steps` more steps were simulated (a run that stops early counts its remaining steps).
    fn steps(&self, steps: u64);
    /// One more run gave its row.
    fn run_done(&self);
}

/// No progress reported.
pub struct Quiet;

impl Progress for Quiet {
    fn steps(&self, _: u64) {}
    fn run_done(&self) {}
}

fn facts(scene: &Scene) -> Facts {
    let cfg = scene.net_or_default();
    let net = Net::new(&cfg);
    let rest = net.rest_positions();
    let nearest = (0..net.len())
        .filter(|&p| !net.pinned[p])
        .map(|p| rest[0][p].hypot(rest[1][p]))
        .fold(f64::INFINITY, f64::min);
    Facts {
        activation: scene.contact_or_default().activation_distance,
        nearest_node: nearest,
        layout: Some(cfg.layout),
        integrator: Some(scene.sim.integrator),
    }
}

/// Bytes a run of `scene` holds at its peak, estimated from its particles and its integrator:
/// measured peaks of 1000 × 1000 nets (about 90 bytes a particle for symplectic Euler, 110 for
/// explicit Euler, 320 for RK4, 480 for implicit Euler), plus a quarter for what a study's row,
/// recorder and allocator add.
pub fn net_bytes(scene: &Scene) -> u64 {
    let net = scene.net_or_default();
    let particles = net.nodes[0] as u64 * net.nodes[1] as u64;
    let per = match scene.sim.integrator {
        Integrator::SymplecticEuler => 90,
        Integrator::ExplicitEuler => 110,
        Integrator::Rk4 => 320,
        Integrator::ImplicitEuler => 480,
    };
    (particles * per).saturating_mul(5) / 4 + (1 << 20)
}

/// Lets runs in while their memory adds up to at most a budget and they are at most `slots`.
pub struct Gate {
    budget: u64,
    slots: usize,
    /// (bytes, runs) held now.
    held: Mutex<(u64, usize)>,
    freed: Condvar,
}

impl Gate {
    /// A gate of `budget` bytes and `slots` runs.
    pub fn new(budget: u64, slots: usize) -> Gate {
        Gate {
            budget,
            slots: slots.max(1),
            held: Mutex::new((0, 0)),
            freed: Condvar::new(),
        }
    }

    /// What a run of `bytes` holds of the budget: all of it at most (one bigger than the whole
    /// budget runs alone).
    pub fn share(&self, bytes: u64) -> u64 {
        bytes.min(self.budget)
    }

    /// Waits until a run of `bytes` fits, and holds its share.
    pub fn enter(&self, bytes: u64) {
        let need = self.share(bytes);
        let mut held = self.held.lock().unwrap_or_else(|e| e.into_inner());
        while held.1 >= self.slots || held.0 + need > self.budget {
            held = self.freed.wait(held).unwrap_or_else(|e| e.into_inner());
        }
        held.0 += need;
        held.1 += 1;
    }

    /// Gives back a run's share.
    pub fn leave(&self, bytes: u64) {
        let need = self.share(bytes);
        let mut held = self.held.lock().unwrap_or_else(|e| e.into_inner());
        held.0 -= need;
        held.1 -= 1;
        self.freed.notify_all();
    }
}

/// How many of the runs of `bytes` the gate would hold at once at most, taken in order.
pub fn at_once(bytes: &[u64], budget: u64, slots: usize) -> usize {
    let gate = Gate::new(budget, slots);
    let mut window: std::collections::VecDeque<u64> = Default::default();
    let (mut held, mut most) = (0u64, 0usize);
    for &b in bytes {
        let need = gate.share(b);
        while !window.is_empty() && (window.len() >= gate.slots || held + need > budget) {
            held -= window.pop_front().expect("not empty");
        }
        window.push_back(need);
        held += need;
        most = most.max(window.len());
    }
    most
}

/// Runs every scene, as many at once as the rayon pool's threads and a memory `budget` (bytes;
/// `u64::MAX` for none) allow, one row each, in the order of `items`. `progress` hears of the
/// steps and runs as they are done.
pub fn run_all(items: &[(Value, Scene)], budget: u64, progress: &dyn Progress) -> Vec<Row> {
    let threads = rayon::current_num_threads();
    let bytes: Vec<u64> = items.iter().map(|(_, s)| net_bytes(s)).collect();
    let gate = Gate::new(budget, threads);
    let rows: Vec<Mutex<Option<Row>>> = items.iter().map(|_| Mutex::new(None)).collect();
    // The runs go to the rayon pool one by one as the gate lets them in; this thread (not one
    // of the pool's) waits at the gate, so no worker is held waiting.
    rayon::in_place_scope(|s| {
        for (k, (value, scene)) in items.iter().enumerate() {
            gate.enter(bytes[k]);
            let (gate, rows, bytes) = (&gate, &rows, &bytes);
            s.spawn(move |_| {
                let row = run_one(value, scene, progress);
                *rows[k].lock().unwrap_or_else(|e| e.into_inner()) = Some(row);
                progress.run_done();
                gate.leave(bytes[k]);
            });
        }
    });
    rows.into_iter()
        .map(|r| {
            r.into_inner()
                .unwrap_or_else(|e| e.into_inner())
                .expect("every run gives a row")
        })
        .collect()
}

/// Runs one scene of a study to its row: a run that fails (a scene the simulator refuses, a run
/// that diverges) is a row with outcome `error` and the error's text.
pub fn run_one(value: &Value, scene: &Scene, progress: &dyn Progress) -> Row {
    let facts = facts(scene);
    let error_row = |msg: String| Row {
        value: value.clone(),
        outcome: "error".into(),
        max_deflection: None,
        max_contacts: None,
        broken: None,
        rest_time: None,
        error: Some(msg),
        facts: facts.clone(),
    };
    let steps = scene.steps();
    let mut sim = match GoalSim::new(scene) {
        Ok(s) => s,
        Err(e) => {
            progress.steps(steps);
            return error_row(e.to_string());
        }
    };
    let mut rec = GoalRecorder::new(&sim);
    for k in 0..steps {
        if let Err(e) = sim.step() {
            progress.steps(steps - k);
            return error_row(e.to_string());
        }
        rec.observe(&sim);
        if k % 64 == 63 {
            progress.steps(64);
        }
    }
    progress.steps(steps % 64);
    let s = rec.summary(&sim, &scene.name);
    Row {
        value: value.clone(),
        outcome: s.ball.outcome.name().to_string(),
        max_deflection: Some(s.net.max_deflection),
        max_contacts: Some(s.ball.max_contacts),
        broken: Some(s.net.broken),
        rest_time: s.net.rest_time,
        error: None,
        facts,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};
    use std::time::Duration;

    #[test]
    fn the_gate_never_holds_more_than_its_budget() {
        let gate = Gate::new(100, 8);
        let held = AtomicU64::new(0);
        let most = AtomicU64::new(0);
        let sizes = [60u64, 30, 50, 10, 90, 40, 20, 300];
        std::thread::scope(|s| {
            for &b in &sizes {
                gate.enter(b);
                let (gate, held, most) = (&gate, &held, &most);
                s.spawn(move || {
                    let now = held.fetch_add(gate.share(b), Ordering::SeqCst) + gate.share(b);
                    most.fetch_max(now, Ordering::SeqCst);
                    std::thread::sleep(Duration::from_millis(20));
                    held.fetch_sub(gate.share(b), Ordering::SeqCst);
                    gate.leave(b);
                });
            }
        });
        assert!(most.load(Ordering::SeqCst) <= 100, "{most:?}");
        assert!(
            most.load(Ordering::SeqCst) >= 60,
            "runs that fit go together: {most:?}"
        );
    }

    #[test]
    fn big_nets_run_fewer_at_once() {
        // Two 7000 x 7000 nets (about 5.5 GB each) under a 6 GB budget: one at a time.
        let mut scene = Scene::builtin("goal").unwrap();
        let mut net = scene.net_or_default();
        net.nodes = [7000, 7000];
        scene.net = Some(net);
        let b = net_bytes(&scene);
        assert!((4_000_000_000..8_000_000_000).contains(&b), "{b}");
        assert_eq!(at_once(&[b, b], 6_000_000_000, 2), 1);
        assert_eq!(at_once(&[b, b], 12_000_000_000, 2), 2);
        // Small nets: as many as the threads.
        assert_eq!(at_once(&[1 << 20; 5], 6_000_000_000, 2), 2);
        // A net bigger than the whole budget still runs, alone.
        assert_eq!(at_once(&[b, 1 << 20], b / 2, 2), 1);
    }
}

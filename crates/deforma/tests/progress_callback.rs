//! `Simulation::run`'s progress callback: it sees the run advance to its end, its `Stop` ends the
//! run at that step, and it changes nothing: the same bits as a plain loop of `step`.

use std::time::Duration;

use deforma::progress::{Flow, ProgressInfo, ProgressMeter};
use deforma::{Scene, Simulation};

fn sim(name: &str) -> Simulation {
    Simulation::new(&Scene::builtin(name).unwrap()).unwrap()
}

fn bits(sim: &Simulation) -> Vec<u64> {
    let f = sim.frame();
    let mut out = vec![f.time.to_bits(), f.step];
    if let Some(net) = f.net {
        for axis in net.positions.iter().chain(net.velocities.iter()) {
            out.extend(axis.iter().map(|x| x.to_bits()));
        }
    }
    if let Some(b) = f.ball {
        out.extend(b.centre.iter().chain(&b.velocity).map(|x| x.to_bits()));
    }
    out
}

#[test]
fn a_run_with_a_callback_is_a_plain_run() {
    for name in ["goal", "rough-sea"] {
        let mut plain = sim(name);
        for _ in 0..400 {
            plain.step().unwrap();
        }
        let mut watched = sim(name);
        let mut reports: Vec<ProgressInfo> = Vec::new();
        // A zero interval: a report at every reading of the clock, the most a callback can see.
        let meter = ProgressMeter::new(400, 0.0, 400.0 * watched.dt()).every(Duration::ZERO);
        let ran = watched
            .run_with(400, meter, |p| {
                reports.push(*p);
                Flow::Continue
            })
            .unwrap();
        assert_eq!((ran.steps, ran.stopped), (400, false));
        assert_eq!(
            bits(&plain),
            bits(&watched),
            "{name}: the callback changed the run"
        );
        let last = reports.last().unwrap();
        assert!(last.finished && last.step == 400, "{name}: {last:?}");
        assert_eq!(last.time.to_bits(), watched.time().to_bits());
        assert!(reports.len() >= 2, "{name}: {} reports", reports.len());
        for w in reports.windows(2) {
            assert!(w[0].step <= w[1].step && w[0].elapsed <= w[1].elapsed);
            assert!(!w[0].finished);
        }
    }
}

#[test]
fn stop_ends_the_run_at_that_step() {
    let mut s = sim("goal");
    let meter = ProgressMeter::new(1000, 0.0, 1.0).every(Duration::ZERO);
    let ran = s.run_with(1000, meter, |p| {
        if p.step >= 37 {
            Flow::Stop
        } else {
            Flow::Continue
        }
    });
    let ran = ran.unwrap();
    assert!(ran.stopped);
    // A zero interval reads the clock (and reports) at every step.
    assert_eq!(ran.steps, 37);
    assert_eq!(s.steps(), ran.steps);
}

#[test]
fn a_failed_run_returns_its_error() {
    let mut scene = Scene::builtin("goal").unwrap();
    scene.sim.dt = 0.05; // far past the springs' stability limit: the divergence watch trips
    scene.sim.substeps = deforma::integrate::Substeps::Fixed(1);
    let mut s = Simulation::new(&scene).unwrap();
    let mut calls = 0;
    let r = s.run(100_000, |_| {
        calls += 1;
        Flow::Continue
    });
    assert!(r.is_err(), "an exploding run must fail, not report: {r:?}");
    assert!(calls < 100_000);
}

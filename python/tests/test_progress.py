"""Simulation.run(progress): the callback a notebook drives a bar with (issue 23)."""

import deforma


def big_goal():
    # 3000 steps of a 200 x 200 net: about half a second, so several reports.
    return deforma.Simulation(deforma.Scene("goal", set={"net.nodes": [200, 200]}))


def test_progress_reports_grow_to_the_end():
    sim = big_goal()
    seen = []
    summary = sim.run(lambda p: seen.append(dict(p)))
    assert seen, "at least the final report"
    fractions = [p["fraction"] for p in seen]
    assert fractions == sorted(fractions)
    last = seen[-1]
    assert last["fraction"] == 1.0
    assert last["step"] == last["steps"] == sim.steps == 3000
    assert last["done"] == last["total"] == 3000
    assert abs(last["time"] - sim.time) < 1e-12
    assert abs(last["end_time"] - 3.0) < 1e-9
    assert summary == sim.summary()


def test_false_stops_the_run_and_the_summary_is_the_run_so_far():
    sim = big_goal()
    calls = []

    def stop(p):
        calls.append(p["step"])
        return False

    summary = sim.run(stop)
    assert len(calls) == 1
    assert 0 < sim.steps < 3000, sim.steps
    assert summary["steps"] == sim.steps
    # It goes on from there.
    sim.run()
    assert sim.steps == 3000


def test_a_run_without_progress_is_the_same_run():
    a, b = big_goal(), big_goal()
    assert a.run(lambda p: None) == b.run()

"""positions, velocities and heights are read-only views of the live state: no copies."""

import gc
import time

import numpy as np
import pytest

import deforma


def goal(**set):
    return deforma.Simulation(deforma.Scene("goal", set=set))


def test_two_reads_share_memory_and_neither_is_writeable():
    sim = goal()
    a, b = sim.positions, sim.positions
    assert np.shares_memory(a, b)
    assert a.shape == (400, 3) and a.dtype == np.float64
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    # NumPy refuses to make it writeable again: its base is the simulation, not a buffer.
    with pytest.raises(ValueError):
        a.setflags(write=True)
    assert np.shares_memory(sim.velocities, sim.velocities)
    assert not sim.velocities.flags.writeable


def test_the_view_is_the_net_laid_out_by_node():
    sim = goal(**{"net.nodes": [7, 5], "net.spacing": [40.0, 20.0]})
    x = sim.positions
    nx, ny = sim.nodes
    assert (nx, ny) == (7, 5) and x.shape == (35, 3)
    # At the start the net is at rest: node (i, j), particle j * nx + i, is on the grid
    # centred on the origin in the plane z = 0.
    i, j = np.meshgrid(np.arange(nx), np.arange(ny))
    expected = np.stack(
        [(i - (nx - 1) / 2) * 40.0, (j - (ny - 1) / 2) * 20.0, np.zeros_like(i, float)], axis=-1
    ).reshape(-1, 3)
    assert np.array_equal(x, expected)
    assert np.array_equal(sim.rest_positions, expected)
    # The ball is not a row of the net's view (it is the next particle of the state).
    assert not np.any(np.all(x == sim.ball_position, axis=1))


def test_a_view_shows_the_live_state_and_outlives_its_simulation():
    sim = goal()
    x, v = sim.positions, sim.velocities
    before = x.copy()
    sim.step(500)  # the ball has hit the net by now
    assert not np.array_equal(x, before), "an old view shows the new state"
    assert np.array_equal(x, sim.positions)
    assert np.abs(v).max() > 0
    # The deflection the summary reports is the largest distance from rest seen so far.
    deflection = np.linalg.norm(x - sim.rest_positions, axis=1).max()
    assert deflection <= sim.summary()["net"]["max_deflection"]
    snapshot = x.copy()
    del sim, v
    gc.collect()
    # The array keeps the simulation (its base) alive: the memory is still the state's.
    assert np.array_equal(x, snapshot)
    assert isinstance(x.base, deforma.Simulation)


def test_reading_costs_the_same_at_20_and_1000_squared():
    def cost(nodes):
        sim = goal(**{"net.nodes": [nodes, nodes]})
        sim.positions  # warm
        t = []
        for _ in range(5):
            t0 = time.perf_counter()
            for _ in range(200):
                sim.positions
            t.append((time.perf_counter() - t0) / 200)
        return min(t), sim.positions.nbytes

    small, small_bytes = cost(20)
    big, big_bytes = cost(1000)
    assert big_bytes == 2500 * small_bytes
    # A copy of the 1000^2 state (24 MB) takes milliseconds; a view takes microseconds
    # whatever the size. Allow 5x (and 20 us) for a loaded machine; a copy is 1000x.
    assert big < 5 * small + 20e-6, (small, big)


def test_heights_is_a_live_view_of_the_sea():
    sim = deforma.Simulation(deforma.Scene("rough-sea"))
    h = sim.heights
    nz, nx = h.shape
    summary = sim.summary()
    assert [nx, nz] == summary["sea"]["resolution"]
    assert np.shares_memory(h, sim.heights) and not h.flags.writeable
    first = h.copy()
    sim.step(10)
    assert not np.array_equal(h, first)
    s = sim.summary()["sea"]
    # The run's height range holds every height seen, these included.
    assert s["height_min"] <= h.min() and h.max() <= s["height_max"]
    with pytest.raises(AttributeError, match="a sea scene has no net"):
        sim.positions
    with pytest.raises(AttributeError, match="a goal scene has no sea"):
        goal().heights


def test_springs_and_which_are_whole():
    sim = goal()
    s, alive = sim.springs, sim.spring_alive
    assert s.shape == (sim.summary()["net"]["springs"], 2) and s.dtype == np.int64
    assert alive.all() and alive.shape == (len(s),)
    assert np.shares_memory(s, sim.springs)  # built once: the topology never changes
    # Structural springs join neighbours one spacing apart at rest.
    r = sim.rest_positions
    lengths = np.linalg.norm(r[s[:, 0]] - r[s[:, 1]], axis=1)
    assert set(np.round(lengths, 9)) == {40.0, 20.0}
    sim.run()
    broken = sim.summary()["net"]["broken"]
    assert broken > 0 and (~sim.spring_alive).sum() == broken


def test_an_f32_run_shows_f32_values_and_takes_set_state():
    # sim.precision = "f32": the views stay float64 arrays of the live state, which holds
    # values an f32 represents exactly; set_state between steps is what the f32 sweep steps.
    sim = goal(**{"sim.precision": "f32"})
    sim.step(400)  # the ball reaches the net at 0.31 s
    x = sim.positions
    assert x.dtype == np.float64
    assert np.array_equal(x, x.astype(np.float32).astype(np.float64))
    assert np.abs(sim.velocities).max() > 1.0
    moved = x.copy()
    moved[210, 2] += 7.0
    sim.set_state(positions=moved)
    sim.step(1)
    assert abs(sim.positions[210, 2] - moved[210, 2]) < 1.0
    with pytest.raises(deforma.SceneError, match="sim.precision"):
        deforma.Scene("goal", set={"sim.precision": "f32", "sim.integrator": "rk4"})

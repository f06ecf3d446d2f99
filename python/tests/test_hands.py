"""Writing the state and the scene events (pin, grab, cut) from Python keep the
simulation's invariants, and do what the same [[events]] in a scene do."""

import numpy as np
import pytest

import deforma

# No springs, no damping, no gravity, the ball far off: particles fly free.
FREE = {
    "net.stiffness": 0.0,
    "net.damping": 0.0,
    "net.nodes": [6, 5],
    "ball.distance": 1e6,
    "sim.dt": 0.001,
}


def test_written_velocities_fly_as_free_particles_do():
    sim = deforma.Simulation(deforma.Scene("goal", set=FREE))
    free = ~sim.pinned
    v = np.zeros((30, 3))
    v[free] = [3.0, -2.0, 1.0]
    sim.set_state(velocities=v)
    assert np.array_equal(sim.velocities, v)
    x0 = sim.positions.copy()
    sim.step(250)
    # x(t) = x0 + v t exactly for a free particle, up to the rounding of 250 additions of
    # v dt (symplectic Euler with zero force: x += dt v each step).
    t = 250 * 0.001
    assert np.allclose(sim.positions, x0 + v * t, rtol=0, atol=1e-12)
    assert np.array_equal(sim.positions[~free], x0[~free])


def test_writes_that_break_an_invariant_are_refused_whole():
    sim = deforma.Simulation(deforma.Scene("goal", set=FREE))
    before = sim.positions.copy()
    bad = np.zeros((30, 3))
    bad[0] = [0.0, 0.0, 1.0]  # particle 0 is a pinned corner
    with pytest.raises(deforma.SceneError, match=r"velocities\[0\].*is pinned.*unpin it first"):
        sim.set_state(velocities=bad)
    x = before.copy()
    x[7, 2] = np.nan
    with pytest.raises(deforma.SceneError, match=r"positions\[7, 2\] = NaN: values must be finite"):
        sim.set_state(positions=x)
    with pytest.raises(deforma.SceneError, match=r"shape \(29, 3\); allowed: shape \(30, 3\)"):
        sim.set_state(positions=before[:29])
    assert np.array_equal(sim.positions, before)
    assert not sim.velocities.any()
    # Unpinned, it may move.
    assert sim.unpin(0, 0)
    sim.set_state(velocities=bad)
    sim.step(10)
    assert sim.positions[0, 2] == pytest.approx(0.01, abs=1e-15)


def test_pinning_holds_a_node_where_it_is():
    sim = deforma.Simulation(deforma.Scene("goal", set=FREE))
    v = np.where(sim.pinned[:, None], 0.0, 1.0) * np.array([0.0, 0.0, 1.0])
    sim.set_state(velocities=v)
    sim.step(100)
    p = 2 * 6 + 2  # node (2, 2)
    assert sim.pin(2, 2) and not sim.pin(2, 2)
    held = sim.positions[p].copy()
    assert sim.velocities[p].tolist() == [0.0, 0.0, 0.0]
    sim.step(100)
    assert np.array_equal(sim.positions[p], held)
    assert sim.positions[p + 1, 2] > held[2]
    with pytest.raises(deforma.SceneError, match=r"pin = \[6, 0\]: a node of the net: i < 6 and j < 5"):
        sim.pin(6, 0)


def test_a_grab_pulls_its_node_to_the_target():
    sim = deforma.Simulation(deforma.Scene("goal", set={"ball.distance": 1e6}))
    target = [0.0, 0.0, 60.0]
    sim.grab(10, 10, target)
    sim.step(3000)
    p = 10 * 20 + 10
    # Held against the net's springs, the node settles short of the target but well off the
    # net's plane, towards it.
    z = sim.positions[p, 2]
    assert 5.0 < z < 60.0
    assert sim.release(10, 10) and not sim.release(10, 10)
    with pytest.raises(deforma.SceneError, match="grab target"):
        sim.grab(10, 10, [0.0, float("inf"), 0.0])


def cut_scene(events):
    text = deforma.Scene("goal").to_toml() + events
    return deforma.Scene.from_toml(text)


def test_a_cut_from_python_is_the_cut_of_a_scene_event():
    stroke = ([-120.0, -300.0, 0.0], [-120.0, 300.0, 0.0])
    by_event = deforma.Simulation(
        cut_scene(
            "\n[[events]]\nat = 0.0\ncut = { from = [-120.0, -300.0, 0.0], to = [-120.0, 300.0, 0.0] }\n"
        )
    )
    by_hand = deforma.Simulation(deforma.Scene("goal"))
    # At rest, the stroke x = -120 (past the net's top and bottom) crosses the springs whose
    # ends lie on either side of it.
    r, s = by_hand.rest_positions, by_hand.springs
    crossing = (r[s[:, 0], 0] < -120) != (r[s[:, 1], 0] < -120)
    n = by_hand.cut(*stroke)
    assert n == crossing.sum() == 20  # one horizontal spring in each of the 20 rows
    assert np.array_equal(~by_hand.spring_alive, crossing)
    assert (~by_hand.spring_alive).sum() == n
    a, b = by_event.run(), by_hand.run()
    assert a == b
    assert b["net"]["springs_cut"] == n
    with pytest.raises(deforma.SceneError, match=r"cut = family 9"):
        by_hand.cut_spring(9, 0, 0)


def test_hands_on_a_sea_say_there_is_no_net():
    sim = deforma.Simulation(deforma.Scene("calm-sea"))
    with pytest.raises(AttributeError, match="pin: a sea scene has no net"):
        sim.pin(0, 0)

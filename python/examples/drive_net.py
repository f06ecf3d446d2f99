"""Drive the net with a force of your own, computed in NumPy each step: a gust of wind that
drags every free particle towards the wind's velocity, F = c (w(t) - v), rising and falling.

The state is read through the zero-copy views (sim.positions, sim.velocities) and written
through the one explicit writeable call, sim.set_state(velocities=...), which keeps the
simulation's invariants: finite values, pinned particles at rest, and the divergence watch
re-measured from the new state.

    python examples/drive_net.py
"""

import numpy as np

import deforma


def main():
    # No ball in the way: park it far off.
    sim = deforma.Simulation(deforma.Scene("goal", set={"ball.distance": 1e6}))
    dt, m = sim.dt, sim.node_mass
    free = ~sim.pinned[:, None]  # pinned particles get no push
    c = 0.05  # drag coefficient, mass/s
    v = sim.velocities  # a live view: it follows the state as the simulation steps
    x, rest = sim.positions, sim.rest_positions
    print(f"{'t (s)':>6} {'wind z':>8} {'mean z':>9} {'max |x - rest|':>15}")
    for step in range(1500):
        t = step * dt
        wind = np.array([0.0, 0.0, 300.0 * np.sin(np.pi * t / 1.5) ** 2])
        force = c * (wind - v)
        # One symplectic kick of our own before the library's step: v += dt F / m.
        sim.set_state(velocities=v + dt * np.where(free, force, 0.0) / m)
        sim.step()
        if step % 150 == 0:
            d = np.linalg.norm(x - rest, axis=1).max()
            print(f"{t:6.2f} {wind[2]:8.1f} {x[:, 2].mean():9.3f} {d:15.3f}")
    s = sim.summary()
    print(f"after {s['steps']} steps: max deflection {s['net']['max_deflection']:.2f}, "
          f"{s['net']['broken']} springs broken")


if __name__ == "__main__":
    main()

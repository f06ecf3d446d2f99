"""deforma: mass–spring goal nets and ocean waves, simulated by the deforma library (Rust).

Build a scene, step a simulation of it, read its state as NumPy arrays that are views of the
live state (no copies), and get the summary ``deforma run NAME --json`` prints::

    import deforma
    scene = deforma.Scene("goal", set={"net.layout": "shear", "ball.velocity": [0, 0, -900]})
    sim = deforma.Simulation(scene)
    sim.step(100)                 # releases the GIL while it steps
    sim.positions                 # (nx*ny, 3) read-only view of the net's particles
    summary = sim.run()           # to the scene's duration; the same dict as --json

``deforma.scenes()`` lists the built-in scenes, ``deforma.keys()`` every scene key, and
``deforma.study(name, values=[...], set={...})`` runs a named study (its rows as dicts).
A bad key or value raises ``SceneError`` (a ``ValueError``); a run that diverges raises
``SimulationError``, naming the step. Both carry the CLI's messages.
"""

from ._deforma import Scene, SceneError, Simulation, SimulationError, keys, scenes, study

__all__ = ["Scene", "SceneError", "Simulation", "SimulationError", "keys", "scenes", "study"]

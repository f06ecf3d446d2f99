"""step() releases the GIL: other Python threads run while it steps. (The wall-time
benchmark of two simulations in two threads is python/bench/gil_and_views.py.)"""

import threading

import deforma


def test_other_threads_run_while_a_simulation_steps():
    sim = deforma.Simulation(deforma.Scene("goal", set={"net.nodes": [150, 150]}))
    sim.step(1)
    started, done = threading.Event(), threading.Event()
    ticks_during = []

    def stepper():
        started.set()
        sim.step(400)
        done.set()

    t = threading.Thread(target=stepper)
    t.start()
    started.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
        if ticks % 1000 == 0:
            ticks_during.append(sim_steps_or_busy(sim))
    t.join()
    # Holding the GIL through the whole step(400) would leave this loop no turn until it
    # ended; released, the loop counts all the while.
    assert ticks > 10_000, ticks
    assert sim.steps == 401


def sim_steps_or_busy(sim):
    # Reading a simulation that another thread is stepping is refused, not torn.
    try:
        return sim.steps
    except RuntimeError:
        return "busy"

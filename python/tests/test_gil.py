"""step() releases the GIL: other Python threads run while it steps. (The wall-time
benchmark of two simulations in two threads is python/bench/gil_and_views.py.)"""

import threading
import time

import deforma


def test_other_threads_run_while_a_simulation_steps():
    sim = deforma.Simulation(deforma.Scene("goal", set={"net.nodes": [150, 150]}))
    sim.step(1)
    span = []
    done = threading.Event()

    def stepper():
        t0 = time.perf_counter()
        sim.step(400)
        span.extend([t0, time.perf_counter()])
        done.set()

    t = threading.Thread(target=stepper)
    t.start()
    beats = []
    while not done.is_set():
        beats.append(time.perf_counter())
        for _ in range(100):
            pass
    t.join()
    begin, end = span
    marks = [begin] + [b for b in beats if begin < b < end] + [end]
    gap = max(b - a for a, b in zip(marks, marks[1:]))
    # Holding the GIL through the whole step(400) would leave this thread no turn from the
    # step's start to its end: one gap as long as the step. Released, it beats all the
    # while (its gaps are the scheduler's, milliseconds).
    assert gap < 0.5 * (end - begin), (gap, end - begin, len(marks))
    assert sim.steps == 401


def test_a_simulation_being_stepped_refuses_other_threads_instead_of_tearing():
    sim = deforma.Simulation(deforma.Scene("goal", set={"net.nodes": [150, 150]}))
    t = threading.Thread(target=sim.step, args=(300,))
    t.start()
    refused = 0
    while t.is_alive():
        try:
            sim.steps
        except RuntimeError as e:
            assert "borrowed" in str(e)
            refused += 1
    t.join()
    assert refused > 0 and sim.steps == 300

"""Scenes: built-ins with overrides, files and text, TOML round trips, the key list, help()."""

import pydoc

import numpy as np

import deforma


def test_scenes_and_keys_are_the_clis(cli):
    code, out, _ = cli("scenes")
    assert code == 0
    listed = [line.split()[0] for line in out.splitlines() if line.strip()]
    assert list(deforma.scenes()) == listed
    assert deforma.scenes()["goal"] == "goal" and deforma.scenes()["rough-sea"] == "sea"
    code, out, _ = cli("keys")
    lines = [line.split(None, 1) for line in out.splitlines() if line.strip()]
    assert [(k, d.strip()) for k, d in lines] == list(deforma.keys().items())


def test_to_toml_reads_back_to_an_equal_scene():
    s = deforma.Scene("goal", set={"net.layout": "shear", "ball.velocity": np.array([0, 0, -900])})
    again = deforma.Scene.from_toml(s.to_toml())
    assert again == s and again.to_toml() == s.to_toml()
    assert s != deforma.Scene("goal")
    assert (s.kind, s.steps, s.dt, s.duration) == ("goal", 3000, 0.001, 3.0)


def test_python_values_are_scene_values():
    s = deforma.Scene(
        "goal",
        set={
            "net.nodes": (np.int64(8), 6),
            "net.stiffness": np.float32(150.0),
            "sim.substeps": "auto",
            "net.break_force": float("inf"),
        },
    )
    t = s.to_toml()
    assert "nodes = [8, 6]" in t and "stiffness = 150.0" in t and 'substeps = "auto"' in t
    assert s.with_set({"net.nodes": [5, 5]}).to_toml().count("nodes = [5, 5]") == 1


def test_help_reads():
    text = " ".join(pydoc.render_doc(deforma.Simulation, renderer=pydoc.plaintext).split())
    for name in ("step(self, /, n=1)", "positions", "summary", "set_state", "with the GIL released", "no copy"):
        assert name in text, name
    assert "dotted scene key" in pydoc.render_doc(deforma.Scene, renderer=pydoc.plaintext)
    assert "ValueError" in pydoc.render_doc(deforma.SceneError, renderer=pydoc.plaintext)

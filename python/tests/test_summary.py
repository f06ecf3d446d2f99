"""Simulation.summary() is `deforma run NAME --json`, field for field and bit for bit."""

import json

import pytest

import deforma


@pytest.mark.parametrize("name", ["goal", "calm-sea", "gerstner-wave"])
def test_a_whole_run_summarises_as_the_cli_does(cli_json, name):
    expected, text = cli_json(name)
    sim = deforma.Simulation(deforma.Scene(name))
    summary = sim.run()
    assert summary == expected
    # Bit for bit: the same JSON text, so every float has the same shortest repr.
    assert sim.summary_json_text() == text
    assert sim.summary() == summary
    assert sim.steps == expected["steps"] and sim.time == expected["time"]


def test_overrides_summarise_as_the_cli_does(cli_json):
    expected, text = cli_json(
        "goal", "--set", "net.layout=shear", "--set", "ball.velocity=[0, 0, -900]"
    )
    scene = deforma.Scene("goal", set={"net.layout": "shear", "ball.velocity": [0, 0, -900]})
    sim = deforma.Simulation(scene)
    assert sim.run() == expected
    assert sim.summary_json_text() == text
    # The overrides took: a faster ball, a shear net.
    assert expected["net"]["layout"] == "shear"


def test_stepping_in_pieces_is_the_same_run(cli_json):
    expected, _ = cli_json("goal")
    sim = deforma.Simulation(deforma.Scene("goal"))
    for n in (1, 10, 489, 1500):
        sim.step(n)
    assert sim.steps == 2000
    sim.run()
    assert sim.summary() == expected


def test_a_scene_file_summarises_as_the_cli_does(cli_json, tmp_path):
    path = tmp_path / "my-net.toml"
    path.write_text(
        deforma.Scene("goal", set={"net.nodes": [12, 9], "sim.duration": 0.8})
        .to_toml()
        .replace('name = "goal"\n', "")
    )
    expected, _ = cli_json(str(path))
    scene = deforma.Scene.from_file(path)
    assert scene.name == "my-net" == expected["scene"]
    assert deforma.Simulation(scene).run() == expected


def test_the_summary_so_far_matches_a_shorter_cli_run(cli_json):
    expected, _ = cli_json("goal", "--steps", "700")
    sim = deforma.Simulation(deforma.Scene("goal", set={"sim.duration": 0.7}))
    sim.step(700)
    assert sim.summary() == expected
    json.dumps(sim.summary())  # plain Python values

"""deforma.study(...) gives the rows of `deforma study NAME --json`, as study.json holds them."""

import json

import pytest

import deforma


def cli_study(cli, *args):
    code, out, err = cli("study", *args, "--json")
    assert code == 0, err
    return json.loads(out)


def test_a_named_study_gives_the_clis_rows(cli):
    expected = cli_study(
        cli, "ball-speed", "--values", "250,3000", "--set", "net.layout=shear", "--duration", "0.5"
    )
    rows = deforma.study("ball-speed", values=[250, 3000], set={"net.layout": "shear"}, duration=0.5)
    assert rows == expected["rows"]
    # The physics of the study: an unbreakable net turns a slow ball back, a fast one passes.
    assert [r["value"] for r in rows] == [250, 3000]
    assert rows[0]["outcome"] != "passed_through" and rows[1]["outcome"] == "passed_through"


def test_a_study_on_a_scene_object(cli, tmp_path):
    scene = deforma.Scene("goal", set={"net.nodes": [10, 10], "sim.duration": 0.4})
    path = tmp_path / "small.toml"
    path.write_text(scene.to_toml())
    expected = cli_study(cli, "stiffness", "--values", "50,400", "--scene", str(path))
    assert deforma.study("stiffness", values=[50, 400.0], scene=scene) == expected["rows"]


def test_bad_studies_say_what_is_allowed():
    with pytest.raises(deforma.SceneError, match="no study `speed`: the studies are ball-speed"):
        deforma.study("speed")
    with pytest.raises(deforma.SceneError, match="this study sweeps ball.velocity"):
        deforma.study("ball-speed", values=[100], set={"ball.velocity": [0, 0, -1]})
    with pytest.raises(deforma.SceneError, match="--values -5: study ball-speed takes speeds >= 0"):
        deforma.study("ball-speed", values=[-5])
    with pytest.raises(deforma.SceneError, match="scene calm-sea: a study runs goal-net scenes"):
        deforma.study("nodes", values=[4], scene="calm-sea")
    # As the CLI: the study's own override (an unbreakable net) does not fit a sea.
    with pytest.raises(deforma.SceneError, match=r"\[sea\] together with \[net\]"):
        deforma.study("ball-speed", values=[100], scene="calm-sea")

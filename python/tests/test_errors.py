"""Bad input raises SceneError (a ValueError) and a diverging run SimulationError, with the
CLI's messages; neither crashes the interpreter."""

import subprocess
import sys

import pytest

import deforma


def cli_error(cli, *args):
    code, out, err = cli("run", *args, "--json")
    assert code != 0 and out == ""
    return err.strip()


def test_a_bad_key_names_the_key_and_what_is_allowed(cli):
    with pytest.raises(deforma.SceneError) as e:
        deforma.Scene("goal", set={"net.stifness": 3})
    assert isinstance(e.value, ValueError)
    msg = str(e.value)
    assert "net.stifness" in msg and "net.stiffness" in msg
    assert msg in cli_error(cli, "goal", "--set", "net.stifness=3")


def test_a_value_out_of_range_names_what_is_allowed(cli):
    with pytest.raises(deforma.SceneError) as e:
        deforma.Scene("goal", set={"net.node_mass": -1.0})
    msg = str(e.value)
    assert msg.startswith("net.node_mass = -1")
    assert msg in cli_error(cli, "goal", "--set", "net.node_mass=-1.0")


def test_wrong_types_and_unknown_scenes():
    with pytest.raises(deforma.SceneError, match="net.layout"):
        deforma.Scene("goal", set={"net.layout": 3})
    with pytest.raises(deforma.SceneError, match=r"ball.velocity = <object.*a scene value is"):
        deforma.Scene("goal", set={"ball.velocity": object()})
    with pytest.raises(deforma.SceneError, match="the built-in scenes are goal, calm-sea"):
        deforma.Scene("gaol")
    with pytest.raises(deforma.SceneError, match="does not parse"):
        deforma.Scene.from_toml("[net\nnodes = 3")
    with pytest.raises(deforma.SceneError, match=r"for a scene file, Scene.from_file\("):
        deforma.Scene("my.toml")
    with pytest.raises(ValueError, match=r"step\(n = -1\): n is a number of steps >= 0"):
        deforma.Simulation(deforma.Scene("goal")).step(-1)
    with pytest.raises(FileNotFoundError, match="cannot read scene file"):
        deforma.Scene.from_file("/nonexistent/scene.toml")


def test_a_bad_file_names_the_file(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text("[net]\nstiffness = -5\n")
    with pytest.raises(deforma.SceneError, match=r"bad.toml: net.stiffness = -5"):
        deforma.Scene.from_file(p)


DIVERGING = {"sim.integrator": "explicit-euler", "sim.dt": 0.01, "net.damping": 0.0}


def test_a_diverging_run_names_the_step(cli):
    sim = deforma.Simulation(deforma.Scene("goal", set=DIVERGING))
    with pytest.raises(deforma.SimulationError) as e:
        sim.run()
    msg = str(e.value)
    assert "at step" in msg and "sim.dt" in msg
    args = [a for k, v in DIVERGING.items() for a in ("--set", f"{k}={v}")]
    assert msg in cli_error(cli, "goal", *args)
    # The step it names is the last one taken.
    assert f"at step {sim.steps} " in msg
    # It stays stopped, and says why.
    with pytest.raises(deforma.SimulationError, match="this simulation stopped"):
        sim.step()


def test_neither_error_crashes_the_interpreter():
    code = (
        "import deforma\n"
        "try:\n"
        "    deforma.Scene('goal', set={'net.stiffness': float('nan')})\n"
        "except deforma.SceneError as e:\n"
        "    print('scene error:', e)\n"
        f"sim = deforma.Simulation(deforma.Scene('goal', set={DIVERGING!r}))\n"
        "try:\n"
        "    sim.run()\n"
        "except deforma.SimulationError as e:\n"
        "    print('simulation error:', str(e)[:40])\n"
        "print('still here')\n"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "scene error: net.stiffness = NaN" in p.stdout
    assert "simulation error: the simulation" in p.stdout
    assert p.stdout.endswith("still here\n")

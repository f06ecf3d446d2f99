"""Type stubs of deforma's native module (deforma._deforma); deforma re-exports every name."""

from os import PathLike
from typing import Any, Callable, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

SceneValue = Union[bool, int, float, str, "list[Any]", "tuple[Any, ...]", Mapping[str, Any], np.generic, npt.NDArray[Any]]

class SceneError(ValueError):
    """A scene that cannot be built: an unknown key, a value of the wrong type or out of its
    range, TOML that does not parse. The message names the key and what is allowed."""

class SimulationError(RuntimeError):
    """A run that went non-finite or diverged; the message names the step, the time, what was
    seen and what to change. The simulation refuses further steps."""

class Scene:
    """A scene: a goal net hit by a ball, or a sea with a beach ball.

    ``Scene(name, set={...})`` is a built-in scene with overrides (dotted keys as
    ``deforma run --set`` takes them, values as Python numbers, bools, strings, lists, dicts).
    Scenes are immutable and compare equal by content."""

    def __init__(self, name: str = "goal", *, set: Optional[Mapping[str, SceneValue]] = None) -> None: ...
    @staticmethod
    def from_file(path: Union[str, "PathLike[str]"], *, set: Optional[Mapping[str, SceneValue]] = None) -> "Scene":
        """A scene file; one without a ``name`` key is named after the file."""
    @staticmethod
    def from_toml(text: str, *, set: Optional[Mapping[str, SceneValue]] = None) -> "Scene":
        """A scene from TOML text."""
    def to_toml(self) -> str:
        """TOML text that ``from_toml`` reads back to an equal scene."""
    def with_set(self, set: Mapping[str, SceneValue]) -> "Scene":
        """A copy with more overrides applied."""
    @property
    def name(self) -> str: ...
    @property
    def kind(self) -> str:
        """``"goal"`` or ``"sea"``."""
    @property
    def dt(self) -> float:
        """``sim.dt``, s."""
    @property
    def duration(self) -> float:
        """``sim.duration``, s."""
    @property
    def steps(self) -> int:
        """Steps of a whole run: ``round(duration / dt)``."""

class Simulation:
    """A running simulation of a scene.

    ``step``/``run`` release the GIL. ``positions``, ``velocities``, ``rest_positions`` and
    ``heights`` are read-only views of the live state (no copy; they change as the
    simulation steps and stay valid while the array lives)."""

    def __init__(self, scene: Scene) -> None: ...
    def step(self, n: int = 1) -> None:
        """Advance ``n`` steps with the GIL released; raises ``SimulationError`` on divergence."""
    def run(
        self, progress: Callable[[dict[str, Any]], bool | None] | None = None
    ) -> dict[str, Any]:
        """Step to the end of the scene's run; returns ``summary()``. ``progress(info)`` is
        called about every 50 ms and at the end (``step``, ``steps``, ``done``, ``total``,
        ``time``, ``end_time``, ``fraction``); returning ``False`` stops the run there."""
    def summary(self) -> dict[str, Any]:
        """The dict ``deforma run NAME --json`` prints after as many steps."""
    def summary_json_text(self) -> str:
        """The same summary as the JSON text the CLI prints."""
    @property
    def scene(self) -> Scene: ...
    @property
    def kind(self) -> str: ...
    @property
    def time(self) -> float:
        """Simulated time, s."""
    @property
    def steps(self) -> int:
        """Steps taken."""
    @property
    def dt(self) -> float: ...
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """(nx*ny, 3) read-only view of the net's positions (goal scenes)."""
    @property
    def velocities(self) -> npt.NDArray[np.float64]:
        """(nx*ny, 3) read-only view of the net's velocities (goal scenes)."""
    @property
    def rest_positions(self) -> npt.NDArray[np.float64]:
        """(nx*ny, 3) read-only view of the net's rest positions (goal scenes)."""
    @property
    def heights(self) -> npt.NDArray[np.float64]:
        """(nz, nx) read-only view of the sea's surface heights (sea scenes)."""
    @property
    def ball_position(self) -> Optional[npt.NDArray[np.float64]]:
        """The ball's centre (a copy); None for a sea without a ball."""
    @property
    def ball_velocity(self) -> Optional[npt.NDArray[np.float64]]:
        """The ball's velocity (a copy); None for a sea without a ball."""
    @property
    def springs(self) -> npt.NDArray[np.int64]:
        """(springs, 2) particle index pairs of every spring of the layout."""
    @property
    def spring_alive(self) -> npt.NDArray[np.bool_]:
        """(springs,) which springs are whole now (a snapshot)."""
    @property
    def pinned(self) -> npt.NDArray[np.bool_]:
        """(nx*ny,) which particles are pinned now (a snapshot)."""
    @property
    def nodes(self) -> tuple[int, int]:
        """(nx, ny); particle j*nx + i is node (i, j)."""
    @property
    def node_mass(self) -> float: ...
    def set_state(self, *, positions: Optional[npt.ArrayLike] = None, velocities: Optional[npt.ArrayLike] = None) -> None:
        """Write the net's positions and/or velocities ((nx*ny, 3), finite; pinned velocities stay 0)."""
    def set_ball(self, position: "tuple[float, float, float] | list[float]", velocity: "tuple[float, float, float] | list[float]") -> None:
        """Put the ball at ``position`` moving with ``velocity``."""
    def pin(self, i: int, j: int) -> bool: ...
    def unpin(self, i: int, j: int) -> bool: ...
    def grab(self, i: int, j: int, target: "tuple[float, float, float] | list[float]") -> None: ...
    def move_grab(self, i: int, j: int, target: "tuple[float, float, float] | list[float]") -> bool: ...
    def release(self, i: int, j: int) -> bool: ...
    def cut(self, start: "tuple[float, float, float] | list[float]", end: "tuple[float, float, float] | list[float]") -> int: ...
    def cut_spring(self, family: int, i: int, j: int) -> bool: ...

def scenes() -> dict[str, str]:
    """The built-in scenes: name -> kind ("goal" or "sea")."""

def keys() -> dict[str, str]:
    """Every scene key: dotted key -> its description and default, as ``deforma keys`` prints."""

def study(
    name: str,
    values: Optional["list[Union[int, float, str]]"] = None,
    *,
    set: Optional[Mapping[str, SceneValue]] = None,
    scene: Optional[Union[str, Scene]] = None,
    duration: Optional[float] = None,
) -> "list[dict[str, Any]]":
    """Run a named study (``deforma study NAME``); its rows as study.json holds them."""

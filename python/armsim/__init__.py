"""armsim for Python: planar robot arms simulated from first principles, in Rust.

>>> import armsim
>>> arm = armsim.load("scenarios/damped_driven.toml")     # or TOML text
>>> run = arm.simulate()                                  # numpy arrays and the summary
>>> run.theta.shape                                       # (frames, joints)
>>> arm.frame(2.5, size=(600, 600))                       # RGBA uint8, (height, width, 4)
>>> arm.with_(**{"joints[0].torque": 7.0}).simulate().summary["joints"][0]
>>> arm.render("out")                                     # the files `armsim render` writes

Errors are raised as :class:`ScenarioError` with the text ``armsim check`` prints;
warnings about the scenario (a plain number that reads like a slip of units) as
:class:`ScenarioWarning`. With gymnasium installed, importing armsim registers the
environments ``armsim/SwingUp-v0``, ``armsim/Reach-v0`` and ``armsim/Arm-v0``
(see :mod:`armsim.envs`).
"""

from __future__ import annotations

import base64
import json
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

import numpy as np

from . import _armsim
from ._armsim import ScenarioError, SimulationError

__all__ = [
    "Run",
    "Scenario",
    "ScenarioError",
    "ScenarioWarning",
    "SimulationError",
    "load",
]
__version__ = _armsim.__version__


class ScenarioWarning(UserWarning):
    """A scenario that loads but reads like a slip (``armsim check``'s warnings)."""


@dataclass(frozen=True)
class Run:
    """A run of a scenario, one row per sample.

    ``t`` (s, shape (k,)); ``theta`` and ``omega`` (absolute angles, rad and rad/s, shape
    (k, joints)); ``state`` (the whole state: θ₁, θ̇₁, …, then motor currents and
    controller integrals, shape (k, dimension)); the drive signals ``torque`` (actuator,
    N·m), ``friction`` (N·m), ``current`` (A) and ``voltage`` (V), each (k, joints);
    ``kinetic``, ``potential`` and ``energy`` (J, shape (k,)); and ``summary``, the keys
    of ``summary.json`` (None when sampled at times of your own). ``friction`` is the
    drives' friction beyond the model's own viscous term (Coulomb, static, drag), as in
    the CSV.
    """

    t: np.ndarray
    theta: np.ndarray
    omega: np.ndarray
    state: np.ndarray
    torque: np.ndarray
    friction: np.ndarray
    current: np.ndarray
    voltage: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    summary: dict | None = field(repr=False)

    @property
    def energy(self) -> np.ndarray:
        """Kinetic plus potential energy, J."""
        return self.kinetic + self.potential

    def __repr__(self) -> str:
        k, joints = self.theta.shape
        span = f"{self.t[0]:g} to {self.t[-1]:g} s" if k else "no samples"
        return f"<armsim.Run {k} samples, {span}, {joints} joint(s), state of {self.state.shape[1]}>"

    def to_dict(self) -> dict[str, np.ndarray]:
        """Columns for a table (``pandas.DataFrame(run.to_dict())``): t, then theta1,
        omega1, torque1, … per joint (1-based, as the CSV names them), then the energies."""
        columns: dict[str, np.ndarray] = {"t": self.t}
        for name in ("theta", "omega", "torque", "friction", "current", "voltage"):
            values = getattr(self, name)
            for j in range(values.shape[1]):
                columns[f"{name}{j + 1}"] = values[:, j]
        columns.update(kinetic=self.kinetic, potential=self.potential, energy=self.energy)
        return columns


PathLike = Union[str, "os.PathLike[str]"]


class Scenario:
    """A checked scenario. Make one with :func:`load`."""

    def __init__(self, inner: _armsim.Scenario, overrides: tuple[str, ...] = ()):
        self._inner = inner
        self._overrides = overrides

    def __reduce__(self):
        # Pickled and copied as its text (checked again when loaded).
        return (_from_text, (self.text, str(self.path), self._overrides))

    @property
    def outputs(self) -> list[str]:
        """Each output's file, in order (``png(output=i)`` takes the index)."""
        return [file for _, file in self._inner.outputs]

    # What it is -----------------------------------------------------------------------

    @property
    def text(self) -> str:
        """The scenario's TOML text (after any :meth:`with_`)."""
        return self._inner.text

    @property
    def path(self) -> Path:
        return Path(self._inner.path)

    @property
    def title(self) -> str | None:
        return self._inner.title

    @property
    def model(self) -> str:
        return self._inner.model

    @property
    def duration(self) -> float:
        return self._inner.duration

    @property
    def fps(self) -> float:
        return self._inner.fps

    @property
    def joint_count(self) -> int:
        return self._inner.joint_count

    @property
    def warnings(self) -> list[str]:
        return list(self._inner.warnings)

    def __repr__(self) -> str:
        title = f" {self.title!r}" if self.title else ""
        return (
            f"<armsim.Scenario {self.path}{title}: {self.joint_count} joint(s), "
            f"{self.model} model, {self.duration:g} s>"
        )

    # Running it -----------------------------------------------------------------------

    def simulate(self, t: Any = None, *, window: float = 10.0) -> Run:
        """The run at the scenario's frames (t = k / fps, as ``armsim simulate`` samples
        it) or at the times ``t`` (s, not decreasing, within the duration)."""
        times = None if t is None else np.ascontiguousarray(np.atleast_1d(t), dtype=np.float64)
        raw = self._inner.simulate(times, window)
        summary_json = raw.pop("summary_json")
        summary = None if summary_json is None else json.loads(summary_json)
        return Run(summary=summary, **raw)

    def frame(self, t: float, size: tuple[int, int] = (600, 600)) -> np.ndarray:
        """The arm at ``t`` (s) as an animation frame: RGBA ``uint8`` of shape
        (height, width, 4), from the rasterizer that draws the GIFs."""
        width, height = size
        return self._inner.frame(float(t), int(width), int(height))

    def render(self, out: PathLike = "out", name: str | None = None) -> list[dict]:
        """Renders every output into ``out`` as ``armsim render`` does, into the folder
        named after the scenario's file (``name`` instead, when given: a sweep of
        :meth:`with_` copies needs one each; a scenario from text is "scenario"); gives
        the manifest entries written (one dict each, the keys of ``manifest.json``)."""
        inner = self._inner
        if name is not None or str(self.path) == _TEXT:
            inner = _armsim.Scenario.parse(self.text, f"{name or 'scenario'}.toml")
        entries, found = inner.render(os.fspath(out))
        for line in found:
            warnings.warn(line, ScenarioWarning, stacklevel=2)
        return json.loads(entries)

    def png(self, output: int | None = None) -> bytes:
        """A still output's PNG bytes (the first still when ``output`` is None)."""
        stills = [i for i, (animated, _) in enumerate(self._inner.outputs) if not animated]
        if output is None:
            if not stills:
                raise ValueError(f"{self.path}: has no still output")
            output = stills[0]
        return self._inner.still_png(int(output))

    def with_(self, *assignments: str, **overrides: Any) -> "Scenario":
        """A changed copy: ``with_(**{"joints[0].torque": 7.0, "duration": 20})`` or
        ``with_("joints[0].torque=7")``, the overrides ``--set`` takes, checked like the
        file's own fields."""
        pairs = list(assignments)
        for key, value in overrides.items():
            pairs.append(f"{key}={_toml_value(value)}")
        inner = _armsim.Scenario.with_set(self._inner, pairs)
        _warn(inner)
        return Scenario(inner, self._overrides + tuple(pairs))

    # Jupyter --------------------------------------------------------------------------

    def _repr_html_(self) -> str:
        """The first animation (or the default one) inline, else the first still."""
        animations = [i for i, (animated, _) in enumerate(self._inner.outputs) if animated]
        if animations or not self._inner.outputs:
            index = animations[0] if animations else None
            # A preview within 480 × 480 px: the notebook keeps what it shows.
            data, extension = self._inner.animation_bytes(index, (480, 480))
            encoded = base64.b64encode(data).decode("ascii")
            if extension == "mp4":
                return (
                    f'<video controls loop autoplay muted src="data:video/mp4;base64,{encoded}">'
                    "</video>"
                )
            mime = "image/apng" if extension == "apng" else "image/gif"
            return f'<img src="data:{mime};base64,{encoded}" alt="{_escape(str(self.path))}">'
        encoded = base64.b64encode(self.png()).decode("ascii")
        return f'<img src="data:image/png;base64,{encoded}" alt="{_escape(str(self.path))}">'


def _escape(text: str) -> str:
    return text.replace("&", "&amp;").replace('"', "&quot;").replace("<", "&lt;")


def _toml_value(value: Any) -> str:
    """A Python value as TOML: numbers, strings, booleans and lists of them."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        value = float(value)
        if value != value:
            return "nan"
        if value in (float("inf"), float("-inf")):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a scenario value")


def _warn(inner: _armsim.Scenario) -> None:
    for line in inner.warnings:
        warnings.warn(line, ScenarioWarning, stacklevel=3)


_TEXT = "<string>"


def _from_text(text: str, path: str, overrides: tuple[str, ...] = ()) -> Scenario:
    return Scenario(_armsim.Scenario.parse(text, path), overrides)


def load(source: PathLike) -> Scenario:
    """A scenario from a file (a path, or a string naming a file that exists) or from TOML
    text (any other string holding a newline or an ``=``). Raises :class:`ScenarioError`
    with the text ``armsim check`` prints, every independent problem on its own line;
    a scenario from text is named ``<string>`` in them."""
    if isinstance(source, str) and ("\n" in source or "=" in source) and not os.path.isfile(
        os.path.expanduser(source)
    ):
        inner = _armsim.Scenario.parse(source, _TEXT)
    elif isinstance(source, (str, os.PathLike)):
        inner = _armsim.Scenario.load(os.path.expanduser(os.fspath(source)))
    else:
        raise TypeError(f"load takes a path or TOML text (got {type(source).__name__})")
    _warn(inner)
    return Scenario(inner)


try:  # The environments, when gymnasium is there to register them.
    from . import envs as envs  # noqa: F401
except ImportError as error:  # pragma: no cover - depends on what is installed
    if getattr(error, "name", None) != "gymnasium":
        raise

"""gymnasium environments of armsim arms, stepped in Rust.

Registered on ``import armsim``:

``armsim/SwingUp-v0``
    A double pendulum (exact rigid model, 1 m and 1 kg a link, joint damping
    0.05 N·m·s/rad) hanging at rest (±0.1 rad, ±0.1 rad/s). Actions: the two joint
    torques, ±8 N·m (holding the arm out level takes 29 N·m, so it must pump).
    Reward each step: ``y_tip / R − 0.1·effort − 0.001·mean(q̇²)`` with R = 2 m the
    reach and effort = mean((u/U)²): 1 balanced upright, −1 hanging. Never
    terminates; truncated after 200 steps (10 s).
``armsim/Reach-v0``
    Two 0.5 m links in a horizontal plane (no gravity), any pose at rest to start, a
    target drawn uniformly over the annulus 0.2 R … 0.9 R. Actions: joint torques ±1 N·m.
    Reward: ``−|p_tip − p*| / R − 0.1·effort``; terminates when the tip is within 5 % of
    R of the target; truncated after 100 steps (5 s).
``armsim/Arm-v0``
    Any arm a scenario describes: ``gymnasium.make("armsim/Arm-v0", scenario=path)``
    (a path, TOML text or an :class:`armsim.Scenario`), with ``goal`` "swing_up" or
    "reach" and the options of :class:`ArmEnv`. An episode lasts the scenario's
    ``duration`` (``max_episode_steps`` may shorten it). Actions are joint torques (N·m), motor
    voltages (V) at joints with a motor; bounded by the motor's ``voltage_limit``, or at
    a torque joint by the torque that holds the arm out level, unless ``action_limits``
    is given. Joints with controllers or stops are refused.

Observations (float32): cos qᵢ, sin qᵢ of each joint angle (interleaved), then each
joint rate q̇ᵢ (rad/s); reaching adds the target (x, y) and the tip's offset from it,
m. qᵢ is the angle between link i and the one before (q₁ from the +x axis) for the rigid
model, each link's absolute angle for the paper model. Each action is held for the
control step ``dt`` (0.05 s) while RK4 takes ``substeps`` (5) steps inside. Actions
outside the bounds are clipped. ``reset(seed=s)`` gives the same episode on every
machine (SplitMix64 streams); ``render_mode="rgb_array"`` frames come from armsim's
rasterizer (``render_size``, default 400 × 400). The registered tasks take the options
``dt``, ``substeps``, ``action_limits``, ``angle_noise``, ``rate_noise`` and
``tolerance`` to change their own (``gymnasium.make("armsim/SwingUp-v0", dt=0.02)``).
``substeps`` defaults to steps of at most 10 ms, shorter where a motor's current or a
strongly damped joint decays faster (a DC motor with L/R = 0.5 ms takes 100 a step).
A NaN action raises ValueError; a state that stops being finite raises
``armsim.SimulationError``. Vector environments use every core; ``RAYON_NUM_THREADS=k``
limits them to k (set it before ``import armsim``; under a trainer with several env
runners on one machine, divide the cores among them).

Vector environments (``gymnasium.make_vec(id, num_envs=N)``) step all N arms in one
call in Rust, over the cores, with gymnasium's autoreset modes: ``NEXT_STEP`` (default),
``SAME_STEP`` (``infos["final_obs"]`` and ``infos["final_info"]``) and ``DISABLED``
(``reset(options={"reset_mask": mask})``); ``reset(seed=s)`` seeds env i with s + i.
"""

from __future__ import annotations

import operator
from typing import Any, Sequence

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from . import _armsim

__all__ = ["ArmEnv", "ArmVectorEnv"]

# The registered tasks' own settings; any of them may be given to gymnasium.make to change
# it (armsim's Rust side holds the same, Task::swing_up and Task::reach; a test compares).
_DEFAULTS = {
    "swing_up": {"goal": "swing_up", "action_limits": [8.0, 8.0], "angle_noise": 0.1, "rate_noise": 0.1},
    "reach": {"goal": "reach", "action_limits": [1.0, 1.0], "angle_noise": float(np.pi), "tolerance": 0.05},
}
_OPTIONS = ("dt", "substeps", "action_limits", "angle_noise", "rate_noise", "tolerance")


def _task(task: str | None, scenario: Any = None, goal: str | None = None, **options: Any) -> _armsim.Task:
    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise TypeError(f"unknown option(s) {', '.join(unknown)}; options are scenario, goal, {', '.join(_OPTIONS)}")
    from . import Scenario, load

    if task is not None:
        if scenario is not None or goal is not None:
            raise TypeError(f"the {task} task has its own arm and goal; use armsim/Arm-v0 for scenario= and goal=")
        if not options:
            return _armsim.Task.swing_up() if task == "swing_up" else _armsim.Task.reach()
        base = (_armsim.Task.swing_up() if task == "swing_up" else _armsim.Task.reach()).scenario
        settings = {**_DEFAULTS[task], **options}
        goal = settings.pop("goal")
        inner = base
    else:
        if scenario is None:
            raise ValueError("armsim/Arm-v0 needs scenario= (a path, TOML text or armsim.Scenario)")
        if not isinstance(scenario, Scenario):
            scenario = load(scenario)
        inner = scenario._inner
        settings = dict(options)
        goal = "swing_up" if goal is None else goal
    limits = settings.get("action_limits")
    substeps = settings.get("substeps")
    return _armsim.Task.from_scenario(
        inner,
        goal,
        float(settings.get("dt", 0.05)),
        None if substeps is None else operator.index(substeps),
        None if limits is None else [float(v) for v in np.atleast_1d(limits)],
        float(settings.get("angle_noise", 0.0)),
        float(settings.get("rate_noise", 0.0)),
        float(settings.get("tolerance", 0.05)),
    )


def _scenario_steps(task: _armsim.Task) -> int:
    """The control steps in the scenario's duration (at least 1)."""
    return max(1, int(np.ceil(task.scenario.duration / task.dt - 1e-9)))


def _spaces(task: _armsim.Task) -> tuple[spaces.Box, spaces.Box]:
    n = task.joint_count
    limits = np.asarray(task.action_limits, dtype=np.float32)
    action = spaces.Box(-limits, limits, dtype=np.float32)
    high = np.full(task.observation_len, np.inf, dtype=np.float32)
    high[: 2 * n] = 1.0
    if task.goal == "reach":
        high[3 * n : 3 * n + 2] = task.arm_reach
        high[3 * n + 2 : 3 * n + 4] = 2 * task.arm_reach
    observation = spaces.Box(-high, high, dtype=np.float32)
    return action, observation


class ArmEnv(gymnasium.Env):
    """One arm, stepped in Rust. ``task`` is "swing_up" or "reach" (the registered
    tasks), or None with ``scenario`` for any arm (``armsim/Arm-v0``), with ``goal``,
    ``dt`` (s), ``substeps``, ``action_limits``, ``angle_noise`` (rad), ``rate_noise``
    (rad/s) and ``tolerance`` (reaching, a fraction of the reach)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20}

    def __init__(
        self,
        task: str | None = None,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (400, 400),
        **options: Any,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array' (got {render_mode!r})")
        self._arguments = (task, render_mode, tuple(render_size), dict(options))
        self._task = _task(task, **options)
        self.action_space, self.observation_space = _spaces(self._task)
        # An arm of a scenario runs for the scenario's duration (the registered tasks are
        # truncated by gymnasium's TimeLimit).
        steps = None if task else _scenario_steps(self._task)
        self._core = _armsim.Env(self._task, steps)
        self.render_mode = render_mode
        self.render_size = (int(render_size[0]), int(render_size[1]))
        self.metadata = {**self.metadata, "render_fps": round(1 / self._task.dt)}

    @property
    def task(self) -> _armsim.Task:
        return self._task

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        return self._core.reset(seed), {}

    def step(self, action):
        return self._core.step(action)

    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn(
                "render() without a render_mode: make the environment with render_mode='rgb_array'"
            )
            return None
        return self._core.render(*self.render_size)

    @property
    def state(self) -> np.ndarray:
        """The whole state [θ₁, θ̇₁, …] (absolute angles, rad and rad/s)."""
        return self._core.state

    # A copy or a pickle is made afresh from the arguments and continues from the
    # original's snapshot: the same episode, step for step.
    def __getstate__(self):
        return {"arguments": self._arguments, "core": self._core.snapshot(), "np_random": self._np_random}

    def __setstate__(self, saved):
        task, render_mode, render_size, options = saved["arguments"]
        self.__init__(task, render_mode=render_mode, render_size=render_size, **options)
        self._core.restore(saved["core"])
        self._np_random = saved["np_random"]


class ArmVectorEnv(VectorEnv):
    """``num_envs`` arms of one task stepped together in Rust, in parallel."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 20, "autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        task: str | None = None,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        render_mode: str | None = None,
        render_size: tuple[int, int] = (400, 400),
        **options: Any,
    ):
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array' (got {render_mode!r})")
        mode = AutoresetMode(autoreset_mode)
        self._task = _task(task, **options)
        self.num_envs = operator.index(num_envs)
        if self.num_envs < 1:
            raise ValueError(f"num_envs must be at least 1 (got {self.num_envs})")
        self.single_action_space, self.single_observation_space = _spaces(self._task)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        if not task:
            # As a single Arm-v0: the scenario's duration, or less if asked.
            steps = _scenario_steps(self._task)
            max_episode_steps = steps if max_episode_steps is None else min(steps, max_episode_steps)
        self._core = _armsim.VecEnv(self._task, self.num_envs, max_episode_steps, mode.value)
        self.render_mode = render_mode
        self.render_size = (int(render_size[0]), int(render_size[1]))
        self.metadata = {
            **self.metadata,
            "autoreset_mode": mode,
            "render_fps": round(1 / self._task.dt),
        }
        self._autoreset_mode = mode

    @property
    def task(self) -> _armsim.Task:
        return self._task

    def reset(self, *, seed: int | Sequence[int | None] | None = None, options: dict | None = None):
        if seed is None:
            seeds: list = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
            self._np_random, self._np_random_seed = gymnasium.utils.seeding.np_random(int(seed))
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(
                    f"If seeds are passed as a list the length must match num_envs={self.num_envs} "
                    f"but got length={len(seeds)}."
                )
        mask = None
        if options is not None and "reset_mask" in options:
            mask = options["reset_mask"]
            if not isinstance(mask, np.ndarray):
                raise TypeError(f"`options['reset_mask']` must be a numpy array, got {type(mask)}")
            if mask.shape != (self.num_envs,):
                raise ValueError(
                    f"`options['reset_mask']` must have shape `({self.num_envs},)`, got {mask.shape}"
                )
            if mask.dtype != np.bool_:
                raise TypeError(f"`options['reset_mask']` must have `dtype=np.bool_`, got {mask.dtype}")
            if not np.any(mask):
                raise ValueError(
                    "`options['reset_mask']` must contain a boolean array with at least one True value, "
                    f"got reset_mask={mask}"
                )
        return self._core.reset(seeds, mask), {}

    def step(self, actions):
        observations, rewards, terminated, truncated, finals = self._core.step(actions)
        infos: dict[str, Any] = {}
        if finals is not None:
            ended = np.logical_or(terminated, truncated)
            if ended.any():
                final_obs = np.full(self.num_envs, None, dtype=object)
                for i in np.flatnonzero(ended):
                    final_obs[i] = finals[i]
                infos = {
                    "final_obs": final_obs,
                    "_final_obs": ended,
                    "final_info": {},
                    "_final_info": ended.copy(),
                }
        return observations, rewards, terminated, truncated, infos

    def render(self):
        if self.render_mode is None:
            gymnasium.logger.warn(
                "render() without a render_mode: make the environment with render_mode='rgb_array'"
            )
            return None
        return tuple(self._core.render(i, *self.render_size) for i in range(self.num_envs))


def _single(task: str | None):
    def make(**kwargs: Any) -> ArmEnv:
        return ArmEnv(task, **kwargs)

    return make


def _vector(task: str | None):
    def make(num_envs: int, **kwargs: Any) -> ArmVectorEnv:
        return ArmVectorEnv(num_envs, task, **kwargs)

    return make


make_swing_up, make_swing_up_vector = _single("swing_up"), _vector("swing_up")
make_reach, make_reach_vector = _single("reach"), _vector("reach")
make_arm, make_arm_vector = _single(None), _vector(None)


def _register() -> None:
    registered = gymnasium.envs.registration.registry
    for name, steps, single, vector in [
        ("SwingUp-v0", 200, "armsim.envs:make_swing_up", "armsim.envs:make_swing_up_vector"),
        ("Reach-v0", 100, "armsim.envs:make_reach", "armsim.envs:make_reach_vector"),
        ("Arm-v0", None, "armsim.envs:make_arm", "armsim.envs:make_arm_vector"),
    ]:
        if f"armsim/{name}" not in registered:
            gymnasium.register(
                id=f"armsim/{name}",
                entry_point=single,
                vector_entry_point=vector,
                max_episode_steps=steps,
            )


_register()

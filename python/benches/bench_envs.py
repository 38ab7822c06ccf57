"""Steps per second of armsim's environments beside gymnasium's Acrobot-v1 and Pendulum-v1,
on this machine, in one script (issue 30's numbers). Run: python python/benches/bench_envs.py
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np

import armsim  # noqa: F401  (registers the environments)


def single(env_id: str, steps: int, action) -> float:
    env = gym.make(env_id)
    env.reset(seed=0)
    step = env.step
    best = 0.0
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(steps):
            _, _, terminated, truncated, _ = step(action)
            if terminated or truncated:
                env.reset()
        best = max(best, steps / (time.perf_counter() - start))
    return best


class _Idle(gym.Env):
    """An environment that does nothing: what gymnasium's wrappers (OrderEnforcing,
    PassiveEnvChecker, TimeLimit) and the Python call cost alone, the ceiling of any single
    environment made by ``gym.make`` on this machine."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (6,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return np.zeros(6, np.float32), {}

    def step(self, action):
        return np.zeros(6, np.float32), 0.0, False, False, {}


gym.register("bench/Idle-v0", entry_point=_Idle, max_episode_steps=200)


def vector(env_id: str, num_envs: int, steps: int) -> float:
    env = gym.make_vec(env_id, num_envs=num_envs)
    env.reset(seed=0)
    actions = np.zeros((num_envs, env.single_action_space.shape[0]), dtype=np.float32)
    actions[:, 0] = 1.0
    best = 0.0
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(steps):
            env.step(actions)
        best = max(best, num_envs * steps / (time.perf_counter() - start))
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer steps (CI)")
    quick = parser.parse_args().quick
    n = 2_000 if quick else 20_000
    acrobot = single("Acrobot-v1", n // 4, 1)
    pendulum = single("Pendulum-v1", n // 4, np.array([1.0], dtype=np.float32))
    idle = single("bench/Idle-v0", n, np.zeros(2, dtype=np.float32))
    swing_up = single("armsim/SwingUp-v0", n, np.array([1.0, 0.0], dtype=np.float32))
    reach = single("armsim/Reach-v0", n, np.array([0.5, -0.5], dtype=np.float32))
    print(f"Acrobot-v1            {acrobot:12,.0f} steps/s")
    print(f"Pendulum-v1           {pendulum:12,.0f} steps/s")
    print(f"an idle env (ceiling) {idle:12,.0f} steps/s  ({idle / acrobot:.0f}× Acrobot-v1)")
    print(f"armsim/SwingUp-v0     {swing_up:12,.0f} steps/s  ({swing_up / acrobot:.0f}× Acrobot-v1)")
    print(f"armsim/Reach-v0       {reach:12,.0f} steps/s")
    for num_envs in (1, 16, 256, 1024, 4096):
        rate = vector("armsim/SwingUp-v0", num_envs, max(10, (20 if quick else 200) * 1024 // num_envs))
        print(f"SwingUp-v0 × {num_envs:<5}     {rate:12,.0f} env-steps/s")


if __name__ == "__main__":
    main()

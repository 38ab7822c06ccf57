"""Augmented random search (Mania, Guy and Recht 2018, "Simple random search provides a
competitive approach to reinforcement learning", ARS V1-t) on armsim/Reach-v0, numpy only.

A linear policy a = U · tanh(M o) (U the torque bounds) is perturbed in `directions`
random directions δ; the 2 × directions policies M ± ν δ run together in one vector
environment (one Rust call a step for all of them), each pair on the same targets, and M
moves along the best directions' return differences. Prints the learning curve: the mean
return of M over 32 fixed evaluation episodes.

    python python/examples/ars_reach.py --iterations 100
"""

from __future__ import annotations

import argparse

import gymnasium as gym
import numpy as np

import armsim  # noqa: F401  (registers the environments)


def episodes(vector, policies: np.ndarray, seed: int) -> np.ndarray:
    """Total reward of one episode per environment, environment i following policies[i]
    (a linear map from observation to action before the tanh), all from `seed`-derived
    starts (env i starts from seed + i // 2, so + and − of a pair share a target)."""
    n = vector.num_envs
    limits = vector.single_action_space.high
    seeds = [seed + i // 2 for i in range(n)]
    obs, _ = vector.reset(seed=seeds)
    returns = np.zeros(n)
    alive = np.ones(n, dtype=bool)
    while alive.any():
        actions = np.tanh(np.einsum("nao,no->na", policies, obs)) * limits
        obs, rewards, terminated, truncated, _ = vector.step(actions.astype(np.float32))
        returns += np.where(alive, rewards, 0.0)
        alive &= ~(terminated | truncated)
    return returns


def train(iterations: int = 100, directions: int = 32, top: int = 16, step_size: float = 0.05,
          noise: float = 0.05, seed: int = 0, log=print) -> list[float]:
    """Runs ARS; gives the evaluation return after each iteration (the learning curve)."""
    rng = np.random.default_rng(seed)
    # DISABLED: every episode runs to its own end, and the next reset starts all together.
    vector = gym.make_vec("armsim/Reach-v0", num_envs=2 * directions, autoreset_mode="Disabled")
    evaluation = gym.make_vec("armsim/Reach-v0", num_envs=32, autoreset_mode="Disabled")
    o = vector.single_observation_space.shape[0]
    a = vector.single_action_space.shape[0]
    policy = np.zeros((a, o))
    curve = []

    def evaluate() -> float:
        stacked = np.broadcast_to(policy, (32, a, o))
        # 32 distinct starts: a seed list, each its own.
        seeds = [10_000 + i for i in range(32)]
        obs, _ = evaluation.reset(seed=seeds)
        returns = np.zeros(32)
        alive = np.ones(32, dtype=bool)
        limits = evaluation.single_action_space.high
        while alive.any():
            actions = np.tanh(np.einsum("nao,no->na", stacked, obs)) * limits
            obs, rewards, terminated, truncated, _ = evaluation.step(actions.astype(np.float32))
            returns += np.where(alive, rewards, 0.0)
            alive &= ~(terminated | truncated)
        return float(returns.mean())

    curve.append(evaluate())
    log(f"iteration   0: mean return {curve[-1]:8.2f}")
    for k in range(1, iterations + 1):
        deltas = rng.standard_normal((directions, a, o))
        policies = np.empty((2 * directions, a, o))
        policies[0::2] = policy + noise * deltas
        policies[1::2] = policy - noise * deltas
        returns = episodes(vector, policies, seed=int(rng.integers(1 << 31)))
        plus, minus = returns[0::2], returns[1::2]
        best = np.argsort(-np.maximum(plus, minus))[:top]
        spread = np.concatenate([plus[best], minus[best]]).std() + 1e-8
        policy += step_size / (top * spread) * np.einsum("d,dao->ao", plus[best] - minus[best], deltas[best])
        curve.append(evaluate())
        if k % 5 == 0 or k == iterations:
            log(f"iteration {k:3d}: mean return {curve[-1]:8.2f}")
    return curve


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--iterations", type=int, default=100)
    parser.add_argument("--seed", type=int, default=0)
    arguments = parser.parse_args()
    train(arguments.iterations, seed=arguments.seed)


if __name__ == "__main__":
    main()

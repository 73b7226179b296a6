"""Noise-free evaluation of a policy on seeds that training never uses."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

MOD = 2**32


def train_seed(run_seed: int, episode: int) -> int:
    """Reset seed of training episode ``episode``: always even."""
    return (run_seed * 1_000_003 + episode) * 2 % MOD


def eval_seed(seed: int, episode: int) -> int:
    """Reset seed of evaluation episode ``episode``: always odd, so never a training one."""
    return ((seed * 1_000_003 + episode) * 2 + 1) % MOD


def evaluate(policy: Callable[[np.ndarray], np.ndarray], env, episodes: int, seed: int = 0,
             on_step: Callable | None = None) -> dict:
    """Run ``episodes`` episodes with the deterministic ``policy``; outcome rates and means.

    An episode is a success when its last info says ``success``, a collision when it says
    ``collision``, and a timeout when it was truncated.
    """
    returns, steps, success, collision, timeout = [], [], 0, 0, 0
    for i in range(episodes):
        obs, info = env.reset(seed=eval_seed(seed, i))
        total, n = 0.0, 0
        while True:
            obs, r, terminated, truncated, info = env.step(policy(obs))
            total, n = total + r, n + 1
            if on_step is not None:
                on_step(env, info)
            if terminated or truncated:
                break
        returns.append(total)
        steps.append(n)
        success += bool(info.get("success", False))
        collision += bool(info.get("collision", False))
        timeout += bool(truncated)
    return {"episodes": episodes, "success_rate": success / episodes,
            "collision_rate": collision / episodes, "timeout_rate": timeout / episodes,
            "mean_return": float(np.mean(returns)), "mean_episode_steps": float(np.mean(steps))}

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
             meter=None, reset_seed: Callable[[int, int], int] = eval_seed) -> dict:
    """Run ``episodes`` episodes with the deterministic ``policy``; outcome rates and means.
    Episode ``i`` resets with ``reset_seed(seed, i)`` (:func:`eval_seed`'s odd seeds, unless
    a probe asks for training-type ones).

    An episode is a success when its last info says ``success``; otherwise a collision when
    any of its infos said ``collision`` (a task whose collisions do not end the episode
    counts a touch too), otherwise a timeout when it was truncated. ``contact_rate`` is the
    share of episodes that touched anything, successes included. A ``meter`` measures more: its
    ``reset(env, info)``, ``step(env, info)`` and ``end(info, steps)`` see every episode,
    and its ``result()`` joins the returned dict.
    """
    returns, steps, success, collision, timeout, contact = [], [], 0, 0, 0, 0
    for i in range(episodes):
        obs, info = env.reset(seed=reset_seed(seed, i))
        if meter is not None:
            meter.reset(env, info)
        total, n, touched = 0.0, 0, False
        while True:
            obs, r, terminated, truncated, info = env.step(policy(obs))
            total, n = total + r, n + 1
            touched = touched or bool(info.get("collision", False))
            if meter is not None:
                meter.step(env, info)
            if terminated or truncated:
                break
        if meter is not None:
            meter.end(info, n)
        returns.append(total)
        steps.append(n)
        reached = bool(info.get("success", False))
        success += reached
        collision += touched and not reached
        timeout += bool(truncated) and not (reached or touched)
        contact += touched
    out = {"episodes": episodes, "success_rate": success / episodes,
           "collision_rate": collision / episodes, "timeout_rate": timeout / episodes,
           "contact_rate": contact / episodes,
           "mean_return": float(np.mean(returns)), "mean_episode_steps": float(np.mean(steps))}
    return {**out, **meter.result()} if meter is not None else out

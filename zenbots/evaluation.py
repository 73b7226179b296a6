"""Evaluation with the path metrics of a navigation task: the ``zenbots eval`` and Table 2
figures come from this one place."""

from __future__ import annotations

import math

import numpy as np

from agents.evaluate import evaluate


class PathMeter:
    """Steps to the target and path length over the straight line, over successes. The
    straight line runs from the start to the target's threshold circle; the robot's path
    is read by privileged access, every control step."""

    def __init__(self, env):
        self.task = env.unwrapped.task
        self.node = env.unwrapped.getFromDef(self.task.robot)
        self.to_target: list[int] = []
        self.ratios: list[float] = []

    def reset(self, env, info: dict) -> None:
        self.start, self.last, self.path = info["distance"], self.node.getPosition()[:2], 0.0

    def step(self, env, info: dict) -> None:
        pos = self.node.getPosition()[:2]
        self.path, self.last = self.path + math.dist(pos, self.last), pos

    def end(self, info: dict, steps: int) -> None:
        if info.get("success"):
            self.to_target.append(steps)
            self.ratios.append(self.path / max(self.start - self.task.threshold, 1e-9))

    def result(self) -> dict:
        def mean(v: list) -> float | None:
            return float(np.mean(v)) if v else None

        return {"mean_steps_to_target": mean(self.to_target), "path_ratio": mean(self.ratios)}


def is_navigation(env) -> bool:
    task = getattr(env.unwrapped, "task", None)
    return task is not None and hasattr(task, "threshold") and hasattr(task, "target_def")


def evaluate_policy(policy, env, episodes: int, seed: int = 0) -> dict:
    """:func:`agents.evaluate.evaluate`, with :class:`PathMeter` on a navigation task."""
    return evaluate(policy, env, episodes, seed, PathMeter(env) if is_navigation(env) else None)

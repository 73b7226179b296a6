"""The generalisation benchmark: a fixed, versioned suite of held-out layouts, and one
policy's figures on each (``bench/generalisation.py`` runs it).

The suite (version :data:`SUITE_VERSION`):

- the bundled worlds no training world draws: ``nav_unseen_*`` and ``nav_detour_*``;
- each family of :mod:`worlds.families` at ``easy``, ``medium`` and ``hard``;
- find_and_avoid_v2's corridor protocol, as its paper describes it: rows with two
  obstacles each, at three difficulties (the ``corridor`` family; zenbots' own
  generator, not its code).

Each case plays the same episodes for every policy: reset seeds ``eval_seed(SEED, i)``,
odd like every evaluation seed, while training's are even (:func:`agents.evaluate.
train_seed`). A layout is a function of its reset seed alone, so training never draws
a test layout. :data:`SEED` is the suite's own base seed; a run whose ``--seed`` is
:data:`SEED` would see these episodes in its periodic evaluations, so do not train with it.

For each case: success, collision and timeout rates, and the path ratio of the successes
against the A* planner's shortest path on the true map (inflated by the robot's radius).
"""

from __future__ import annotations

import math

import numpy as np

SUITE_VERSION = 1
SEED = 7919  # the suite's base evaluation seed
BUNDLED = ("nav_unseen_more", "nav_unseen_large", "nav_detour_wall", "nav_detour_utrap",
           "nav_detour_packed")
FAMILIES = ("clutter", "wall_gap", "utrap", "maze", "corridor")
LEVELS = ("easy", "medium", "hard")


def cases() -> list[dict]:
    """The suite: ``case`` (its name), ``world`` and ``difficulty`` (None: the world's)."""
    out = [{"case": w, "world": w, "difficulty": None} for w in BUNDLED]
    for family in FAMILIES:
        for level in LEVELS:
            name = f"{family} {level}"
            if family == "corridor":
                name += " (find_and_avoid_v2's protocol)"
            out.append({"case": name, "world": f"family:{family}", "difficulty": level})
    return out


class AStarMeter:
    """The robot's path over the A* planner's shortest path (on the true map, the robot's
    radius inflated), over successes."""

    def __init__(self, env):
        self.env = env.unwrapped
        self.task = self.env.task
        self.node = self.env.getFromDef(self.task.robot)
        self.radius = self.env.world.robots[0].footprint
        self.ratios: list[float] = []

    def reset(self, env, info: dict) -> None:
        from planners import Problem
        from planners.astar import astar

        x, y, _ = self.node.pose2d()
        goal = tuple(self.env.getFromDef(self.task.target_def).getPosition()[:2])
        problem = Problem.from_layout(self.env.world, self.env.simulator.layout, (x, y),
                                      goal, self.radius)
        plan = astar(problem)
        # the planner's path to the target's threshold circle, as the robot's success is
        self.best = max(plan.length - self.task.threshold, 1e-9) if plan.path else None
        self.last, self.path = (x, y), 0.0

    def step(self, env, info: dict) -> None:
        pos = tuple(self.node.getPosition()[:2])
        self.path, self.last = self.path + math.dist(pos, self.last), pos

    def end(self, info: dict, steps: int) -> None:
        if info.get("success") and self.best is not None:
            self.ratios.append(self.path / self.best)

    def result(self) -> dict:
        return {"path_ratio_astar": float(np.mean(self.ratios)) if self.ratios else None}


def evaluate_case(case: dict, make_env, policy_for, episodes: int) -> dict:
    """One case's figures: ``make_env(world, difficulty)`` builds its env and
    ``policy_for(env)`` the policy on it."""
    from agents.evaluate import evaluate

    env = make_env(case["world"], case["difficulty"])
    try:
        r = evaluate(policy_for(env), env, episodes, SEED, AStarMeter(env))
    finally:
        env.close()
    return {"suite": SUITE_VERSION, **case, "episodes": episodes,
            **{k: r[k] for k in ("success_rate", "collision_rate", "timeout_rate",
                                 "mean_episode_steps", "path_ratio_astar")}}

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


FAILURE_WINDOW = 300  # steps (9.6 s) at the end of a timed-out episode that say why
STUCK_M = 0.05  # travelled less than this in the window: stuck
CIRCLING_M = 0.10  # travelled more, but never further than this from where it was: circling


def failure_mode(outcome: str, track: list[tuple[float, float]]) -> str | None:
    """Why an episode failed: ``collision``; or, for a timeout, from the robot's last
    :data:`FAILURE_WINDOW` positions, ``stuck`` (it hardly moved), ``circling`` (it moved
    but stayed within :data:`CIRCLING_M` of its mean position: turning on the spot,
    looping, oscillating) or ``timeout`` (it wandered and did not arrive). None: success."""
    if outcome in ("success", "collision"):
        return None if outcome == "success" else "collision"
    tail = np.asarray(track[-FAILURE_WINDOW:], float)
    if len(tail) < 2:
        return "stuck"
    travelled = float(np.linalg.norm(np.diff(tail, axis=0), axis=1).sum())
    if travelled < STUCK_M:
        return "stuck"
    spread = float(np.linalg.norm(tail - tail.mean(0), axis=1).max())
    return "circling" if spread < CIRCLING_M else "timeout"


class CaseMeter:
    """Per case: the robot's path over the A* planner's shortest path (on the true map, the
    robot's radius inflated), over successes; each failure's mode (:func:`failure_mode`);
    and each episode's row (its index, outcome, mode, and the layout's A* path over its
    straight line, how hard it was)."""

    def __init__(self, env):
        self.env = env.unwrapped
        self.task = self.env.task
        self.node = self.env.getFromDef(self.task.robot)
        self.radius = self.env.world.robots[0].footprint
        self.ratios: list[float] = []
        self.rows: list[dict] = []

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
        self.hardness = plan.length / max(math.dist((x, y), goal), 1e-9) if plan.path \
            else None
        self.last, self.path, self.track = (x, y), 0.0, [(x, y)]

    def step(self, env, info: dict) -> None:
        pos = tuple(self.node.getPosition()[:2])
        self.path, self.last = self.path + math.dist(pos, self.last), pos
        self.track.append(pos)

    def end(self, info: dict, steps: int) -> None:
        outcome = "success" if info.get("success") else (
            "collision" if info.get("collision") else "timeout")
        if outcome == "success" and self.best is not None:
            self.ratios.append(self.path / self.best)
        self.rows.append({"episode": len(self.rows), "outcome": outcome,
                          "mode": failure_mode(outcome, self.track), "steps": steps,
                          "astar_ratio": self.hardness})

    def result(self) -> dict:
        modes = {m: sum(r["mode"] == m for r in self.rows)
                 for m in ("stuck", "circling", "collision", "timeout")}
        return {"path_ratio_astar": float(np.mean(self.ratios)) if self.ratios else None,
                "failures": modes, "episode_rows": self.rows}


def on_case(case_world, run_world):
    """The case's room (arena, layout, randomisation, limits) with the run's robot stack:
    each robot as the run declares it (its devices and controller) at the case's pose,
    and the run's task and supervisor, so a policy trained on its own controller's
    message (as ``tuned+map``'s) meets each case with it."""
    import dataclasses

    own = {r.def_name: r for r in run_world.robots}
    robots = []
    for r in case_world.robots:
        mine = own.get(r.def_name)
        if mine is None or mine.model != r.model:
            raise ValueError(f"case world {case_world.name!r}: robot {r.def_name!r} "
                             f"({r.model}) is not the run's (world {run_world.name!r}: "
                             f"{', '.join(f'{k} ({v.model})' for k, v in own.items())})")
        robots.append(dataclasses.replace(mine, position=r.position, yaw=r.yaw))
    return dataclasses.replace(case_world, robots=tuple(robots), task=run_world.task,
                               supervisor=run_world.supervisor,
                               robot_supervisor=run_world.robot_supervisor)


def evaluate_case(case: dict, make_env, policy_for, episodes: int) -> dict:
    """One case's figures: ``make_env(world, difficulty)`` builds its env and
    ``policy_for(env)`` the policy on it."""
    from agents.evaluate import evaluate

    env = make_env(case["world"], case["difficulty"])
    try:
        r = evaluate(policy_for(env), env, episodes, SEED, CaseMeter(env))
    finally:
        env.close()
    return {"suite": SUITE_VERSION, **case, "episodes": episodes,
            **{k: r[k] for k in ("success_rate", "collision_rate", "timeout_rate",
                                 "mean_episode_steps", "path_ratio_astar", "failures",
                                 "episode_rows")}}

"""A probe, not a feature: where a run's policy spends its steps in the maze at hard, and
three robot-side changes played with it, on training-type layouts (even reset seeds, which
the generalisation suite never uses).

    .venv/bin/python experiments/maze_probe.py --run runs/cruise-s0 --budget
    .venv/bin/python experiments/maze_probe.py --run runs/cruise-s0 --map sticky
    .venv/bin/python experiments/maze_probe.py --run runs/cruise-s0 --turn-ema 0.5
    .venv/bin/python experiments/maze_probe.py --run runs/cruise-s0 --give-up 80

The policy plays as trained (its own shield). ``--budget`` also prints one JSON row per
episode: its outcome, its steps, A*'s path at the start (m, ``path_distance``), how far the
robot drove (m), how far its true shortest path grew in the steps it moved away (m,
``regress``: a dead end entered), how far its heading turned (rad), and the same counted
from every 15th step to the next (a weave taken back within 15 steps does not count);
then their means by outcome (:func:`budget`). The e-puck's control step is 32 ms.
The changes, in this process only:

- ``--map sticky``: a cell the map holds occupied is never freed again (a beam passing
  through it at a grazing angle no longer wears a wall into dots);
- ``--turn-ema K``: the turn command smoothed, ``K × new + (1 − K) × last``;
- ``--give-up N``: a robot that gives up on a way it cannot reach. When its route has not
  got 2 cm shorter in N steps (a route found longer in one step starts the count again),
  the unseen cells where the route first enters the unknown, within 6 cm of it, count as
  blocked, so it plans another way; if that leaves no way, it forgets them.

Prints one JSON row per case: success and collision rates, mean steps, and with
``--give-up`` how often it gave up. docs/results/generalisation.md has what it measured.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "experiments"))

GIVE_UP = {"given_up": 0, "forgotten": 0}
VETO_M, SKIP_M, AHEAD_M, SHORTER_M, JUMP_M = 0.06, 0.04, 0.5, 0.02, 0.03
STEP_S = 0.032  # the mapping worlds' control step


def sticky_map() -> None:
    """Occupied cells are never freed again."""
    import slam.grid as grid

    update = grid.OccupancyGrid.update

    def held(self, pose, ranges, angles, max_range):
        before = self.log_odds.copy()
        update(self, pose, ranges, angles, max_range)
        keep = (before > 0) & (self.log_odds < before)
        self.log_odds[keep] = before[keep]

    grid.OccupancyGrid.update = held


def give_up(steps: int) -> None:
    """The route's unseen cells ahead count as blocked after ``steps`` without progress."""
    import slam.mapper as sm
    from slam.geodesic import _MOVES, NO_WAY_M

    reset, sense, route, hold = (sm.RouteMapper.reset, sm.RouteMapper.sense,
                                 sm.RouteMapper.route, sm.RouteMapper._hold)

    def apply(self) -> None:
        if self._veto.shape != self.grid.shape:  # the map grew: forget the vetoes
            self._veto = np.zeros(self.grid.shape, bool)
        occupied = (self.grid.log_odds > 0) | self._veto
        if not np.array_equal(occupied, self._occupied):
            self._occupied = occupied
            for plan in self._plans:
                plan.walls_changed()

    def new_reset(self) -> None:
        reset(self)
        self._veto = np.zeros(self.grid.shape, bool)
        self._best, self._since, self._last = math.inf, 0, math.inf

    def new_sense(self, ranges, angles, max_range) -> None:
        sense(self, ranges, angles, max_range)
        apply(self)

    def new_hold(self, xy) -> bool:
        ok = hold(self, xy)
        apply(self)
        return ok

    def ahead(self):
        """The route's cells from the robot, up to ``AHEAD_M`` along."""
        plan = self._plans[1 if self.thin and len(self._plans) > 1 else 0]
        row, col, inside = self.grid.cells(np.asarray(self.pose[:2], float)[None])
        if plan.field is None or not inside[0]:
            return
        f, (r, c) = plan.field, (int(row[0]), int(col[0]))
        for _ in range(int(AHEAD_M / self.resolution)):
            best = min(((f[r + dr, c + dc], r + dr, c + dc) for dr, dc, _ in _MOVES
                        if 0 <= r + dr < f.shape[0] and 0 <= c + dc < f.shape[1]),
                       default=(np.inf, r, c))
            if not best[0] < f[r, c]:
                return
            r, c = best[1], best[2]
            yield r, c

    def veto(self) -> None:
        lo, res, here = self.grid.log_odds, self.resolution, np.asarray(self.pose[:2])
        k = int(math.ceil(VETO_M / res))
        rr, cc = np.mgrid[-k:k + 1, -k:k + 1]
        for r, c in ahead(self):
            at = self.grid.origin + (np.array([c, r]) + 0.5) * res
            if np.hypot(*(at - here)) < SKIP_M or lo[r, c] != 0:
                continue
            rows, cols = r + rr, c + cc
            near = ((rr ** 2 + cc ** 2) * res ** 2 <= VETO_M ** 2) & (rows >= 0) & (
                rows < lo.shape[0]) & (cols >= 0) & (cols < lo.shape[1])
            rows, cols = rows[near], cols[near]
            unseen = lo[rows, cols] == 0
            self._veto[rows[unseen], cols[unseen]] = True
            GIVE_UP["given_up"] += 1
            apply(self)
            return

    def new_route(self, goal):
        d, waypoint = route(self, goal)
        if d >= NO_WAY_M:
            if self._veto.any():  # the vetoes closed every way: forget them
                self._veto[:] = False
                GIVE_UP["forgotten"] += 1
                apply(self)
                self._best, self._since = math.inf, 0
                d, waypoint = route(self, goal)
            return d, waypoint
        jump, self._last = d - self._last > JUMP_M, d
        if d < self._best - SHORTER_M or jump:
            self._best, self._since = d, 0
            return d, waypoint
        self._since += 1
        if self._since < steps:
            return d, waypoint
        veto(self)
        self._best, self._since = math.inf, 0
        return route(self, goal)

    sm.RouteMapper.reset, sm.RouteMapper.sense = new_reset, new_sense
    sm.RouteMapper.route, sm.RouteMapper._hold = new_route, new_hold


class Probe:
    """The policy, its turn smoothed if asked, and the meter of each episode's budget."""

    def __init__(self, policy, ema: float):
        self.policy, self.ema, self.rows = policy, ema, []

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        a = np.array(self.policy(obs), np.float32)
        if self.last is not None:
            a[1] = self.ema * a[1] + (1.0 - self.ema) * self.last
        self.last = float(a[1])
        return a

    def reset(self, env, info) -> None:
        self.env, self.last = env.unwrapped, None
        self.path, self.pose = [info["path_distance"]], [self._pose()]

    def _pose(self):
        return self.env.getFromDef(self.env.task.robot).pose2d()

    def step(self, env, info) -> None:
        self.path.append(info["path_distance"])
        self.pose.append(self._pose())

    def end(self, info, steps: int) -> None:
        p, path = np.array(self.pose), np.array(self.path)
        grown = np.diff(path)
        turns = np.remainder(np.diff(p[:, 2]) + math.pi, math.tau) - math.pi
        outcome = ("success" if info.get("success") else "collision"
                   if info.get("collision") else "timeout")
        self.rows.append({"outcome": outcome, "steps": steps, "astar_m": float(path[0]),
                          "driven_m": float(np.linalg.norm(np.diff(p[:, :2], axis=0),
                                                           axis=1).sum()),
                          "regress_m": float(grown[grown > 0].sum()),
                          "turned_rad": float(np.abs(turns).sum()),
                          "turned_15_rad": float(np.abs(np.diff(
                              np.unwrap(p[:, 2])[::15])).sum())})

    def result(self) -> dict:
        return {}


def budget(rows: list[dict]) -> list[dict]:
    """The episodes' means by outcome, and the steps their driving and their turning take
    at the e-puck's top speed (both wheels at it; a turn of one radian slows one wheel by
    half the axle's length against the other, so it costs that much travel)."""
    from worlds.epuck import EpuckParams

    p = EpuckParams()
    top = p.max_wheel_speed * p.wheel_radius * STEP_S  # m a control step
    out = []
    for outcome in ("success", "timeout", "collision"):
        mine = [r for r in rows if r["outcome"] == outcome]
        if not mine:
            continue
        mean = {k: float(np.mean([r[k] for r in mine])) for k in mine[0] if k != "outcome"}
        out.append({"outcome": outcome, "episodes": len(mine), "mean": mean,
                    "driving_steps_at_top": mean["driven_m"] / top,
                    "turning_steps_at_top": mean["turned_rad"] * p.axle_length / 2 / top,
                    "dead_ends": sum(r["regress_m"] > 0.3 for r in mine)})
    return out


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", type=Path, required=True)
    p.add_argument("--cases", default="maze hard", help="';'-separated 'family level'")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--base", type=int, default=500_000, help="reset seeds 2 * (base + i)")
    p.add_argument("--checkpoint", default="best", help="best, latest or a file")
    p.add_argument("--budget", action="store_true", help="a row per episode too")
    p.add_argument("--map", choices=("as-is", "sticky"), default="as-is")
    p.add_argument("--turn-ema", type=float, default=1.0, help="1: the turn as it is")
    p.add_argument("--give-up", type=int, default=0, help="steps; 0: never")
    args = p.parse_args()
    if not 0.0 < args.turn_ema <= 1.0 or args.give_up < 0:
        p.error("--turn-ema must lie in (0, 1] and --give-up be >= 0")
    from generalisation import _makers
    from unknown_cost_probe import even

    from agents.evaluate import evaluate

    if args.map == "sticky":
        sticky_map()
    if args.give_up:
        give_up(args.give_up)
    checkpoint = None if args.checkpoint == "latest" else args.checkpoint
    env_for, policy_for = _makers(args.run, None, checkpoint, 1000)
    for case in args.cases.split(";"):
        family, level = case.split()
        env = env_for("family:" + family, level)
        try:
            probe = Probe(policy_for(env), args.turn_ema)
            r = evaluate(probe, env, args.episodes, args.base, probe, reset_seed=even)
        finally:
            env.close()
        print(json.dumps({"run": args.run.name, "checkpoint": args.checkpoint, "case": case,
                          "map": args.map, "turn_ema": args.turn_ema,
                          "give_up": args.give_up, **(GIVE_UP if args.give_up else {}),
                          "episodes": args.episodes, "success": r["success_rate"],
                          "collision": r["collision_rate"],
                          "mean_steps": r["mean_episode_steps"]}), flush=True)
        for row in probe.rows if args.budget else ():
            print(json.dumps({"case": case, **row}), flush=True)
        for row in budget(probe.rows) if args.budget else ():
            print(json.dumps({"case": case, **row}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

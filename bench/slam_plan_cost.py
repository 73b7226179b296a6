"""What the robot's own planning costs per control step: Dijkstra's wavefront through its
SLAM map, the entry cell, the smooth path distance and the waypoint
(robot_controller.controllers.slam_navigation), timed inside the robot's controller over
one ``zenbots plan --planner slam`` episode, as the controller runs it (the wavefront
cropped to the seen box and cached) and, side by side, recomputed on the whole grid at
every step.

    .venv/bin/python bench/slam_plan_cost.py [--world slam_nav_detour_wall] [--seed 1]
"""

from __future__ import annotations

import argparse
import statistics
import time

import robot_controller.controllers.slam_navigation as nav
from slam.geodesic import distance_field


class _Uncached:
    """The field on the whole grid, recomputed at every step."""

    def __init__(self, radius: float = 0.0, margin: float = 0.0):
        self.radius, self.margin = radius, margin

    def __call__(self, grid, goal_xy):
        return distance_field(grid, goal_xy, self.radius, margin=self.margin)


def _episode(world: str, seed: int) -> tuple[dict, list[float]]:
    spent: list[float] = []
    message, update = nav.SlamNavigationController.create_message, nav.RBPF.update
    filtering = [0.0]

    def timed_update(self, *a, **kw):
        t = time.perf_counter()
        out = update(self, *a, **kw)
        filtering[0] += time.perf_counter() - t
        return out

    def timed_message(self):
        filtering[0] = 0.0
        t = time.perf_counter()
        out = message(self)
        spent.append((time.perf_counter() - t - filtering[0]) * 1e3)
        return out

    nav.SlamNavigationController.create_message = timed_message
    nav.RBPF.update = timed_update
    try:
        from zenbots.plan import run

        return run(world, "slam", episodes=1, seed=seed), spent
    finally:
        nav.SlamNavigationController.create_message, nav.RBPF.update = message, update


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--world", default="slam_nav_detour_wall")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    means = {}
    for mode in ("whole grid, every step", "cropped and cached"):
        if mode.startswith("whole"):
            cache, nav.FieldCache = nav.FieldCache, _Uncached
        try:
            r, spent = _episode(a.world, a.seed)
        finally:
            if mode.startswith("whole"):
                nav.FieldCache = cache
        means[mode] = statistics.fmean(spent)
        print(f"{a.world}, seed {a.seed}, {mode}: success {r['success_rate']:.0%}; planning "
              f"per control step: mean {means[mode]:.1f} ms, median "
              f"{statistics.median(spent):.1f} ms, max {max(spent):.1f} ms, {len(spent)} steps")
    whole, cached = means.values()
    print(f"mean ratio whole / cropped and cached: {whole / cached:.1f}x")


if __name__ == "__main__":
    main()

"""What the robot's own planning costs per control step: Dijkstra's wavefront through its
SLAM map, the entry cell and the waypoint (robot_controller.controllers.slam_navigation),
timed inside the robot's controller over one ``zenbots plan --planner slam`` episode.

    .venv/bin/python bench/slam_plan_cost.py [--world slam_nav_detour_wall] [--seed 1]
"""

from __future__ import annotations

import argparse
import statistics
import time

import robot_controller.controllers.slam_navigation as nav


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="slam_nav_detour_wall")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    spent: list[float] = []
    for name in ("distance_field", "entry", "descend"):
        fn = getattr(nav, name)

        def timed(*args, fn=fn, **kw):
            t = time.perf_counter()
            out = fn(*args, **kw)
            spent.append(time.perf_counter() - t)
            return out
        setattr(nav, name, timed)
    from zenbots.plan import run

    r = run(a.world, "slam", episodes=1, seed=a.seed)
    per_step = [sum(spent[i:i + 3]) * 1e3 for i in range(0, len(spent) - 2, 3)]
    print(f"{a.world}, seed {a.seed}: success {r['success_rate']:.0%}; planning per control "
          f"step: median {statistics.median(per_step):.1f} ms, max {max(per_step):.1f} ms, "
          f"{len(per_step)} plans")


if __name__ == "__main__":
    main()

"""``zenbots plan``: a classical planner and a path follower on a navigation world, on the
same evaluation episodes as the RL policies.

    zenbots plan --world nav_all_random --planner astar [--episodes 100] [--seed 1]
        [--json] [--gif OUT]
    zenbots plan --list

The planner gets the privileged layout, inflated by the robot's radius; the follower
drives through ``env.step``. ``--seed 1`` is Table 2's test set (as ``zenbots eval``).
``--planner slam`` plans on the robot's own partial map instead (the SLAM worlds,
``slam_nav_*``): Dijkstra's wavefront in the robot process, replanned at every step as
the map grows (:mod:`planners.slam_follower`).
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from planners import PLANNERS, planner

SLAM = "slam"  # the robot's own map: planners.slam_follower
NAMES = (*PLANNERS, SLAM)


def _policy(env, name: str, time_limit: float, seed: int):
    if name == SLAM:
        from planners.slam_follower import SlamMapPolicy

        if not hasattr(env.unwrapped.task, "slam_shaping"):
            raise ValueError(f"--planner {SLAM} plans on the robot's SLAM map; world "
                             f"{env.unwrapped.world.name!r} has no SLAM task (try a "
                             "slam_nav_* world)")
        return SlamMapPolicy(env)
    from planners.follower import PlannedPolicy

    if name not in PLANNERS:
        raise ValueError(f"planner {name!r}: expected one of {', '.join(NAMES)}")
    return PlannedPolicy(env, planner(name), time_limit=time_limit, seed=seed)


def gif(world: str, name: str, out: str, seed: int = 1, time_limit: float = 1.0) -> dict:
    """The first evaluation episode of planner ``name`` and the follower, as a GIF."""
    from zenbots.media import render_episode
    from zenbots.runs import make_env

    env = make_env(world, "single-process", max_episode_steps=600, render_mode="rgb_array")
    try:
        return render_episode(_policy(env, name, time_limit, seed), env, out, seed)
    finally:
        env.close()


def run(world: str, name: str, episodes: int = 100, seed: int = 1,
        time_limit: float = 1.0, max_episode_steps: int = 600) -> dict:
    from zenbots.evaluation import evaluate_policy
    from zenbots.runs import make_env

    if name not in NAMES:
        raise ValueError(f"planner {name!r}: expected one of {', '.join(NAMES)}")
    env = make_env(world, "single-process", max_episode_steps=max_episode_steps)
    try:
        if env.unwrapped.world.target is None:
            raise ValueError(f"world {world!r} has no target to plan to")
        policy = _policy(env, name, time_limit, seed)
        r = evaluate_policy(policy, env, episodes, seed)
    finally:
        env.close()
    plans = getattr(policy, "plans", [])  # the robot plans in its own process: not timed
    tracking = getattr(policy, "tracking", [])
    ms = [p.plan_ms for p in plans]
    return {"planner": name, "world": world, "episodes": episodes,
            "success_rate": r["success_rate"], "collision_rate": r["collision_rate"],
            "timeout_rate": r["timeout_rate"], "path_ratio": r.get("path_ratio"),
            "mean_steps_to_target": r.get("mean_steps_to_target"),
            "plan_ms": float(np.mean(ms)) if ms else None,
            "max_off_path_m": float(max(tracking)) if tracking else None,
            "no_plan": sum(p.path is None for p in plans)}


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(prog="zenbots plan", description=summary(__doc__))
    ap.add_argument("--list", action="store_true", help="print the planner names")
    ap.add_argument("--world")
    ap.add_argument("--planner")
    ap.add_argument("--episodes", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--time-limit", type=float, default=1.0,
                    help="seconds per plan for the sampling planners")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--gif", metavar="OUT", help="also write the first episode as a GIF")
    args = ap.parse_args(argv)
    if args.list:
        print("\n".join(NAMES))
        return 0
    if not (args.world and args.planner):
        ap.error("--world and --planner are required (or --list)")
    r = run(args.world, args.planner, args.episodes, args.seed, args.time_limit)
    if args.gif:
        g = gif(args.world, args.planner, args.gif, args.seed, args.time_limit)
        r["gif"] = {"path": args.gif, "success": g["success"], "steps": g["steps"]}
    if args.json:
        print(json.dumps(r, indent=2))
    else:
        print(f"{r['planner']} on {r['world']}: {r['episodes']} episodes, success "
              f"{r['success_rate']:.0%}, collision {r['collision_rate']:.0%}, timeout "
              f"{r['timeout_rate']:.0%}, path/straight {r['path_ratio'] or float('nan'):.2f}"
              + (f", planning {r['plan_ms']:.1f} ms" if r["plan_ms"] is not None else
                 ", planned in the robot process at every step"))
    return 0


if __name__ == "__main__":
    sys.exit(main())

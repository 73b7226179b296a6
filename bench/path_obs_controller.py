"""A hand-written proportional controller steering by the observation's bearing alone, on
the SLAM navigation task: what the distance and bearing features hold, with no learner.

It turns towards the observed bearing and drives when facing it. Per episode it prints the
outcome, the share of steps whose distance feature sits clipped at 1, and the bearing's
step-to-step jumps (99th percentile, and how many exceed 30 degrees).

    .venv/bin/python bench/path_obs_controller.py [--world W] [--mode path|simulator|pose]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--world", default="slam_nav_detour_wall")
    ap.add_argument("--mode", default="path", choices=("path", "simulator", "pose"))
    ap.add_argument("--episodes", type=int, default=10)
    ap.add_argument("--max-steps", type=int, default=800)
    args = ap.parse_args()
    from supervisor_env.registration import make
    from supervisor_env.tasks.lidar_navigation import SECTORS
    from supervisor_env.tasks.slam_navigation import SlamNavigationTask

    env = make(SlamNavigationTask, args.world, "single-process",
               max_episode_steps=args.max_steps, slam_observation=args.mode)
    outcomes = []
    print("seed | outcome | steps | distance clipped | bearing jump p99 (deg) | jumps > 30 deg")
    try:
        for seed in range(1, 2 * args.episodes, 2):  # the validation episodes' resets
            obs, _ = env.reset(seed=seed)
            ds, bs = [], []
            for _ in range(args.max_steps):
                d, b = float(obs[SECTORS]), float(obs[SECTORS + 1])
                ds.append(d)
                bs.append(b)
                obs, _, term, trunc, info = env.step(np.array(
                    [0.5 if abs(b) < 0.25 else 0.0, np.clip(3 * b, -1, 1)], np.float32))
                if term or trunc:
                    break
            jumps = np.degrees(np.abs(np.remainder(np.diff(bs) * math.pi + math.pi,
                                                   2 * math.pi) - math.pi))
            what = ("success" if info["success"] else
                    "collision" if info["collision"] else "timeout")
            outcomes.append(what)
            print(f"{seed} | {what} | {len(ds)} | {np.mean(np.array(ds) >= 1):.0%} | "
                  f"{np.percentile(jumps, 99):.1f} | {int((jumps > 30).sum())}", flush=True)
    finally:
        env.close()
    print(f"{args.world}, {args.mode}: " + ", ".join(
        f"{k} {outcomes.count(k)}/{len(outcomes)}" for k in ("success", "collision", "timeout")))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Where a SLAM navigation policy fails: the test episodes it does not finish, with where
it ended (true distance to the target, the map's path distance ``phi``) and how far it
moved over its last 100 steps (little: it spins or dithers in place).

    .venv/bin/python bench/slam_failures.py RUN [--episodes N] [--checkpoint best]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("run")
    ap.add_argument("--episodes", type=int, default=40)
    ap.add_argument("--checkpoint", default="best")
    args = ap.parse_args()
    from agents.evaluate import eval_seed
    from zenbots.runs import RunSpec, load_agent

    spec = RunSpec.load(Path(args.run))
    env = spec.make_env(scheme="single-process")
    failed = 0
    print("test episode | outcome | steps | true distance (m) | map path distance (m) | "
          "moved in the last 100 steps (m)")
    try:
        agent, _, _ = load_agent(Path(args.run), env, args.checkpoint)
        for i in range(args.episodes):
            obs, info = env.reset(seed=eval_seed(1, i))  # Table 2's test episodes
            poses = []
            while True:
                obs, _, term, trunc, info = env.step(agent.act(obs))
                poses.append(info["slam_pose"][:2])
                if term or trunc:
                    break
            if info["success"]:
                continue
            failed += 1
            moved = np.abs(np.diff(np.array(poses[-100:]), axis=0)).sum()
            print(f"{i} | {'collision' if info['collision'] else 'timeout'} | {len(poses)} | "
                  f"{info['distance']:.2f} | {-info['slam_phi']:.2f} | {moved:.2f}", flush=True)
    finally:
        env.close()
    print(f"{failed} of {args.episodes} test episodes failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())

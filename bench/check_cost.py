"""The cost of checking each observation against observation_space: a single-process
e-puck step with ``check=True`` against ``check=False``, interleaved blocks, medians.

    .venv/bin/python bench/check_cost.py [--blocks 7] [--steps 400]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    from zenbots.cli import summary
    from zenbots.runs import make_env

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--blocks", type=int, default=7)
    ap.add_argument("--steps", type=int, default=400)
    args = ap.parse_args()
    envs = {c: make_env("nav_all_random", "single-process", max_episode_steps=10**9,
                        terminate_on_collision=False, check=c) for c in (True, False)}
    rng = np.random.default_rng(0)
    for env in envs.values():
        env.reset(seed=0)
    us = {True: [], False: []}
    for _ in range(args.blocks):
        for c, env in envs.items():
            t = time.perf_counter()
            for _ in range(args.steps):
                env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            us[c].append((time.perf_counter() - t) / args.steps * 1e6)
    for env in envs.values():
        env.close()
    ratio = statistics.median(a / b for a, b in zip(us[True], us[False], strict=True))
    print(f"step with check: {statistics.median(us[True]):.1f} us, without: "
          f"{statistics.median(us[False]):.1f} us, ratio {ratio:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

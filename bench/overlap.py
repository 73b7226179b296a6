"""Would overlapping the learner's update with the env step raise steps/s? A prototype.

    .venv/bin/python bench/overlap.py --scheme two-process [--preset tuned]

Each training step acts, samples a batch, then either updates and steps one after the
other, or runs the update in a worker thread while the main thread steps the env (joined
before the next action: no policy lag, the batch one transition older). Interleaved blocks
of 200 steps; the median steps/s of each, and of the block ratios.
"""

from __future__ import annotations

import argparse
import statistics
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import torch

from agents.ddpg import DDPG
from agents.presets import preset
from zenbots.runs import make_env


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--scheme", default="two-process", choices=("two-process", "single-process"))
    ap.add_argument("--preset", default="tuned")
    ap.add_argument("--world", default="nav_random_empty")
    args = ap.parse_args()
    torch.set_num_threads(1)
    env = make_env(args.world, args.scheme)
    cfg = preset(args.preset)
    agent = DDPG(env.observation_space, env.action_space, cfg)
    rng = np.random.default_rng(0)
    n, dim = 5000, env.observation_space.shape[0]
    data = (rng.normal(size=(n, dim)).astype(np.float32),
            rng.uniform(-1, 1, (n, 2)).astype(np.float32), rng.normal(size=n).astype(np.float32),
            rng.normal(size=(n, dim)).astype(np.float32), np.zeros(n, np.float32))
    pool = ThreadPoolExecutor(1)
    state = {"obs": env.reset(seed=0)[0]}

    def block(steps: int, overlap: bool) -> float:
        t = time.perf_counter()
        for _ in range(steps):
            a = np.clip(agent.act(state["obs"]) + rng.normal(0, 0.2, 2), -1, 1).astype(
                np.float32)
            i = rng.integers(0, n, cfg.batch_size)
            batch = tuple(x[i] for x in data)
            job = pool.submit(agent.update, *batch) if overlap else None
            obs, _, term, trunc, _ = env.step(a)
            if job is None:
                agent.update(*batch)
            else:
                job.result()
            state["obs"] = env.reset()[0] if term or trunc else obs
        return steps / (time.perf_counter() - t)

    try:
        block(50, False)
        block(50, True)
        seq, ovl = [], []
        for _ in range(5):
            seq.append(block(200, False))
            ovl.append(block(200, True))
    finally:
        env.close()
        pool.shutdown()
    print(f"{args.scheme}, {args.preset}: sequential {statistics.median(seq):.1f} steps/s, "
          f"overlapped {statistics.median(ovl):.1f}, ratio "
          f"{statistics.median(b / a for a, b in zip(seq, ovl, strict=True)):.3f}")


if __name__ == "__main__":
    main()

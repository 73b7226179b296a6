"""Does ``torch.compile`` speed up a DDPG update on the CPU? The seed_literal networks,
batch 64, one thread: eager against the actor and critics compiled (inductor), interleaved.

    .venv/bin/python bench/learner_compile.py
"""

from __future__ import annotations

import statistics
import time

import numpy as np
import torch
from gymnasium import spaces

from agents.ddpg import DDPG
from agents.presets import preset


def block(agent: DDPG, batch: list, n: int = 100) -> float:
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        agent.update(*batch)
        ts.append(time.perf_counter() - t)
    return statistics.median(ts) * 1e6


def main() -> None:
    torch.set_num_threads(1)
    obs, act = spaces.Box(-1, 1, (10,), np.float32), spaces.Box(-1, 1, (2,), np.float32)
    cfg = preset("seed_literal")
    rng = np.random.default_rng(0)
    batch = [rng.random((64, 10), dtype=np.float32), rng.random((64, 2), dtype=np.float32),
             rng.random(64, dtype=np.float32), rng.random((64, 10), dtype=np.float32),
             np.zeros(64, np.float32)]
    eager, compiled = DDPG(obs, act, cfg, 0), DDPG(obs, act, cfg, 0)
    compiled.actor = torch.compile(compiled.actor)
    compiled.critics = torch.nn.ModuleList(torch.compile(c) for c in compiled.critics)
    t = time.perf_counter()
    for _ in range(5):
        compiled.update(*batch)
    print(f"compiling: {time.perf_counter() - t:.1f} s")
    e, c = [], []
    for _ in range(5):
        e.append(block(eager, batch))
        c.append(block(compiled, batch))
    ratio = statistics.median(x / y for x, y in zip(e, c, strict=True))
    print(f"update: eager {statistics.median(e):.0f} us, compiled {statistics.median(c):.0f} us, "
          f"speed-up {ratio:.2f}x")


if __name__ == "__main__":
    main()

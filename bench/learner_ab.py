"""One DDPG update of this tree against the same update at an earlier commit, side by side.

    .venv/bin/python bench/learner_ab.py [--rev 81508a1] [--preset seed_literal]

Both agents get the same batches; their losses and weights must stay bit-identical (a
pure-speed change), and the medians of interleaved blocks give the speed-up.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess

import numpy as np
import torch
from gymnasium import spaces
from timing import median_update_us

from agents.ddpg import DDPG
from agents.presets import preset


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--rev", default="81508a1", help="the commit whose agents/ddpg.py to race")
    ap.add_argument("--preset", default="seed_literal")
    ap.add_argument("--blocks", type=int, default=9)
    args = ap.parse_args()
    torch.set_num_threads(1)
    src = subprocess.run(["git", "show", f"{args.rev}:agents/ddpg.py"], capture_output=True,
                         text=True, check=True).stdout
    ns: dict = {}
    exec(compile(src, f"{args.rev}:agents/ddpg.py", "exec"), ns)  # noqa: S102 - our own file
    cfg = preset(args.preset)
    o, a = spaces.Box(-np.inf, np.inf, (10,), np.float32), spaces.Box(-1, 1, (2,), np.float32)
    new, old = DDPG(o, a, cfg), ns["DDPG"](o, a, cfg)
    rng = np.random.default_rng(0)
    n = 5000
    obs = rng.normal(size=(n, 10)).astype(np.float32)
    act = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
    rew = rng.normal(size=n).astype(np.float32)
    term = (rng.uniform(size=n) < 0.05).astype(np.float32)
    batches = [(obs[i], act[i], rew[i], obs[(i + 1) % n], term[i])
               for i in (rng.integers(0, n, cfg.batch_size) for _ in range(100))]
    for k, b in enumerate(batches[:30]):  # TD3's target noise draws from torch's global RNG
        torch.manual_seed(k)
        out = new.update(*b)
        torch.manual_seed(k)
        if out != old.update(*b):
            raise SystemExit("the two updates differ: not a pure-speed change")
    same = all(torch.equal(x, y) for x, y in zip(new.actor.parameters(),
                                                   old.actor.parameters(), strict=True))

    now, before = [], []
    for _ in range(args.blocks):
        now.append(median_update_us(new, batches))
        before.append(median_update_us(old, batches))
    print(f"{args.preset}, batch {cfg.batch_size}, one thread; bit-identical weights: {same}")
    print(f"  update at {args.rev}: {statistics.median(before):8.1f} us")
    print(f"  update now:        {statistics.median(now):8.1f} us")
    print(f"  speed-up (median of block ratios): "
          f"{statistics.median(b / a for a, b in zip(now, before, strict=True)):.3f}")


if __name__ == "__main__":
    main()

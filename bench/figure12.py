"""The report's Figure 12 for the seed recipe: reward accumulated over each episode, for
Table 2's rows 1 and 2 (each seed a line, with its mean over 20 episodes).

    .venv/bin/python bench/figure12.py [--runs runs/seed/seed] [--out FILE.png]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from agents.metrics import read_metrics  # noqa: E402

ROWS = {"nav_fixed_empty": "row 1: no obstacles, all fixed",
        "nav_random_empty": "row 2: no obstacles, target and robot random"}


def main() -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--runs", default="runs/seed/seed")
    ap.add_argument("--out", default="docs/results/gifs/seed_figure12.png")
    args = ap.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.5), constrained_layout=True)
    for ax, (world, title) in zip(axes, ROWS.items(), strict=True):
        for run in sorted((Path(args.runs) / world).glob("seed*")):
            ep = [r for r in read_metrics(run) if r["kind"] == "episode"]
            ret = np.array([r["ret"] for r in ep])
            mean = np.array([ret[max(0, i - 19):i + 1].mean() for i in range(len(ret))])
            line, = ax.plot(ret, ".", ms=2, alpha=0.35)
            ax.plot(mean, color=line.get_color(), label=f"{run.name} (mean of 20)")
            print(f"{world} {run.name}: {len(ep)} episodes, {ep[-1]['step'] if ep else 0} "
                  f"steps, success in the last 50: {sum(r['success'] for r in ep[-50:])}")
        ax.set(title=title, xlabel="episode", ylabel="reward accumulated over the episode")
        ax.legend()
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=90)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

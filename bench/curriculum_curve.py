"""The learning curve by difficulty of curriculum runs: each periodic evaluation's success
and collision at the level it was played at.

    .venv/bin/python bench/curriculum_curve.py RUN_DIR... [--png F.png]

Prints one markdown table row per evaluation and run; with ``--png``, plots success
against environment steps, one line per run, each point coloured by its level.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def evaluations(run_dir: Path) -> list[dict]:
    rows = []
    for line in (run_dir / "metrics.jsonl").read_text().splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue  # a line cut by a kill
        if row.get("kind") == "eval":
            rows.append(row)
    return rows


def level_name(level: float | None) -> str:
    from worlds.families import LEVELS

    names = {v: k for k, v in LEVELS.items()}
    return "-" if level is None else names.get(level, f"{level:g}")


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("runs", nargs="+", type=Path)
    p.add_argument("--png", type=Path)
    a = p.parse_args(argv)
    curves = {r.name: evaluations(r) for r in a.runs}
    print("| run | env steps | level | success | collision |")
    print("|---|---|---|---|---|")
    for name, rows in curves.items():
        for r in rows:
            print(f"| {name} | {r['step']} | {level_name(r.get('level'))} | "
                  f"{r['success_rate']:.0%} | {r['collision_rate']:.0%} |")
    if a.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        colours = {"easy": "tab:green", "medium": "tab:orange", "hard": "tab:red"}
        fig, ax = plt.subplots(figsize=(8, 4.5), constrained_layout=True)
        for name, rows in curves.items():
            steps = [r["step"] for r in rows]
            ax.plot(steps, [r["success_rate"] for r in rows], "-", color="0.6", lw=1)
            for r in rows:
                lv = level_name(r.get("level"))
                ax.plot(r["step"], r["success_rate"], "o", color=colours.get(lv, "k"), ms=5)
            if rows:
                ax.annotate(name, (steps[-1], rows[-1]["success_rate"]), fontsize=8)
        for lv, c in colours.items():
            ax.plot([], [], "o", color=c, label=f"evaluated at {lv}")
        ax.set_xlabel("environment steps")
        ax.set_ylabel("evaluation success")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        a.png.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(a.png, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())

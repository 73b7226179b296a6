"""docs/results/slam_shaping.md's tables from a JSONL file of ``zenbots time-to-success``
lines of the recipes ``slam`` and ``slam-shaping`` (experiments/slam_shaping.sh).

    .venv/bin/python bench/shaping_table.py [FILE.jsonl ...] [--png curves.png]

With ``--png`` it also draws the learning curves: validation success against env steps,
one line per run (the recipe its colour, the seed its line style), one panel per file.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

R = Path(__file__).resolve().parents[1] / "docs" / "results"


def _read(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def curves(paths: list[Path], out: str) -> None:
    """One panel per file of ``zenbots time-to-success`` lines."""
    panels = []
    for path in paths:
        rows = _read(path)
        panels.append((f"{rows[0]['world']} ({path.name})", rows[0]["eval_episodes"],
                       [(r["recipe"], r["seed"], [p["steps"] for p in r["curve"]],
                         [p["success_rate"] for p in r["curve"]]) for r in rows]))
    draw(panels, out)


def draw(panels: list[tuple[str, int, list[tuple[str, int, list, list]]]], out: str) -> None:
    """Validation success against env steps: per panel (title, evaluation episodes, runs),
    each run (recipe, seed, steps, success rates); the recipe its colour in every panel,
    seed 0 solid and the others dashed."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    recipes = sorted({run[0] for _, _, runs in panels for run in runs})
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4.2), squeeze=False,
                             constrained_layout=True)
    for ax, (title, episodes, runs) in zip(axes[0], panels, strict=True):
        for recipe, seed, steps, success in sorted(runs, key=lambda r: (r[0], r[1])):
            ax.plot(steps, [100 * v for v in success], marker="o", ms=3,
                    color=f"C{recipes.index(recipe)}", ls="-" if seed == 0 else "--",
                    label=f"{recipe} seed {seed}")
        ax.set(title=title, xlabel="env steps",
               ylabel=f"validation success, % of {episodes} episodes", ylim=(-5, 105))
        ax.legend(fontsize=8)
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


def main() -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("files", nargs="*", type=Path, default=[R / "slam_shaping_path.jsonl"])
    ap.add_argument("--png", help="also draw the learning curves into this file")
    a = ap.parse_args()
    paths = a.files
    if a.png:
        curves(paths, a.png)
    for path in paths:
        table(_read(path))
    return 0


def table(rows: list[dict]) -> None:
    out = ["| recipe | seed | success >= 90 % twice running at | last evaluation: steps, "
           "success, collision |", "|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (r["recipe"], r["seed"])):
        last = r["curve"][-1]
        at = (f"{r['steps']} steps, {r['wall_s'] / 60:.1f} min" if r["reached"]
              else f"not within {last['steps']} steps")
        out.append(f"| {r['recipe']} | {r['seed']} | {at} | {last['steps']}, "
                   f"{last['success_rate']:.0%}, {last['collision_rate']:.0%} |")
    rows = sorted(rows, key=lambda r: (r["world"], r["recipe"], r["seed"]))
    steps = sorted({p["steps"] for r in rows for p in r["curve"]})
    head = [f"{r['recipe']} seed {r['seed']}" for r in rows]
    out += ["", "| env steps | " + " | ".join(head) + " |",
            "|---|" + "---|" * len(rows)]
    for s in steps:
        cells = []
        for r in rows:
            p = next((p for p in r["curve"] if p["steps"] == s), None)
            cells.append("–" if p is None else f"{p['success_rate']:.0%} "
                         f"({p['collision_rate']:.0%} coll.)")
        out.append(f"| {s} | " + " | ".join(cells) + " |")
    print("\n".join(out))


if __name__ == "__main__":
    raise SystemExit(main())

"""docs/results/robustness.md: the robustness grids (``zenbots eval --perturb``) of
trained runs, side by side, with the goal of issue 35 checked for each.

    .venv/bin/python bench/robustness.py --runs RUN_DIR... [--episodes 100] [--seed 1]
        [--lanes 2] [--out docs/results]

Each run's grid is written to ``<out>/robustness_<run name>.json`` (and skipped if that
file exists, so an interrupted run resumes); then the table, one column per run, and
``robustness.png`` (success, collision and path ratio against each factor, the mean of
each recipe's seeds) are rewritten. The page's hand-written sections (from its first
``## `` heading on) are kept.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

# the goal: at each of these cells, success >= 95 % and collisions <= 1 %
GOAL_CELLS = [("latency", "3 +- 1 steps"), ("ir_noise", "x2"), ("friction", "x0.5"),
              ("friction", "x1.5"), ("wheel_radius", "-5%"), ("wheel_radius", "+5%"),
              ("packet_loss", "10%"), ("all", "all together")]


def grid(run: Path, out: Path, episodes: int, seed: int) -> Path:
    path = out / f"robustness_{run.name}.json"
    if not path.exists():
        tmp = path.with_name(path.stem + ".partial.json")
        subprocess.run([sys.executable, "-m", "zenbots", "eval", "--run", str(run),
                        "--perturb", "--episodes", str(episodes), "--seed", str(seed),
                        "--out", str(tmp)], check=True, cwd=ROOT)
        tmp.replace(path)
        for ext in (".md", ".png"):
            tmp.with_suffix(ext).unlink(missing_ok=True)
    return path


def recipe_of(run: Path) -> str:
    return json.loads((run / "run.json").read_text()).get("recipe") or run.name


def tables(grids: dict[str, list[dict]], recipes: dict[str, str]) -> list[str]:
    names = list(grids)
    head = "| factor | level | " + " | ".join(f"{n} ({recipes[n]})" for n in names) + " |"
    lines = [head, "|---|---|" + "---|" * len(names)]
    first = grids[names[0]]
    for i, cell in enumerate(first):
        vals = []
        for n in names:
            r = grids[n][i]
            vals.append(f"{100 * r['success_rate']:.0f} / {100 * r['collision_rate']:.0f}")
        lines.append(f"| {cell['factor']} | {cell['level']} | " + " | ".join(vals) + " |")
    return lines


def goal(grids: dict[str, list[dict]], recipes: dict[str, str]) -> list[str]:
    lines = ["| run | recipe | cells meeting >= 95 % success and <= 1 % collisions | "
             "nominal success | worst goal cell |", "|---|---|---|---|---|"]
    for n, rows in grids.items():
        by = {(r["factor"], r["level"]): r for r in rows}
        met = [c for c in GOAL_CELLS if by[c]["success_rate"] >= 0.95
               and by[c]["collision_rate"] <= 0.01]
        worst = min(GOAL_CELLS, key=lambda c: by[c]["success_rate"])
        nominal = by[("latency", "0 steps")]["success_rate"]
        lines.append(f"| {n} | {recipes[n]} | {len(met)} of {len(GOAL_CELLS)} | "
                     f"{100 * nominal:.0f} % | {worst[0]} {worst[1]}: "
                     f"{100 * by[worst]['success_rate']:.0f} % / "
                     f"{100 * by[worst]['collision_rate']:.0f} % |")
    return lines


def mean_by_recipe(grids: dict[str, list[dict]], recipes: dict[str, str]) -> dict:
    out: dict[str, list[dict]] = {}
    for recipe in dict.fromkeys(recipes.values()):
        members = [grids[n] for n in grids if recipes[n] == recipe]
        rows = []
        for cells in zip(*members, strict=True):
            row = dict(cells[0])
            for k in ("success_rate", "collision_rate", "path_ratio"):
                vals = [c[k] for c in cells if c.get(k) is not None]
                row[k] = sum(vals) / len(vals) if vals else None
            rows.append(row)
        out[f"{recipe} ({len(members)} seeds)"] = rows
    return out


def main(argv: list[str] | None = None) -> int:
    from planners_table import write_keeping_prose

    from zenbots import robustness
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--runs", nargs="+", required=True, type=Path)
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--seed", type=int, default=1, help="1: Table 2's test seeds")
    p.add_argument("--lanes", type=int, default=2)
    p.add_argument("--out", type=Path, default=ROOT / "docs" / "results")
    args = p.parse_args(argv)
    with ThreadPoolExecutor(args.lanes) as pool:
        paths = list(pool.map(lambda r: grid(r, args.out, args.episodes, args.seed),
                              args.runs))
    grids = {r.name: json.loads(path.read_text()) for r, path in zip(args.runs, paths,
                                                                         strict=True)}
    recipes = {r.name: recipe_of(r) for r in args.runs}
    robustness.plot(mean_by_recipe(grids, recipes), args.out / "robustness.png")
    page = ["# Robustness: policies under sim-to-real perturbations", "",
            f"`bench/robustness.py --runs {' '.join(r.name for r in args.runs)} --episodes "
            f"{args.episodes} --seed {args.seed}`: each run's policy over the grid of "
            "`zenbots eval --perturb`, on row 5 (`nav_all_random`), each factor alone with "
            "the others at nominal, then all together. Cells: success / collisions (%), "
            f"{args.episodes} test episodes each.", "", *tables(grids, recipes), "",
            "The goal (issue 35): at 3 ± 1 steps of latency, IR noise ×2, friction ×0.5 and "
            "×1.5, a wheel radius error of −5 % and +5 %, 10 % packet loss and all "
            "together, success ≥ 95 % and collisions ≤ 1 %:", "", *goal(grids, recipes),
            "", "![success, collision and path ratio against each factor]"
            "(robustness.png)"]
    write_keeping_prose(args.out / "robustness.md", page)
    print("\n".join(page))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Markdown tables of generalisation benchmark results (bench/generalisation.py --out).

    .venv/bin/python bench/generalisation_table.py A.jsonl B.jsonl ... [--goal]

Prints one table of success / collision per case (rows) and policy (columns), then one of
each policy's failures by mode summed over the suite. With ``--goal``, marks each cell
against issue 36's goal: >= 95 % success and <= 1 % collision on the bundled detour worlds
and on each family at medium, >= 85 % success at hard.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

MODES = ("stuck", "circling", "collision", "timeout")


def load(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def goal_met(row: dict) -> bool | None:
    """Issue 36's goal for this case, or None where it sets none (easy, nav_unseen_*)."""
    case, level = row["case"], row["difficulty"]
    if level == "hard":
        return row["success_rate"] >= 0.85
    if level == "medium" or case.startswith("nav_detour"):
        return row["success_rate"] >= 0.95 and row["collision_rate"] <= 0.01
    return None


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("results", nargs="+", type=Path)
    p.add_argument("--goal", action="store_true")
    a = p.parse_args(argv)
    runs = {}
    for f in a.results:
        rows = load(f)
        if rows:
            runs[rows[0]["policy"]] = {r["case"]: r for r in rows}
    cases = list(dict.fromkeys(c for rows in runs.values() for c in rows))
    names = list(runs)
    print("| case | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for case in cases:
        cells = []
        for n in names:
            r = runs[n].get(case)
            if r is None:
                cells.append("")
                continue
            mark = {True: " ✓", False: " ✗", None: ""}[goal_met(r)] if a.goal else ""
            ratio = f", {r['path_ratio_astar']:.2f}×" if r.get("path_ratio_astar") else ""
            cells.append(f"{r['success_rate']:.0%} / {r['collision_rate']:.0%}{ratio}{mark}")
        print(f"| {case} | " + " | ".join(cells) + " |")
    print()
    print("| policy | episodes | " + " | ".join(MODES) + " | goal cells met |")
    print("|---|---|" + "---|" * (len(MODES) + 1))
    for n in names:
        rows = list(runs[n].values())
        total = sum(r["episodes"] for r in rows)
        fails = {m: sum(r.get("failures", {}).get(m, 0) for r in rows) for m in MODES}
        goals = [goal_met(r) for r in rows if goal_met(r) is not None]
        print(f"| {n} | {total} | " + " | ".join(str(fails[m]) for m in MODES)
              + f" | {sum(goals)} of {len(goals)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""docs/results/slam_shaping.md's tables from a JSONL file of ``zenbots time-to-success``
lines of the recipes ``slam`` and ``slam-shaping`` (experiments/slam_shaping.sh).

    .venv/bin/python bench/shaping_table.py [docs/results/slam_shaping_path.jsonl]
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

R = Path(__file__).resolve().parents[1] / "docs" / "results"


def main() -> int:
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else R / "slam_shaping_path.jsonl"
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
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
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

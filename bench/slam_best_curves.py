"""The detour worlds' learning curves, with the map's shaping and without: validation
success against env steps for each run in docs/results/slam_best.jsonl (the recipe its
colour, the seed its line style), one panel per world.

    .venv/bin/python bench/slam_best_curves.py [--jsonl FILE] [--out FILE.png]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))  # bench/shaping_table
R = Path(__file__).resolve().parents[1] / "docs" / "results"
RECIPES = ("slam_detour+smooth", "slam_detour", "slam-shaping")


def main() -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--jsonl", default=str(R / "slam_best.jsonl"))
    ap.add_argument("--out", default=str(R / "gifs" / "slam_best_curves.png"))
    a = ap.parse_args()
    from shaping_table import draw

    runs: dict[tuple, list] = {}  # one curve per run: its best and last policy share it
    for line in Path(a.jsonl).read_text().splitlines():
        r = json.loads(line)
        if r["recipe"] in RECIPES and "validation" in r:  # older lines lack the curve
            runs[(r["world"], r["recipe"], r["seed"])] = r["validation"]
    worlds = sorted({w for w, _, _ in runs})
    draw([(world, 20, [(recipe, seed, [c[0] for c in curve], [c[1] for c in curve])
                       for (w, recipe, seed), curve in runs.items() if w == world])
          for world in worlds], a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

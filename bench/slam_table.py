"""The SLAM table of every lidar world from docs/results/slam_worlds.jsonl, printed as
markdown (docs/results/slam.md holds it): one row per world and seed, then each world's
worst over its seeds against the issue's targets.

    .venv/bin/python bench/slam_table.py
"""

from __future__ import annotations

import json
from pathlib import Path

R = Path(__file__).resolve().parents[1] / "docs" / "results"


def main() -> int:
    rows = [json.loads(line) for line in (R / "slam_worlds.jsonl").read_text().splitlines()
            if line.strip()]
    print("| world | seed | ATE | odometry alone | heading | map F1 | resamples | min N_eff |")
    print("|---|---|---|---|---|---|---|---|")
    for r in sorted(rows, key=lambda r: r["seed"]):
        print(f"| {r['world']} | {r['seed']} | {100 * r['ate_m']:.2f} cm | "
              f"{100 * r['odometry_ate_m']:.0f} cm | {r['heading_err_deg']:.2f} deg | "
              f"{r['map_f1']:.3f} | {r['resamples']} | {r['min_n_eff']:.1f} |")
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    print()
    print("| world | seeds | worst ATE (<= 3 cm) | worst heading (<= 3 deg) | "
          "worst map F1 (>= 0.9) |")
    print("|---|---|---|---|---|")
    for w in worlds:
        rs = [r for r in rows if r["world"] == w]
        print(f"| {w} | {len(rs)} | {100 * max(r['ate_m'] for r in rs):.2f} cm | "
              f"{max(r['heading_err_deg'] for r in rs):.2f} deg | "
              f"{min(r['map_f1'] for r in rs):.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""The SLAM table of every lidar world from docs/results/slam_worlds.jsonl, printed as
markdown (docs/results/slam.md holds it).

    .venv/bin/python bench/slam_table.py
"""

from __future__ import annotations

import json
from pathlib import Path

R = Path(__file__).resolve().parents[1] / "docs" / "results"


def main() -> int:
    rows = [json.loads(line) for line in (R / "slam_worlds.jsonl").read_text().splitlines()
            if line.strip()]
    print("| world | ATE | odometry alone | heading | map F1 | resamples | min N_eff |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['world']} | {100 * r['ate_m']:.2f} cm | {100 * r['odometry_ate_m']:.0f} cm"
              f" | {r['heading_err_deg']:.2f} deg | {r['map_f1']:.3f} | {r['resamples']} | "
              f"{r['min_n_eff']:.1f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

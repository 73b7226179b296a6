"""docs/results/planners.md from planners.jsonl, beside the tuned DDPG policies' figures
(table2.json on Table 2's worlds, detours.jsonl on the detour worlds); with ``--slam``,
docs/results/planners_slam.md from planners_slam.jsonl (the lidar robot: A* on the
layout against planning on its own SLAM map).

    .venv/bin/python bench/planners_table.py [--slam]
"""

from __future__ import annotations

import json
from pathlib import Path

R = Path(__file__).resolve().parents[1] / "docs" / "results"


def write_keeping_prose(path: Path, table: list[str]) -> None:
    """Write the generated head and table, keeping the file's hand-written sections (from
    its first ``## `` heading on)."""
    old = path.read_text().splitlines() if path.exists() else []
    rest = next((old[i:] for i, line in enumerate(old) if line.startswith("## ")), [])
    path.write_text("\n".join(table + ([""] + rest if rest else [])) + "\n")


def pct(v):
    return "–" if v is None else f"{100 * v:.0f} %"


def main() -> int:
    rows = [json.loads(line) for line in (R / "planners.jsonl").read_text().splitlines()
            if line.strip()]
    t2 = json.loads((R / "table2.json").read_text())["rows"]
    rl = {}
    for r in t2:
        if r["recipe"] == "tuned":
            rl.setdefault(r["world"], []).append(r)
    for line in (R / "detours.jsonl").read_text().splitlines():
        d = json.loads(line)
        if d["world"].startswith("nav_detour"):
            rl.setdefault(d["world"], []).append(d)
    out = ["# Classical planners against the tuned DDPG policy", "",
           "`bash experiments/planners.sh 10`: every planner on the first 10 test episodes "
           "(seed 1, "
           "Table 2's test set) of each world, with the pure-pursuit follower; then "
           "`.venv/bin/python bench/planners_table.py`. The planners are given the "
           "privileged layout (inflated by the e-puck's radius); the DDPG policy sees 8 IR "
           "readings, the distance and the bearing. Its rows are from `table2.json` (100 "
           "test episodes, seeds 0 and 1 averaged) and `detours.jsonl` (the rows 4 and 5 "
           "policies, seed 0, averaged, 100 episodes each), so they cover more episodes "
           "than the planners'.",
           "", "| world | planner | success | collision | timeout | path / straight | "
           "steps to target | planning ms |", "|---|---|---|---|---|---|---|---|"]
    worlds = list(dict.fromkeys(r["world"] for r in rows))
    for w in worlds:
        for r in (r for r in rows if r["world"] == w):
            pr = "–" if r["path_ratio"] is None else f"{r['path_ratio']:.2f}"
            st = "–" if r["mean_steps_to_target"] is None else f"{r['mean_steps_to_target']:.0f}"
            out.append(f"| {w} | {r['planner']} | {pct(r['success_rate'])} | "
                       f"{pct(r['collision_rate'])} | {pct(r['timeout_rate'])} | {pr} | {st} | "
                       f"{r['plan_ms']:.1f} |")
        ref = rl.get(w, [])
        if ref:
            n = len(ref)
            s = sum(r["success_rate"] for r in ref) / n
            c = sum(r["collision_rate"] for r in ref) / n
            t = sum(r["timeout_rate"] for r in ref) / n
            prs = [r["path_ratio"] for r in ref if r.get("path_ratio")]
            pr = f"{sum(prs) / len(prs):.2f}" if prs else "–"
            out.append(f"| {w} | **tuned DDPG** | {pct(s)} | {pct(c)} | {pct(t)} | {pr} | – | – |")
    write_keeping_prose(R / "planners.md", out)
    print("\n".join(out))
    return 0


def slam_table() -> int:
    rows = [json.loads(line) for line in (R / "planners_slam.jsonl").read_text().splitlines()
            if line.strip()]
    out = ["# Planning on the robot's own map", "",
           "`bash experiments/planners_slam.sh 10`, then `.venv/bin/python "
           "bench/planners_table.py --slam`: the lidar robot (16 cm across) on the first 10 "
           "test episodes (seed 1) of the SLAM worlds (Table 2's five and the three detour "
           "worlds, layouts x2.5). **astar** plans once on the privileged layout; **slam** "
           "plans on the robot's own partial map, in the robot process: at every control "
           "step Dijkstra's wavefront from the goal through its RBPF map (3 particles, 4 cm "
           "cells; unknown cells count as free, occupied ones grown by 10 cm), and the "
           "supervisor's follower steers at the point 12 cm along that path from the SLAM "
           "pose alone (`planners/slam_follower.py`). Its planning time is spent in the "
           "robot process at every step, so it has no per-episode figure.", "",
           "| world | planner | success | collision | timeout | path / straight | "
           "steps to target | planning ms |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        pr = "–" if r["path_ratio"] is None else f"{r['path_ratio']:.2f}"
        st = "–" if r["mean_steps_to_target"] is None else f"{r['mean_steps_to_target']:.0f}"
        ms = "every step" if r["plan_ms"] is None else f"{r['plan_ms']:.1f}"
        out.append(f"| {r['world']} | {r['planner']} | {pct(r['success_rate'])} | "
                   f"{pct(r['collision_rate'])} | {pct(r['timeout_rate'])} | {pr} | {st} | "
                   f"{ms} |")
    write_keeping_prose(R / "planners_slam.md", out)
    print("\n".join(out))
    return 0


if __name__ == "__main__":
    import sys

    raise SystemExit(slam_table() if "--slam" in sys.argv[1:] else main())

#!/usr/bin/env bash
# Every planner on the five Table 2 worlds and the three detour worlds, on the first N
# test episodes (seed 1, as Table 2), one JSON line per (planner, world).
# Usage: experiments/planners.sh [EPISODES] [OUT]   (default 20, docs/results/planners.jsonl)
set -euo pipefail
cd "$(dirname "$0")/.."
episodes=${1:-20}
out=${2:-docs/results/planners.jsonl}
: > "$out"
for world in nav_fixed_empty nav_random_empty nav_fixed_obstacles nav_random_obstacles \
    nav_all_random nav_detour_wall nav_detour_packed nav_detour_utrap; do
  for planner in $(.venv/bin/zenbots plan --list | grep -v '^slam$'); do
    .venv/bin/zenbots plan --world "$world" --planner "$planner" --episodes "$episodes" \
      --seed 1 --json | python3 -c "import json,sys; print(json.dumps(json.load(sys.stdin)))" \
      >> "$out"
  done
done
# The lidar robot on the SLAM worlds: A* on the privileged layout against planning on the
# robot's own partial map (--planner slam), the same episodes: docs/results/planners_slam.jsonl
bash experiments/planners_slam.sh "$episodes"

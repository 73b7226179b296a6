#!/usr/bin/env bash
# The lidar robot on the SLAM worlds: A* on the privileged layout against Dijkstra on the
# robot's own partial map, replanned each step (--planner slam), on the first N test
# episodes (seed 1) of each world, one JSON line per (planner, world).
# Usage: experiments/planners_slam.sh [EPISODES] [OUT]   (default 10, docs/results/planners_slam.jsonl)
set -euo pipefail
cd "$(dirname "$0")/.."
episodes=${1:-10}
out=${2:-docs/results/planners_slam.jsonl}
: > "$out"
for world in slam_nav_fixed_empty slam_nav_random_empty slam_nav_fixed_obstacles \
    slam_nav_random_obstacles slam_nav_all_random slam_nav_detour_wall slam_nav_detour_packed \
    slam_nav_detour_utrap; do
  for planner in astar slam; do
    .venv/bin/zenbots plan --world "$world" --planner "$planner" --episodes "$episodes" \
      --seed 1 --json | python3 -c "import json,sys; print(json.dumps(json.load(sys.stdin)))" \
      >> "$out"
  done
done

#!/usr/bin/env bash
# zenbots slam on every lidar world, 60 s each, 30 particles, 180 beams, for each seed in
# SEEDS (default 0). Results: docs/results/slam_worlds.jsonl (one JSON line per world and
# seed). Usage: [SEEDS="0 1 2"] experiments/slam_worlds.sh [OUT]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/slam_worlds.jsonl}
: > "$out"
for seed in ${SEEDS:-0}; do
  for w in slam_room slam_nav_fixed_empty slam_nav_random_empty slam_nav_fixed_obstacles \
      slam_nav_random_obstacles slam_nav_all_random slam_nav_detour_wall slam_nav_detour_packed \
      slam_nav_detour_utrap; do
    .venv/bin/zenbots slam --world "$w" --steps 1875 --particles 30 --seed "$seed" --json \
      | python3 -c "import json,sys; print(json.dumps(json.load(sys.stdin)))" >> "$out"
  done
done

#!/usr/bin/env bash
# The SLAM-shaped policy and its unshaped twin on the three lidar detour worlds (issue 18):
# recipes "slam" and "slam-shaping", seed 0, STEPS env steps each (single-process), then
# 100 test episodes each (eval seed 1). Two lanes of one thread each.
# Results: docs/results/slam_detours.jsonl (one `zenbots eval --json` line per policy).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/slam_detours.jsonl}
steps=${STEPS:-40000}
one() {  # one RECIPE WORLD
  local dir=runs/slam_detours/$1/$2/seed0
  [ -f "$dir/done.json" ] || .venv/bin/zenbots train --recipe "$1" --world "$2" \
    --scheme single-process --steps "$steps" --seed 0 --eval-every 0 --quiet --out "$dir"
  .venv/bin/zenbots eval --run "$dir" --episodes 100 --seed 1 --scheme single-process \
    --json | python3 -c "import json, sys; d = json.load(sys.stdin); \
d.update(recipe='$1', trained_world='$2', seed=0); print(json.dumps(d))" >> "$out"
}
(one slam slam_nav_detour_wall; one slam slam_nav_detour_utrap;
 one slam-shaping slam_nav_detour_packed) &
(one slam-shaping slam_nav_detour_wall; one slam slam_nav_detour_packed;
 one slam-shaping slam_nav_detour_utrap) &
wait

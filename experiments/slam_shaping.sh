#!/usr/bin/env bash
# Learning with the robot's SLAM shaping against without (issue 18): the tuned preset on
# the lidar detour world (a wall with one gap between robot and target), recipes "slam"
# (slam_shaping 1) and "slam-shaping" (0), seeds 0 and 1, two lanes of one thread each.
# Results: docs/results/slam_shaping.jsonl (one JSON line per run, with its curve).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/slam_shaping.jsonl}
world=${WORLD:-slam_nav_detour_wall}
run() {  # run RECIPE SEED
  .venv/bin/zenbots time-to-success --world "$world" --recipe "$1" --seed "$2" \
    --eval-every 5000 --eval-episodes 10 --max-steps 50000 --out "$out"
}
(run slam 0; run slam-shaping 1) &
(run slam-shaping 0; run slam 1) &
wait

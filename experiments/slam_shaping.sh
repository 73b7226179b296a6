#!/usr/bin/env bash
# Learning with the robot's SLAM shaping against without (issue 18): the tuned preset on
# the lidar detour world (a wall with one gap between robot and target), recipes "slam"
# (the progress reward paid along the robot's map path) and "slam-shaping" (along the
# straight line), seeds 0 and 1, two lanes of one thread each.
# Results: docs/results/slam_shaping_path.jsonl (one JSON line per run, with its curve).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/slam_shaping_path.jsonl}
world=${WORLD:-slam_nav_detour_wall}
run() {  # run RECIPE SEED
  .venv/bin/zenbots time-to-success --world "$world" --recipe "$1" --seed "$2" \
    --eval-every 5000 --eval-episodes 10 --max-steps "${MAX_STEPS:-60000}" --out "$out"
}
on=${SHAPED:-slam} off=${UNSHAPED:-slam-shaping}  # or slam+path_obs, slam-shaping+path_obs
(run "$on" 0; run "$off" 1) &
(run "$off" 0; run "$on" 1) &
wait

#!/usr/bin/env bash
# The seed recipe's Table 2 rows, with the report's budget (499 episodes of at most 600
# steps), two lanes of one thread each on the 2 cores; then the lanes are merged into
# docs/results/table2.{json,md}. Usage: experiments/seed_rows.sh [RECIPE] (default seed)
set -euo pipefail
cd "$(dirname "$0")/.."
recipe=${1:-seed}
z=.venv/bin/zenbots
out=runs/seed
lane() {  # lane NAME WORLD:SEED ...
  local name=$1; shift
  for ws in "$@"; do
    $z table2 --recipes "$recipe" --worlds "${ws%%:*}" --seeds "${ws##*:}" --out "$out" \
      --results "$out/results_${recipe}_$name"
  done
}
lane a nav_fixed_empty:0 nav_fixed_obstacles:0 nav_random_empty:1 nav_random_obstacles:0 \
  nav_all_random:0 > "$out/${recipe}_a.log" 2>&1 &
lane b nav_random_empty:0 nav_fixed_obstacles:1 nav_fixed_empty:1 nav_random_obstacles:1 \
  nav_all_random:1 > "$out/${recipe}_b.log" 2>&1 &
wait

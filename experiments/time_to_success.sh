#!/usr/bin/env bash
# Time to a working policy: the tuned recipe against SB3 TD3 on Table 2's rows 2 and 5,
# two seeds each, one run after the other (never two at once), one thread each.
# Results: docs/results/time_to_success.jsonl (one JSON line per run).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/time_to_success.jsonl}
: > "$out"
for world in nav_random_empty nav_all_random; do
  for recipe in tuned sb3_td3; do
    for seed in 0 1; do
      .venv/bin/zenbots time-to-success --world "$world" --recipe "$recipe" --seed "$seed" \
        --eval-every 2500 --eval-episodes 20 --max-steps 60000 --out "$out"
    done
  done
done

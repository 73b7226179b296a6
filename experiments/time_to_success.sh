#!/usr/bin/env bash
# Time to a working policy: the tuned recipe against SB3 TD3 on Table 2's rows 2 and 5,
# three seeds each, one run after the other (never two at once), one thread each, an
# evaluation every 1,000 steps. Results: one JSON line per run (default
# docs/results/time_to_success_3seeds.jsonl); a run already there is skipped, so a stopped
# script resumes where it stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/time_to_success_3seeds.jsonl}
zenbots=${ZENBOTS:-.venv/bin/zenbots}
touch "$out"
for world in nav_random_empty nav_all_random; do
  max=$([ "$world" = nav_random_empty ] && echo 30000 || echo 40000)
  for recipe in tuned sb3_td3; do
    for seed in 0 1 2; do
      if python3 - "$out" "$world" "$recipe" "$seed" <<'PY'
import json, sys
out, world, recipe, seed = sys.argv[1:]
done = any((r["world"], r["recipe"], r["seed"]) == (world, recipe, int(seed))
           for r in map(json.loads, open(out)))
sys.exit(0 if done else 1)
PY
      then continue; fi
      "$zenbots" time-to-success --world "$world" --recipe "$recipe" --seed "$seed" \
        --eval-every 1000 --eval-episodes 20 --max-steps "$max" --out "$out"
    done
  done
done

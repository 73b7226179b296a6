#!/usr/bin/env bash
# The tuned policies of Table 2's rows 4 and 5 (seed 0) on the detour worlds and on their
# own, 100 test episodes each (zenbots eval --seed 1). Results: docs/results/detours.jsonl.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/detours.jsonl}
: > "$out"
for trained in nav_random_obstacles nav_all_random; do
  run=runs/v3/tuned/$trained/seed0
  for world in "$trained" nav_detour_wall nav_detour_utrap nav_detour_packed; do
    .venv/bin/zenbots eval --run "$run" --world "$world" --episodes 100 --seed 1 --json \
      | python3 -c "import json,sys; r=json.load(sys.stdin); r['trained_on']='$trained'; print(json.dumps(r))" >> "$out"
  done
done

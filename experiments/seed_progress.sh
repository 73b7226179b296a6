#!/usr/bin/env bash
# The seed+progress ablation (issue 16): the report's system with tuned's progress reward in
# place of the report's -d per step, on a fixed-layout row. Trained in stages (each resumes
# the last exactly) and evaluated without noise after each on 10 test episodes (a fixed
# layout plays the same episode each time).
# Usage: experiments/seed_progress.sh [WORLD [SEED [OUT]]]
#   (defaults: nav_fixed_empty, 0, docs/results/seed_progress_<WORLD>.jsonl)
# Results: one JSON line per stage, with the world, seed and trained steps.
set -euo pipefail
cd "$(dirname "$0")/.."
world=${1:-nav_fixed_empty}
seed=${2:-0}
out=${3:-docs/results/seed_progress_$world.jsonl}
dir=runs/seed_abl/staged/seed+progress/$world/seed$seed
for steps in ${STAGES:-15000 30000 45000 60000 75000 90000}; do
  if [ -f "$dir/run.json" ]; then
    .venv/bin/zenbots train --resume "$dir" --steps "$steps" --quiet
  else
    .venv/bin/zenbots train --recipe seed+progress --world "$world" --seed "$seed" \
      --scheme single-process --steps "$steps" --eval-every 0 --quiet --out "$dir"
  fi
  .venv/bin/zenbots eval --run "$dir" --episodes 10 --seed 1 --scheme single-process --json |
    .venv/bin/python -c "import json, sys; d = json.load(sys.stdin); \
print(json.dumps({'seed': $seed, **{k: v for k, v in d.items() if not isinstance(v, (list, dict))}}))" >> "$out"
done

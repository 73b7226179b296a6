#!/usr/bin/env bash
# The seed ablations on the fixed-layout rows (issue 16): a recipe trained in stages (each
# resumes the last exactly) and evaluated without noise after each on 10 test episodes (a
# fixed layout plays the same episode each time).
# Usage: experiments/seed_staged.sh [RECIPE [WORLD [SEED [OUT]]]]
#   (defaults: seed+progress, nav_fixed_empty, 0, docs/results/seed_ablation_<WORLD>.jsonl)
#   STAGES="15000 30000" sets the stages (default 15,000 to 90,000 by 15,000).
# Results: one JSON line per stage, with the recipe, world, seed and trained steps.
set -euo pipefail
cd "$(dirname "$0")/.."
recipe=${1:-seed+progress}
world=${2:-nav_fixed_empty}
seed=${3:-0}
out=${4:-docs/results/seed_ablation_$world.jsonl}
dir=runs/seed_abl/staged/$recipe/$world/seed$seed
for steps in ${STAGES:-15000 30000 45000 60000 75000 90000}; do
  if [ -f "$dir/run.json" ]; then
    .venv/bin/zenbots train --resume "$dir" --steps "$steps" --quiet
  else
    .venv/bin/zenbots train --recipe "$recipe" --world "$world" --seed "$seed" \
      --scheme single-process --steps "$steps" --eval-every 0 --quiet --out "$dir"
  fi
  .venv/bin/zenbots eval --run "$dir" --episodes 10 --seed 1 --scheme single-process --json |
    RECIPE="$recipe" SEED="$seed" .venv/bin/python -c "import json, os, sys
d = json.load(sys.stdin)
print(json.dumps({'recipe': os.environ['RECIPE'], 'seed': int(os.environ['SEED']),
                  **{k: v for k, v in d.items() if not isinstance(v, (list, dict))}}))" >> "$out"
done

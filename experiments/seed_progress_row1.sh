#!/usr/bin/env bash
# The seed+progress ablation on row 1 (issue 16): the report's system with tuned's progress
# reward in place of the report's -d per step. Trained in stages (each resumes the last
# exactly) and evaluated without noise after each on 10 test episodes (row 1 is one fixed
# layout: its episodes are all the same). Results: docs/results/seed_progress_row1.jsonl.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-docs/results/seed_progress_row1.jsonl}
dir=runs/seed_abl/staged/seed+progress/nav_fixed_empty/seed0
for steps in ${STAGES:-15000 30000 45000 60000 75000 90000}; do
  if [ -f "$dir/run.json" ]; then
    .venv/bin/zenbots train --resume "$dir" --steps "$steps" --quiet
  else
    .venv/bin/zenbots train --recipe seed+progress --world nav_fixed_empty --seed 0 \
      --scheme single-process --steps "$steps" --eval-every 0 --quiet --out "$dir"
  fi
  .venv/bin/zenbots eval --run "$dir" --episodes 10 --seed 1 --scheme single-process --json |
    python3 -c "import json, sys; d = json.load(sys.stdin); \
print(json.dumps({k: v for k, v in d.items() if not isinstance(v, (list, dict))}))" >> "$out"
done

#!/usr/bin/env bash
# The SLAM-shaped policies on the test episodes (issue 18): each run trains 60,000 steps
# (tuned preset), evaluates 20 validation episodes every 5,000 steps and keeps the best
# evaluation's policy (checkpoints/best.pt); then the best and the final policy each play
# the 100 test episodes (eval seed 1; POLICIES=best: the best alone). One lane, one run
# after the other.
# Usage: experiments/slam_best.sh WORLD:RECIPE:SEED ...
# Results: docs/results/slam_best.jsonl, one line per policy with the run's validation curve
# ([step, success, collision, timeout] per evaluation); runs in runs/slam_best.
set -euo pipefail
cd "$(dirname "$0")/.."
z=.venv/bin/zenbots
out=${OUT:-docs/results/slam_best.jsonl}
for spec in "$@"; do
  IFS=: read -r world recipe seed <<< "$spec"
  run=runs/slam_best/${world#slam_nav_detour_}_${recipe}_s$seed
  if ! .venv/bin/python -c "import json, sys
sys.exit(json.load(open('$run/summary.json')).get('interrupted', False))" 2>/dev/null; then
    # no summary, or one of a run stopped early (Ctrl-C, kill): train on, or resume
    if [ -d "$run" ]; then
      $z train --resume "$run" --quiet
    else
      $z train --recipe "$recipe" --world "$world" --steps 60000 --seed "$seed" \
        --eval-every 5000 --eval-episodes 20 --scheme single-process --quiet --out "$run"
    fi
  fi
  for ck in ${POLICIES:-best latest}; do
    arg=(); [ "$ck" = best ] && arg=(--checkpoint best)
    $z eval --run "$run" "${arg[@]}" --episodes ${EPISODES:-100} --seed 1 --scheme single-process \
      --json | .venv/bin/python -c "import json, sys
from agents.metrics import read_metrics
curve = [[r['step'], r['success_rate'], r['collision_rate'], r['timeout_rate']]
         for r in read_metrics('$run') if r['kind'] == 'eval']  # the validation curve
print(json.dumps({'world': '$world', 'recipe': '$recipe', 'seed': $seed, 'policy': '$ck',
                  **json.load(sys.stdin), 'validation': curve}))" >> "$out"
  done
done

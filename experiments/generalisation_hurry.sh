#!/usr/bin/env bash
# docs/results/generalisation.md, "A step that costs more": tuned+map+hurry (a step costs
# 0.05 in place of 0.01) trained as in generalisation.sh (60 minutes of wall clock, 2 seeds,
# one lane per core) on map_nav_mixed_margin (the route keeps 5 cm off mapped walls), then
# the same benchmark (suite v1, 20 episodes a case).
# Run from a snapshot worktree: git worktree add --detach /tmp/zb-snap HEAD.
set -euo pipefail
OUT=${OUT:-runs/generalisation}
EPISODES=${EPISODES:-20}
ZB=${ZB:-.venv/bin/zenbots}
PY=${PY:-.venv/bin/python}
mkdir -p "$OUT"
for s in 0 1; do
  timeout -s INT 3600 $ZB train --world map_nav_mixed_margin --recipe tuned+map+hurry \
    --scheme single-process --steps 400000 --seed $s --eval-every 20000 --eval-episodes 20 \
    --curriculum easy,medium,hard --out "$OUT/hurry-s$s" --quiet &
done
wait
for s in 0 1; do
  $PY bench/generalisation.py --run "$OUT/hurry-s$s" --checkpoint best \
    --episodes "$EPISODES" --out "$OUT/bench_hurry-s$s.jsonl" &
done
wait
$PY bench/curriculum_curve.py "$OUT"/hurry-s0 "$OUT"/hurry-s1 --png "$OUT/curriculum_hurry.png"

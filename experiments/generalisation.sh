#!/usr/bin/env bash
# docs/results/generalisation.md: one policy trained only on generated families for 60
# minutes of wall clock (2 seeds, one lane per core), the anchors, then the benchmark.
# Run from a snapshot worktree: git worktree add --detach /tmp/zb-snap HEAD.
set -euo pipefail
OUT=${OUT:-runs/generalisation}
EPISODES=${EPISODES:-10}  # this session: 20 for map-s1, 10 for the rest; the issue: 100
ZB=${ZB:-.venv/bin/zenbots}
PY=${PY:-.venv/bin/python}
mkdir -p "$OUT"
# 1. tuned+map, 60 minutes each, both seeds side by side (SIGINT at 60 min: a clean stop)
for s in 0 1; do
  timeout -s INT 3600 $ZB train --world map_nav_mixed --recipe tuned+map \
    --scheme single-process --steps 400000 --seed $s --eval-every 20000 --eval-episodes 20 \
    --curriculum easy,medium,hard --out "$OUT/map-s$s" --quiet &
done
wait
# 2. SB3 TD3 on the same env and observation, at medium (this session: 25 minutes, TD3
# only; ALGOS="TD3 PPO" for both)
for algo in ${ALGOS:-TD3}; do
  $PY experiments/generalisation_sb3.py --algo $algo --minutes "${SB3_MINUTES:-25}" \
    --seed 0 --out "$OUT/sb3-$algo" &
done
wait
# 3. the benchmark: each policy, A* with the true map, tuned trained on row 5
for r in "$OUT"/map-s0 "$OUT"/map-s1; do
  $PY bench/generalisation.py --run "$r" --checkpoint best --episodes "${MAP_EPISODES:-$EPISODES}" \
    --out "$OUT/bench_$(basename "$r").jsonl"
done
for algo in ${ALGOS:-TD3}; do
  $PY bench/generalisation.py --sb3 "$OUT/sb3-$algo" --episodes "$EPISODES" \
    --out "$OUT/bench_sb3-$algo.jsonl"
done
$PY bench/generalisation.py --planner astar --episodes "$EPISODES" --out "$OUT/bench_astar.jsonl"
# tuned on row 5 (zenbots train --world nav_all_random --recipe tuned --steps 100000)
for r in ${TUNED_RUNS:-}; do
  $PY bench/generalisation.py --run "$r" --checkpoint best --episodes "$EPISODES" \
    --out "$OUT/bench_$(basename "$r").jsonl"
done
$PY bench/curriculum_curve.py "$OUT"/map-s0 "$OUT"/map-s1 --png "$OUT/curriculum.png"

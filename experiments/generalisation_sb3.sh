#!/usr/bin/env bash
# docs/results/generalisation.md, "SB3's TD3 and PPO with the same observation": each
# trained as the ToF pair was (map_nav_mixed_tof, tuned+map's env options, the curriculum
# easy -> medium -> hard at 90 %, an evaluation of 20 episodes every 20,000 steps, 60
# minutes of wall clock), side by side, one core each, then the benchmark of its best
# evaluation (suite v1, 20 episodes a case). SEED picks the seed.
# Run from a snapshot worktree: git worktree add --detach /tmp/zb-snap HEAD.
set -euo pipefail
OUT=${OUT:-runs/generalisation}
EPISODES=${EPISODES:-20}
SEED=${SEED:-0}
PY=${PY:-.venv/bin/python}
export OMP_NUM_THREADS=1
mkdir -p "$OUT"
core=0
for algo in TD3 PPO; do
  taskset -c $core $PY experiments/generalisation_sb3.py --algo $algo --recipe tuned+map \
    --world map_nav_mixed_tof --curriculum easy,medium,hard --eval-every 20000 \
    --eval-episodes 20 --minutes 60 --seed "$SEED" --out "$OUT/sb3-$algo-s$SEED" &
  core=$((core + 1))
done
wait
core=0
for algo in TD3 PPO; do
  taskset -c $core $PY bench/generalisation.py --sb3 "$OUT/sb3-$algo-s$SEED" --checkpoint best \
    --episodes "$EPISODES" --out "$OUT/bench_sb3-$algo-s$SEED.jsonl" &
  core=$((core + 1))
done
wait
$PY bench/curriculum_curve.py "$OUT/sb3-TD3-s$SEED" "$OUT/sb3-PPO-s$SEED"

#!/usr/bin/env bash
# docs/results/generalisation.md, "With a margin in the route": tuned+map trained as in
# generalisation.sh (60 minutes of wall clock, 2 seeds side by side, one lane per core) on
# map_nav_mixed_margin, whose e-puck's route keeps 5 cm off what it has mapped
# (EpuckMarginMappingController), then the same benchmark (suite v1, 20 episodes a case).
# RECIPE, NAME and SEEDS run a variant the same way: "A step that costs more" is
# RECIPE=tuned+map+hurry NAME=hurry SEEDS=1; the ToF's is WORLD=map_nav_mixed_tof NAME=tof;
# the memory's RECIPE=tuned+map+stall+sweep_shield WORLD=map_nav_mixed_sweep NAME=sweep
# EPISODES=100 (run again at d98ffa9, on the mended robot map, as NAME=sweepmap); trained
# behind cruise, RECIPE=tuned+map+stall+sweep_cruise WORLD=map_nav_mixed_sweep NAME=cruise
# EPISODES=100; with the mazes drawn twice as often, the same with
# WORLD=map_nav_mixed_sweep_maze NAME=cruisemaze; with the smoothness term,
# RECIPE=tuned+map+stall+sweep_cruise+smooth WORLD=map_nav_mixed_sweep NAME=smooth.
# Run from a snapshot worktree: git worktree add --detach /tmp/zb-snap HEAD.
set -euo pipefail
OUT=${OUT:-runs/generalisation}
EPISODES=${EPISODES:-20}
RECIPE=${RECIPE:-tuned+map}
WORLD=${WORLD:-map_nav_mixed_margin}
NAME=${NAME:-margin}
SEEDS=${SEEDS:-0 1}
ZB=${ZB:-.venv/bin/zenbots}
PY=${PY:-.venv/bin/python}
mkdir -p "$OUT"
for s in $SEEDS; do
  timeout -s INT 3600 $ZB train --world "$WORLD" --recipe "$RECIPE" \
    --scheme single-process --steps 400000 --seed $s --eval-every 20000 --eval-episodes 20 \
    --curriculum easy,medium,hard --out "$OUT/$NAME-s$s" --quiet &
done
wait
for s in $SEEDS; do
  $PY bench/generalisation.py --run "$OUT/$NAME-s$s" --checkpoint best \
    --episodes "$EPISODES" --out "$OUT/bench_$NAME-s$s.jsonl" &
done
wait
runs=(); for s in $SEEDS; do runs+=("$OUT/$NAME-s$s"); done
$PY bench/curriculum_curve.py "${runs[@]}" --png "$OUT/curriculum_$NAME.png"

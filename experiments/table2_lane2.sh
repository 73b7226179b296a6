#!/usr/bin/env bash
# Table 2, lane 2 of 2: see experiments/table2_lane1.sh.
set -e
Z=.venv/bin/zenbots
A="--steps 100000 --out runs/v3 --results runs/results_v3_l2"
$Z table2 --recipes tuned --seeds 1 $A --generalise
# stopped here; lane 2 went on with experiments/table2_lane2b.sh (the SB3 anchor, then
# tuned-n_step); tuned-clearance and tuned-layer_norm moved to experiments/table2_lane1b.sh; not run:
# $Z table2 --recipes tuned-layer_norm --worlds nav_fixed_empty --seeds 0 1 $A

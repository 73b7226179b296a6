#!/usr/bin/env bash
# Table 2, lane 1 after experiments/table2_lane1.sh: two more ablations, as time allowed.
set -e
Z=.venv/bin/zenbots
A="--steps 100000 --out runs/v3 --results runs/results_v3_l1"
$Z table2 --recipes tuned-clearance tuned-layer_norm --worlds nav_random_obstacles --seeds 0 $A

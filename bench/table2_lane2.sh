#!/usr/bin/env bash
# Table 2, lane 2 of 2: see bench/table2_lane1.sh.
set -e
Z=.venv/bin/zenbots
A="--steps 100000 --out runs/table2 --results runs/results_l2"
$Z table2 --recipes tuned --seeds 1 $A --generalise
# its seed-1 tuned-layer_norm evaluations ran beside the SB3 run, into runs/results_l4:
$Z table2 --recipes tuned-layer_norm --worlds nav_fixed_empty nav_random_obstacles --seeds 1 --steps 100000 --out runs/table2 --results runs/results_l4
# not finished in the committed table (docs/results/README.md):
# $Z table2 --recipes sb3_td3 --worlds nav_random_obstacles nav_all_random --seeds 0 $A
# $Z table2 --recipes tuned-td3 tuned+obs_norm --worlds nav_random_obstacles --seeds 0 $A

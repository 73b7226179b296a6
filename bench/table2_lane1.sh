#!/usr/bin/env bash
# Table 2, lane 1 of 2 (run both lanes at once on the 2-core machine, then merge):
#   bash bench/table2_lane1.sh & bash bench/table2_lane2.sh; wait
#   zenbots table2 --merge runs/results_l1/table2.json runs/results_l2/table2.json \
#       runs/results_l4/table2.json runs/results_seed/table2.json --results docs/results
set -e
Z=.venv/bin/zenbots
A="--steps 100000 --out runs/table2 --results runs/results_l1"
$Z table2 --recipes tuned --seeds 0 $A --generalise
$Z table2 --recipes tuned-layer_norm --worlds nav_fixed_empty nav_random_obstacles --seeds 0 $A
$Z table2 --recipes tuned-clearance tuned-linear_ir tuned-forward_only --worlds nav_random_obstacles --seeds 0 $A
# not finished in the committed table (docs/results/README.md):
# $Z table2 --recipes tuned-progress --worlds nav_random_obstacles --seeds 0 $A
# $Z table2 --recipes sb3_td3 --worlds nav_fixed_empty nav_random_empty nav_fixed_obstacles --seeds 0 $A

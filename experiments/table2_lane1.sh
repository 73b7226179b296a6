#!/usr/bin/env bash
# Table 2, lane 1 of 2 (run both lanes at once on the 2-core machine, then merge):
#   bash experiments/table2_lane1.sh & bash experiments/table2_lane2.sh; wait
#   zenbots table2 --merge runs/results_v3_l1/table2.json runs/results_v3_l2/table2.json \
#       --results docs/results
# Everything is evaluated on the "test" episodes (recipes were chosen on "validation").
set -e
Z=.venv/bin/zenbots
A="--steps 100000 --out runs/v3 --results runs/results_v3_l1"
$Z table2 --recipes tuned --seeds 0 $A --generalise
$Z table2 --recipes seed --seeds 0 --steps 50000 --out runs/table2 --results runs/results_v3_l1
$Z table2 --recipes tuned-history tuned-body_clearance tuned-td3 --worlds nav_random_obstacles --seeds 0 $A

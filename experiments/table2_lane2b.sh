#!/usr/bin/env bash
# Table 2, lane 2 after its first line (experiments/table2_lane2.sh was stopped there so that the
# SB3 anchor could run instead of three of its ablations; see docs/results/README.md).
set -e
Z=.venv/bin/zenbots
A="--steps 100000 --out runs/v3 --results runs/results_v3_l2"
$Z table2 --recipes sb3_td3 --worlds nav_random_obstacles --seeds 0 $A
$Z table2 --recipes tuned-n_step --worlds nav_random_obstacles --seeds 0 $A

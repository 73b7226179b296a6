set -e
Z=.venv/bin/zenbots
$Z table2 --recipes tuned --seeds 0 --steps 50000 --out runs/table2 --results runs/results_p1 --generalise
$Z table2 --recipes seed --worlds nav_fixed_empty nav_random_empty nav_fixed_obstacles --seeds 0 --steps 50000 --out runs/table2 --results runs/results_p1
$Z table2 --recipes sb3_td3 --worlds nav_all_random --seeds 0 --steps 50000 --out runs/table2 --results runs/results_p1

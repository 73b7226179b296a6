set -e
Z=.venv/bin/zenbots
$Z table2 --recipes tuned --seeds 1 --steps 50000 --out runs/table2 --results runs/results_p2 --generalise
$Z table2 --recipes tuned-reverse tuned-seed_reward tuned-no_td3 --worlds nav_random_obstacles --seeds 0 --steps 50000 --out runs/table2 --results runs/results_p2
$Z table2 --recipes seed --worlds nav_random_obstacles nav_all_random --seeds 0 --steps 50000 --out runs/table2 --results runs/results_p2
$Z table2 --recipes sb3_td3 --worlds nav_random_obstacles --seeds 0 --steps 50000 --out runs/table2 --results runs/results_p2

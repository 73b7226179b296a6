while pgrep -f table2_p2.sh > /dev/null; do sleep 5; done
.venv/bin/zenbots table2 --recipes tuned --worlds nav_random_obstacles --seeds 1 --steps 150000 --out runs/table2 --results runs/results_p2 --generalise

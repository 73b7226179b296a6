while pgrep -f table2_p1.sh > /dev/null; do sleep 5; done
.venv/bin/zenbots table2 --recipes tuned --worlds nav_random_obstacles --seeds 0 --steps 150000 --out runs/table2 --results runs/results_p1 --generalise

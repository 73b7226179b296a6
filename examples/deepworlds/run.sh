#!/usr/bin/env bash
# Run one of deepworlds' examples on zenbots, changing its import lines and nothing else.
#
#   bash examples/deepworlds/run.sh DEEPWORLDS EXAMPLE WORLD [TIMEOUT_S] [OUT]
#
# DEEPWORLDS: a copy of aidudezzz/deepworlds (not part of zenbots: GPL-3.0, never committed
# here); EXAMPLE: the example's folder in it (examples/cartpole/cartpole_discrete); WORLD:
# a world file of this folder, written for that example (cartpole_er.toml). The example's
# controllers/ are copied to OUT (default runs/deepworlds/<world>), their imports changed
# (deepbots -> zenbots.deepbots, gym -> gymnasium), the world file and models/ put beside
# them, and `zenbots run` plays it; its output goes to OUT/log.txt, its wall clock to
# OUT/time.txt. With STOP="a line's text" and STOP_COUNT=N the run is stopped (as Ctrl-C
# would) once N lines of the log hold that text: deepworlds' runners end in an endless test
# loop once solved ("Reward accumulated" once per test episode): zenbots run gets SIGTERM,
# and its programs end as they would at their timeout. EXTRA_SED="sed script"
# applies a change that the example needs on any machine (not for zenbots: the Panda's
# agent asks for CUDA); OUT/changes.txt lists every change made. SEED=N seeds numpy's and
# torch's global generators as each program starts (seeded/sitecustomize.py): deepworlds
# seeds nothing, and this repeats a run without changing its code.
set -euo pipefail
src=$(cd "$1" && pwd); example=$2; world=$3; limit=${4:-3600}
here=$(cd "$(dirname "$0")" && pwd)
out=${5:-runs/deepworlds/$(basename "$world" .toml)}
rm -rf "$out"; mkdir -p "$out"; out=$(cd "$out" && pwd)
cp -r "$src/$example/controllers" "$out/"
find "$out/controllers" -name '*.py' -exec sed -i -E \
  -e 's/^(\s*)from deepbots\./\1from zenbots.deepbots./' \
  -e 's/^(\s*)from gym\./\1from gymnasium./' \
  -e 's/^(\s*)import gym$/\1import gymnasium as gym/' {} +
echo "imports: deepbots -> zenbots.deepbots, gym -> gymnasium" > "$out/changes.txt"
if [ -n "${EXTRA_SED:-}" ]; then
  find "$out/controllers" -name '*.py' -exec sed -i -E -e "$EXTRA_SED" {} +
  echo "extra: $EXTRA_SED" >> "$out/changes.txt"
fi
cp "$here/$world" "$out/world.toml"
[ -d "$here/models" ] && cp -r "$here/models" "$out/"
if [ -n "${SEED:-}" ]; then
  export ZB_SEED=$SEED PYTHONPATH="$here/seeded${PYTHONPATH:+:$PYTHONPATH}"
  echo "seed: $SEED (numpy's and torch's global generators, at each program's start)" >> "$out/changes.txt"
fi
cd "$out"
start=$(date +%s)
MPLBACKEND=Agg zenbots run world.toml --timeout "$limit" > log.txt 2>&1 &
run=$!
while kill -0 "$run" 2>/dev/null; do
  sleep 5
  if [ -n "${STOP:-}" ] && [ "$(grep -c -F "$STOP" log.txt || true)" -ge "${STOP_COUNT:-1}" ]; then
    kill -TERM "$run" 2>/dev/null || true
    echo "stopped after ${STOP_COUNT:-1} lines with '$STOP'" >> log.txt
    break
  fi
done
code=0
wait "$run" 2>/dev/null || code=$?
echo "exit $code, $(( $(date +%s) - start )) s" | tee time.txt

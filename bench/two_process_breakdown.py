"""Where the time of one two-process env step goes, hop by hop, on one host.

    python bench/two_process_breakdown.py [--steps 3000]

Both processes stamp ``time.monotonic_ns()`` (one clock for the whole host) at each
hand-over of the lockstep; the medians of the differences are printed.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import tempfile
import time

import numpy as np

from supervisor_env.registration import make
from supervisor_env.tasks import NavigationTask

STAGES = (
    ("supervisor emits a -> robot awake with it", "s0", "r1"),
    ("robot applies a (handle_receiver)", "r1", "r2"),
    ("robot's commands -> supervisor has them", "r2", "s2"),
    ("supervisor advances the world (round)", "s2", "s3"),
    ("supervisor sends the readings (reply)", "s3", "s4"),
    ("readings -> robot's step returns", "s4", "r4"),
    ("robot emits its observation", "r4", "r5"),
    ("observation -> supervisor has it", "r5", "s6"),
    ("supervisor's task (obs, reward, flags)", "s6", "s7"),
    ("whole env.step", "s0", "s7"),
)


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--steps", type=int, default=3000)
    n = ap.parse_args().steps
    out = os.path.join(tempfile.mkdtemp(), "robot.json")
    os.environ["ZENBOTS_HOP_OUT"] = out
    env = make(NavigationTask, "nav_all_random", "two-process", max_episode_steps=10**9,
               terminate_on_collision=False, controllers={"EPUCK": "hop_controller:Ctrl"})
    s: dict[str, list[int]] = {k: [] for k in ("s0", "s2", "s3", "s4", "s6", "s7")}
    ns = time.monotonic_ns

    def stamp(key, fn):
        def wrapped(*a, **k):
            if key == "s0":
                s[key].append(ns())
            r = fn(*a, **k)
            if key != "s0":
                s[key].append(ns())
            return r
        return wrapped

    try:
        env.reset(seed=0)
        env.handle_emitter = stamp("s0", env.handle_emitter)
        env.server.wait_commands = stamp("s2", env.server.wait_commands)
        env.host.round = stamp("s3", env.host.round)
        env.server.reply = stamp("s4", env.server.reply)
        env.wait_packet = stamp("s6", env.wait_packet)
        rng = np.random.default_rng(0)
        for _ in range(n):
            env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            s["s7"].append(ns())
    finally:
        env.close()
    time.sleep(0.5)
    with open(out) as f:
        robot = json.load(f)
    # The robot's lists start with the reset round (r4, r5) and end with the end notice.
    r = {"r1": robot["r1"][:n], "r2": robot["r2"][:n], "r4": robot["r4"][1:n + 1],
         "r5": robot["r5"][1:n + 1]}
    stamps = {**s, **r}
    print(f"{n} steps of nav_all_random over zenoh on one host; medians in microseconds")
    for label, a, b in STAGES:
        med = statistics.median((y - x) / 1000 for x, y in zip(stamps[a], stamps[b],
                                                                 strict=True))
        print(f"  {label:<44} {med:8.1f}")


if __name__ == "__main__":
    main()

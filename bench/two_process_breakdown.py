"""Where the time of one two-process env step goes, hop by hop, on one host: in the
zero-delay lockstep (two round trips a step) or with Webots' stepping (one).

    python bench/two_process_breakdown.py [--steps 3000] [--stepping webots] [--spin-us N]

Both processes stamp ``time.monotonic_ns()`` (one clock for the whole host) at each
hand-over of the lockstep; the medians of the differences are printed.
"""

from __future__ import annotations

import argparse
import bisect
import json
import os
import statistics
import tempfile
import time

import numpy as np

from supervisor_env.registration import make
from supervisor_env.tasks import NavigationTask
from transport import TransportConfig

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
# Webots' stepping: the robot's step carries its commands and its message, the reply its
# readings and the supervisor's; "next" stamps are the following step's
WEBOTS_STAGES = (
    ("robot's code: receive, controller, emit",),
    ("robot's step -> supervisor has its commands",),
    ("supervisor advances the world (round)",),
    ("supervisor sends the readings (reply)",),
    ("readings -> robot's step returns",),
    ("supervisor: task, caller, until it waits",),
    ("supervisor waits for the commands",),
    ("whole env.step",),
)


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--stepping", choices=("lockstep", "webots"), default="lockstep")
    ap.add_argument("--spin-us", type=int, default=0, help="TransportConfig.spin_us")
    args = ap.parse_args()
    n = args.steps
    if args.stepping == "webots":
        return webots(n, args.spin_us)
    out = os.path.join(tempfile.mkdtemp(), "robot.json")
    os.environ["ZENBOTS_HOP_OUT"] = out
    env = make(NavigationTask, "nav_all_random", "two-process", max_episode_steps=10**9,
               terminate_on_collision=False, controllers={"EPUCK": "hop_controller:Ctrl"},
               transport=TransportConfig.listener(spin_us=args.spin_us))
    s: dict[str, list[int]] = {k: [] for k in ("s0", "s2", "s3", "s4", "s6", "s7")}
    try:
        env.reset(seed=0)
        env.handle_emitter = _stamped(s, env.handle_emitter, before="s0")
        env.server.wait_commands = _stamped(s, env.server.wait_commands, after="s2")
        env.host.round = _stamped(s, env.host.round, after="s3")
        env.server.reply = _stamped(s, env.server.reply, after="s4")
        env.wait_packet = _stamped(s, env.wait_packet, after="s6")
    except BaseException:
        env.close()
        raise
    robot = _drive(env, n, s, out)
    # The robot's lists start with the reset round (r4, r5) and end with the end notice.
    r = {"r1": robot["r1"][:n], "r2": robot["r2"][:n], "r4": robot["r4"][1:n + 1],
         "r5": robot["r5"][1:n + 1]}
    stamps = {**s, **r}
    print(f"{n} steps of nav_all_random over zenoh on one host; medians in microseconds")
    for label, a, b in STAGES:
        med = statistics.median((y - x) / 1000 for x, y in zip(stamps[a], stamps[b],
                                                                 strict=True))
        print(f"  {label:<44} {med:8.1f}")


def _stamped(s: dict[str, list[int]], fn, before: str | None = None,
             after: str | None = None):
    """``fn``, stamping ``s[before]`` as it is called and ``s[after]`` as it returns."""
    def wrapped(*a, **k):
        if before:
            s[before].append(time.monotonic_ns())
        r = fn(*a, **k)
        if after:
            s[after].append(time.monotonic_ns())
        return r
    return wrapped


def _drive(env, n: int, s: dict[str, list[int]], out: str) -> dict[str, list[int]]:
    """``n`` random steps of ``env`` (each end stamped ``s7``), then the robot's stamps."""
    try:
        rng = np.random.default_rng(0)
        for _ in range(n):
            env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            s["s7"].append(time.monotonic_ns())
    finally:
        env.close()
    time.sleep(0.5)
    with open(out) as f:
        return json.load(f)


def webots(n: int, spin_us: int) -> None:
    """The breakdown with Webots' stepping: one round trip a step."""
    out = os.path.join(tempfile.mkdtemp(), "robot.json")
    os.environ["ZENBOTS_HOP_OUT"] = out
    env = make(NavigationTask, "nav_all_random", "two-process", max_episode_steps=10**9,
               terminate_on_collision=False, controllers={"EPUCK": "hop_controller:Ctrl"},
               stepping="webots", transport=TransportConfig.listener(spin_us=spin_us))
    s: dict[str, list[int]] = {k: [] for k in ("s0", "s1", "s2", "s3", "s4", "s7")}
    try:
        env.reset(seed=0)
        env.handle_emitter = _stamped(s, env.handle_emitter, before="s0")
        env.server.wait_commands = _stamped(s, env.server.wait_commands, "s1", "s2")
        env.host.round = _stamped(s, env.host.round, after="s3")
        env.server.reply = _stamped(s, env.server.reply, after="s4")
    except BaseException:
        env.close()
        raise
    robot = _drive(env, n, s, out)
    # match by time: step i's reply (s4), the robot's step returning with it (r4), its
    # code ending (r5), the supervisor having the commands it sent (s2 of step i + 1)
    rows: dict[str, list[float]] = {label: [] for label, *_ in WEBOTS_STAGES}

    def first_after(xs: list[int], t: int) -> int | None:
        k = bisect.bisect_left(xs, t)
        return xs[k] if k < len(xs) else None

    for i in range(n - 1):
        r4 = first_after(robot["r4"], s["s4"][i])
        r5 = None if r4 is None else first_after(robot["r5"], r4)
        if r5 is None or r5 > s["s2"][i + 1]:
            continue
        for label, value in zip((x[0] for x in WEBOTS_STAGES), (
                r5 - r4, s["s2"][i + 1] - r5, s["s3"][i] - s["s2"][i], s["s4"][i] - s["s3"][i],
                r4 - s["s4"][i], s["s1"][i + 1] - s["s4"][i], s["s2"][i] - s["s1"][i],
                s["s7"][i] - s["s0"][i]), strict=True):
            rows[label].append(value / 1000)
    print(f"{n} steps of nav_all_random over zenoh on one host, Webots' stepping, spin_us "
          f"{spin_us}; medians in microseconds")
    for label, xs in rows.items():
        print(f"  {label:<44} {statistics.median(xs):8.1f}")

if __name__ == "__main__":
    main()

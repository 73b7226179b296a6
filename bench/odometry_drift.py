"""How far the mapping e-puck's own pose drifts from the truth, by where its heading comes
from: the wheels alone, a gyro read once a control step, or an IMU's fused heading. The
same episodes and the same steering rule (bench/route_mapper.py's) for each.

    .venv/bin/python bench/odometry_drift.py [--episodes 10] [--steps 600]

Prints per heading source the drift of the position (m) and heading (deg) at each
episode's end, median and worst, in the robot's start frame.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

SOURCES = {"wheels": None, "gyro": "gyro", "imu": "inertial_unit"}


def world_with(source: str):
    from worlds.loader import load_world
    from worlds.spec import DeviceSpec

    w = load_world("map_nav_mixed")
    r = w.robots[0]
    devices = tuple(d for d in r.devices if d.name not in ("imu", "gyro"))
    kind = SOURCES[source]
    if kind is not None:
        from worlds.devices import KIND_NAMES

        devices += (DeviceSpec("imu" if source == "imu" else "gyro", KIND_NAMES[kind]),)
    return dataclasses.replace(w, name=f"map_nav_mixed ({source})",
                               robots=(dataclasses.replace(r, devices=devices),))


def drift(source: str, episodes: int, steps: int) -> dict:
    import gymnasium as gym
    import numpy as np
    from route_mapper import OPTIONS, steer

    import zenbots  # noqa: F401

    env = gym.make("zenbots/EpuckMapping-v0", world=world_with(source),
                   scheme="single-process", difficulty="medium", **OPTIONS)
    pos, head = [], []
    try:
        for ep in range(episodes):
            obs, _ = env.reset(seed=2 * ep + 1)
            node = env.unwrapped.getFromDef("EPUCK")
            x0, y0, th0 = node.pose2d()
            c, s = math.cos(th0), math.sin(th0)
            for _ in range(steps):
                obs, _, term, trunc, info = env.step(steer(obs))
                if term or trunc:
                    break
            x, y, th = node.pose2d()
            true = (c * (x - x0) + s * (y - y0), -s * (x - x0) + c * (y - y0))
            ox, oy, oth = info["odometry_pose"]
            pos.append(math.dist(true, (ox, oy)))
            head.append(abs(math.degrees(math.remainder(oth - (th - th0), math.tau))))
    finally:
        env.close()
    return {"source": source, "episodes": episodes,
            "position_m_median": round(float(np.median(pos)), 4),
            "position_m_max": round(max(pos), 4),
            "heading_deg_median": round(float(np.median(head)), 2),
            "heading_deg_max": round(max(head), 2)}


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--episodes", type=int, default=10)
    p.add_argument("--steps", type=int, default=600)
    a = p.parse_args(argv)
    for source in SOURCES:
        print(json.dumps(drift(source, a.episodes, a.steps)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

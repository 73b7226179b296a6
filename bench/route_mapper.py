"""What the e-puck's own map costs a step: zenbots/EpuckMapping-v0 (IR map, odometry,
the route replanned lazily) against zenbots/EpuckNavigation-v0 on the same layouts, side
by side in one run, driven by the same steering rule (towards the observed bearing).

    .venv/bin/python bench/route_mapper.py [--episodes 6] [--steps 300] [--world W ...]
        [--task-options '{"tof_obs": true, "sweep_obs": true}']

Prints per family and mapping world (default ``map_nav_mixed``; ``map_nav_mixed_margin``
and ``map_nav_mixed_tof`` are its variants): ms per env step of each env, their ratio,
and the mapper's replans per 100 steps. ``--task-options`` are the mapping task's for a
world whose robot sends more (``map_nav_mixed_sweep`` needs the two above).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

FAMILIES = ("clutter", "wall_gap", "maze")
OPTIONS = {"ir_obs": "linear", "reverse": False, "reward": "progress_time"}


def steer(obs) -> list[float]:
    """Towards the observed bearing, away from the nearer side's IR, slower when near."""
    ir, bearing = obs[:8], float(obs[9]) * math.pi
    wheel = max(-1.0, min(1.0, 2.0 * bearing + 2.0 * (max(ir[0:3]) - max(ir[5:8]))))
    gas = max(0.0, math.cos(bearing)) * (1.0 - max(ir[0], ir[7], 0.7 * ir[1], 0.7 * ir[6]))
    return [2.0 * gas - 1.0, wheel]


def timed(env_id: str, world: str, family: str, episodes: int, steps: int,
          options: dict | None = None) -> dict:
    import gymnasium as gym

    import zenbots  # noqa: F401

    env = gym.make(env_id, world=world, scheme="single-process", difficulty="medium",
                   **OPTIONS, **(options or {}))
    try:
        n, spent, replans = 0, 0.0, 0
        for ep in range(episodes):
            obs, _ = env.reset(seed=2 * ep + 1)
            for _ in range(steps):
                t = time.perf_counter()
                obs, _, term, trunc, _ = env.step(steer(obs))
                spent, n = spent + time.perf_counter() - t, n + 1
                if term or trunc:
                    break
            mapper = getattr(env.unwrapped.controller, "mapper", None)
            replans += mapper.replans if mapper else 0
    finally:
        env.close()
    return {"ms_per_step": 1e3 * spent / n, "steps": n, "replans_per_100": 100 * replans / n}


def main(argv: list[str] | None = None) -> int:
    import dataclasses

    from worlds.families import family_world
    from worlds.loader import load_world
    from zenbots.cli import summary
    from zenbots.generalisation import on_case

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--episodes", type=int, default=6)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--world", nargs="+", default=["map_nav_mixed"],
                   help="the mapping worlds whose robot stack maps (each beside the plain env)")
    p.add_argument("--task-options", type=json.loads, default={}, metavar="JSON",
                   help="the mapping task's options, a JSON object")
    a = p.parse_args(argv)
    if not isinstance(a.task_options, dict):
        p.error(f"--task-options {a.task_options!r}: expected a JSON object")
    owns = {w: load_world(w) for w in a.world}
    for family in FAMILIES:
        plain = family_world(family, "medium")
        for name, own in owns.items():
            mapped = dataclasses.replace(on_case(plain, own), name=f"{family} ({name})")
            m = timed("zenbots/EpuckMapping-v0", mapped, family, a.episodes, a.steps,
                      a.task_options)
            b = timed("zenbots/EpuckNavigation-v0", plain, family, a.episodes, a.steps)
            print(json.dumps({"family": family, "world": name,
                              "mapping_ms": round(m["ms_per_step"], 3),
                              "plain_ms": round(b["ms_per_step"], 3),
                              "mapping_over_plain": round(m["ms_per_step"] / b["ms_per_step"],
                                                         2),
                              "replans_per_100_steps": round(m["replans_per_100"], 1),
                              "steps": m["steps"]}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

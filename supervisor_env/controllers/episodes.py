"""The bundled worlds' supervisor controller: plays episodes of the world's task.

``zenbots run WORLD -- [--episodes N] [--seed S]`` starts it, as Webots starts a
supervisor's controller, beside the robot controllers the world names. It builds the
world's registered task with no world argument (it is the one it was started in), acts
at random from a seeded generator and prints one line per episode.
"""

from __future__ import annotations

import argparse
import sys

import gymnasium as gym

import zenbots  # noqa: F401  (registers the tasks)
from supervisor_env.env import resolve_world


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="episodes", description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)
    world = resolve_world(None)
    if world.task is None:
        print(f"episodes: world {world.name!r} names no [supervisor] task", file=sys.stderr)
        return 2
    env = gym.make(world.task)
    try:
        env.action_space.seed(args.seed)
        for k in range(args.episodes):
            _, info = env.reset(seed=args.seed + k)
            ret, steps, done = 0.0, 0, False
            while not done:
                _, r, terminated, truncated, info = env.step(env.action_space.sample())
                ret, steps, done = ret + float(r), steps + 1, terminated or truncated
            outcome = ("success" if info.get("success") else "collision"
                       if info.get("collision") else "timeout" if truncated else "ended")
            print(f"{world.name} episode {k}: {steps} steps, return {ret:.2f}, {outcome}",
                  flush=True)
    finally:
        env.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

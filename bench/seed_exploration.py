"""How often does the seed recipe's untrained policy reach the target by chance? (issue 16)

    .venv/bin/python bench/seed_exploration.py [--episodes 20] [--out FILE]

The ``seed`` preset's actor before any update (three initialisations), with its
exploration noise (OU, dt 0.01), with OU at dt 1 (``seed-ou_dt``), without noise, and
uniformly random actions instead of the actor (``seed_literal``'s warm-up), plays
episodes of the seed recipe's task (600 steps) on Table 2's rows 1-3. DDPG learns the +500
of the target only from transitions that reach it, so the fraction of such episodes at the
start of training says whether a row can be learnt from this exploration at all.
Single-process scheme; no learning happens.
"""

from __future__ import annotations

import argparse
import dataclasses
import json

import numpy as np
import torch

from agents.ddpg import DDPG
from agents.noise import make_noise
from agents.presets import preset
from zenbots.recipes import RECIPES
from zenbots.runs import make_env

WORLDS = ("nav_fixed_empty", "nav_random_empty", "nav_fixed_obstacles")
NOISES = {"seed (OU, dt 0.01)": {}, "OU, dt 1": {"ou_dt": 1.0}, "none": None,
          "uniform random actions": "uniform"}


def play(world: str, noise_opts: dict | None, init: int, episodes: int) -> dict:
    env = make_env(world, "single-process", **RECIPES["seed"]["env"])
    cfg = preset("seed")
    agent = DDPG(env.observation_space, env.action_space, cfg, seed=init)
    rng = np.random.default_rng([init, 3])
    low, high = env.action_space.low, env.action_space.high
    uniform = noise_opts == "uniform"  # no policy at all: seed_literal's warm-up actions
    noise = None if uniform or noise_opts is None else make_noise(
        dataclasses.replace(cfg, **noise_opts), 2, rng)
    hits, closest, collided = 0, [], 0
    try:
        for ep in range(episodes):
            obs, _ = env.reset(seed=1000 * init + ep)
            if noise is not None:
                noise.reset()
            best, done, contact = np.inf, False, False
            while not done:
                a = rng.uniform(low, high) if uniform else agent.act(obs) + (
                    0 if noise is None else noise())
                obs, _, term, trunc, info = env.step(np.clip(a, low, high).astype(np.float32))
                best = min(best, float(info["distance"]))
                contact |= bool(info.get("collision"))
                done = term or trunc
            hits += bool(info.get("success"))
            collided += contact
            closest.append(best)
    finally:
        env.close()
    return {"world": world, "init": init, "episodes": episodes, "reached": hits,
            "touched_a_wall": collided, "median_closest_m": float(np.median(closest))}


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--episodes", type=int, default=20)
    ap.add_argument("--inits", type=int, default=3)
    ap.add_argument("--worlds", nargs="+", default=list(WORLDS), help="names or .toml paths")
    ap.add_argument("--out")
    args = ap.parse_args()
    torch.set_num_threads(1)
    rows = []
    for world in args.worlds:
        for name, opts in NOISES.items():
            runs = [play(world, opts, i, args.episodes) for i in range(args.inits)]
            n = sum(r["episodes"] for r in runs)
            row = {"world": world, "noise": name, "episodes": n,
                   "reached": sum(r["reached"] for r in runs),
                   "median_closest_m": float(np.median([r["median_closest_m"] for r in runs])),
                   "runs": runs}
            rows.append(row)
            print(f"{world:<20} {name:<20} reached the target in {row['reached']:3d} of {n} "
                  f"episodes; median closest approach {row['median_closest_m']:.2f} m",
                  flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()

"""Stable-Baselines3's TD3 or PPO (its defaults, one thread) on a recipe's env for a wall
clock budget: the outside anchors of docs/results/generalisation.md.

    .venv/bin/python experiments/generalisation_sb3.py --algo TD3 --recipe tuned+map \
        --world map_nav_mixed --difficulty medium --minutes 60 --seed 0 --out DIR

Writes ``DIR/model.zip`` and ``DIR/sb3.json`` (the algorithm, world, difficulty, the
recipe's env options, steps done, wall clock), which ``bench/generalisation.py --sb3 DIR``
reads. SB3 has no curriculum here: it trains at one difficulty throughout. TD3 gets the
exploration noise of zenbots' ``sb3_td3`` anchor (Gaussian, sigma 0.1) and 5,000
learning starts; PPO its defaults.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def make_model(algo: str, env, seed: int):
    import numpy as np
    from stable_baselines3 import PPO, TD3
    from stable_baselines3.common.noise import NormalActionNoise

    if algo == "TD3":
        return TD3("MlpPolicy", env, learning_starts=5_000, seed=seed, device="cpu",
                   action_noise=NormalActionNoise(np.zeros(2), np.full(2, 0.1)), verbose=0)
    return PPO("MlpPolicy", env, seed=seed, device="cpu", verbose=0)


def main(argv: list[str] | None = None) -> int:
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    from zenbots.cli import summary
    from zenbots.recipes import RECIPES
    from zenbots.runs import make_env

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--algo", choices=("TD3", "PPO"), required=True)
    p.add_argument("--recipe", default="tuned+map", choices=sorted(RECIPES))
    p.add_argument("--world", default="map_nav_mixed")
    p.add_argument("--difficulty", default="medium")
    p.add_argument("--minutes", type=float, default=60.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True)
    a = p.parse_args(argv)
    if a.minutes <= 0:
        p.error(f"--minutes {a.minutes}: expected > 0")
    torch.set_num_threads(1)
    options = {**RECIPES[a.recipe]["env"], "difficulty": a.difficulty}
    env = make_env(a.world, "single-process", **options)
    model = make_model(a.algo, env, a.seed)
    deadline = time.monotonic() + 60 * a.minutes

    class Budget(BaseCallback):
        def _on_step(self) -> bool:
            return time.monotonic() < deadline

    t0 = time.monotonic()
    try:
        model.learn(total_timesteps=10**9, callback=Budget())
    finally:
        env.close()
    a.out.mkdir(parents=True, exist_ok=True)
    model.save(a.out / "model.zip")
    meta = {"algo": a.algo, "recipe": a.recipe, "world": a.world, "difficulty": a.difficulty,
            "env": RECIPES[a.recipe]["env"], "seed": a.seed, "steps": int(model.num_timesteps),
            "wall_s": time.monotonic() - t0}
    (a.out / "sb3.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(json.dumps(meta))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""``zenbots time-to-success``: env steps and wall clock until a recipe's policy works.

Training runs in the single-process scheme (bit-identical to the two-process one); every
``eval_every`` steps the noise-free policy plays ``eval_episodes`` episodes of Table 2's
validation set. The result is the first evaluation whose success reaches ``threshold``
and the next one holds it: its env steps, the training wall clock up to it (evaluations
excluded), and the wall clock with evaluations. A zenbots recipe trains with
:class:`agents.train.Trainer`; ``sb3_td3`` with Stable-Baselines3's TD3 (its defaults, one
thread), on the same env.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from zenbots.evaluation import evaluate_policy

VALIDATION = 0  # zenbots.table2.EVAL_SETS["validation"]


def _zenbots_learner(recipe: dict, make_env, seed: int):
    """(learn(n) -> seconds, policy, close) for a zenbots recipe."""
    import torch

    from agents.metrics import NullMetrics
    from agents.presets import preset
    from agents.train import TrainConfig, Trainer

    torch.set_num_threads(1)
    cfg = preset(recipe["preset"]).replace(**recipe.get("overrides", {}))
    tmp = tempfile.TemporaryDirectory()
    tr = Trainer(make_env, tmp.name, cfg, TrainConfig(10**9, seed=seed, eval_every=0,
                                                   checkpoint_every=10**9),
                 progress=False)
    tr._build()
    tr.metrics = NullMetrics()
    tr._start_episode()

    def learn(n: int) -> float:
        t = time.perf_counter()
        for _ in range(n):
            tr._one_step()
        return time.perf_counter() - t

    def close() -> None:
        tr.close()
        tmp.cleanup()
    return learn, tr.agent.act, close


def _sb3_learner(make_env, seed: int):
    import torch
    from stable_baselines3 import TD3
    from stable_baselines3.common.noise import NormalActionNoise

    torch.set_num_threads(1)
    env = make_env()
    model = TD3("MlpPolicy", env, learning_starts=5_000, seed=seed, device="cpu",
                action_noise=NormalActionNoise(np.zeros(2), np.full(2, 0.1)), verbose=0)
    first = [True]

    def learn(n: int) -> float:
        t = time.perf_counter()
        model.learn(total_timesteps=n, reset_num_timesteps=first[0])
        first[0] = False
        return time.perf_counter() - t

    def policy(obs):
        return model.predict(obs, deterministic=True)[0]
    return learn, policy, env.close


def measure(world: str, recipe: str, seed: int = 0, eval_every: int = 2500,
            eval_episodes: int = 20, max_steps: int = 100_000, threshold: float = 0.9,
            log=None) -> dict:
    """Train ``recipe`` on ``world`` until success reaches ``threshold`` twice running."""
    from zenbots.recipes import RECIPES
    from zenbots.runs import make_env

    if recipe not in RECIPES:
        raise ValueError(f"--recipe {recipe!r}: expected one of {', '.join(RECIPES)}")
    r = RECIPES[recipe]
    factory = lambda: make_env(world, "single-process", **r["env"])  # noqa: E731
    learn, policy, close = (_sb3_learner(factory, seed) if "sb3" in r
                            else _zenbots_learner(r, factory, seed))
    eval_env = factory()
    curve, train_s, wall0, found = [], 0.0, time.perf_counter(), None
    try:
        steps = 0
        while steps < max_steps:
            train_s += learn(eval_every)
            steps += eval_every
            result = evaluate_policy(policy, eval_env, eval_episodes, VALIDATION)
            point = {"steps": steps, "success_rate": result["success_rate"],
                     "collision_rate": result["collision_rate"], "train_s": train_s,
                     "wall_s": time.perf_counter() - wall0}
            curve.append(point)
            if log:
                log(f"{recipe} {world} seed {seed}: {steps} steps, success "
                    f"{point['success_rate']:.0%}, {train_s:.0f} s training")
            if len(curve) >= 2 and min(curve[-2]["success_rate"], point["success_rate"]) \
                    >= threshold:
                found = curve[-2]
                break
    finally:
        eval_env.close()
        close()
    return {"world": world, "recipe": recipe, "seed": seed, "threshold": threshold,
            "eval_every": eval_every, "eval_episodes": eval_episodes,
            "reached": found is not None,
            "steps": found["steps"] if found else None,
            "train_s": found["train_s"] if found else None,
            "wall_s": found["wall_s"] if found else None, "curve": curve}


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(prog="zenbots time-to-success", description=summary(__doc__))
    p.add_argument("--world", required=True)
    p.add_argument("--recipe", required=True, help="a zenbots table2 recipe, or sb3_td3")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--eval-every", type=int, default=2500)
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--max-steps", type=int, default=100_000)
    p.add_argument("--threshold", type=float, default=0.9)
    p.add_argument("--json", action="store_true")
    p.add_argument("--out", help="append the result as one JSON line to this file")
    a = p.parse_args(argv)
    for name in ("eval_every", "eval_episodes", "max_steps"):
        if getattr(a, name) <= 0:
            p.error(f"--{name.replace('_', '-')} {getattr(a, name)}: expected a positive int")
    if not 0 < a.threshold <= 1:
        p.error(f"--threshold {a.threshold}: expected a success rate in (0, 1]")
    try:
        r = measure(a.world, a.recipe, a.seed, a.eval_every, a.eval_episodes, a.max_steps,
                    a.threshold, log=lambda m: print(m, file=sys.stderr, flush=True))
    except (ValueError, FileNotFoundError) as e:
        print(f"zenbots time-to-success: error: {e}", file=sys.stderr)
        return 2
    if a.out:
        with Path(a.out).open("a") as f:
            f.write(json.dumps(r) + "\n")
    if a.json:
        print(json.dumps(r, indent=2))
    elif r["reached"]:
        print(f"{a.recipe} on {a.world}, seed {a.seed}: success >= {a.threshold:.0%} at "
              f"{r['steps']} steps, {r['train_s']:.1f} s of training ({r['wall_s']:.1f} s "
              "with the evaluations)")
    else:
        print(f"{a.recipe} on {a.world}, seed {a.seed}: not reached in {a.max_steps} steps")
    return 0

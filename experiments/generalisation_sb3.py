"""Stable-Baselines3's TD3 or PPO (its defaults, one thread) on a recipe's env for a wall
clock budget: the outside anchors of docs/results/generalisation.md.

    .venv/bin/python experiments/generalisation_sb3.py --algo TD3 --recipe tuned+map \
        --world map_nav_mixed_tof --curriculum easy,medium,hard --minutes 60 --seed 0 \
        --out DIR

Writes ``DIR/model.zip`` (the last policy) and ``DIR/sb3.json`` (the algorithm, world,
levels, the recipe's env options, steps done, wall clock), which ``bench/generalisation.py
--sb3 DIR`` reads. With ``--eval-every`` it evaluates as ``zenbots train`` does (the same
episodes of the run's own evaluation seeds, deterministic actions, at the level it trains
on), logs each evaluation to ``DIR/metrics.jsonl`` and keeps the best one's policy, by
``zenbots train``'s rule, in ``DIR/best.zip`` (``--checkpoint best``). With
``--curriculum`` the difficulty rises through the levels at ``--promote-at``, as
``agents.curriculum`` does for zenbots' learner; without it, it trains at
``--difficulty`` throughout. TD3 gets the exploration noise of zenbots' ``sb3_td3``
anchor (Gaussian, sigma 0.1) and 5,000 learning starts; PPO its defaults.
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

    from agents.curriculum import Curriculum
    from agents.evaluate import evaluate
    from agents.train import better_evaluation
    from worlds.families import difficulty_value
    from zenbots.cli import curriculum_levels, summary
    from zenbots.recipes import RECIPES
    from zenbots.runs import make_env

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--algo", choices=("TD3", "PPO"), required=True)
    p.add_argument("--recipe", default="tuned+map", choices=sorted(RECIPES))
    p.add_argument("--world", default="map_nav_mixed")
    p.add_argument("--difficulty", default="medium", help="without --curriculum")
    p.add_argument("--curriculum", type=curriculum_levels, metavar="LEVELS",
                   help="a comma list of difficulties, easiest first (needs --eval-every)")
    p.add_argument("--promote-at", type=float, default=0.9)
    p.add_argument("--eval-every", type=int, default=0, help="env steps (0: no evaluations)")
    p.add_argument("--eval-episodes", type=int, default=20)
    p.add_argument("--minutes", type=float, default=60.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True)
    a = p.parse_args(argv)
    if a.minutes <= 0:
        p.error(f"--minutes {a.minutes}: expected > 0")
    if a.eval_every < 0 or a.eval_episodes < 1:
        p.error("--eval-every: expected >= 0; --eval-episodes: expected >= 1")
    if a.curriculum and not a.eval_every:
        p.error("--curriculum rises on the periodic evaluations: set --eval-every")
    try:
        curriculum = Curriculum(tuple(a.curriculum), a.promote_at) if a.curriculum else None
        levels = list(curriculum.levels) if curriculum else [difficulty_value(a.difficulty)]
    except ValueError as e:
        p.error(str(e))
    torch.set_num_threads(1)
    options = {**RECIPES[a.recipe]["env"], "difficulty": levels[0]}
    env = make_env(a.world, "single-process", **options)
    eval_env = make_env(a.world, "single-process", **options) if a.eval_every else None
    model = make_model(a.algo, env, a.seed)
    deadline = time.monotonic() + 60 * a.minutes
    a.out.mkdir(parents=True, exist_ok=True)
    metrics = (a.out / "metrics.jsonl").open("w", encoding="utf-8")
    best: dict | None = None

    class Budget(BaseCallback):
        """Stops at the deadline; every ``--eval-every`` steps evaluates, keeps the best
        policy and moves the curriculum (the train env takes a new level at its next
        reset, so an episode keeps the level it began at)."""

        def _on_step(self) -> bool:
            nonlocal best
            step = self.num_timesteps
            if a.eval_every and step % a.eval_every == 0:
                level = curriculum.level if curriculum else levels[0]
                eval_env.set_wrapper_attr("difficulty", level)
                ev = {**evaluate(lambda o: self.model.predict(o, deterministic=True)[0],
                                 eval_env, a.eval_episodes, a.seed), "level": level}
                metrics.write(json.dumps({"kind": "eval", "step": step, **ev}) + "\n")
                if better_evaluation(ev, best):
                    best = {**ev, "step": step}
                    self.model.save(a.out / "best.zip")
                if curriculum is not None and curriculum.update(ev["success_rate"]):
                    env.set_wrapper_attr("difficulty", curriculum.level)
                    metrics.write(json.dumps({"kind": "curriculum", "step": step,
                                              "level": curriculum.level,
                                              "index": curriculum.index}) + "\n")
                metrics.flush()
                print(json.dumps({"step": step, **ev}), flush=True)
            return time.monotonic() < deadline

    t0 = time.monotonic()
    try:
        model.learn(total_timesteps=10**9, callback=Budget())
    finally:
        env.close()
        if eval_env is not None:
            eval_env.close()
        metrics.close()
    model.save(a.out / "model.zip")
    meta = {"algo": a.algo, "recipe": a.recipe, "world": a.world, "levels": levels,
            "difficulty": levels[-1] if curriculum is None else curriculum.level,
            "env": RECIPES[a.recipe]["env"], "seed": a.seed, "steps": int(model.num_timesteps),
            "wall_s": time.monotonic() - t0, "best": best}
    (a.out / "sb3.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(json.dumps(meta))
    return 0


if __name__ == "__main__":
    sys.exit(main())

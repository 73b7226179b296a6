"""Steps per second of N envs at once, zenbots against Stable-Baselines3's SubprocVecEnv on
the same env, env only and training, on this machine.

    .venv/bin/python bench/vector.py [--ns 1 2 4 8] [--steps 1600]
        [--out docs/results/vector.json]

Env only: random actions on nav_all_random. zenbots runs N two-process envs in its lockstep
vector env (N robot processes, one supervisor process) and N single-process envs in
gymnasium's SyncVectorEnv; SB3's SubprocVecEnv runs N single-process envs, one worker
process each. Training: DDPG with the seed_literal networks (plain MLPs, as SB3's), batch
64, one update per env step: zenbots' VecTrainer on the lockstep two-process envs against
SB3's DDPG on SubprocVecEnv (``gradient_steps=-1``: one update per env step collected).
Each figure is the median of three blocks, the systems interleaved block by block.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

ID, WORLD = "zenbots/EpuckNavigation-v0", "nav_all_random"
KW = {"world": WORLD, "max_episode_steps": 400}


def env_only(vec, steps: int, n: int) -> float:
    rng = np.random.default_rng(0)
    t = time.perf_counter()
    for _ in range(steps // n):
        a = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        vec.step(a)
    return (steps // n) * n / (time.perf_counter() - t)


def zenbots_trainer(n: int, warmup: int):
    import gymnasium as gym

    from agents.metrics import NullMetrics
    from agents.presets import preset
    from agents.train import TrainConfig
    from agents.vec_train import VecTrainer
    from zenbots.vector import env_fns, vec_of

    tmp = tempfile.mkdtemp()
    one = env_fns(ID, 1, scheme="two-process", **KW)[0]
    tr = VecTrainer(lambda: vec_of(one, n), tmp,
                    preset("seed_literal").replace(warmup_steps=warmup),
                    TrainConfig(10**9, eval_every=0, checkpoint_every=10**9, num_envs=n),
                    lambda: gym.make(ID, scheme="single-process", **KW), progress=False)
    tr._build()
    tr.metrics = NullMetrics()
    tr._start_episode()
    while tr.step <= warmup:
        tr._one_step()

    def block(steps: int) -> float:
        s, t = tr.step, time.perf_counter()
        while tr.step - s < steps:
            tr._one_step()
        return (tr.step - s) / (time.perf_counter() - t)
    return block, tr.close


def sb3_trainer(n: int, warmup: int):
    from stable_baselines3 import DDPG
    from stable_baselines3.common.vec_env import SubprocVecEnv
    from torch import nn

    from agents.presets import preset
    from zenbots.vector import env_fns

    c = preset("seed_literal")
    vec = SubprocVecEnv(env_fns(ID, n, scheme="single-process", **KW), start_method="spawn")
    model = DDPG("MlpPolicy", vec, learning_rate=c.actor_lr, buffer_size=c.buffer_size,
                 learning_starts=warmup, batch_size=c.batch_size, tau=c.tau, gamma=c.gamma,
                 train_freq=1, gradient_steps=-1, seed=0, device="cpu", verbose=0,
                 policy_kwargs={"net_arch": {"pi": list(c.actor_hidden),
                                             "qf": [*c.critic_hidden, *c.critic_head]},
                                "activation_fn": nn.LeakyReLU})
    model.learn(total_timesteps=warmup + n)

    def block(steps: int) -> float:
        t = time.perf_counter()
        model.learn(total_timesteps=steps, reset_num_timesteps=False)
        return steps / (time.perf_counter() - t)
    return block, vec.close


def main() -> None:
    import gymnasium as gym
    import torch
    from stable_baselines3.common.vec_env import SubprocVecEnv

    from zenbots.bench import machine
    from zenbots.cli import summary
    from zenbots.vector import env_fns, make_vec

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--ns", type=int, nargs="+", default=[1, 2, 4, 8])
    ap.add_argument("--steps", type=int, default=1600, help="env steps per block")
    ap.add_argument("--train-steps", type=int, default=800)
    ap.add_argument("--out")
    a = ap.parse_args()
    torch.set_num_threads(1)
    out = {"command": "python bench/vector.py " + " ".join(sys.argv[1:]),
           "machine": machine(), "env_only": {}, "training": {}}
    for n in a.ns:
        print(f"N = {n}: env only", file=sys.stderr, flush=True)
        systems = {
            "zenbots_two_process_lockstep": make_vec(ID, n, scheme="two-process", **KW),
            "zenbots_single_process_sync": gym.vector.SyncVectorEnv(
                env_fns(ID, n, scheme="single-process", **KW)),
            "sb3_subproc_single_process": SubprocVecEnv(
                env_fns(ID, n, scheme="single-process", **KW), start_method="spawn"),
        }
        rates = {k: [] for k in systems}
        try:
            for vec in systems.values():
                vec.reset(seed=0) if not isinstance(vec, SubprocVecEnv) else vec.reset()
            for _ in range(3):
                for k, vec in systems.items():
                    rates[k].append(env_only(vec, a.steps, n))
        finally:
            for vec in systems.values():
                vec.close()
        out["env_only"][n] = {k: statistics.median(v) for k, v in rates.items()}
        print(f"  {out['env_only'][n]}", file=sys.stderr, flush=True)
        print(f"N = {n}: training", file=sys.stderr, flush=True)
        blocks, closers = {}, []
        for k, make in (("zenbots_vec_trainer_two_process", zenbots_trainer),
                        ("sb3_ddpg_subproc", sb3_trainer)):
            blocks[k], close = make(n, 300)
            closers.append(close)
        try:
            rates = {k: [] for k in blocks}
            for _ in range(3):
                for k, block in blocks.items():
                    rates[k].append(block(a.train_steps))
        finally:
            for close in closers:
                close()
        out["training"][n] = {k: statistics.median(v) for k, v in rates.items()}
        print(f"  {out['training'][n]}", file=sys.stderr, flush=True)
    out["cores"] = os.cpu_count()
    text = json.dumps(out, indent=2)
    print(text)
    if a.out:
        Path(a.out).write_text(text + "\n")


if __name__ == "__main__":
    main()

"""Where a training run's wall clock goes: env steps, acting, replay sampling, updates,
evaluations, logging and checkpoints, for a recipe on a Table 2 world.

    .venv/bin/python bench/train_breakdown.py [--recipe tuned] [--world nav_random_empty]
        [--steps 10000] [--out docs/results/train_breakdown.json]

Each part is timed by wrapping the call that does it (``time.perf_counter``); the rest of
the loop (noise, bookkeeping) is what remains of the total.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


IN_EVAL = [False]  # an evaluation's own acting is counted as evaluation, not as "act"


def timed(obj, name: str, acc: dict, key: str) -> None:
    fn = getattr(obj, name)

    def wrapper(*a, **kw):
        t = time.perf_counter()
        try:
            return fn(*a, **kw)
        finally:
            if not IN_EVAL[0]:
                acc[key] = acc.get(key, 0.0) + time.perf_counter() - t
    setattr(obj, name, wrapper)


def main() -> int:
    import torch

    import agents.train as train_mod
    from agents.train import TrainConfig, Trainer
    from zenbots.cli import summary
    from zenbots.recipes import RECIPES
    from zenbots.runs import RunSpec

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--recipe", default="tuned")
    ap.add_argument("--world", default="nav_random_empty")
    ap.add_argument("--steps", type=int, default=10_000)
    ap.add_argument("--out")
    args = ap.parse_args()
    torch.set_num_threads(1)
    r = RECIPES[args.recipe]
    spec = RunSpec.resolve(args.world, "single-process", r["preset"], r.get("overrides"),
                           {"total_steps": args.steps}, r["env"], recipe=args.recipe)
    acc: dict[str, float] = {}
    evaluate = train_mod.evaluate

    def timed_eval(*a, **kw):
        t, IN_EVAL[0] = time.perf_counter(), True
        try:
            return evaluate(*a, **kw)
        finally:
            IN_EVAL[0] = False
            acc["evaluation"] = acc.get("evaluation", 0.0) + time.perf_counter() - t
    train_mod.evaluate = timed_eval
    with tempfile.TemporaryDirectory() as d:
        tc = TrainConfig(args.steps, seed=0, eval_every=2_500, eval_episodes=20,
                         checkpoint_every=5_000, log_every=1_000)
        tr = Trainer(spec.make_env, Path(d), spec.ddpg_config(), tc, progress=False)
        build = tr._build

        def instrumented_build():
            build()
            timed(tr.env, "step", acc, "env_step")
            timed(tr.agent, "act", acc, "act")
            timed(tr.agent, "update", acc, "update")
            timed(tr.buffer, "sample", acc, "replay_sample")
            timed(tr, "save", acc, "checkpoint")
        tr._build = instrumented_build
        real_metrics = train_mod.Metrics

        class TimedMetrics(real_metrics):
            def log(self, *a, **kw):
                t = time.perf_counter()
                super().log(*a, **kw)
                acc["logging"] = acc.get("logging", 0.0) + time.perf_counter() - t

            def flush(self, *a, **kw):
                t = time.perf_counter()
                super().flush(*a, **kw)
                acc["logging"] = acc.get("logging", 0.0) + time.perf_counter() - t
        train_mod.Metrics = TimedMetrics
        t0 = time.perf_counter()
        summary = tr.run()
        total = time.perf_counter() - t0
    eval_env_s = acc.get("evaluation", 0.0)
    parts = {k: round(v, 3) for k, v in acc.items()}
    parts["other (noise, buffer add, bookkeeping, startup)"] = round(
        total - sum(acc.values()), 3)
    import os

    out = {"recipe": args.recipe, "world": args.world, "steps": summary["steps"],
           "load_average_1min_at_end": round(os.getloadavg()[0], 2),
           "total_s": round(total, 3), "parts_s": parts,
           "shares": {k: round(v / total, 3) for k, v in parts.items()},
           "note": f"evaluation = {eval_env_s:.1f} s of noise-free episodes (its env steps "
                   "and actions are inside it, not in env_step/act)"}
    text = json.dumps(out, indent=2)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

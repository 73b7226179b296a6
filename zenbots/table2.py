"""The seed's Table 2, reproduced and extended: train, evaluate, tabulate.

    zenbots table2 --recipes seed tuned --worlds nav_all_random --seeds 0 1 \\
        --steps 100000 --out runs/table2 [--results docs/results]

Each (recipe, world, seed) is a run directory ``<out>/<recipe>/<world>/seed<k>`` that
``zenbots eval/render/plot`` understand; an unfinished one is resumed, a finished one is
skipped, so the table can be built one configuration at a time. Training uses the
single-process scheme, which is bit-for-bit the two-process one (tests/test_two_process.py)
at a fifth of the cost. Every policy is then evaluated without noise on 100 episodes whose
seeds training never uses, and the results go to ``<results>/table2.json`` and ``.md``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from zenbots.evaluation import evaluate_policy
from zenbots.recipes import RECIPES
from zenbots.runs import RunSpec, make_env

WORLDS = ("nav_fixed_empty", "nav_random_empty", "nav_fixed_obstacles", "nav_random_obstacles",
          "nav_all_random")
REPORT = {"nav_fixed_empty": "✓", "nav_random_empty": "✓", "nav_fixed_obstacles": "✓",
          "nav_random_obstacles": "✗", "nav_all_random": "✗"}
UNSEEN = ("nav_unseen_more", "nav_unseen_large")  # layouts no training run ever sees
# Evaluation episode sets (agents.evaluate.eval_seed bases; odd seeds, never training's):
# recipes are compared and chosen on "validation", the committed table is on "test".
EVAL_SETS = {"validation": 0, "test": 1}



def train_one(recipe: str, world: str, seed: int, steps: int, run_dir: Path) -> dict:
    """Train (or resume, or skip) one run; returns its wall clock and steps."""
    r = RECIPES[recipe]
    budget = {"total_steps": steps, **r.get("train", {})}
    done = run_dir / "done.json"
    if done.exists():
        d = json.loads(done.read_text())
        if d.get("budget", {"total_steps": d["steps"]}) == budget or d["steps"] >= steps:
            return d
    t0 = time.monotonic()
    prior = json.loads((run_dir / "wall.json").read_text())["wall_s"] if (
        run_dir / "wall.json").exists() else 0.0
    try:
        steps_done, episodes = _train(r, recipe, world, seed, steps, budget, run_dir)
    finally:  # an interrupted run's time counts too when it resumes
        wall = prior + time.monotonic() - t0
        if run_dir.exists():
            (run_dir / "wall.json").write_text(json.dumps({"wall_s": wall}) + "\n")
    out = {"steps": steps_done, "wall_s": wall, "budget": budget}
    if "sb3" not in r:
        out["train_episodes"] = episodes
    done.write_text(json.dumps(out) + "\n")
    return out


def _train(r: dict, recipe: str, world: str, seed: int, steps: int, budget: dict,
           run_dir: Path) -> tuple[int, int | None]:
    """Train one run to its budget (resuming it if it has a checkpoint): (steps, episodes)."""
    if "sb3" in r:
        return _train_sb3(r, world, seed, steps, run_dir), None
    from agents.train import Trainer

    train = {**budget, "seed": seed, "eval_every": 0, "checkpoint_every": 25_000}
    spec = RunSpec.resolve(world, "single-process", r["preset"], r.get("overrides"), train,
                           r["env"], recipe=recipe)
    if (run_dir / "run.json").exists():  # resuming: the run's own record decides
        spec = RunSpec.load(run_dir)
        spec.train.update(budget)
    spec.save(run_dir)
    (run_dir / "recipe.json").write_text(json.dumps(r, indent=2) + "\n")
    trainer = Trainer(spec.make_env, run_dir, spec.ddpg_config(), spec.train_config(),
                      progress=sys.stderr.isatty())
    summary = trainer.run(resume=(run_dir / "checkpoints" / "latest.json").exists())
    if summary["interrupted"]:
        raise KeyboardInterrupt
    return summary["steps"], summary["episodes"]


def _train_sb3(r: dict, world: str, seed: int, steps: int, run_dir: Path) -> int:
    """SB3 TD3 as an outside anchor: its defaults, Gaussian action noise 0.1, 5,000 random
    warm-up steps (as tuned), on the same env."""
    import torch
    from stable_baselines3 import TD3
    from stable_baselines3.common.noise import NormalActionNoise

    torch.set_num_threads(1)  # as our agent: two runs share the 2 cores without contention
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "recipe.json").write_text(json.dumps(r, indent=2) + "\n")
    env = make_env(world, "single-process", **r["env"])
    try:
        model = TD3("MlpPolicy", env, learning_starts=5_000, seed=seed, device="cpu",
                    action_noise=NormalActionNoise(np.zeros(2), np.full(2, 0.1)), verbose=0)
        model.learn(total_timesteps=steps)
        model.save(run_dir / "sb3_td3.zip")
    finally:
        env.close()
    return steps


def policy_of(recipe: str, run_dir: Path, env):
    if "sb3" in RECIPES[recipe]:
        from stable_baselines3 import TD3

        model = TD3.load(run_dir / "sb3_td3.zip", device="cpu")
        return lambda obs: model.predict(obs, deterministic=True)[0]
    from zenbots.runs import load_agent

    return load_agent(run_dir, env)[0].act


def evaluate_nav(policy, env, episodes: int = 100, seed: int = 0) -> dict:
    """Outcome rates, mean steps to the target and path length over the straight line."""
    r = evaluate_policy(policy, env, episodes, seed)
    return {k: r[k] for k in ("episodes", "success_rate", "collision_rate", "timeout_rate",
                              "contact_rate",
                              "mean_steps_to_target", "path_ratio")}


def evaluate_one(recipe: str, world: str, run_dir: Path, eval_world: str | None = None,
                 episodes: int = 100, eval_set: str = "test") -> dict:
    r = RECIPES[recipe]
    if "sb3" in r:
        env = make_env(eval_world or world, "single-process", **r["env"])
    else:  # the run's own record of its task options
        env = RunSpec.load(run_dir).make_env(eval_world or world, "single-process")
    try:
        return evaluate_nav(policy_of(recipe, run_dir, env), env, episodes,
                            seed=EVAL_SETS[eval_set])
    finally:
        env.close()


def is_ablation(recipe: str) -> bool:
    return recipe.startswith(("tuned-", "tuned+", "seed-", "seed+"))


def markdown(rows: list[dict], gen: list[dict]) -> str:
    def pct(v):  # a mean over 2 seeds of 100 episodes is a multiple of 0.5 %: show it
        return "–" if v is None else f"{100 * v:.1f}".removesuffix(".0") + " %"

    def num(v, f="{:.0f}"):
        return "–" if v is None else f.format(v)

    def keyfn(r: dict) -> tuple:
        return (WORLDS.index(r["world"]) if r["world"] in WORLDS else 99,
                list(RECIPES).index(r["recipe"]) if r["recipe"] in RECIPES else 99)

    def lines(rs_all: list[dict]) -> list[str]:
        groups: dict[tuple, list[dict]] = {}
        for r in sorted(rs_all, key=keyfn):
            groups.setdefault((r["world"], r["recipe"]), []).append(r)
        out = []
        for (world, recipe), rs in groups.items():
            def avg(k, rs=rs):
                v = [r[k] for r in rs if r[k] is not None]
                return float(np.mean(v)) if v else None
            succ = " / ".join(pct(r["success_rate"]) for r in rs)
            row = WORLDS.index(world) + 1 if world in WORLDS else "?"
            wall = avg("wall_s")
            out.append(f"| {world} ({row}) | {REPORT.get(world, '')} | {recipe} | {len(rs)} | "
                       f"{pct(avg('success_rate'))} ({succ}) | {pct(avg('collision_rate'))} | "
                       f"{pct(avg('timeout_rate'))} | {num(avg('mean_steps_to_target'))} | "
                       f"{num(avg('path_ratio'), '{:.2f}')} | {num(avg('steps'))} | "
                       f"{num(wall / 60 if wall else None, '{:.0f} min')} |")
        return out

    head = ["| configuration (Table 2 row) | report | recipe | seeds | success | collision | "
            "timeout | steps to target | path / straight | env steps | wall clock |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    ablated = [r for r in rows if is_ablation(r["recipe"])]
    out = head + lines([r for r in rows if not is_ablation(r["recipe"])])
    if ablated:
        worlds = {r["world"] for r in ablated}
        bases = {r["recipe"][:4] for r in ablated}  # "seed" or "tune"
        out += ["", "Ablation: `R-X` is recipe `R` with ingredient X removed (or replaced by "
                "`seed_literal`'s), `R+X` with X added.", ""] + head + lines(
            [r for r in rows if r["world"] in worlds and r["recipe"] in ("seed", "tuned")
             and r["recipe"][:4] in bases] + ablated)
    if gen:
        out += ["", "Generalisation: the same policies on layouts they never saw.", "",
                "| trained on | evaluated on | recipe | seeds | success | collision | timeout |",
                "|---|---|---|---|---|---|---|"]
        g2: dict[tuple, list[dict]] = {}
        for r in gen:
            g2.setdefault((r["world"], r["eval_world"], r["recipe"]), []).append(r)
        for (world, ew, recipe), rs in g2.items():
            m = {k: float(np.mean([r[k] for r in rs])) for k in ("success_rate",
                                                               "collision_rate", "timeout_rate")}
            out.append(f"| {world} | {ew} | {recipe} | {len(rs)} | {pct(m['success_rate'])} | "
                       f"{pct(m['collision_rate'])} | {pct(m['timeout_rate'])} |")
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(prog="zenbots table2", description=summary(__doc__))
    ap.add_argument("--recipes", nargs="+", default=["seed", "tuned"], choices=list(RECIPES))
    ap.add_argument("--worlds", nargs="+", default=list(WORLDS))
    ap.add_argument("--seeds", nargs="+", type=int, default=[0, 1])
    ap.add_argument("--steps", type=int, default=100_000,
                    help="training env steps per run (a recipe with its own budget, as "
                         "seed's 499 episodes, keeps it)")
    ap.add_argument("--episodes", type=int, default=100,
                    help="evaluation episodes per policy (not training episodes)")
    ap.add_argument("--out", default="runs/table2")
    ap.add_argument("--results", default="docs/results")
    ap.add_argument("--eval-set", choices=list(EVAL_SETS), default="test",
                    help="the evaluation episodes: 'validation' to compare recipes, 'test' "
                         "(held out from that choice) for the table (default)")
    ap.add_argument("--generalise", action="store_true",
                    help="also evaluate the rows 4 and 5 policies on unseen layouts")
    ap.add_argument("--merge", nargs="+", metavar="JSON",
                    help="only merge these table2.json files (runs done in parallel) into "
                         "--results, then print the table")
    args = ap.parse_args(argv)
    results = Path(args.results)
    results.mkdir(parents=True, exist_ok=True)
    store = results / "table2.json"
    if args.merge:
        merged: dict = {"rows": [], "generalisation": []}
        for path in args.merge:
            part = json.loads(Path(path).read_text())
            for k in merged:
                merged[k] += part.get(k, [])
        sets = {r.get("eval_set", "validation") for k in merged for r in merged[k]}
        if len(sets) > 1:
            raise SystemExit(f"table2 --merge: the parts were evaluated on different episode "
                             f"sets ({', '.join(sorted(sets))}); re-evaluate them on one")
        store.write_text(json.dumps(merged, indent=2) + "\n")
        (results / "table2.md").write_text(markdown(merged["rows"], merged["generalisation"]))
        print((results / "table2.md").read_text())
        return 0
    data = json.loads(store.read_text()) if store.exists() else {"rows": [], "generalisation": []}
    for recipe in args.recipes:
        for world in args.worlds:
            for seed in args.seeds:
                run_dir = Path(args.out) / recipe / world / f"seed{seed}"
                print(f"table2: {recipe} {world} seed {seed}", file=sys.stderr, flush=True)
                trained = train_one(recipe, world, seed, args.steps, run_dir)
                ev = evaluate_one(recipe, world, run_dir, episodes=args.episodes,
                                  eval_set=args.eval_set)
                row = {"recipe": recipe, "world": world, "seed": seed, **trained, **ev,
                       "eval_set": args.eval_set, "run": str(run_dir)}
                data["rows"] = [r for r in data["rows"] if (r["recipe"], r["world"], r["seed"])
                                != (recipe, world, seed)] + [row]
                if args.generalise and world in ("nav_random_obstacles", "nav_all_random"):
                    for ew in UNSEEN:
                        g = evaluate_one(recipe, world, run_dir, ew, args.episodes,
                                         args.eval_set)
                        data["generalisation"] = [
                            r for r in data["generalisation"]
                            if (r["recipe"], r["world"], r["seed"], r["eval_world"])
                            != (recipe, world, seed, ew)] + [
                            {"recipe": recipe, "world": world, "seed": seed, "eval_world": ew,
                             **g, "eval_set": args.eval_set}]
                store.write_text(json.dumps(data, indent=2) + "\n")
                (results / "table2.md").write_text(markdown(data["rows"],
                                                            data["generalisation"]))
                print(f"table2: {recipe} {world} seed {seed}: success "
                      f"{ev['success_rate']:.0%}, collision {ev['collision_rate']:.0%}",
                      file=sys.stderr, flush=True)
    print((results / "table2.md").read_text())
    return 0

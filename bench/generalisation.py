"""The generalisation benchmark (zenbots/generalisation.py): a trained run's policy, or a
planner with the true map, over the fixed suite of held-out layouts.

    .venv/bin/python bench/generalisation.py --run RUN_DIR [--episodes 100] [--out F.jsonl]
    .venv/bin/python bench/generalisation.py --planner astar [--episodes 100] [--out F.jsonl]
        [--cases "maze hard,nav_detour_wall"]

Prints one JSON row per case (success, collision and timeout rates, the path ratio of the
successes against A*'s shortest path) and, with ``--out``, writes them. Every policy
plays the same episodes: a re-run gives the same numbers.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def run(run_dir: Path | None, planner: str | None, episodes: int,
        names: list[str] | None = None, max_episode_steps: int = 1000) -> list[dict]:
    from zenbots.generalisation import cases, evaluate_case
    from zenbots.runs import RunSpec, load_agent, make_env

    suite = cases()
    if names:
        known = {c["case"] for c in suite}
        unknown = [n for n in names if n not in known]
        if unknown:
            raise ValueError(f"--cases {', '.join(unknown)}: not in the suite; its cases: "
                             f"{', '.join(sorted(known))}")
        suite = [c for c in suite if c["case"] in names]
    spec = RunSpec.load(run_dir) if run_dir else None

    def env_for(world: str, difficulty):
        extra = {"difficulty": difficulty} if difficulty else {}
        if spec is not None:  # the run's task options, its effects replaced by none
            from worlds.effects import Effects

            return spec.make_env(world, "single-process", max_episode_steps=max_episode_steps,
                                 effects=Effects(), **extra)
        return make_env(world, "single-process", max_episode_steps=max_episode_steps, **extra)

    def policy_for(env):
        if spec is not None:
            agent, _, _ = load_agent(run_dir, env)
            return agent.act
        from planners import planner as planner_fn
        from planners.follower import PlannedPolicy

        return PlannedPolicy(env, planner_fn(planner))

    rows = []
    for case in suite:
        row = evaluate_case(case, env_for, policy_for, episodes)
        row["policy"] = str(run_dir.name) if run_dir else f"planner {planner}"
        print(json.dumps(row), flush=True)
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    who = p.add_mutually_exclusive_group(required=True)
    who.add_argument("--run", type=Path, help="a trained run directory")
    who.add_argument("--planner", help="a planner with the true map (astar: the ceiling)")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--cases", help="a comma list of case names (default: the whole suite)")
    p.add_argument("--out", type=Path)
    args = p.parse_args(argv)
    names = [c.strip() for c in args.cases.split(",")] if args.cases else None
    rows = run(args.run, args.planner, args.episodes, names)
    if args.out:
        args.out.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())

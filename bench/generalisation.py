"""The generalisation benchmark (zenbots/generalisation.py): a trained run's policy, or a
planner with the true map, over the fixed suite of held-out layouts.

    .venv/bin/python bench/generalisation.py --run RUN_DIR [--episodes 100] [--out F.jsonl]
        [--checkpoint best] [--gifs DIR] [--max-episode-steps 1000]
    .venv/bin/python bench/generalisation.py --planner astar [--episodes 100] [--out F.jsonl]
        [--cases "maze hard,nav_detour_wall"]
    .venv/bin/python bench/generalisation.py --sb3 DIR  # experiments/generalisation_sb3.py's
    .venv/bin/python bench/generalisation.py --run RUN_DIR --prior-alone  # its prior, no policy
    .venv/bin/python bench/generalisation.py --run RUN_DIR --shield cruise+ir+tof+sweep

Prints one JSON row per case (success, collision and timeout rates, the path ratio of the
successes against A*'s shortest path, the failures by mode) and, with ``--out``, writes
them with each episode's outcome. A run's policy meets each case's room with its own
robot stack (its controller and task: :func:`zenbots.generalisation.on_case`). Every
policy plays the same episodes: a re-run gives the same numbers. ``--gifs DIR`` then
renders the hardest layout solved (by A*'s path over the straight line) and the first
failure of each mode. ``--prior-alone`` plays a run whose policy is a residual
(``prior`` in its task options, :mod:`supervisor_env.residual`) with a zero residual: the
hand-written controller alone, in the run's own robot stack. ``--shield NAME`` plays the
run's policy behind another of :data:`supervisor_env.shield.SHIELDS` than it trained
behind; the rows' policy name says which.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

MAX_EPISODE_STEPS = 1000


def run(run_dir: Path | None, planner: str | None, episodes: int,
        names: list[str] | None = None, checkpoint: str | None = None,
        max_episode_steps: int = MAX_EPISODE_STEPS, sb3: Path | None = None,
        on_row=None, prior_alone: bool = False, shield: str | None = None) -> list[dict]:
    """Each case's row, in the suite's order; ``on_row(row)`` as each is done."""
    from zenbots.generalisation import cases, evaluate_case

    suite = cases()
    if names:
        known = {c["case"] for c in suite}
        unknown = [n for n in names if n not in known]
        if unknown:
            raise ValueError(f"--cases {', '.join(unknown)}: not in the suite; its cases: "
                             f"{', '.join(sorted(known))}")
        suite = [c for c in suite if c["case"] in names]
    env_for, policy_for = _makers(run_dir, planner, checkpoint, max_episode_steps, sb3,
                                  prior_alone, shield)
    rows = []
    for case in suite:
        row = evaluate_case(case, env_for, policy_for, episodes)
        row["policy"] = policy_name(run_dir, planner, checkpoint, sb3, prior_alone, shield)
        if shield is not None:
            row["shield"] = shield
        if max_episode_steps != MAX_EPISODE_STEPS:  # not the suite's: the row says so
            row["max_episode_steps"] = max_episode_steps
        print(json.dumps({k: v for k, v in row.items() if k != "episode_rows"}), flush=True)
        rows.append(row)
        if on_row is not None:
            on_row(row)
    return rows


def policy_name(run_dir: Path | None, planner: str | None, checkpoint: str | None,
                sb3: Path | None = None, prior_alone: bool = False,
                shield: str | None = None) -> str:
    if shield is not None:
        return f"{policy_name(run_dir, planner, checkpoint)} behind {shield}"
    if prior_alone:
        return f"{run_dir.name} (prior alone)"
    if sb3 is not None:
        return f"sb3 {sb3.name}" + (f" ({checkpoint})" if checkpoint else "")
    if run_dir is None:
        return f"planner {planner}"
    return run_dir.name + (f" ({checkpoint})" if checkpoint else "")


def _makers(run_dir: Path | None, planner: str | None, checkpoint: str | None,
            max_episode_steps: int, sb3: Path | None = None, prior_alone: bool = False,
            shield: str | None = None):
    from zenbots.runs import RunSpec, load_agent, make_env

    spec = RunSpec.load(run_dir) if run_dir else None
    if prior_alone and (spec is None or not spec.env.get("prior")):
        raise ValueError(f"--prior-alone: run {run_dir} has no prior in its task options "
                         "(a recipe with 'prior', such as tuned+map+stall+follow)")
    meta = json.loads((sb3 / "sb3.json").read_text()) if sb3 else None
    from worlds.loader import load_world

    # the world whose robot stack meets every case: loaded once
    own = load_world(spec.world) if spec else load_world(meta["world"]) if meta else None

    def env_for(world: str, difficulty, render_mode: str | None = None):
        extra = {"difficulty": difficulty} if difficulty else {}
        if shield is not None:
            extra["shield"] = shield
        if render_mode:
            extra["render_mode"] = render_mode
        if spec is not None:  # the case's room, the run's robot stack and task options
            from worlds.effects import Effects
            from zenbots.generalisation import on_case

            room = on_case(load_world(world), own)
            return spec.make_env(room, "single-process", max_episode_steps=max_episode_steps,
                                 effects=Effects(), **extra)
        if meta is not None:
            from zenbots.generalisation import on_case

            room = on_case(load_world(world), own)
            return make_env(room, "single-process", max_episode_steps=max_episode_steps,
                            **meta["env"], **extra)
        return make_env(world, "single-process", max_episode_steps=max_episode_steps, **extra)

    def policy_for(env):
        if meta is not None:
            from stable_baselines3 import PPO, TD3

            name = "best.zip" if checkpoint == "best" else "model.zip"
            model = {"TD3": TD3, "PPO": PPO}[meta["algo"]].load(sb3 / name, device="cpu")
            return lambda obs: model.predict(obs, deterministic=True)[0]
        if prior_alone:
            import numpy as np

            zero = np.zeros(env.action_space.shape, np.float32)
            return lambda obs: zero
        if spec is not None:
            agent, _, _ = load_agent(run_dir, env, checkpoint)
            return agent.act
        from planners import planner as planner_fn
        from planners.follower import PlannedPolicy

        return PlannedPolicy(env, planner_fn(planner))

    return env_for, policy_for


def gifs(rows: list[dict], out_dir: Path, run_dir: Path | None, planner: str | None,
         checkpoint: str | None, sb3: Path | None = None,
         prior_alone: bool = False, shield: str | None = None) -> list[dict]:
    """GIFs of the hardest layout solved and of the first failure of each mode."""
    from zenbots.generalisation import SEED
    from zenbots.media import render_episode

    picks: dict[str, tuple[dict, dict]] = {}
    solved = [(e["astar_ratio"] or 0.0, r, e) for r in rows for e in r["episode_rows"]
              if e["outcome"] == "success"]
    if solved:
        _, r, e = max(solved, key=lambda t: t[0])
        picks["hardest_solved"] = (r, e)
    for r in rows:
        for e in r["episode_rows"]:
            if e["mode"] and e["mode"] not in picks:
                picks[e["mode"]] = (r, e)
    env_for, policy_for = _makers(run_dir, planner, checkpoint, MAX_EPISODE_STEPS, sb3,
                                  prior_alone, shield)
    made = []
    for label, (r, e) in picks.items():
        env = env_for(r["world"], r["difficulty"], render_mode="rgb_array")
        try:
            name = f"{label}_{r['case'].split(' (')[0].replace(' ', '_')}.gif"
            out = render_episode(policy_for(env), env, out_dir / name, SEED, every=4,
                                 episode=e["episode"])
        finally:
            env.close()
        made.append({"gif": name, "case": r["case"], "episode": e["episode"],
                     "astar_ratio": e["astar_ratio"], "mode": e["mode"], **out})
        print(json.dumps(made[-1]), flush=True)
    return made


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    who = p.add_mutually_exclusive_group(required=True)
    who.add_argument("--run", type=Path, help="a trained run directory")
    who.add_argument("--planner", help="a planner with the true map (astar: the ceiling)")
    who.add_argument("--sb3", type=Path, metavar="DIR",
                     help="an SB3 model from experiments/generalisation_sb3.py")
    p.add_argument("--prior-alone", action="store_true", help="with --run: its prior (the "
                   "hand-written controller its policy is a residual on) with no policy")
    p.add_argument("--checkpoint", help="with --run: best, latest (default) or a file; "
                   "with --sb3: best (best.zip) or the last policy (default)")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--cases", help="a comma list of case names (default: the whole suite)")
    p.add_argument("--max-episode-steps", type=int, default=MAX_EPISODE_STEPS,
                   help=f"each episode's step limit (default: the suite's "
                        f"{MAX_EPISODE_STEPS}; another is a diagnostic, not the suite)")
    p.add_argument("--shield", help="with --run: play its policy behind this shield in place "
                   "of its own (supervisor_env.shield.SHIELDS)")
    p.add_argument("--out", type=Path)
    p.add_argument("--gifs", type=Path, metavar="DIR", help="then render the hardest solved "
                   "and the first failure of each mode into DIR")
    args = p.parse_args(argv)
    if args.sb3 and args.checkpoint not in (None, "best"):
        p.error(f"--checkpoint {args.checkpoint}: with --sb3, expected best or none")
    if args.prior_alone and (args.run is None or args.checkpoint):
        p.error("--prior-alone: expected with --run and without --checkpoint")
    if args.shield is not None:
        from supervisor_env.shield import SHIELDS

        if args.run is None or args.prior_alone:
            p.error("--shield: expected with --run and without --prior-alone")
        if args.shield not in SHIELDS:
            p.error(f"--shield {args.shield}: expected one of {', '.join(SHIELDS)}")
    if args.episodes < 1:
        p.error(f"--episodes {args.episodes}: expected at least 1")
    if args.max_episode_steps < 1:
        p.error(f"--max-episode-steps {args.max_episode_steps}: expected at least 1")
    names = [c.strip() for c in args.cases.split(",")] if args.cases else None
    on_row = None
    if args.out:  # each case's row as it is done: a failure later keeps the cases before it
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text("")

        def on_row(row: dict) -> None:
            with args.out.open("a") as f:
                f.write(json.dumps(row) + "\n")
    rows = run(args.run, args.planner, args.episodes, names, args.checkpoint,
               max_episode_steps=args.max_episode_steps, sb3=args.sb3, on_row=on_row,
               prior_alone=args.prior_alone, shield=args.shield)
    if args.gifs:
        gifs(rows, args.gifs, args.run, args.planner, args.checkpoint, args.sb3,
             args.prior_alone, args.shield)
    return 0


if __name__ == "__main__":
    sys.exit(main())

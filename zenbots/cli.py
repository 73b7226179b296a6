"""The ``zenbots`` command line."""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import signal
import sys
import traceback
from pathlib import Path

from transport.auth import read_credentials
from transport.errors import TransportError
from worlds import WorldError, bundled_worlds, load_world
from zenbots.hosts import add_host_flags, host_options, serves_hosts


def _cmd_worlds(args: argparse.Namespace) -> int:
    if args.action == "generate":
        return _generate_world(args)
    rows = []
    for path in bundled_worlds():
        w = load_world(path)
        rows.append({"name": w.name, "description": w.description, "path": str(path)})
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        width = max(len(r["name"]) for r in rows)
        for r in rows:
            print(f"{r['name']:<{width}}  {r['description']}")
    return 0


def _generate_world(args: argparse.Namespace) -> int:
    """``zenbots worlds generate FAMILY``: one generated layout as a world file."""
    import numpy as np

    from worlds.families import FAMILIES, family_world, generate, metrics, world_toml

    if not args.family or not args.out:
        raise ValueError("zenbots worlds generate: expected FAMILY and --out W.toml, e.g. "
                         "zenbots worlds generate clutter --seed 3 --out clutter3.toml")
    if args.family not in FAMILIES:
        raise ValueError(f"zenbots worlds generate {args.family}: unknown family; expected "
                         f"one of {', '.join(FAMILIES)}")
    if not args.out.endswith(".toml"):
        raise ValueError(f"--out {args.out}: expected a .toml world file")
    world = family_world(args.family, args.difficulty)
    d = world.randomization.family.difficulty
    layout = generate(args.family, d, np.random.default_rng(args.seed), world)
    m = metrics(layout, world)
    source = (f"zenbots worlds generate {args.family} --seed {args.seed} --difficulty {d:g}: "
              f"path {m['path_ratio']:.2f}x the straight line, {m['blocking']:.0f} "
              "obstacle(s) on it")
    Path(args.out).write_text(world_toml(world, layout, source), encoding="utf-8")
    load_world(args.out)  # what was written loads back (feasibility checked)
    print(f"{args.out}: {source}")
    return 0


def _cmd_sim(args: argparse.Namespace) -> int:
    from zenbots.demo import run_demo

    s = run_demo(load_world(args.world), args.steps, args.seed, gui=args.gui)
    if args.json:
        print(json.dumps(s, indent=2))
        return 0
    x, y, yaw = s["robot_start"]
    print(f"world {s['world']} (seed {s['seed']}): e-puck starts at ({x:+.3f}, {y:+.3f}) "
          f"facing {yaw * 57.29578:+.0f} deg, target at ({s['target'][0]:+.3f}, "
          f"{s['target'][1]:+.3f}), obstacles: {', '.join(s['obstacles']) or 'none'}")
    outcome = (f"reached the target at step {s['reached_at_step']}" if s["reached_at_step"]
               else f"stopped {s['final_distance']:.3f} m from the target")
    print(f"{s['steps']} control steps = {s['sim_time_s']:.2f} s simulated in "
          f"{s['wall_time_s']:.2f} s wall ({s['steps'] / max(s['wall_time_s'], 1e-9):.0f} steps/s)")
    print(f"Braitenberg controller {outcome}; steps in collision: {s['collision_steps']}")
    return 0


def _cmd_robot(args: argparse.Namespace) -> int:
    from robot_controller.launch import run_controller
    from transport import TransportConfig

    world = load_world(args.world)
    spec = world.robot(args.robot) if args.robot else world.robots[0]
    ref = args.controller or spec.controller
    if ref is None:
        raise ValueError(f"world {world.name!r}: robot {spec.def_name!r} names no controller; "
                         "pass --controller module:Class")
    login = read_credentials(args.credentials) if args.credentials else {}
    connect = tuple(e for e in (args.connect or "").split(",") if e) or tuple(
        login.get("connect", ()))
    run_id = args.run_id or login.get("run_id")
    if not run_id or not (connect or args.config):
        raise ValueError("zenbots robot: give --credentials FILE (the supervisor prints it "
                         "when it waits for this robot), or --run-id with --connect or "
                         "--config")
    cfg = TransportConfig(run_id, connect=connect, config_file=args.config,
                          timeout_s=args.timeout, user=login.get("user"),
                          password=login.get("password"))
    print(f"zenbots robot: {spec.def_name} ({ref}) joining run {run_id!r} at "
          f"{', '.join(connect) or args.config}", file=sys.stderr, flush=True)
    run_controller(ref, spec.def_name, cfg)
    print(f"zenbots robot: {spec.def_name}: the simulation ended", file=sys.stderr)
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    """zenbots' own options may also follow the world (``zenbots run W --timeout 3``):
    before a ``--`` they are zenbots'; the rest, and all after ``--``, are the program's."""
    from zenbots.run import run_world

    cut = args.args.index("--") if "--" in args.args else len(args.args)
    own = argparse.ArgumentParser(prog="zenbots run", add_help=False)
    own.add_argument("--timeout", type=_positive_float, default=args.timeout)
    own.add_argument("--listen", default=args.listen)
    own.add_argument("--config", default=args.config)
    ns, passed = own.parse_known_args(args.args[:cut])
    return run_world(args.world, passed + args.args[cut + 1:], ns.timeout,
                     listen=ns.listen, config=ns.config)


def _task_options(args: argparse.Namespace, recipe: dict, world) -> dict:
    """The env options of a new run: the recipe's task options that the world's task takes
    (the others are named and left out: a recipe's learner suits any task), then the
    flags, which the task must take; the task checks them before anything is written."""
    from supervisor_env.registration import ENV_KEYS, MAKE_KEYS
    from zenbots.runs import task_parameters

    env = dict(recipe.get("env", {}))
    cls, name, takes = (None, "its env class", None) if world.task is None else \
        task_parameters(world)  # deepbots-style classes: the options go as they are
    if takes is not None:
        left = sorted(k for k in env if k not in takes)
        if left:
            print(f"zenbots train: --recipe {args.recipe}: task {name} takes none of the "
                  f"recipe's task options {', '.join(left)}; they are left out (its learner "
                  "settings apply)", file=sys.stderr)
            env = {k: v for k, v in env.items() if k in takes}
    if args.max_episode_steps:
        env["max_episode_steps"] = args.max_episode_steps
    if args.reward:
        if takes is not None and "reward" not in takes:
            own = ", ".join(sorted(takes - ENV_KEYS - MAKE_KEYS)) \
                or "none"
            raise ValueError(f"--reward {args.reward}: task {name} takes no 'reward' option "
                             f"(its options: {own}); drop --reward and set the task's own "
                             "options in its code or world")
        env["reward"] = args.reward
    if cls is not None and takes is not None:
        cls(**{k: v for k, v in env.items()
               if k not in ENV_KEYS and k not in MAKE_KEYS})
    return env


def _recipe(name: str, preset_flag: str | None) -> dict:
    """A zenbots table2 recipe of DDPG (not an SB3 anchor)."""
    from zenbots.recipes import RECIPES

    if preset_flag is not None:
        raise ValueError(f"--recipe {name} sets the preset; drop --preset {preset_flag}")
    usable = [k for k, v in RECIPES.items() if "sb3" not in v]
    r = RECIPES.get(name)
    if r is None or "sb3" in r:
        raise ValueError(f"--recipe {name!r}: expected one of {', '.join(usable)}")
    return r


# train's flags: the TrainConfig field each sets (None: not given; its default is TrainConfig's)
TRAIN_FLAGS = {"steps": "total_steps", "episodes": "total_episodes", "seed": "seed",
               "eval_every": "eval_every", "eval_episodes": "eval_episodes",
               "checkpoint_every": "checkpoint_every", "log_every": "log_every",
               "envs": "num_envs", "utd": "utd", "curriculum": "curriculum",
               "promote_at": "promote_at"}
FIXED_ON_RESUME = ("world", "scheme", "preset", "recipe", "seed", "out", "eval_every",
                   "eval_episodes", "checkpoint_every", "log_every", "max_episode_steps",
                   "reward", "warmup", "envs", "utd", "curriculum", "promote_at")


def curriculum_levels(text: str) -> list[float]:
    """--curriculum's comma list of difficulties (numbers in [0, 1] or easy/medium/hard)."""
    from worlds.families import difficulty_value

    try:
        return [difficulty_value(v.strip()) for v in text.split(",") if v.strip()]
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def summary(doc: str) -> str:
    """A module docstring's first paragraph as one line: the description of a command's
    ``--help`` (its first line alone may stop mid-sentence)."""
    return " ".join(doc.split("\n\n")[0].split())


@contextlib.contextmanager
def _term_as_interrupt():
    """Within the block, SIGTERM raises KeyboardInterrupt in the main thread, so a command
    stopped by ``kill`` (or by a scheduler) ends as on Ctrl-C: a training run saves its
    checkpoint. A background job started by a non-interactive shell ignores SIGINT."""
    def interrupt(signum, frame):
        raise KeyboardInterrupt
    try:
        old = signal.signal(signal.SIGTERM, interrupt)
    except ValueError:  # not the main thread: leave SIGTERM alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def _cmd_train(args: argparse.Namespace) -> int:
    from agents.train import Trainer
    from zenbots.runs import RunSpec

    if args.resume:
        run_dir = Path(args.resume)
        spec = RunSpec.load(run_dir)
        if args.world is not None and args.world == spec.world:
            args.world = None  # naming the run's own world again confirms it (check_trust)
            confirmed = spec.world
        else:
            confirmed = None
        for flag in FIXED_ON_RESUME:
            if getattr(args, flag) is not None:
                raise ValueError(f"--resume {run_dir}: --{flag.replace('_', '-')} is fixed by "
                                 f"the run ({run_dir / 'run.json'}); only --steps and --episodes "
                                 "may change")
        spec.check_trust(run_dir, confirmed, args.trust_run)
        if args.steps is not None:
            spec.train["total_steps"] = args.steps
        if args.episodes is not None:
            spec.train["total_episodes"] = args.episodes
    else:
        if args.world is None or args.out is None:
            raise ValueError("--world and --out are required (or --resume DIR)")
        run_dir = Path(args.out)
        if args.checkpoint is not None:
            raise ValueError("--checkpoint picks where --resume continues from; it needs "
                             "--resume DIR")
        if run_dir.exists() and not run_dir.is_dir():
            raise ValueError(f"--out {run_dir} is a file, not a directory")
        if any((run_dir / "checkpoints").glob("step_*.pt")):
            raise ValueError(f"--out {run_dir} already holds a run; continue it with "
                             f"--resume {run_dir}, or choose another --out")
        r = _recipe(args.recipe, args.preset) if args.recipe else {}
        world = load_world(args.world)  # a bad world fails before anything is written
        if args.curriculum is not None and world.randomization.family is None:
            raise ValueError(f"--curriculum: world {args.world!r} generates no layouts; use a "
                             "family world (--world family:clutter, or [randomize.family])")
        env = _task_options(args, r, world)
        overrides = dict(r.get("overrides", {}))
        if args.warmup is not None:
            overrides["warmup_steps"] = args.warmup
        train = {**r.get("train", {}), **{f: getattr(args, flag) for flag, f in
                                          TRAIN_FLAGS.items() if getattr(args, flag) is not None}}
        spec = RunSpec.resolve(args.world, args.scheme or "two-process",
                               r.get("preset", args.preset or "seed"), overrides, train, env,
                               recipe=args.recipe)
    tc = spec.train_config()  # every setting checked before anything is written
    hosts = host_options(args, spec.scheme)
    if args.resume:
        world = load_world(spec.world)  # once check_trust has accepted it
    remote = spec.scheme == "two-process" and serves_hosts(args, world)
    if remote and tc.num_envs > 1:
        raise ValueError(f"--envs {tc.num_envs}: a run that serves robots on other hosts "
                         "trains one env; drop --envs")

    def env_fn():
        return spec.make_env(**(hosts() if hosts else {}))

    # The robot on the other host is the training robot's: the periodic evaluations run
    # the same task in one process (the schemes' trajectories are equal).
    eval_fn = (lambda: spec.make_env(scheme="single-process")) if remote else None
    if args.ray and tc.num_envs < args.ray:
        raise ValueError(f"--ray {args.ray}: more workers than envs ({tc.num_envs}); set "
                         "--envs to at least the workers")
    if tc.num_envs > 1:
        from agents.vec_train import VecTrainer
        from zenbots.vector import vec_of

        def vec_fn():
            if args.ray:
                from zenbots.ray_envs import RayVecEnv

                return RayVecEnv(spec.make_env, tc.num_envs, args.ray)
            return vec_of(spec.make_env, tc.num_envs)

        trainer = VecTrainer(vec_fn, run_dir, spec.ddpg_config(), tc, spec.make_env,
                             progress=not args.quiet)
    else:
        trainer = Trainer(env_fn, run_dir, spec.ddpg_config(), tc, eval_fn,
                          progress=not args.quiet)
    budget = f"{tc.total_steps} steps" + (f" or {tc.total_episodes} episodes"
                                          if tc.total_episodes else "")
    if tc.num_envs > 1:
        budget += f", {tc.num_envs} envs, {trainer.utd:g} updates per env step"
    print(f"zenbots train: {spec.world} ({spec.scheme}), {spec.recipe or spec.preset}, seed "
          f"{tc.seed}, {budget} -> {run_dir}", file=sys.stderr)
    summary = trainer.run(resume=bool(args.resume), checkpoint=args.checkpoint,
                          on_ready=lambda: spec.save(run_dir))
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    state = "interrupted, checkpoint saved" if summary["interrupted"] else "done"
    print(f"zenbots train: {state} at step {summary['steps']} ({summary['episodes']} "
          f"episodes, {summary['wall_s']:.0f} s); resume with: zenbots train --resume "
          f"{run_dir}", file=sys.stderr)
    best = summary.get("best_eval")
    if best:
        print(f"zenbots train: best evaluation {best['success_rate']:.0%} success, "
              f"{best['collision_rate']:.0%} collision at step {best['step']}; evaluate it "
              f"with: zenbots eval --run {run_dir} --checkpoint best", file=sys.stderr)
    return 130 if summary["interrupted"] else 0


def _cmd_eval(args: argparse.Namespace) -> int:
    from zenbots.evaluation import evaluate_policy
    from zenbots.runs import RunSpec, load_agent

    spec = RunSpec.load(Path(args.run))
    spec.check_trust(Path(args.run), args.world, args.trust_run)
    extra = {"max_episode_steps": args.max_episode_steps} if args.max_episode_steps else {}
    if args.perturb is not None:
        return _eval_perturbed(args, spec, extra)
    hosts = host_options(args, args.scheme or spec.scheme)
    env = spec.make_env(args.world, args.scheme, **extra, **(hosts() if hosts else {}))
    try:
        agent, path, step = load_agent(Path(args.run), env, args.checkpoint)
        result = evaluate_policy(agent.act, env, args.episodes, args.seed)
    finally:
        env.close()
    result.update(world=args.world or spec.world, checkpoint=str(path), trained_steps=step)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"{result['world']}: {args.episodes} episodes, policy of step {step}: success "
              f"{result['success_rate']:.0%}, collision {result['collision_rate']:.0%}, "
              f"timeout {result['timeout_rate']:.0%}, mean return {result['mean_return']:.1f}, "
              f"mean length {result['mean_episode_steps']:.0f} steps")
    return 0


def _eval_perturbed(args: argparse.Namespace, spec, extra: dict) -> int:
    """``eval --perturb``: the robustness grid of one policy (zenbots/robustness.py)."""
    from worlds.loader import load_world
    from zenbots import robustness
    from zenbots.runs import load_agent

    grid = robustness.cells([f for f in args.perturb.split(",") if f] or None)
    if args.out and not args.out.endswith(".json"):
        raise ValueError(f"--out {args.out}: expected a .json file (the table and the plot "
                         "are written beside it)")
    world = args.world or spec.world
    step_ms = load_world(world).simulation.basic_time_step_ms
    loaded: dict = {}

    def policy_for(env):
        if "agent" not in loaded:
            loaded["agent"], loaded["path"], loaded["step"] = load_agent(
                Path(args.run), env, args.checkpoint)
        return loaded["agent"].act

    rows = robustness.evaluate_grid(
        lambda fx: spec.make_env(args.world, args.scheme or "single-process", effects=fx,
                                 **extra),
        policy_for, args.episodes, args.seed, grid, step_ms,
        log=lambda m: print(f"zenbots eval --perturb: {m}", file=sys.stderr, flush=True))
    title = (f"{Path(args.run).name}: {spec.recipe or spec.preset} on {world}, policy of step "
             f"{loaded['step']}, {args.episodes} episodes per cell, seed {args.seed}")
    if args.out:
        robustness.write(rows, Path(args.out), title)
    print(json.dumps(rows, indent=2) if args.json else robustness.table(rows, title))
    return 0


def _cmd_render(args: argparse.Namespace) -> int:
    from zenbots.media import render_episode
    from zenbots.runs import RunSpec, load_agent

    if args.run is None:
        return _render_world(args)
    spec = RunSpec.load(Path(args.run))
    spec.check_trust(Path(args.run), args.world, args.trust_run)
    env = spec.make_env(args.world, "single-process", render_mode="rgb_array")
    try:
        agent, _, step = load_agent(Path(args.run), env, args.checkpoint)
        out = render_episode(agent.act, env, Path(args.out), args.seed)
    finally:
        env.close()
    outcome = ("reached the target" if out["success"] else "collided" if out["collision"]
               else "timed out")
    print(f"{args.out}: {out['frames']} frames; the policy of step {step} {outcome} after "
          f"{out['steps']} steps")
    return 0


def _render_world(args: argparse.Namespace) -> int:
    """``zenbots render --world W --out F.png``: the layout of W's reset at --seed."""
    from PIL import Image

    from worlds import Simulator

    if not args.world or not args.out.endswith(".png"):
        raise ValueError("zenbots render: without --run, give --world W and a .png --out "
                         "(the world's layout, top view)")
    with Simulator(load_world(args.world)) as sim:
        layout = sim.reset(seed=args.seed)
        Image.fromarray(sim.render(480, 480)).save(args.out)
    print(f"{args.out}: {args.world}, seed {args.seed}: {len(layout.obstacles)} obstacles")
    return 0


def _cmd_plot(args: argparse.Namespace) -> int:
    from agents.metrics import read_metrics
    from zenbots.media import plot_metrics
    from zenbots.runs import RunSpec

    spec = RunSpec.load(Path(args.run))
    rows = read_metrics(Path(args.run))
    plot_metrics(rows, Path(args.out), f"{spec.world} ({spec.scheme}), "
                 f"{spec.recipe or spec.preset}, seed {spec.train['seed']}")
    print(f"{args.out}: {sum(r['kind'] == 'episode' for r in rows)} episodes plotted")
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from zenbots.bench import format_table, run

    result = run(quick=args.quick, log=lambda m: print(f"zenbots bench: {m}", file=sys.stderr))
    text = json.dumps(result, indent=2)
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(text + "\n")
    print(text if args.json else format_table(result))
    return 0


def _positive_float(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}") from None
    if not v > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {v}")
    return v


def _positive_int(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {text!r}") from None
    if v <= 0:
        raise argparse.ArgumentTypeError(f"expected a positive integer, got {v}")
    return v


def _utd(text: str) -> float:
    """Updates per env step, in (0, 64]."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of updates per env step, got "
                                         f"{text!r}") from None
    if not 0 < v <= 64:
        raise argparse.ArgumentTypeError(f"expected updates per env step in (0, 64], got {v}")
    return v


def _count(text: str) -> int:
    """An int >= 0."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}") from None
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {v}")
    return v


TRUST_HELP = ("accept a run directory whose run.json names code (a world file outside the "
              "bundled set, controllers): only for runs you wrote")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="zenbots", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    w = sub.add_parser("worlds", help="list the bundled worlds, or generate one "
                       "(zenbots worlds generate FAMILY --seed S --out W.toml)")
    w.add_argument("action", nargs="?", choices=("list", "generate"), default="list")
    w.add_argument("family", nargs="?", help="with generate: clutter, corridor, wall_gap, "
                   "utrap, maze or mixed")
    w.add_argument("--seed", type=int, default=0, help="with generate: the layout's seed")
    w.add_argument("--difficulty", default="medium", help="with generate: 0-1, or easy, "
                   "medium, hard (default medium)")
    w.add_argument("--out", help="with generate: the .toml to write")
    w.add_argument("--json", action="store_true", help="print name, description and path")
    w.set_defaults(func=_cmd_worlds)
    s = sub.add_parser("sim", help="run a short headless simulation with a scripted e-puck")
    s.add_argument("--world", default="nav_all_random", help="bundled world name or path")
    s.add_argument("--steps", type=_positive_int, default=300)
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--gui", action="store_true", help="open the PyBullet GUI (needs DISPLAY)")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_cmd_sim)
    r = sub.add_parser("robot", help="start a robot controller that joins a waiting supervisor")
    r.add_argument("--world", required=True, help="bundled world name or path")
    r.add_argument("--robot", help="the robot's DEF name (default: the world's first robot)")
    r.add_argument("--controller", help="controller class 'module:Class' (default: the world's)")
    r.add_argument("--credentials", metavar="FILE",
                   help="the robot's login, which the waiting supervisor prints (run id, "
                        "endpoint, user, password)")
    r.add_argument("--run-id", help="the supervisor's run id (default: the credentials')")
    r.add_argument("--connect", help="zenoh endpoints, comma-separated (default: the "
                                     "credentials')")
    r.add_argument("--config", help="a zenoh json5 config file (routers, TLS, user/password)")
    r.add_argument("--timeout", type=_positive_float, default=10.0,
                   help="seconds to wait for the supervisor to answer the join")
    r.set_defaults(func=_cmd_robot)

    u = sub.add_parser("run", help="run a world as Webots does: every controller it names "
                       "(the supervisor's too) as its own program")
    u.add_argument("world", help="bundled world name or path")
    u.add_argument("--timeout", type=_positive_float, help="stop the run after this many s")
    add_host_flags(u, external=False)
    u.add_argument("args", nargs=argparse.REMAINDER,
                   help="arguments of the supervisor's controller (after --; zenbots run's "
                        "own options may come before or after the world)")
    u.set_defaults(func=_cmd_run)

    t = sub.add_parser("train", help="train DDPG on a world (two-process by default)")
    t.add_argument("--world", help="bundled world name or path")
    t.add_argument("--scheme", choices=("two-process", "single-process"))
    t.add_argument("--preset", help="DDPG preset (default: seed)")
    t.add_argument("--recipe", help="a zenbots table2 recipe: its preset and task options "
                                    "(e.g. tuned)")
    t.add_argument("--steps", type=_positive_int, help="total environment steps")
    t.add_argument("--episodes", type=_positive_int,
                   help="also stop after this many episodes (the seed recipe: 499)")
    t.add_argument("--seed", type=_count)
    t.add_argument("--envs", type=_positive_int, help="envs stepped at once, one batched "
                   "actor call each step (default 1)")
    t.add_argument("--utd", type=_utd, help="with --envs: gradient updates per env step "
                   "(default: the preset's, 1 for DDPG)")
    t.add_argument("--ray", type=_positive_int, metavar="WORKERS", help="with --envs: split "
                   "the envs over this many Ray workers (RAY_ADDRESS: a cluster; else a local "
                   "one; pip install zenbots[ray])")
    t.add_argument("--out", help="the run directory to create")
    t.add_argument("--resume", metavar="DIR", help="continue the run in DIR exactly")
    t.add_argument("--trust-run", action="store_true", help=TRUST_HELP)
    t.add_argument("--checkpoint", metavar="FILE",
                   help="with --resume: continue from this checkpoint (default: the newest "
                        "loadable one)")
    t.add_argument("--eval-every", type=_count, help="steps between evaluations (0: none)")
    t.add_argument("--eval-episodes", type=_positive_int, help="episodes per evaluation")
    t.add_argument("--checkpoint-every", type=_positive_int, help="steps between checkpoints")
    t.add_argument("--log-every", type=_positive_int,
                   help="steps per logged mean of the losses")
    t.add_argument("--max-episode-steps", type=_positive_int, help="the env's step limit")
    t.add_argument("--reward", help="the task's reward preset (e.g. seed, progress)")
    t.add_argument("--warmup", type=_count, help="random steps before learning (preset's)")
    t.add_argument("--curriculum", type=curriculum_levels, metavar="LEVELS",
                   help="a family world's difficulty levels, easiest first (e.g. "
                   "easy,medium,hard or 0.2,0.5,0.8): the next one once a periodic "
                   "evaluation reaches --promote-at success")
    t.add_argument("--promote-at", type=float, help="with --curriculum: the evaluation "
                   "success that moves up a level (default 0.9)")
    t.add_argument("--quiet", action="store_true", help="no progress line")
    add_host_flags(t)
    t.set_defaults(func=_cmd_train)

    e = sub.add_parser("eval", help="evaluate a run's policy without noise on fresh seeds")
    e.add_argument("--run", required=True, help="a run directory")
    e.add_argument("--episodes", type=_positive_int, default=20)
    e.add_argument("--seed", type=int, default=0, help="evaluation seed (never a training "
                   "one; 1 is Table 2's test set, 0 its validation set)")
    e.add_argument("--max-episode-steps", type=_positive_int,
                   help="the env's step limit (default: the run's)")
    e.add_argument("--world", help="evaluate in another world")
    e.add_argument("--scheme", choices=("two-process", "single-process"))
    e.add_argument("--checkpoint", help="a checkpoint file, or 'best' for the policy of "
                   "the best periodic evaluation (default: the latest)")
    e.add_argument("--json", action="store_true")
    e.add_argument("--perturb", nargs="?", const="", metavar="FACTORS",
                   help="evaluate over a grid of sim-to-real perturbations, each factor "
                   "alone and then all at once (a comma list of latency, ir_noise, "
                   "friction, wheel_radius, packet_loss, all; default: every one); "
                   "--episodes per cell")
    e.add_argument("--out", help="with --perturb: write the grid's JSON here, and its table "
                   "(.md) and plot (.png) beside it")
    e.add_argument("--trust-run", action="store_true", help=TRUST_HELP)
    add_host_flags(e)
    e.set_defaults(func=_cmd_eval)

    g = sub.add_parser("render", help="a GIF of one evaluation episode, top view; without "
                       "--run, a PNG of a world's layout")
    g.add_argument("--run", help="a run directory (without it: --world and a .png --out)")
    g.add_argument("--out", required=True, help="the .gif to write (a .png without --run)")
    g.add_argument("--seed", type=int, default=0)
    g.add_argument("--world")
    g.add_argument("--checkpoint", help="as for eval: a file, or 'best'")
    g.add_argument("--trust-run", action="store_true", help=TRUST_HELP)
    g.set_defaults(func=_cmd_render)

    q = sub.add_parser("plot", help="learning curves of a run as a PNG")
    q.add_argument("--run", required=True)
    q.add_argument("--out", required=True, help="the .png to write")
    q.set_defaults(func=_cmd_plot)

    b = sub.add_parser("bench", help="speed and memory against the floors and SB3, side by side")
    b.add_argument("--quick", action="store_true", help="fewer repeats, under a minute")
    b.add_argument("--json", action="store_true", help="print the JSON instead of a table")
    b.add_argument("--out", help="also write the JSON to this file")
    b.set_defaults(func=_cmd_bench)
    sub.add_parser("table2", help="train and evaluate the seed's Table 2 "
                   "(zenbots table2 --help)", add_help=False)
    sub.add_parser("time-to-success", help="env steps and wall clock until a recipe's policy "
                   "succeeds (zenbots time-to-success --help)", add_help=False)
    sub.add_parser("plan", help="a classical planner and a path follower on a world's "
                   "evaluation episodes (zenbots plan --help)", add_help=False)
    sub.add_parser("slam", help="RBPF SLAM on a lidar robot's own sensors, scored against "
                   "the ground truth (zenbots slam --help)", add_help=False)
    return p


_OWN = tuple(str(Path(__file__).resolve().parents[1] / d) + os.sep for d in (
    "zenbots", "worlds", "transport", "robot_controller", "supervisor_env", "agents", "slam"))
_LIBRARIES = tuple({sys.prefix, sys.base_prefix, sys.exec_prefix})


def raised_in_user_code(e: BaseException) -> bool:
    """Whether the innermost frame that raised ``e`` is the user's code (not zenbots', not
    the standard library's or an installed package's): then its traceback is the message."""
    frames = traceback.extract_tb(e.__traceback__)
    if not frames:
        return False
    f = str(Path(frames[-1].filename).resolve())
    return not (f.startswith(_OWN) or f.startswith(_LIBRARIES) or f.startswith("<"))


# the extra that installs a package zenbots imports (pyproject.toml)
EXTRAS = {"pybullet": "supervisor", "pybullet_data": "supervisor", "gymnasium": "supervisor",
          "torch": "train", "tensorboardX": "train", "matplotlib": "train", "PIL": "train",
          "ompl": "planners", "ray": "ray"}
# commands that train or read a trained run: they need the train extra as a whole
TRAINING = {"train", "eval", "render", "plot", "bench", "table2", "time-to-success", "slam"}


def missing_extra(command: str, module: str | None) -> str | None:
    """The extra to install for ``command`` when ``module`` is missing; None: not one
    of zenbots' optional packages (a user's own import)."""
    extra = EXTRAS.get((module or "").split(".")[0])
    if extra in ("supervisor", "train") and command in TRAINING:
        return "train"
    return extra


def _missing(command: str, e: ModuleNotFoundError) -> int:
    """Name the extra that installs a missing package of zenbots'; a user's own missing
    import is re-raised with its traceback."""
    extra = missing_extra(command, e.name)
    if extra is None:
        raise e
    print(f"zenbots {command}: error: it needs {e.name}, which is not installed: "
          f"pip install 'zenbots[{extra}]'", file=sys.stderr)
    return 2


# commands whose module parses its own arguments: name -> module with main(argv)
OWN_PARSERS = {"table2": "zenbots.table2", "time-to-success": "zenbots.time_to_success",
               "plan": "zenbots.plan", "slam": "zenbots.slam_eval"}


def main(argv: list[str] | None = None) -> int:
    with _term_as_interrupt():  # `kill PID` stops every command as Ctrl-C does
        return _main(sys.argv[1:] if argv is None else argv)


def entry() -> None:
    """The ``zenbots`` program: :func:`main`, then a prompt exit. Once the command is done
    (its files written and closed, its sessions closed, the exit hooks run), the process
    ends without tearing down every loaded module: PyTorch's teardown alone took 2 s on
    a loaded 2-core machine, which a user (or a scheduler) waited for after a run's
    error had already been printed."""
    import atexit

    try:
        code = main()
    except SystemExit as e:  # argparse's --help and usage errors
        code = e.code if isinstance(e.code, int) else (0 if e.code is None else 2)
        if e.code is not None and not isinstance(e.code, int):
            print(e.code, file=sys.stderr)
    import threading

    with contextlib.suppress(Exception):  # what a normal exit runs first: non-daemon
        threading._shutdown()  # threads joined, threading's exit hooks (unclosed envs)
    atexit._run_exitfuncs()  # then the session and file hooks
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(Exception):
            stream.flush()
    os._exit(code)


def _main(argv: list[str]) -> int:
    own = OWN_PARSERS.get(argv[0]) if argv else None
    if own is not None:  # a command with a parser of its own (many options)
        import importlib

        try:
            return importlib.import_module(own).main(argv[1:])
        except ModuleNotFoundError as e:
            return _missing(argv[0], e)
        except (WorldError, ValueError) as e:
            print(f"zenbots {argv[0]}: error: {e}", file=sys.stderr)
            return 2
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ModuleNotFoundError as e:
        return _missing(args.command, e)
    except KeyboardInterrupt:
        print(f"zenbots {args.command}: interrupted", file=sys.stderr)
        return 130
    except (WorldError, ValueError, KeyError, RuntimeError, TransportError,
            FileNotFoundError) as e:
        if raised_in_user_code(e):  # a bug in the user's task or controller: its traceback
            traceback.print_exception(e)
            return 1
        if not getattr(e, "announced", False):  # else printed before the robot's traceback
            print(f"zenbots {args.command}: error: {e}", file=sys.stderr)
        return 2

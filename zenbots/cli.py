"""The ``zenbots`` command line."""

from __future__ import annotations

import argparse
import json
import sys

from transport.config import EXTERNAL_ENDPOINT, EXTERNAL_RUN_ID
from transport.errors import TransportError
from worlds import WorldError, bundled_worlds, load_world


def _cmd_worlds(args: argparse.Namespace) -> int:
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
    connect = tuple(e for e in (args.connect or "").split(",") if e)
    if not connect and not args.config:
        connect = (EXTERNAL_ENDPOINT,)
    cfg = TransportConfig(args.run_id, connect=connect, config_file=args.config,
                          timeout_s=args.timeout)
    print(f"zenbots robot: {spec.def_name} ({ref}) joining run {args.run_id!r} at "
          f"{', '.join(connect) or args.config}", file=sys.stderr, flush=True)
    run_controller(ref, spec.def_name, cfg)
    print(f"zenbots robot: {spec.def_name}: the simulation ended", file=sys.stderr)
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


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="zenbots", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)
    w = sub.add_parser("worlds", help="list the bundled worlds")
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
    r.add_argument("--run-id", default=EXTERNAL_RUN_ID,
                   help=f"the supervisor's run id (default {EXTERNAL_RUN_ID!r})")
    r.add_argument("--connect", help=f"zenoh endpoints, comma-separated "
                   f"(default {EXTERNAL_ENDPOINT} unless --config)")
    r.add_argument("--config", help="a zenoh json5 config file (routers, TLS, user/password)")
    r.add_argument("--timeout", type=_positive_float, default=10.0,
                   help="seconds a wait may last before the supervisor counts as hung")
    r.set_defaults(func=_cmd_robot)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(f"zenbots {args.command}: interrupted", file=sys.stderr)
        return 130
    except (WorldError, ValueError, KeyError, RuntimeError, TransportError) as e:
        print(f"zenbots {args.command}: error: {e}", file=sys.stderr)
        return 2

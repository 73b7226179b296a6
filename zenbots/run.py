"""``zenbots run WORLD``: Webots' process model, as pressing play does. Every controller the
world file names runs as its own program, and they meet over zenoh.

- The emitter-receiver scheme: the supervisor's controller (``[supervisor] controller``, a
  module run with ``python -m`` or a ``.py`` file) owns the physics. It gets the world in
  ``ZENBOTS_WORLD`` and its listening endpoint in ``ZENBOTS_LISTEN``, so an env it builds
  with no world argument is that world and finds the robot controllers already started;
  each robot's controller (``[[robot]] controller``) joins it as ``zenbots robot`` would.
- The robot-supervisor scheme: a robot with ``supervisor = true`` owns the physics; its
  controller runs alone (``ZENBOTS_WORLD``, and ``ZENBOTS_ROBOT`` naming it).

A ``.py`` controller runs in its own folder, as Webots runs one. The run ends when the
physics owner's program ends; the robots are then told the end (an env the program did not
close is closed at its exit), and any that lingers is stopped. The exit code is the
owner's, else 1 if a robot's own program failed; a robot zenbots had to stop is named as
such, never as a failure.
"""

from __future__ import annotations

import dataclasses
import signal
import subprocess
import sys
import time

from robot_controller.launch import (
    REACTED,
    ControllerProcess,
    child_environment,
    is_script,
    launcher_command,
)
from transport import TransportConfig
from worlds.loader import load_world

JOIN_S = 60.0  # a robot started beside its supervisor waits this long for the hello
LINGER_S = 10.0  # how long the robots may take to end once the physics owner has ended
TERM_S = 5.0  # how long a stopped physics owner may take to close its env


def program_command(ref: str, args: list[str]) -> list[str]:
    """How to run a supervisor's (or supervisor robot's) program: a ``.py`` file through
    the launcher (its folder, zenbots' packages bound first), a module with ``-m``, a
    ``module:Class`` controller through the launcher."""
    if is_script(ref) or ":" in ref:
        return launcher_command(ref, *args)
    return launcher_command("--module", ref, *args)


def _stopped(signum, frame) -> None:
    raise KeyboardInterrupt(f"signal {signum}")


def run_world(world_ref: str, args: list[str], timeout: float | None = None,
              listen: str | None = None, config: str | None = None) -> int:
    """Run the world's programs to the end; the physics owner's exit code (a robot that
    fails makes it 1 if the owner did not fail; 124 after ``timeout``). ``listen`` and
    ``config``: where the supervisor listens, for robots on other hosts (``external``)."""
    world = load_world(world_ref)
    path = str(world.path.resolve())
    owner = next((r for r in world.robots if r.supervisor), None)
    cfg = TransportConfig.listener(endpoint=listen, config_file=config)
    if owner is not None:
        program = owner.controller
        main = program_command(owner.controller, args)
        variables = {"ZENBOTS_WORLD": path, "ZENBOTS_ROBOT": owner.def_name}
    elif world.supervisor_controller is not None:
        program = world.supervisor_controller
        main = program_command(world.supervisor_controller, args)
        variables = {"ZENBOTS_WORLD": path, "ZENBOTS_LISTEN": ",".join(cfg.listen),
                     "ZENBOTS_RUN_ID": cfg.run_id, "ZENBOTS_SECRET": cfg.secret or "",
                     "ZENBOTS_SUPERVISOR_CONFIG": cfg.config_file or ""}
    else:
        raise ValueError(f"world {world.name!r} names no supervisor controller; set "
                         f"[supervisor] controller = 'package.module' or 'file.py', or "
                         f"supervisor = true on a robot, in {world.path}")
    sup = subprocess.Popen(main, env=child_environment(variables))
    robots: dict[str, ControllerProcess] = {}
    try:
        for r in world.robots:
            if owner is None and r.controller is not None and not r.external:
                robots[r.def_name] = ControllerProcess(
                    r.controller, r.def_name,
                    dataclasses.replace(cfg.connector(r.def_name), timeout_s=JOIN_S))
        try:
            previous = signal.signal(signal.SIGTERM, _stopped)  # SIGTERM: stop as Ctrl-C does
            try:
                code = sup.wait(timeout)
            finally:
                signal.signal(signal.SIGTERM, previous)
        except subprocess.TimeoutExpired:
            print(f"zenbots run: the physics owner did not end within {timeout:g} s; stopped",
                  file=sys.stderr)
            code = 124
    finally:
        if sup.poll() is None:  # a timeout or Ctrl-C: let it close its env, then kill it
            sup.terminate()
            try:
                sup.wait(TERM_S)
            except subprocess.TimeoutExpired:
                sup.kill()
                sup.wait(5)
        deadline = time.monotonic() + LINGER_S
        stopped = []
        for name, p in robots.items():
            p.join(max(0.0, deadline - time.monotonic()))
            if p.is_alive():
                stopped.append(name)
                p.kill()
    failed = {n: p.exitcode for n, p in robots.items()
              if p.exitcode not in (0, REACTED) and n not in stopped}
    if code not in (0, 124, REACTED):
        how = f"was killed by signal {-code}" if code < 0 else f"exited with code {code}"
        print(f"zenbots run: the physics owner's program {program!r} {how}", file=sys.stderr)
    if failed:
        print(f"zenbots run: robot controllers that failed (exit codes): {failed}",
              file=sys.stderr)
    if stopped:
        print(f"zenbots run: stopped robot controllers still running {LINGER_S:g} s after "
              f"the physics owner ended: {', '.join(stopped)}", file=sys.stderr)
    if code < 0:  # killed by a signal: the shell's convention
        code = 128 - code
    return code if code != 0 or not failed else 1

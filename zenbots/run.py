"""``zenbots run WORLD``: Webots' process model. Every controller the world file names runs
as its own program, the supervisor's included, and they meet over zenoh.

The supervisor's controller (``[supervisor] controller``, a module run with ``python -m``
or a ``.py`` script) gets the world in ``ZENBOTS_WORLD`` and its listening endpoint in
``ZENBOTS_LISTEN``, so an env it builds with no world argument is that world and finds the
robot controllers already started. Each robot's controller (``[[robot]] controller``)
joins it as ``zenbots robot`` would. The run ends with the supervisor; the robots are then
told the end (or see it go), and any that lingers is killed.
"""

from __future__ import annotations

import subprocess
import sys

from robot_controller.launch import ControllerProcess, child_environment, is_script
from transport import TransportConfig
from worlds.loader import load_world

JOIN_S = 60.0  # a robot started beside its supervisor waits this long for the hello


def supervisor_command(ref: str, args: list[str]) -> list[str]:
    return [sys.executable, ref, *args] if is_script(ref) else [sys.executable, "-m", ref,
                                                                 *args]


def run_world(world_ref: str, args: list[str], timeout: float | None = None) -> int:
    """Run the world's supervisor and robot controllers to the end; the supervisor's exit
    code (a robot that fails makes it 1 if the supervisor did not fail)."""
    world = load_world(world_ref)
    if world.supervisor_controller is None:
        raise ValueError(f"world {world.name!r} names no supervisor controller; set "
                         f"[supervisor] controller = 'package.module' or 'file.py' in "
                         f"{world.path}")
    cfg = TransportConfig.listener()
    variables = {"ZENBOTS_WORLD": str(world.path), "ZENBOTS_LISTEN": ",".join(cfg.listen),
                 "ZENBOTS_RUN_ID": cfg.run_id}
    sup = subprocess.Popen(supervisor_command(world.supervisor_controller, args),
                           env=child_environment(variables))
    robots: dict[str, ControllerProcess] = {}
    connector = TransportConfig(cfg.run_id, connect=cfg.listen, timeout_s=JOIN_S)
    try:
        for r in world.robots:
            if r.controller is not None and not r.external:
                robots[r.def_name] = ControllerProcess(r.controller, r.def_name, connector)
        try:
            code = sup.wait(timeout)
        except subprocess.TimeoutExpired:
            print(f"zenbots run: the supervisor did not end within {timeout:g} s; stopped",
                  file=sys.stderr)
            code = 124
    finally:
        if sup.poll() is None:
            sup.kill()
            sup.wait(5)
        for p in robots.values():
            p.join(10)
            p.kill()
    failed = {n: p.exitcode for n, p in robots.items() if p.exitcode != 0}
    if failed:
        print(f"zenbots run: robot controllers that failed (exit codes): {failed}",
              file=sys.stderr)
    return code if code != 0 or not failed else 1

"""Start a robot controller as its own program, as Webots runs a controller file.

``python -m robot_controller.launch REF`` runs the controller ``REF``: a class
``"package.module:Class"`` (built and ``run()``) or a script ``path/to/file.py`` (run as
``__main__``). It joins its supervisor through the ``ZENBOTS_*`` variables of
:func:`controller_environment`. A supervisor starts its controllers this way, as fresh
interpreters, so a user's script is never re-imported: it needs no main guard.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import importlib.abc
import importlib.util
import os
import runpy
import signal
import subprocess
import sys
from pathlib import Path

from robot_controller import robot as _robot
from transport import PeerDiedError, PeerTimeoutError, TransportConfig


def import_ref(ref: str, what: str = "class"):
    """``"package.module:Name"`` to the object, with an error naming what failed."""
    module, _, attr = ref.partition(":")
    if not module or not attr:
        raise ValueError(f"{ref!r}: expected a {what} reference 'module:Name'")
    try:
        mod = importlib.import_module(module)
    except ImportError as e:
        raise ValueError(f"{ref!r}: cannot import module {module!r}: {e}") from None
    try:
        return getattr(mod, attr)
    except AttributeError:
        raise ValueError(f"{ref!r}: module {module!r} has no {attr!r}") from None


def is_script(ref: str) -> bool:
    """A controller given as a file to run, rather than a ``module:Class``."""
    return ref.endswith(".py")


def load_controller_class(ref: str) -> type:
    """The controller class of ``ref``: ``module:Class``, or the one controller class a
    ``.py`` script defines (the script is loaded as a module, so its main-guarded
    ``run()`` does not run)."""
    if not is_script(ref):
        return import_ref(ref, "controller class")
    from robot_controller.emitter_receiver import RobotEmitterReceiver

    name = f"zenbots_controller_{Path(ref).stem}"
    folder = str(Path(ref).resolve().parent)
    if folder not in sys.path:
        sys.path.insert(0, folder)  # the modules beside it (zenbots' packages are bound)
    found = runpy.run_path(ref, run_name=name)
    classes = [v for v in found.values() if isinstance(v, type)
               and issubclass(v, RobotEmitterReceiver) and v.__module__ == name]
    if len(classes) != 1:
        raise ValueError(f"{ref}: expected one RobotEmitterReceiver subclass defined in the "
                         f"script, found {len(classes)}; name it as 'module:Class'")
    return classes[0]


def controller_environment(robot: str, config: TransportConfig) -> dict[str, str]:
    """The variables a controller process reads to join its supervisor."""
    return {"ZENBOTS_ROBOT": robot, "ZENBOTS_RUN_ID": config.run_id,
            "ZENBOTS_CONNECT": ",".join(config.connect),
            "ZENBOTS_ZENOH_CONFIG": config.config_file or "",
            "ZENBOTS_TIMEOUT": repr(config.timeout_s), "ZENBOTS_USER": config.user or "",
            "ZENBOTS_PASSWORD": config.password or "",
            "ZENBOTS_EXPRESS": "1" if config.express else "",
            "ZENBOTS_SPIN_US": str(config.spin_us)}


PATH_VARIABLE = "ZENBOTS_PATH"  # the parent's import path, for the child's launcher


def child_environment(extra: dict[str, str]) -> dict[str, str]:
    """This process's environment plus ``extra``, with its import path in ``ZENBOTS_PATH``:
    the launcher puts it first on ``sys.path`` once zenbots' own packages are bound, so the
    child finds the user's modules and a user file named like a zenbots package (deepbots'
    tutorial has a ``robot_controller.py``) hides nothing."""
    path = [os.getcwd() if p == "" else p for p in sys.path]
    return {**os.environ, **extra, PATH_VARIABLE: os.pathsep.join(path)}


def launcher_command(*args: str) -> list[str]:
    """``python`` running :func:`main` with ``args``, without the working directory on its
    path (``python -m`` would put it first, and a ``robot_controller.py`` there would
    shadow the package)."""
    boot = ("import sys; del sys.path[0]; from robot_controller.launch import main; "
            "sys.exit(main())")
    return [sys.executable, "-c", boot, *args]


PACKAGES = ("agents", "planners", "robot_controller", "slam", "supervisor_env", "transport",
            "worlds", "zenbots")  # zenbots' top-level packages


class _Pinned(importlib.abc.MetaPathFinder):
    """Finds zenbots' own top-level packages where they were before a user's folders
    joined the import path: a Webots project's ``worlds/`` or ``controllers/`` folder, or
    deepbots' tutorial's ``robot_controller.py``, hides none of them."""

    def __init__(self, specs: dict):
        self.specs = specs

    def find_spec(self, name, path=None, target=None):
        spec = self.specs.get(name) if path is None else None
        if spec is None:
            return None
        return importlib.util.spec_from_file_location(
            name, spec.origin, submodule_search_locations=spec.submodule_search_locations)


class _WebotsController(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """``import controller`` finds Webots' module (zenbots' :mod:`robot_controller.webots`)
    when no ``controller`` module is on the path: last, as Webots' own module is found
    after the controller's folder, so a user's ``controller.py`` beside it still wins."""

    def __init__(self, module):
        self.module = module

    def find_spec(self, name, path=None, target=None):
        if name != "controller" or path is not None:
            return None
        return importlib.util.spec_from_loader(name, self)

    def create_module(self, spec):
        return self.module

    def exec_module(self, module) -> None:
        pass


def _bind_paths() -> None:
    """zenbots' packages pinned, then the parent's import path in front of them; Webots'
    ``controller`` module is zenbots' (:mod:`robot_controller.webots`)."""
    import importlib.util

    import robot_controller.emitter_receiver  # noqa: F401
    import robot_controller.webots
    import transport  # noqa: F401

    specs = {name: importlib.util.find_spec(name) for name in PACKAGES}
    sys.meta_path.insert(0, _Pinned({n: s for n, s in specs.items()
                                     if s is not None and s.origin}))
    sys.meta_path.append(_WebotsController(robot_controller.webots))

    extra = [p for p in os.environ.get(PATH_VARIABLE, "").split(os.pathsep) if p]
    sys.path[:0] = [p for p in extra if p not in sys.path]


class ControllerProcess:
    """A controller running as its own interpreter (``subprocess.Popen``)."""

    def __init__(self, ref: str, robot: str, config: TransportConfig):
        self.ref, self.robot = ref, robot
        self.popen = subprocess.Popen(launcher_command("--ignore-sigint", "--controller", ref),
                                      env=child_environment(controller_environment(robot,
                                                                                   config)))

    @property
    def pid(self) -> int:
        return self.popen.pid

    @property
    def exitcode(self) -> int | None:
        """None while it runs, else its exit code (negative: killed by that signal)."""
        return self.popen.poll()

    def is_alive(self) -> bool:
        return self.exitcode is None

    def join(self, timeout: float) -> None:
        with contextlib.suppress(subprocess.TimeoutExpired):
            self.popen.wait(timeout)

    def kill(self) -> None:
        if self.is_alive():
            self.popen.kill()
        self.join(5)


def run_script(path: str, args: list[str] | None = None) -> dict:
    """Run a controller file as Webots does: as ``__main__``, in its own folder, with that
    folder first on ``sys.path`` (so the modules beside it import). zenbots' packages are
    imported already, so a file beside it named like one of them (deepbots' tutorial has a
    ``robot_controller.py``) does not hide them."""
    _bind_paths()
    folder = str(Path(path).resolve().parent)
    sys.argv = [path, *(args or [])]
    sys.path.insert(0, folder)
    os.chdir(folder)
    return runpy.run_path(str(Path(path).resolve()), run_name="__main__")


def never_ran(path: str, found: dict) -> str:
    """What to tell the user of a controller file that ran to its end without starting a
    controller: it has no ``if __name__ == "__main__":`` block that runs one."""
    from robot_controller.emitter_receiver import RobotEmitterReceiver

    names = [k for k, v in found.items() if isinstance(v, type)
             and issubclass(v, RobotEmitterReceiver) and v.__module__ == "__main__"]
    name = names[0] if len(names) == 1 else "MyController"
    return (f"zenbots: {path} ended without starting its controller. A .py controller runs "
            f"as its own program, as in Webots, so it must run one; add at its end:\n\n"
            f"    if __name__ == \"__main__\":\n        {name}().run()\n\n(or name the "
            f"class in the world file: controller = \"{Path(path).stem}:{name}\")")


def run_controller(ref: str, robot: str | None = None,
                   config: TransportConfig | None = None) -> None:
    """Run the controller ``ref`` in this process until the simulation ends.

    ``robot`` and ``config`` set its ``ZENBOTS_*`` environment (a launched process has
    it already). A module that runs its controller at import (Webots' top-level
    ``MyController().run()``) is not run a second time.
    """
    if robot is not None and config is not None:
        os.environ.update(controller_environment(robot, config))
    if is_script(ref):
        run_script(ref)
        return
    made = _robot.created
    cls = import_ref(ref, "controller class")
    if _robot.created > made:  # the module built (and ran) its controller when imported
        return
    controller = cls()
    try:
        controller.run()
    except Exception as e:
        _robot.report_failure(e)  # while the session is still open
        raise
    finally:
        controller.robot.close()


REACTED = 3  # the exit code of a program that stopped because its peer died or hung


def _stop_on_sigterm() -> None:
    """SIGTERM ends the program as an exception would, so its exit hooks run (an env it
    did not close tells its robots the end): ``zenbots run``'s timeout sends it."""
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m robot_controller.launch",
                                description="run a controller (module:Class or .py)")
    p.add_argument("ref", help="controller 'package.module:Class', a .py file, or with "
                               "--module a module to run as __main__")
    p.add_argument("--ignore-sigint", action="store_true",
                   help="leave Ctrl-C to the parent: the terminal's SIGINT reaches the whole "
                        "process group, and the supervisor, not the signal, ends a controller")
    p.add_argument("--module", action="store_true", help="run the module REF as a program")
    p.add_argument("--controller", action="store_true",
                   help="REF is a robot's controller: a file that starts none is named")
    p.add_argument("args", nargs=argparse.REMAINDER, help="the program's arguments")
    args = p.parse_args(argv)
    if args.ignore_sigint:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    _stop_on_sigterm()
    _bind_paths()
    try:
        if args.module:
            sys.argv = [args.ref, *args.args]
            runpy.run_module(args.ref, run_name="__main__", alter_sys=True)
        elif is_script(args.ref):
            made = _robot.created
            found = run_script(args.ref, args.args)
            if args.controller and _robot.created == made:
                print(never_ran(args.ref, found), file=sys.stderr)
                return 2
        else:
            run_controller(args.ref)
    except (PeerDiedError, PeerTimeoutError) as e:
        # a reaction to the peer, whose own failure is named where it happened: one line
        print(f"zenbots: {args.ref}: stopped, as its peer did: {e}", file=sys.stderr)
        return REACTED
    except Exception as e:
        _robot.report_failure(e)  # the supervisor names it; the traceback still prints
        raise
    return 0


if __name__ == "__main__":
    sys.exit(main())


def check_ref(ref: str, where: str) -> None:
    """Fail early, in the parent and without running the user's code, on a controller
    reference that cannot work: a missing ``.py`` file, a module that cannot be found, or
    a module that defines no ``Name`` (read from its source). ``where`` names the world
    file and key, for the message."""
    import ast
    import importlib.util

    if is_script(ref):
        if not Path(ref).is_file():
            raise ValueError(f"{where}: controller {ref!r}: no such file")
        return
    module, _, attr = ref.partition(":")
    if not module or not attr:
        raise ValueError(f"{where}: controller {ref!r}: expected 'package.module:Class' or a "
                         "'.py' file")
    try:
        spec = importlib.util.find_spec(module)
    except (ImportError, ValueError) as e:
        raise ValueError(f"{where}: controller {ref!r}: cannot find module {module!r} "
                         f"({e})") from None
    if spec is None:
        raise ValueError(f"{where}: controller {ref!r}: no module {module!r} on the import "
                         "path (the world file's folder and the working directory are on it)")
    if spec.origin and spec.origin.endswith(".py"):
        tree = ast.parse(Path(spec.origin).read_text(encoding="utf-8"), spec.origin)
        names = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
        names |= {t.id for n in tree.body if isinstance(n, ast.Assign) for t in n.targets
                  if isinstance(t, ast.Name)}
        names |= {a.asname or a.name for n in tree.body if isinstance(n, ast.ImportFrom)
                  for a in n.names}
        if attr not in names:
            raise ValueError(f"{where}: controller {ref!r}: module {module!r} "
                             f"({spec.origin}) defines no {attr!r}")

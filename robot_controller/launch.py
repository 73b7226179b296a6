"""Start a controller class in this process, the way a supervisor or ``zenbots robot`` does."""

from __future__ import annotations

import importlib
import os
import signal

from transport import TransportConfig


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


def controller_environment(robot: str, config: TransportConfig) -> dict[str, str]:
    """The variables a controller process reads to join its supervisor."""
    return {"ZENBOTS_ROBOT": robot, "ZENBOTS_RUN_ID": config.run_id,
            "ZENBOTS_CONNECT": ",".join(config.connect),
            "ZENBOTS_ZENOH_CONFIG": config.config_file or "",
            "ZENBOTS_TIMEOUT": repr(config.timeout_s)}


def run_controller(ref: str, robot: str, config: TransportConfig,
                   ignore_sigint: bool = False) -> None:
    """Process entry point: build the controller class named by ``ref`` and run it.

    The session is closed however the controller ends. A controller started by its
    supervisor ignores Ctrl-C (``ignore_sigint``): the terminal's SIGINT reaches the whole
    process group, and the supervisor, not the signal, ends the controller.
    """
    if ignore_sigint:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ.update(controller_environment(robot, config))
    cls = import_ref(ref, "controller class")
    controller = cls()
    try:
        controller.run()
    finally:
        controller.robot.close()

"""zenbots: deepbots without Webots (PyBullet + Eclipse Zenoh + PyTorch).

Importing it registers the bundled tasks with gymnasium (``zenbots/EpuckNavigation-v0``,
``zenbots/CartPole-v0``), without loading the simulator; a robot-only install, which has
no gymnasium, skips that.
"""

import os as _os
import sys as _sys

__version__ = "0.1.0"

# ``python -m zenbots`` puts the working directory first on the path before this package
# is imported; a folder there named like a zenbots package (a Webots project's worlds/)
# or a file (deepbots' tutorial's robot_controller.py) would hide it. The console script
# ``zenbots`` has no such entry.
_argv = getattr(_sys, "orig_argv", [])
if "-m" in _argv[:-1] and _argv[_argv.index("-m") + 1].split(".")[0] == "zenbots" and \
        _sys.path and _sys.path[0] in ("", _os.getcwd()):
    del _sys.path[0]

try:
    import gymnasium as _gymnasium  # noqa: F401
except ImportError:  # a robot host: no envs to register
    pass
else:
    from supervisor_env.registration import register_envs as _register

    _register()

import os
import sys

# ``python -m zenbots`` puts the working directory first on the path; a file there named
# like a zenbots package (deepbots' tutorial has a robot_controller.py) would hide it. The
# console script ``zenbots`` has no such entry either.
if sys.path and sys.path[0] in ("", os.getcwd()):
    del sys.path[0]

from zenbots.cli import main  # noqa: E402

raise SystemExit(main())

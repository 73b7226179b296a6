"""The simulator side of zenbots: world files, the PyBullet world, robot models and devices.

It knows nothing of the transport. Names are imported on first use: reading a world file
(``load_world``) does not load PyBullet; ``Simulator`` does.
"""

import importlib

_NAMES = {
    "Layout": "worlds.layout", "LayoutError": "worlds.layout", "sample_layout": "worlds.layout",
    "bundled_worlds": "worlds.loader", "load_world": "worlds.loader",
    "parse_world": "worlds.loader", "Simulator": "worlds.simulator", "World": "worlds.spec",
    "WorldError": "worlds.spec",
}

__all__ = sorted(_NAMES)


def __getattr__(name: str):
    if name in _NAMES:
        return getattr(importlib.import_module(_NAMES[name]), name)
    raise AttributeError(f"module 'worlds' has no attribute {name!r}")

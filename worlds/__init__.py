"""The simulator side of zenbots: world files, the PyBullet world, robot models and devices.

It knows nothing of the transport.
"""

from worlds.layout import Layout, LayoutError, sample_layout
from worlds.loader import bundled_worlds, load_world, parse_world
from worlds.simulator import Simulator
from worlds.spec import World, WorldError

__all__ = ["Layout", "LayoutError", "Simulator", "World", "WorldError", "bundled_worlds",
           "load_world", "parse_world", "sample_layout"]

"""A headless e-puck run with a hand-written controller, to show the simulator working.

The controller is a Braitenberg obstacle avoider that also steers toward the target,
driven through the same device readings a robot controller will see.
"""

from __future__ import annotations

import math
import time

from worlds import Simulator, World
from worlds.devices import heading_from_compass
from worlds.epuck import EPUCK, IR_SENSORS
from worlds.kinematics import wrap_angle

# Braitenberg weights: obstacles on the right (ps0-ps2) turn the robot left, and so on.
_WEIGHTS = {"ps0": (-1.0, 1.0), "ps1": (-0.8, 0.8), "ps2": (-0.4, 0.4),
            "ps5": (0.4, -0.4), "ps6": (0.8, -0.8), "ps7": (1.0, -1.0)}


def run_demo(world: World, steps: int, seed: int, gui: bool = False) -> dict:
    """Run ``steps`` control steps and return a summary of what happened."""
    with Simulator(world, gui=gui) as sim:
        robot = next(iter(sim.robots.values()))
        if robot.model_name != "epuck":
            raise ValueError(f"the demo drives an e-puck; world {world.name!r} has a "
                             f"{robot.model_name}")
        robot.enabled.update([n for n, *_ in IR_SENSORS] + ["gps", "compass", "touch"])
        layout = sim.reset(seed=seed)
        target = layout.target
        if target is None:
            raise ValueError(f"the demo drives to the target; world {world.name!r} has none "
                             f"(add a [target] table to {world.path or 'the world file'})")
        collisions, reached_at, t0 = 0, None, time.perf_counter()
        for k in range(steps):
            r = robot.readings
            x, y, _ = r["gps"]
            heading = heading_from_compass(r["compass"])
            err = wrap_angle(math.atan2(target[1] - y, target[0] - x) - heading)
            left = right = 0.6
            left, right = left - 0.5 * err, right + 0.5 * err
            for name, (wl, wr) in _WEIGHTS.items():
                near = max(0.0, (r[name] - 80.0) / 1000.0)
                left, right = left + wl * near * 3, right + wr * near * 3
            robot.set_motor("left wheel motor", math.inf, left * EPUCK.max_wheel_speed)
            robot.set_motor("right wheel motor", math.inf, right * EPUCK.max_wheel_speed)
            sim.step()
            collisions += robot.readings["touch"] > 0
            if math.dist((x, y), target) < 0.05:
                reached_at = k + 1
                break
        wall = time.perf_counter() - t0
        x, y, _ = robot.readings["gps"]
        return {
            "world": world.name, "seed": seed, "robot_start": layout.robots[0],
            "target": target, "obstacles": [o.def_name for o in layout.obstacles],
            "steps": sim.steps, "sim_time_s": sim.time, "wall_time_s": wall,
            "final_position": (x, y), "final_distance": math.dist((x, y), target),
            "reached_at_step": reached_at, "collision_steps": int(collisions),
        }

"""The navigation task on a lidar robot: the seed's task with the IR ring replaced by a lidar.

The robot's controller
(:class:`~robot_controller.controllers.lidar_navigation.LidarNavigationController`) folds
its lidar scan into :data:`SECTORS` sectors and sends the nearest range of each over the
lidar's maximum, in [0, 1]; the observation shows ``1 - that`` (1: touching, 0: nothing
in range), then the distance to the target over the arena diagonal and its bearing over pi,
as :class:`~supervisor_env.tasks.navigation.NavigationTask` does. Reward, termination,
the options and the drive command are that task's, with ``tuned``'s options as defaults;
the clearance term reads the body's true gap (``clearance_from="body"``).
"""

from __future__ import annotations

import numpy as np

from supervisor_env.tasks.navigation import NavigationTask

SECTORS = 16


class LidarNavigationTask(NavigationTask):
    controller = "robot_controller.controllers.lidar_navigation:LidarNavigationController"
    default_world = "lidar_nav"
    robot = "BOT"
    sensors, sensor_name = SECTORS, "lidar sector"

    def __init__(self, *, threshold: float = 0.1, reward: str = "progress_time",
                 reverse: bool = False, clearance: float = 0.4, clearance_from: str = "body",
                 **kw):
        """The defaults are the e-puck's ``tuned`` task options (progress reward with a time
        cost, forward-only drive, body clearance 0.4); the target radius is 10 cm."""
        if clearance_from != "body":
            raise ValueError(f"clearance_from={clearance_from!r}: a lidar robot has no IR; "
                             "expected 'body'")
        super().__init__(threshold=threshold, reward=reward, reverse=reverse,
                         clearance=clearance, clearance_from=clearance_from, **kw)

    def sensor_obs(self, message: list[float]) -> np.ndarray:
        return 1.0 - np.clip(np.asarray(message, np.float64), 0.0, 1.0)

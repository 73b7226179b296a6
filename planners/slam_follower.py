"""Planning on the robot's own partial map, replanned as the map grows.

The lidar robot's :class:`~robot_controller.controllers.slam_navigation.SlamNavigationController`
runs the RBPF in its own process and, at every control step, Dijkstra's wavefront from the
goal through its map (unknown cells count as free, occupied ones are inflated by its
radius: :func:`slam.geodesic.distance_field`). It sends the point 12 cm along that path
(:func:`slam.geodesic.descend`) with its SLAM pose. :class:`SlamMapPolicy` steers
towards that waypoint with the pure-pursuit law of :mod:`planners.follower`, from the
robot's estimates alone: no privileged layout, no simulator pose. When the lidar reveals a
wall across the path, the next step's wavefront goes round it.
"""

from __future__ import annotations

import numpy as np

from planners.follower import DriveParams, drive_action, drive_params, pursue


class SlamMapPolicy:
    """A policy of ``zenbots/SlamNavigation-v0``: follow the robot's own replanned path.

    It reads the step's :class:`~supervisor_env.tasks.slam_navigation.SlamStepState`
    (what the robot sent), so it runs in both schemes."""

    def __init__(self, env, lookahead: float = 0.1, params: DriveParams | None = None):
        self.env = env.unwrapped
        self.p = params or drive_params(env)
        self.lookahead = lookahead

    def __call__(self, obs) -> np.ndarray:
        s = self.env.state
        if not hasattr(s, "waypoint"):
            raise ValueError("SlamMapPolicy needs the SLAM task (zenbots/SlamNavigation-v0); "
                             f"this env's state is {type(s).__name__}")
        x, y, th = s.pose
        if s.waypoint == (x, y):  # no goal yet (the first step) or no way known: stand
            return drive_action(self.env.task, 0.0, 0.0, self.p)
        p = self.p
        vl, vr, _ = pursue((x, y, th), [(x, y), s.waypoint], self.lookahead,
                           0.9 * p.max_wheel_speed * p.wheel_radius, p.axle)
        return drive_action(self.env.task, vl, vr, p)

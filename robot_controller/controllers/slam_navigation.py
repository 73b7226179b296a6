"""A lidar robot that maps as it drives: it runs the RBPF (:mod:`slam`) on its own wheel
encoders and scan, in its own process, and sends the supervisor what the map says.

Message: the lidar sectors of
:class:`~robot_controller.controllers.lidar_navigation.LidarNavigationController`, then
its SLAM pose ``x, y, theta`` (in its start frame), the potential ``phi`` (minus the path
distance to the goal through its map, m, from the exact pose: :func:`slam.geodesic.
distance_at`, or joining the map's paths within its radius: :func:`slam.geodesic.entry`;
``-NO_WAY_M`` when no way is known), ``phi_before`` (the same for the pose of the step
before, through the map as it is now, so that their difference is the robot's progress
and not the map's), the filter's ``n_eff``, and the waypoint ``WAYPOINT_M`` m along the
shortest path to the goal through its map (Dijkstra's, replanned at every step as the
map grows; the robot's own pose when there is no goal or no way). Command: ``[gas, wheel,
goal_x, goal_y]``, the goal in the start frame. A world reset (the simulated time going
back) starts a new map.
"""

from __future__ import annotations

import math

import numpy as np

from robot_controller.controllers.epuck_navigation import GoalCommand
from robot_controller.controllers.lidar_navigation import (
    SECTORS,
    LidarNavigationController,
    sector_minima,
)
from slam import RBPF, OdometryModel
from slam.geodesic import NO_WAY_M, FieldCache, descend, distance_at, entry

WAYPOINT_M = 0.12  # m along the map's shortest path: the waypoint sent


class SlamNavigationController(GoalCommand, LidarNavigationController):
    wheel_radius, axle, body_radius = 0.03, 0.14, 0.1  # the bundled diffbot's (m)
    map_size, resolution, particles = (5.0, 5.0), 0.04, 3
    path_margin = 0.1  # m: paths within it of an obstacle cost more (slam.geodesic)

    def __init__(self):
        super().__init__()
        self.encoders = [self.robot.getDevice(n) for n in ("left wheel sensor",
                                                          "right wheel sensor")]
        for e in self.encoders:
            e.enable(self.timestep)
        self.goal: tuple[float, float] | None = None
        self.filter: RBPF | None = None
        self._last_time = math.inf
        self._fields = FieldCache(self.body_radius, self.path_margin)
        self._pose_before: tuple[float, float, float] | None = None

    def _restart(self) -> None:
        self.filter = RBPF(OdometryModel(self.wheel_radius, self.axle), self.map_size,
                           self.resolution, self.particles, self.lidar.getMaxRange())
        self._enc = [e.getValue() for e in self.encoders]
        self._pose_before = None
        self.goal = None  # the last episode's, in the last start frame: the next command's

    def create_message(self) -> list[float]:
        ranges = self.lidar.getRangeImage()
        if self.robot.getTime() < self._last_time or self.filter is None:
            self._restart()  # a new episode: the robot was put somewhere new
        self._last_time = self.robot.getTime()
        enc = [e.getValue() for e in self.encoders]
        n = len(ranges)
        angles = math.pi - np.arange(n) * (2 * math.pi / n)
        self.filter.update(enc[0] - self._enc[0], enc[1] - self._enc[1], ranges, angles)
        self._enc = enc
        x, y, th = self.filter.pose()
        before = self._pose_before or (x, y, th)
        self._pose_before = (x, y, th)
        phi, phi_before, waypoint = -NO_WAY_M, -NO_WAY_M, (x, y)
        if self.goal is not None:
            grid = self.filter.map()
            field = self._fields(grid, self.goal)
            way = entry(field, grid, (x, y), self.body_radius)
            if way is not None:
                waypoint = descend(field, grid, way[1:], WAYPOINT_M)
            phi, phi_before = (-min(self._path_distance(field, grid, xy), NO_WAY_M)
                               for xy in ((x, y), before[:2]))
        return [*sector_minima(ranges, SECTORS, self.lidar.getMaxRange()),
                float(x), float(y), float(th), phi, phi_before, self.filter.n_eff,
                *map(float, waypoint)]

    def _path_distance(self, field, grid, xy) -> float:
        """From the exact pose where the field reaches it (smooth), else joining the
        map's paths within the robot's radius (:func:`slam.geodesic.entry`); inf: no way."""
        d = distance_at(field, grid, xy)
        if np.isfinite(d):
            return d
        way = entry(field, grid, xy, self.body_radius)
        return math.inf if way is None else way[0]


if __name__ == "__main__":
    SlamNavigationController().run()

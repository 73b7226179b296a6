"""Mapping with known poses, and the route through the map: what a robot without a
particle filter knows of its room.

:class:`RouteMapper` integrates the wheel encoders (and a gyro's rate, if the robot has
one) into a pose in the robot's start frame (dead reckoning,
:func:`worlds.kinematics.odometry`), folds range readings taken from
that pose into a log-odds grid (:class:`slam.grid.OccupancyGrid`), and plans from the
pose to a goal through the map: unknown cells count as free, occupied ones are grown by
the robot's radius (:func:`slam.geodesic.blocked`), and the distance field is the
wavefront of :mod:`slam.geodesic`, swept only until the robot's cell is exact
(:func:`slam.geodesic.wavefront_to`). Replanning is lazy: the field is kept until a cell
that became blocked since the last plan could lie on the robot's way (its field value is
below the robot's), or, with a margin, a cell within the margin of one, whose cost rose;
or the robot stands where the field is not known exactly. A wall seen off the route
changes nothing the robot would do, so it costs nothing.

For a short-range sensor (the e-puck's 7 cm IR) this is the "freespace assumption"
planner of D* navigation: drive the shortest way through what is not known to be
blocked, and replan as walls appear. It is complete in a finite room, however little the
sensor sees, and costs a few milliseconds per replan (``bench/route_mapper.py``).
"""

from __future__ import annotations

import math

import numpy as np

from slam.geodesic import (
    NO_WAY_M,
    blocked,
    descend,
    distance_at,
    entry,
    grown,
    margin_cost,
    wavefront_to,
)
from slam.grid import OccupancyGrid
from worlds.kinematics import odometry


class RouteMapper:
    """A pose from the wheels, a map from range readings, and the route to a goal.

    ``size`` (m) of map centred on the start pose, ``resolution`` m per cell;
    ``radius``: the robot's, by which occupied cells are grown; ``waypoint_m``: how far
    along the route :meth:`route`'s waypoint lies; ``margin`` (m, 0: none): the route
    keeps off what is mapped where it can, a cell within it of a blocked one costing more
    (:func:`slam.geodesic.margin_cost`, a costmap's inflation), so it runs through the
    middle of a gap and round a corner with room. The route's length is then its cost:
    its length in metres, more where it passes near a wall.
    """

    def __init__(self, wheel_radius: float, axle: float, *, size: float = 2.5,
                 resolution: float = 0.025, radius: float = 0.037,
                 waypoint_m: float = 0.1, margin: float = 0.0):
        if not (wheel_radius > 0 and axle > 0 and size > 0 and resolution > 0
                and radius >= 0 and waypoint_m > 0 and margin >= 0):
            raise ValueError(f"RouteMapper(wheel_radius={wheel_radius}, axle={axle}, "
                             f"size={size}, resolution={resolution}, radius={radius}, "
                             f"waypoint_m={waypoint_m}, margin={margin}): expected sizes "
                             "> 0 and margin >= 0")
        self.wheel_radius, self.axle = wheel_radius, axle
        self.size, self.resolution, self.radius = size, resolution, radius
        self.waypoint_m, self.margin = waypoint_m, margin
        self.reset()

    def reset(self) -> None:
        """Forget the map and the pose: the robot is at (0, 0, 0) of a new start frame."""
        self.pose = (0.0, 0.0, 0.0)
        self.grid = OccupancyGrid((self.size, self.size), self.resolution)
        self._occupied = np.zeros(self.grid.shape, bool)
        self._wall = np.zeros(self.grid.shape, bool)
        self._cost: np.ndarray | None = None  # the margin's cell costs (None: no margin)
        self._goal_cell: tuple[int, int] | None = None
        self._field: np.ndarray | None = None
        self._exact_below = 0.0  # m: the field's values below this are exact
        self._full = False  # whether the last plan swept the whole map
        self._planned_wall = self._wall
        self.replans = 0

    def move(self, d_left: float, d_right: float,
             d_theta: float | None = None) -> tuple[float, float, float]:
        """Dead-reckon one step of wheel travel (rad); the new pose. With ``d_theta``
        (rad, a gyro's integrated rate) the heading turns by it and the wheels give only
        the distance: a wheel that slips while the robot spins no longer turns the map."""
        if d_theta is None:
            self.pose = odometry(self.pose, d_left, d_right, self.wheel_radius, self.axle)
            return self.pose
        x, y, th = self.pose
        ds = 0.5 * (d_left + d_right) * self.wheel_radius
        mid = th + 0.5 * d_theta
        self.pose = (x + ds * math.cos(mid), y + ds * math.sin(mid),
                     math.remainder(th + d_theta, math.tau))
        return self.pose

    def sense(self, ranges, angles, max_range: float) -> None:
        """Fold one set of range readings (m, from the robot's centre, at ``angles`` rad
        from its heading) into the map; a reading of ``max_range`` or more hit nothing."""
        self.grid.update(self.pose, np.asarray(ranges, float), np.asarray(angles, float),
                         max_range)
        occupied = self.grid.log_odds > 0
        if not np.array_equal(occupied, self._occupied):
            self._occupied = occupied
            self._wall = blocked(self.grid, self.radius)
            if self.margin > 0:
                self._cost = margin_cost(self._wall, self.resolution, self.margin)

    def route(self, goal: tuple[float, float]) -> tuple[float, tuple[float, float]]:
        """``(distance, waypoint)``: the route's length (m) from the pose to ``goal``
        through the map (``NO_WAY_M`` if the map shows none), and its point
        ``waypoint_m`` along (the pose itself when there is no way)."""
        here = self.pose[:2]
        row, col, inside = self.grid.cells(np.asarray(goal, float)[None])
        if not inside[0]:
            return NO_WAY_M, here
        cell = (int(row[0]), int(col[0]))
        way = self._entry() if cell == self._goal_cell else None
        if cell != self._goal_cell or self._stale(way):
            self._plan(cell)
            way = self._entry()
        if way is None and not self._full:
            self._plan(cell, full=True)  # the partial field may not reach the robot
            way = self._entry()
        if way is None:
            return NO_WAY_M, here
        d = distance_at(self._field, self.grid, here)
        return min(d if math.isfinite(d) else way[0], NO_WAY_M), \
            descend(self._field, self.grid, way[1:], self.waypoint_m)

    def _entry(self):
        return entry(self._field, self.grid, self.pose[:2], self.radius)

    def _stale(self, way) -> bool:
        """Whether the field must be replanned for the robot where it is now."""
        walls_moved = self._wall is not self._planned_wall
        if way is None:  # no way from here: replan, unless nothing changed since a full plan
            return walls_moved or not self._full
        if not way[0] < self._exact_below - self.resolution:
            return True  # the robot has left the part of the field that is exact
        if not walls_moved:
            return False
        new = self._wall & ~self._planned_wall
        if self.margin > 0 and new.any():  # the costs rose within the margin of new walls
            new = grown(new, int(math.ceil(self.margin / self.resolution)))
        # the robot's way runs through cells whose distance is below its own
        return bool(new.any() and (self._field[new] <= way[0]).any())

    def _plan(self, goal_cell: tuple[int, int], full: bool = False) -> None:
        wall = self._wall.copy()
        wall[goal_cell] = False
        d = np.full(self.grid.shape, np.inf)
        d[goal_cell] = 0.0
        row, col, inside = self.grid.cells(np.asarray(self.pose[:2], float)[None])
        # swept until the robot's cell (and a margin about it) is exact, or everywhere
        here = (int(row[0]), int(col[0])) if inside[0] and not full else None
        self._field, self._exact_below = wavefront_to(d, self.resolution, wall, here,
                                                      self._cost)
        self._goal_cell, self._planned_wall = goal_cell, self._wall
        self._full = here is None
        self.replans += 1


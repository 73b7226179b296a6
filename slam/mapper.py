"""Mapping with known poses, and the route through the map: what a robot without a
particle filter knows of its room.

:class:`RouteMapper` integrates the wheel encoders (and a gyro's rate, if the robot has
one) into a pose in the robot's start frame (dead reckoning,
:func:`worlds.kinematics.odometry`), folds range readings taken from
that pose into a log-odds grid (:class:`slam.grid.OccupancyGrid`), and plans from the
pose to a goal through the map: unknown cells count as free, occupied ones are grown by
the robot's radius (:func:`slam.geodesic.grown`; where that leaves no way, by less), and
the distance field is the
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
    descend,
    distance_at,
    entry,
    grown,
    margin_cost,
    wavefront_to,
)
from slam.grid import OccupancyGrid
from worlds.kinematics import odometry

EDGE_M = 0.15  # the pose and the goal stay this far inside the map's edges...
GROW_M = 0.5  # ...the map growing by whole steps of this on a side to keep them there


class RouteMapper:
    """A pose from the wheels, a map from range readings, and the route to a goal.

    ``size`` (m) of map centred on the start pose, ``resolution`` m per cell; the map
    grows (by ``GROW_M`` a side, to ``max_size``) when the pose or the goal comes within
    ``EDGE_M`` of its edge, so a goal beyond it is not "no way" (a goal beyond
    ``max_size`` is). ``radius``: the robot's, by which occupied cells are grown (to whole
    cells, rounded up); where that shows no way, the route is planned with it rounded to
    the nearest cell instead (``thin``): rounding up closes gaps the robot passes (a 12 cm
    gap for the e-puck's 3.7 cm on 2.5 cm cells), rounding down opens some it does not,
    so the thin walls are the fallback. ``waypoint_m``: how far
    along the route :meth:`route`'s waypoint lies; ``margin`` (m, 0: none): the route
    keeps off what is mapped where it can, a cell within it of a blocked one costing more
    (:func:`slam.geodesic.margin_cost`, a costmap's inflation), so it runs through the
    middle of a gap and round a corner with room. The route's length is then its cost:
    its length in metres, more where it passes near a wall.
    """

    def __init__(self, wheel_radius: float, axle: float, *, size: float = 2.5,
                 resolution: float = 0.025, radius: float = 0.037,
                 waypoint_m: float = 0.1, margin: float = 0.0, max_size: float = 10.0):
        if not (wheel_radius > 0 and axle > 0 and size > 0 and resolution > 0
                and radius >= 0 and waypoint_m > 0 and margin >= 0 and max_size >= size):
            raise ValueError(f"RouteMapper(wheel_radius={wheel_radius}, axle={axle}, "
                             f"size={size}, resolution={resolution}, radius={radius}, "
                             f"waypoint_m={waypoint_m}, margin={margin}, "
                             f"max_size={max_size}): expected sizes > 0, margin >= 0 and "
                             "max_size >= size")
        self.wheel_radius, self.axle = wheel_radius, axle
        self.size, self.resolution, self.radius = size, resolution, radius
        self.waypoint_m, self.margin, self.max_size = waypoint_m, margin, max_size
        self._thin_cells = int(math.floor(radius / resolution + 0.5))  # the thin walls
        self.reset()

    def reset(self) -> None:
        """Forget the map and the pose: the robot is at (0, 0, 0) of a new start frame."""
        self.pose = (0.0, 0.0, 0.0)
        self.grid = OccupancyGrid((self.size, self.size), self.resolution)
        self._occupied = np.zeros(self.grid.shape, bool)
        # the occupied cells grown by the radius, and (where that shows no way) by it
        # rounded to whole cells
        cells = [int(math.ceil(self.radius / self.resolution)), self._thin_cells]
        self._plans = [_Plan(k, self.margin, self.resolution)
                       for k in dict.fromkeys(cells)]
        self.thin = False  # whether the last route took the thin walls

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
        self._hold(self.pose[:2])
        self.grid.update(self.pose, np.asarray(ranges, float), np.asarray(angles, float),
                         max_range)
        occupied = self.grid.log_odds > 0
        if not np.array_equal(occupied, self._occupied):
            self._occupied = occupied
            for plan in self._plans:
                plan.walls_changed()

    def _hold(self, xy) -> bool:
        """Grow the map until ``xy`` lies ``EDGE_M`` inside its edges; False if that would
        take it past ``max_size`` (or ``xy`` is not a point)."""
        g, res = self.grid, self.resolution
        x, y = (float(v) for v in xy)
        if not (math.isfinite(x) and math.isfinite(y)):
            return False
        lo = g.origin
        hi = lo + np.array([g.shape[1], g.shape[0]]) * res
        step = int(math.ceil(GROW_M / res))

        def cells(short: float) -> int:  # whole steps of GROW_M to cover ``short`` m
            return step * math.ceil(short / GROW_M) if short > 0 else 0

        left, right = cells(lo[0] + EDGE_M - x), cells(x + EDGE_M - hi[0])
        below, above = cells(lo[1] + EDGE_M - y), cells(y + EDGE_M - hi[1])
        if not (left or right or below or above):
            return True
        rows, cols = g.shape[0] + below + above, g.shape[1] + left + right
        if max(rows, cols) * res > self.max_size + 1e-9:
            return False
        self.grid = g.padded((below, left), (above, right))
        self._occupied = self.grid.log_odds > 0
        for plan in self._plans:
            plan.forget()
        return True

    def route(self, goal: tuple[float, float]) -> tuple[float, tuple[float, float]]:
        """``(distance, waypoint)``: the route's length (m) from the pose to ``goal``
        through the map (``NO_WAY_M`` if the map shows none), and its point
        ``waypoint_m`` along (the pose itself when there is no way). The occupied cells
        are grown by the robot's radius; only when that shows no way are they grown by
        it rounded to whole cells (``thin``)."""
        here = self.pose[:2]
        if not (self._hold(goal) and self._hold(here)):
            return NO_WAY_M, here
        row, col, inside = self.grid.cells(np.asarray(goal, float)[None])
        if not inside[0]:
            return NO_WAY_M, here
        cell = (int(row[0]), int(col[0]))
        for plan in self._plans:
            way = plan.way(self, cell)
            if way is not None:
                self.thin = plan is not self._plans[0]
                d = distance_at(plan.field, self.grid, here)
                return min(d if math.isfinite(d) else way[0], NO_WAY_M), \
                    descend(plan.field, self.grid, way[1:], self.waypoint_m)
        self.thin = False
        return NO_WAY_M, here

    @property
    def replans(self) -> int:
        """How many wavefronts the routes have cost since the reset."""
        return sum(plan.replans for plan in self._plans)


class _Plan:
    """A distance field to the goal over the occupied cells grown by ``inflation`` cells
    (with the margin's costs), replanned lazily (see the module)."""

    def __init__(self, inflation: int, margin: float, resolution: float):
        self.inflation, self.margin, self.resolution = inflation, margin, resolution
        self.replans = 0
        self.forget()

    def forget(self) -> None:
        """Drop the field and the walls (a new map, or one that grew)."""
        self._wall: np.ndarray | None = None
        self._cost: np.ndarray | None = None
        self._planned_wall: np.ndarray | None = None
        self.field: np.ndarray | None = None
        self._goal_cell: tuple[int, int] | None = None
        self._exact_below = 0.0  # m: the field's values below this are exact
        self._full = False  # whether the last plan swept the whole map

    def walls_changed(self) -> None:
        self._wall = None  # grown again when next asked for

    def _walls(self, occupied: np.ndarray) -> np.ndarray:
        if self._wall is None:
            self._wall = grown(occupied, self.inflation)
            if self.margin > 0:
                self._cost = margin_cost(self._wall, self.resolution, self.margin)
        return self._wall

    def way(self, m: RouteMapper, cell: tuple[int, int]):
        """Where the robot joins the field's shortest paths to ``cell`` (see
        :func:`slam.geodesic.entry`), replanned if stale; None: no way."""
        wall = self._walls(m._occupied)
        way = self._entry(m) if cell == self._goal_cell else None
        if cell != self._goal_cell or self._stale(way, wall):
            self._plan(m, cell, wall)
            way = self._entry(m)
        if way is None and not self._full:
            self._plan(m, cell, wall, full=True)  # the partial field may not reach the robot
            way = self._entry(m)
        return way

    def _entry(self, m: RouteMapper):
        return entry(self.field, m.grid, m.pose[:2], m.radius)

    def _stale(self, way, wall: np.ndarray) -> bool:
        """Whether the field must be replanned for the robot where it is now."""
        walls_moved = wall is not self._planned_wall
        if way is None:  # no way from here: replan, unless nothing changed since a full plan
            return walls_moved or not self._full
        if not way[0] < self._exact_below - self.resolution:
            return True  # the robot has left the part of the field that is exact
        if not walls_moved:
            return False
        new = wall & ~self._planned_wall
        if self.margin > 0 and new.any():  # the costs rose within the margin of new walls
            new = grown(new, int(math.ceil(self.margin / self.resolution)))
        # the robot's way runs through cells whose distance is below its own
        return bool(new.any() and (self.field[new] <= way[0]).any())

    def _plan(self, m: RouteMapper, goal_cell: tuple[int, int], wall: np.ndarray,
              full: bool = False) -> None:
        open_goal = wall.copy()
        open_goal[goal_cell] = False
        d = np.full(m.grid.shape, np.inf)
        d[goal_cell] = 0.0
        row, col, inside = m.grid.cells(np.asarray(m.pose[:2], float)[None])
        # swept until the robot's cell (and a margin about it) is exact, or everywhere
        here = (int(row[0]), int(col[0])) if inside[0] and not full else None
        self.field, self._exact_below = wavefront_to(d, self.resolution, open_goal, here,
                                                     self._cost)
        self._goal_cell, self._planned_wall = goal_cell, wall
        self._full = here is None
        self.replans += 1


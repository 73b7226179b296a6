"""A planning problem: the world's free space as a grid, a start and a goal; and a plan."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


@dataclass
class Plan:
    path: list[tuple[float, float]] | None  # start ... goal, or None: no path found
    plan_ms: float
    reason: str = ""  # why there is no path
    cost: float | None = None  # the planner's own measure of the path (grid search: m)

    @property
    def length(self) -> float:
        if not self.path:
            return math.inf
        return float(sum(math.dist(a, b) for a, b in zip(self.path[:-1], self.path[1:],
                                                         strict=True)))


@dataclass
class Problem:
    """``blocked[row, col]``: the robot's centre may not be in that cell (obstacles and
    walls inflated by its radius). Cell (0, 0) has its corner at ``origin``."""

    blocked: np.ndarray
    resolution: float
    origin: tuple[float, float]
    start: tuple[float, float]
    goal: tuple[float, float]
    seed: int = 0
    time_limit: float = 1.0  # s, for the planners that search until a deadline
    _dist: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for name in ("start", "goal"):
            if not self.is_free(getattr(self, name)):
                raise ValueError(f"the {name} {tuple(round(v, 3) for v in getattr(self, name))}"
                                 " is inside an obstacle or a wall (inflated by the robot's "
                                 "radius)")

    @property
    def size(self) -> tuple[float, float]:
        return (self.blocked.shape[1] * self.resolution, self.blocked.shape[0] * self.resolution)

    def cell(self, xy) -> tuple[int, int]:
        return (int((xy[1] - self.origin[1]) // self.resolution),
                int((xy[0] - self.origin[0]) // self.resolution))

    def centre(self, rc) -> tuple[float, float]:
        return (self.origin[0] + (rc[1] + 0.5) * self.resolution,
                self.origin[1] + (rc[0] + 0.5) * self.resolution)

    def is_free(self, xy) -> bool:
        r, c = self.cell(xy)
        h, w = self.blocked.shape
        return 0 <= r < h and 0 <= c < w and not self.blocked[r, c]

    def segment_free(self, a, b) -> bool:
        """Every point of the segment a-b is free (checked at a third of a cell)."""
        n = max(2, int(math.dist(a, b) / (self.resolution / 3)) + 1)
        xs, ys = np.linspace(a[0], b[0], n), np.linspace(a[1], b[1], n)
        rows = ((ys - self.origin[1]) // self.resolution).astype(int)
        cols = ((xs - self.origin[0]) // self.resolution).astype(int)
        h, w = self.blocked.shape
        if rows.min() < 0 or cols.min() < 0 or rows.max() >= h or cols.max() >= w:
            return False
        return not self.blocked[rows, cols].any()

    def clearance(self) -> np.ndarray:
        """Metres from each cell to the nearest blocked cell (0 inside one)."""
        if self._dist is None:
            from slam.geodesic import wavefront  # the same 8-connected relaxation

            d = wavefront(np.where(self.blocked, 0.0, np.inf), self.resolution)
            self._dist = d
        return self._dist

    @classmethod
    def from_layout(cls, world, layout, start, goal, robot_radius: float,
                    resolution: float = 0.01, **kw) -> Problem:
        """The world's arena and the layout's obstacles, inflated by ``robot_radius``."""
        from worlds.layout import footprint_distance

        w, h = world.arena.size
        shape = (int(math.ceil(h / resolution)), int(math.ceil(w / resolution)))
        origin = (-w / 2, -h / 2)
        rows, cols = np.indices(shape)
        pts = np.stack([origin[0] + (cols + 0.5) * resolution,
                        origin[1] + (rows + 0.5) * resolution], -1).reshape(-1, 2)
        near_wall = ((np.abs(pts[:, 0]) > w / 2 - robot_radius)
                     | (np.abs(pts[:, 1]) > h / 2 - robot_radius))
        blocked = near_wall
        for ob in layout.obstacles:
            blocked = blocked | (footprint_distance(pts, ob) < robot_radius)
        return cls(blocked.reshape(shape), resolution, origin, tuple(start), tuple(goal), **kw)

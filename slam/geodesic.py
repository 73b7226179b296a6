"""Geodesic (path) distance on a SLAM map: how far the goal is for a robot that must go
round what the map knows to be occupied. Unknown cells count as free (the optimistic
choice: exploring them may open a way); occupied ones are inflated by the robot's radius.

Computed as a wavefront from the goal: each sweep relaxes every cell from its 8
neighbours (cost one cell straight, sqrt 2 diagonally) until nothing changes.
"""

from __future__ import annotations

import numpy as np

from slam.grid import OccupancyGrid

_MOVES = [(dr, dc, float(np.hypot(dr, dc))) for dr in (-1, 0, 1) for dc in (-1, 0, 1)
          if (dr, dc) != (0, 0)]


def blocked(grid: OccupancyGrid, radius: float = 0.0) -> np.ndarray:
    """Cells the robot's centre cannot occupy: occupied (log-odds > 0), grown by
    ``radius`` m."""
    occ = grid.log_odds > 0
    k = int(np.ceil(radius / grid.resolution))
    if k == 0:
        return occ
    out = occ.copy()
    for dr in range(-k, k + 1):
        for dc in range(-k, k + 1):
            if dr * dr + dc * dc <= k * k:
                out |= np.roll(np.roll(occ, dr, 0), dc, 1)
    return out


def wavefront(d: np.ndarray, resolution: float, walls: np.ndarray | None = None,
              max_sweeps: int | None = None) -> np.ndarray:
    """Relax ``d`` (0 at the sources, inf elsewhere) until every cell holds its 8-connected
    path distance in metres to the nearest source, never through ``walls``."""
    h, w = d.shape
    for _ in range(max_sweeps or (h + w) * 2):
        new = d.copy()
        for dr, dc, cost in _MOVES:
            src = d[max(0, -dr):h - max(0, dr), max(0, -dc):w - max(0, dc)]
            dst = new[max(0, dr):h - max(0, -dr), max(0, dc):w - max(0, -dc)]
            np.minimum(dst, src + cost * resolution, out=dst)
        if walls is not None:
            new[walls] = np.inf
        if np.array_equal(new, d):
            break
        d = new
    return d


def distance_field(grid: OccupancyGrid, goal_xy, radius: float = 0.0,
                   max_sweeps: int | None = None) -> np.ndarray:
    """Metres from every cell to ``goal_xy`` through unblocked cells (inf: unreachable)."""
    wall = blocked(grid, radius)
    d = np.full(grid.shape, np.inf)
    row, col, inside = grid.cells(np.asarray(goal_xy, float)[None])
    if not inside[0]:
        raise ValueError(f"goal {tuple(goal_xy)} is outside the map")
    d[row[0], col[0]] = 0.0
    wall[row[0], col[0]] = False
    return wavefront(d, grid.resolution, wall, max_sweeps)


def geodesic(grid: OccupancyGrid, start_xy, goal_xy, radius: float = 0.0) -> float:
    """The path distance from ``start_xy`` to ``goal_xy`` (m; inf when walled off)."""
    d = distance_field(grid, goal_xy, radius)
    row, col, inside = grid.cells(np.asarray(start_xy, float)[None])
    return float(d[row[0], col[0]]) if inside[0] else float("inf")

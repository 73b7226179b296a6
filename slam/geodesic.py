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
    way = entry(distance_field(grid, goal_xy, radius), grid, start_xy, 0.0)
    return way[0] if way is not None else float("inf")


def entry(field: np.ndarray, grid: OccupancyGrid, xy, radius: float) -> tuple[
        float, int, int] | None:
    """Where a robot at ``xy`` joins the shortest paths of ``field``: ``(distance, row,
    col)``, the distance to the goal through that cell. Its own cell when the field
    reaches it; else, as when the robot stands inside the inflation of an obstacle it
    has just seen, the best reachable cell within ``radius`` m (and the way to it).
    ``None``: no way known."""
    row, col, inside = grid.cells(np.asarray(xy, float)[None])
    if not inside[0]:
        return None
    r, c = int(row[0]), int(col[0])
    if np.isfinite(field[r, c]):
        return float(field[r, c]), r, c
    k = int(np.ceil(radius / grid.resolution))
    r0, r1, c0, c1 = max(0, r - k), min(field.shape[0], r + k + 1), max(0, c - k), \
        min(field.shape[1], c + k + 1)
    rows, cols = np.mgrid[r0:r1, c0:c1]
    cost = field[r0:r1, c0:c1] + np.hypot(rows - r, cols - c) * grid.resolution
    cost[np.hypot(rows - r, cols - c) > k] = np.inf
    i = int(np.argmin(cost))
    if not np.isfinite(cost.flat[i]):
        return None
    return float(cost.flat[i]), int(rows.flat[i]), int(cols.flat[i])


def descend(field: np.ndarray, grid: OccupancyGrid, cell: tuple[int, int],
            length: float) -> tuple[float, float]:
    """The point ``length`` m along the shortest path from ``cell`` down ``field`` (a
    :func:`distance_field`): the waypoint of Dijkstra's path on the map, which moves as
    the map grows. It stops early at the goal."""
    r, c = cell
    h, w = field.shape
    for _ in range(max(1, int(round(length / grid.resolution)))):
        best = min(((field[r + dr, c + dc], r + dr, c + dc) for dr, dc, _ in _MOVES
                    if 0 <= r + dr < h and 0 <= c + dc < w), default=(np.inf, r, c))
        if not best[0] < field[r, c]:
            break  # the goal: stop here
        r, c = best[1], best[2]
    res = grid.resolution
    return (float(grid.origin[0] + (c + 0.5) * res), float(grid.origin[1] + (r + 0.5) * res))

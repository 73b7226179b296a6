"""Geodesic (path) distance on a SLAM map: how far the goal is for a robot that must go
round what the map knows to be occupied. Unknown cells count as free (the optimistic
choice: exploring them may open a way); occupied ones are inflated by the robot's radius.

Computed as a wavefront from the goal: each sweep relaxes every cell from its 8
neighbours (cost one cell straight, sqrt 2 diagonally) until nothing changes.
"""

from __future__ import annotations

import numpy as np

from slam.grid import OccupancyGrid

NO_WAY_M = 10.0  # the path distance reported for a goal the map shows no way to

_MOVES = [(dr, dc, float(np.hypot(dr, dc))) for dr in (-1, 0, 1) for dc in (-1, 0, 1)
          if (dr, dc) != (0, 0)]


def blocked(grid: OccupancyGrid, radius: float = 0.0) -> np.ndarray:
    """Cells the robot's centre cannot occupy: occupied (log-odds > 0), grown by
    ``radius`` m."""
    return grown(grid.log_odds > 0, int(np.ceil(radius / grid.resolution)))


def grown(cells: np.ndarray, k: int) -> np.ndarray:
    """``cells`` grown by a disc of ``k`` cells (the map's edges wrap)."""
    if k == 0:
        return cells
    h, w = cells.shape
    padded = np.pad(cells, k, mode="wrap")  # a shifted window of it is np.roll's result
    out = cells.copy()
    for dr in range(-k, k + 1):
        for dc in range(-k, k + 1):
            if dr * dr + dc * dc <= k * k:
                out |= padded[k - dr:k - dr + h, k - dc:k - dc + w]
    return out


def _moves(shape, resolution: float, cell_cost: np.ndarray | None):
    h, w = shape
    moves = []
    for dr, dc, cost in _MOVES:
        a = (slice(max(0, -dr), h - max(0, dr)), slice(max(0, -dc), w - max(0, dc)))
        b = (slice(max(0, dr), h - max(0, -dr)), slice(max(0, dc), w - max(0, -dc)))
        step = cost * resolution if cell_cost is None else \
            cost * resolution * 0.5 * (cell_cost[a] + cell_cost[b])
        moves.append((a, b, step))
    return moves


def _sweep(d: np.ndarray, moves, walls: np.ndarray | None) -> np.ndarray:
    new = d.copy()
    for a, b, step in moves:
        np.minimum(new[b], d[a] + step, out=new[b])
    if walls is not None:
        new[walls] = np.inf
    return new


def wavefront(d: np.ndarray, resolution: float, walls: np.ndarray | None = None,
              max_sweeps: int | None = None, cell_cost: np.ndarray | None = None
              ) -> np.ndarray:
    """Relax ``d`` (0 at the sources, inf elsewhere) until every cell holds its 8-connected
    path distance in metres to the nearest source, never through ``walls``. With
    ``cell_cost`` (>= 1 per cell) a move costs its length times the mean of its two
    cells' costs."""
    moves = _moves(d.shape, resolution, cell_cost)
    for _ in range(max_sweeps or sum(d.shape) * 2):
        new = _sweep(d, moves, walls)
        if np.array_equal(new, d):
            break
        d = new
    return d


def wavefront_to(d: np.ndarray, resolution: float, walls: np.ndarray | None,
                 cell: tuple[int, int] | None, cell_cost: np.ndarray | None = None
                 ) -> tuple[np.ndarray, float]:
    """:func:`wavefront` stopped once ``cell`` and every cell as near the sources are
    exact: ``(field, exact_below)``, where every cell whose value is below
    ``exact_below`` m holds its exact distance (after k sweeps every path of at most k
    moves is relaxed, and since no move costs less than its length, so is every distance
    under k cells). The rest may be over-estimates or inf. Near sources cost a few
    sweeps, not the whole map's. ``cell=None``: the whole field, exact everywhere.
    ``cell_cost`` (>= 1 per cell, as :func:`wavefront`'s) weighs the moves."""
    moves = _moves(d.shape, resolution, cell_cost)
    limit = sum(d.shape) * 2
    for k in range(1, limit + 1):
        new = _sweep(d, moves, walls)
        if np.array_equal(new, d):
            return new, np.inf  # converged everywhere
        d = new
        if cell is not None and np.isfinite(d[cell]) and \
                k * resolution > d[cell] + 2 * resolution:
            return d, k * resolution
    return d, np.inf


def _cell(grid: OccupancyGrid, xy) -> tuple[int, int]:
    row, col, inside = grid.cells(np.asarray(xy, float)[None])
    if not inside[0]:
        raise ValueError(f"goal {tuple(xy)} is outside the map")
    return int(row[0]), int(col[0])


def _seen_box(grid: OccupancyGrid, cell: tuple[int, int], radius: float) -> tuple[
        slice, slice]:
    """The bounding box of the seen cells and ``cell``, grown by ``radius`` and 2 cells."""
    seen = grid.log_odds != 0
    rows = [cell[0], *np.flatnonzero(seen.any(1))[[0, -1]]] if seen.any() else [cell[0]]
    cols = [cell[1], *np.flatnonzero(seen.any(0))[[0, -1]]] if seen.any() else [cell[1]]
    r0, r1, c0, c1 = min(rows), max(rows), min(cols), max(cols)
    m = int(np.ceil(radius / grid.resolution)) + 2
    return (slice(max(0, int(r0) - m), int(r1) + m + 1),
            slice(max(0, int(c0) - m), int(c1) + m + 1))


MARGIN_GAIN = 2.0  # a cell touching the blocked ones costs this much more than open space


def margin_cost(wall: np.ndarray, resolution: float, margin: float) -> np.ndarray:
    """Per-cell cost ``1 + MARGIN_GAIN (1 - gap / margin)`` for free cells within
    ``margin`` m of a blocked one (1 beyond): paths keep off obstacles where they can,
    through the middle of a gap, round a corner with room, as a costmap's inflation."""
    k = int(np.ceil(margin / resolution))
    gap = wavefront(np.where(wall, 0.0, np.inf), resolution, max_sweeps=k + 1)
    return 1.0 + MARGIN_GAIN * np.clip(1.0 - gap / margin, 0.0, 1.0)


def distance_field(grid: OccupancyGrid, goal_xy, radius: float = 0.0,
                   max_sweeps: int | None = None, crop: bool = False,
                   margin: float = 0.0) -> np.ndarray:
    """Metres from every cell to ``goal_xy`` through unblocked cells (inf: unreachable);
    with ``margin``, paths near obstacles cost more (:func:`margin_cost`).

    With ``crop`` the wavefront runs only over the bounding box of the cells the map has
    seen and the goal, grown by the inflation and two cells (inf outside it): no way is
    offered through space beyond all the lidar has reached. On a map whose seen part is
    walled in, as in an arena, the field is the whole grid's, at a fraction of its cost
    (``bench/slam_plan_cost.py``)."""
    cell = _cell(grid, goal_xy)
    box = _seen_box(grid, cell, radius) if crop else (slice(None), slice(None))
    return _field(grid, cell, blocked(grid, radius), box, margin, max_sweeps)


def _field(grid: OccupancyGrid, cell: tuple[int, int], wall: np.ndarray,
           box: tuple[slice, slice], margin: float, max_sweeps: int | None = None
           ) -> np.ndarray:
    wall = wall.copy()
    wall[cell] = False
    d = np.full(grid.shape, np.inf)
    d[cell] = 0.0
    cost = margin_cost(wall[box], grid.resolution, margin) if margin > 0 else None
    d[box] = wavefront(d[box], grid.resolution, wall[box], max_sweeps, cost)
    return d


class FieldCache:
    """:func:`distance_field`, cropped to the seen box and recomputed only when the goal,
    the blocked cells or the box change: between two scans, and once the map has settled,
    the field is the one already known."""

    def __init__(self, radius: float = 0.0, margin: float = 0.0):
        self.radius, self.margin = radius, margin
        self._key: tuple | None = None
        self._field: np.ndarray | None = None

    def __call__(self, grid: OccupancyGrid, goal_xy) -> np.ndarray:
        cell = _cell(grid, goal_xy)
        box = _seen_box(grid, cell, self.radius)
        wall = blocked(grid, self.radius)
        key = (cell, box[0].start, box[0].stop, box[1].start, box[1].stop, wall.tobytes())
        if self._field is None or key != self._key:
            self._field = _field(grid, cell, wall, box, self.margin)
            self._key = key
        return self._field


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


def distance_at(field: np.ndarray, grid: OccupancyGrid, xy) -> float:
    """The path distance from the exact point ``xy``: the best of its cell's 8 neighbours
    and itself, each costing the straight line from ``xy`` to its centre. Unlike the
    cell's own value it changes smoothly as the robot moves within a cell (inf: none of
    them reached)."""
    row, col, inside = grid.cells(np.asarray(xy, float)[None])
    if not inside[0]:
        return float("inf")
    r, c = int(row[0]), int(col[0])
    rows, cols = np.mgrid[max(0, r - 1):min(field.shape[0], r + 2),
                          max(0, c - 1):min(field.shape[1], c + 2)]
    res = grid.resolution
    along = np.hypot(grid.origin[0] + (cols + 0.5) * res - xy[0],
                     grid.origin[1] + (rows + 0.5) * res - xy[1])
    return float(np.min(field[rows, cols] + along))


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

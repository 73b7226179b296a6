"""A log-odds occupancy grid, updated by range scans (inverse sensor model, ray traced)."""

from __future__ import annotations

import numpy as np

L_OCC = 0.85  # log-odds added to the cell a beam ends in (p ~ 0.70 per hit)
L_FREE = -0.4  # added to every cell a beam passes through (p ~ 0.40 per pass)
L_CLAMP = 8.0  # |log-odds| never exceeds this, so the map can still change its mind


class OccupancyGrid:
    """``shape`` cells of ``resolution`` m; cell (0, 0) has its corner at ``origin``."""

    def __init__(self, size: tuple[float, float], resolution: float = 0.02,
                 origin: tuple[float, float] | None = None):
        if resolution <= 0 or min(size) <= 0:
            raise ValueError(f"grid size {size} and resolution {resolution}: expected > 0")
        self.resolution = float(resolution)
        self.shape = (int(np.ceil(size[1] / resolution)), int(np.ceil(size[0] / resolution)))
        self.origin = np.array(origin if origin is not None else (-size[0] / 2, -size[1] / 2),
                               float)
        self.log_odds = np.zeros(self.shape, np.float32)

    def copy(self) -> OccupancyGrid:
        g = object.__new__(OccupancyGrid)
        g.resolution, g.shape, g.origin = self.resolution, self.shape, self.origin
        g.log_odds = self.log_odds.copy()
        return g

    def padded(self, before: tuple[int, int], after: tuple[int, int]) -> OccupancyGrid:
        """This grid with ``before`` (rows, cols) unknown cells added below and left of it
        and ``after`` above and right: the same cells at the same places, more room."""
        g = object.__new__(OccupancyGrid)
        g.resolution = self.resolution
        g.log_odds = np.pad(self.log_odds, ((before[0], after[0]), (before[1], after[1])))
        g.shape = g.log_odds.shape
        g.origin = self.origin - np.array([before[1], before[0]]) * self.resolution
        return g

    def cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(row, col, inside) of points ``xy`` (..., 2)."""
        ij = np.floor((xy - self.origin) / self.resolution).astype(np.int64)
        col, row = ij[..., 0], ij[..., 1]
        inside = (row >= 0) & (row < self.shape[0]) & (col >= 0) & (col < self.shape[1])
        return row, col, inside

    def probability(self) -> np.ndarray:
        return 1.0 / (1.0 + np.exp(-self.log_odds))

    def update(self, pose, ranges: np.ndarray, angles: np.ndarray, max_range: float) -> None:
        """Fold one scan taken at ``pose`` (x, y, theta) into the map: the cells each beam
        crosses become freer, the cell it ends in (if it hit something within
        ``max_range``) more occupied. Each cell counts once per scan."""
        x, y, th = pose
        r = np.minimum(np.asarray(ranges, float), max_range)
        a = th + np.asarray(angles, float)
        step = self.resolution * 0.75  # under a cell: a beam skips no cell it crosses
        t = np.arange(0.0, float(r.max()), step, dtype=np.float32)
        # points along every beam, stopping short of its end
        along = t[None, :] < (r[:, None] - step)
        px = x + t[None, :] * np.cos(a).astype(np.float32)[:, None]
        py = y + t[None, :] * np.sin(a).astype(np.float32)[:, None]
        row, col, inside = self.cells(np.stack([px, py], -1))
        keep = along & inside
        hits = np.asarray(ranges) < max_range
        ex, ey = x + r * np.cos(a), y + r * np.sin(a)
        erow, ecol, ein = self.cells(np.stack([ex, ey], -1))
        # each cell once per scan: mark, then add (a boolean scatter, no sort)
        free = np.zeros(self.shape, bool)
        free[row[keep], col[keep]] = True
        occ = np.zeros(self.shape, bool)
        occ[erow[hits & ein], ecol[hits & ein]] = True
        free &= ~occ
        lo = self.log_odds
        lo[free] += L_FREE
        lo[occ] += L_OCC
        np.clip(lo, -L_CLAMP, L_CLAMP, out=lo)

"""Scan matching: the pose near a guess that best explains a scan in a map.

A coarse-to-fine search as GMapping's: from the guess, try the 6 moves of +-step in x, y
and theta, keep the best, and halve the steps when none improves, down to a fraction of
a cell. All candidate poses of a round are scored in one vectorised call.
"""

from __future__ import annotations

import numpy as np

from slam.grid import OccupancyGrid
from slam.measurement import log_likelihood


def match(field: np.ndarray, grid: OccupancyGrid, guess, ranges, angles, max_range: float,
          step_xy: float = 0.04, step_th: float = 0.06, rounds: int = 40,
          min_xy: float | None = None) -> tuple[np.ndarray, float]:
    """``(pose, score)``: the best pose found from ``guess`` and its log-likelihood."""
    pose = np.asarray(guess, float).copy()
    score = float(log_likelihood(field, grid, pose[None], ranges, angles, max_range)[0])
    min_xy = grid.resolution / 4 if min_xy is None else min_xy
    moves = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]],
                     float)
    for _ in range(rounds):
        cand = pose + moves * np.array([step_xy, step_xy, step_th])
        scores = log_likelihood(field, grid, cand, ranges, angles, max_range)
        best = int(np.argmax(scores))
        if scores[best] > score + 1e-9:
            pose, score = cand[best], float(scores[best])
            continue
        if step_xy <= min_xy:
            break
        step_xy, step_th = step_xy / 2, step_th / 2
    return pose, score

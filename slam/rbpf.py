"""The Rao-Blackwellized particle filter of GMapping (Grisetti et al. 2007).

Each particle is a pose hypothesis with its own map. Per update: move every particle by
the odometry model; refine its pose by scan matching in its own map (the improved
proposal: the scan, not only the odometry, says where the robot went); weight it by how
well the scan fits there; resample only when the weights degenerate (N_eff below a
threshold); then fold the scan into each particle's map at its pose. As GMapping, the
scan is processed only once the robot has moved ``linear_update`` m or turned
``angular_update`` rad since the last processed one; in between, odometry alone moves the
particles (a standing robot re-reading the same scan adds nothing but cost).
"""

from __future__ import annotations

import numpy as np

from slam.grid import OccupancyGrid
from slam.measurement import blurred, log_likelihood
from slam.motion import OdometryModel
from slam.scan_match import match


class RBPF:
    def __init__(self, motion: OdometryModel, size: tuple[float, float],
                 resolution: float = 0.02, particles: int = 30, max_range: float = 3.5,
                 pose=(0.0, 0.0, 0.0), seed: int = 0, resample_ratio: float = 0.5,
                 temperature: float = 0.05, match_after: int = 3,
                 linear_update: float = 0.02, angular_update: float = 0.05):
        """``temperature`` flattens the scan likelihood into a weight (beams are not
        independent: summed over 180 of them the raw likelihood would make every update
        a resampling); ``match_after``: scans folded in before scan matching starts."""
        if particles < 1:
            raise ValueError(f"particles={particles}: expected >= 1")
        self.motion, self.max_range = motion, max_range
        self.rng = np.random.default_rng(seed)
        self.poses = np.tile(np.asarray(pose, float), (particles, 1))
        self.weights = np.full(particles, 1.0 / particles)
        self.maps = [OccupancyGrid(size, resolution) for _ in range(particles)]
        self.resample_ratio, self.temperature = resample_ratio, temperature
        self.match_after = match_after
        self.linear_update, self.angular_update = linear_update, angular_update
        self._moved = np.inf  # the first scan is always processed
        self._turned = 0.0
        self.updates = self.resamples = self.steps = 0
        self.n_eff_history: list[float] = []

    @property
    def n_eff(self) -> float:
        return float(1.0 / np.sum(self.weights ** 2))

    def best(self) -> int:
        return int(np.argmax(self.weights))

    def pose(self) -> np.ndarray:
        """The pose of the heaviest particle."""
        return self.poses[self.best()].copy()

    def map(self) -> OccupancyGrid:
        return self.maps[self.best()]

    def update(self, d_left: float, d_right: float, ranges, angles) -> dict:
        """One filter step: wheel increments (rad) since the last, and the new scan."""
        ranges, angles = np.asarray(ranges, float), np.asarray(angles, float)
        self.steps += 1
        if d_left or d_right or self.updates == 0:
            self.poses = self.motion.sample(self.poses, d_left, d_right, self.rng)
        r, b = self.motion.wheel_radius, self.motion.axle
        self._moved += r * (abs(d_left) + abs(d_right)) / 2
        self._turned += abs(r * (d_right - d_left) / b)
        if self._moved < self.linear_update and self._turned < self.angular_update:
            return {"n_eff": self.n_eff, "resampled": False, "processed": False}
        self._moved = self._turned = 0.0
        if self.updates >= self.match_after:
            logw = np.empty(len(self.poses))
            for i, grid in enumerate(self.maps):
                field = blurred(grid)
                self.poses[i], _ = match(field, grid, self.poses[i], ranges, angles,
                                         self.max_range)
                logw[i] = log_likelihood(field, grid, self.poses[i][None], ranges, angles,
                                         self.max_range)[0]
            logw = np.log(self.weights) + self.temperature * (logw - logw.max())
            w = np.exp(logw - logw.max())
            self.weights = w / w.sum()
        n_eff = self.n_eff
        self.n_eff_history.append(n_eff)
        resampled = False
        if n_eff < self.resample_ratio * len(self.poses):
            self._resample()
            resampled = True
        for pose, grid in zip(self.poses, self.maps, strict=True):
            grid.update(pose, ranges, angles, self.max_range)
        self.updates += 1
        return {"n_eff": n_eff, "resampled": resampled, "processed": True}

    def _resample(self) -> None:
        """Systematic resampling: low variance, each map copied with its particle."""
        n = len(self.weights)
        positions = (self.rng.random() + np.arange(n)) / n
        idx = np.minimum(np.searchsorted(np.cumsum(self.weights), positions), n - 1)
        self.poses = self.poses[idx].copy()
        self.maps = [self.maps[i].copy() for i in idx]
        self.weights = np.full(n, 1.0 / n)
        self.resamples += 1

"""Distance sensors as Webots' ``DistanceSensor``: rays cast in batches, combined by type.

A sensor casts ``rays`` rays along its +x, spread over a cone of ``aperture`` radians
(one ray: the axis; more: the axis's cone, evenly around it), and turns the distance into
a value through its lookup table, then rounds it to ``resolution`` (-1: none). Types:

- ``generic``, ``infra-red``, ``laser``: the mean distance of the rays (Webots weighs
  them by a Gaussian of their angle; zenbots weighs them equally);
- ``sonar``: the nearest ray whose hit surface faces it within 22.5 degrees (a sonar's
  echo is lost otherwise, as in Webots); no such ray reads the table's range.

Sensors of one robot on one link with one configuration share one ray batch and one
vectorised lookup (the e-puck's eight IR sensors are one batch).
"""

from __future__ import annotations

import math

import numpy as np

from worlds.devices import LookupTable

TYPES = ("generic", "infra-red", "sonar", "laser")
SONAR_INCIDENCE = math.radians(22.5)


def ray_directions(rays: int, aperture: float) -> np.ndarray:
    """Unit ray directions in the sensor frame (+x forward): ``rays`` x 3."""
    if rays == 1:
        return np.array([[1.0, 0.0, 0.0]])
    half = aperture / 2
    angles = 2 * math.pi * np.arange(rays) / rays
    return np.stack([np.full(rays, math.cos(half)), math.sin(half) * np.cos(angles),
                     math.sin(half) * np.sin(angles)], axis=1)


class RayGroup:
    """The sensors of one link that share a configuration: their rays and their table."""

    def __init__(self, link: int, rows, kind: str = "generic", rays: int = 1,
                 aperture: float = 0.0, resolution: float = -1.0):
        self.link, self.rows = link, [tuple(map(float, r)) for r in rows]
        self.kind, self.rays, self.aperture, self.resolution = kind, rays, aperture, resolution
        self.table = LookupTable(self.rows)
        self.names: list[str] = []
        self.ray_from: list[tuple] = []
        self.ray_to: list[tuple] = []
        self._dirs: list[np.ndarray] = []  # each ray's direction in the link's frame
        self.reader = None  # the (names, read) pair the robot registered for this group

    @property
    def key(self) -> tuple:
        return (self.link, tuple(self.rows), self.kind, self.rays, self.aperture,
                self.resolution)

    def add(self, name: str, start: np.ndarray, rotation: np.ndarray) -> None:
        dirs = ray_directions(self.rays, self.aperture) @ rotation.T
        self.names.append(name)
        for d in dirs:
            self.ray_from.append(tuple(start.tolist()))
            self.ray_to.append(tuple((start + d * self.table.max_range).tolist()))
            self._dirs.append(d)

    def remove(self, name: str) -> None:
        i = self.names.index(name)
        del self.names[i]
        cut = slice(i * self.rays, (i + 1) * self.rays)
        del self.ray_from[cut], self.ray_to[cut], self._dirs[cut]

    def distances(self, hits, frame_rotation: np.ndarray) -> np.ndarray:
        """Each sensor's distance from PyBullet's ``rayTestBatch`` results."""
        top = self.table.max_range
        d = np.array([h[2] * top if h[0] >= 0 else top for h in hits])
        if self.kind != "sonar":
            return d if self.rays == 1 else d.reshape(len(self.names), self.rays).mean(axis=1)
        d = d.reshape(len(self.names), self.rays)
        normals = np.array([h[4] for h in hits]).reshape(len(self.names), self.rays, 3)
        world = (np.array(self._dirs) @ frame_rotation.T).reshape(len(self.names), self.rays, 3)
        facing = -(normals * world).sum(axis=2) >= math.cos(SONAR_INCIDENCE)
        return np.where(facing, d, top).min(axis=1)

    def values(self, distances: np.ndarray, rng) -> list[float]:
        v = self.table(distances, rng)
        if self.resolution > 0:
            v = np.round(v / self.resolution) * self.resolution
        return v.tolist()

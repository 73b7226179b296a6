"""The body's free travel straight ahead, against what the range sensors saw lately.

A robot with a few narrow beams (the e-puck's 8 IR sensors) is blind between them: the
end of a 2 cm wall can sit 60-75 degrees off its heading, between the +-46 and +-90
degree beams, and a turn or a drive brings it into the body's path while no beam sees
it. :class:`HitMemory` keeps the hit points of the last few control steps in the
odometry frame and answers how far the body can move straight ahead before touching
one: a local obstacle memory, as a navigation stack's costmap keeps marks its sensors
no longer see. It catches what a beam saw a moment earlier, not a corner no beam ever
touched; it reads only the robot's own pose and sensors.
"""

from __future__ import annotations

import math
from collections import deque

import numpy as np


class HitMemory:
    """Hit points of the last ``steps`` control steps (m, odometry frame), and the free
    travel they leave a disc of ``radius`` (the body and a margin) driving straight."""

    def __init__(self, radius: float, steps: int = 90, reach: float = 0.1):
        if not (radius > 0 and reach > 0 and type(steps) is int and steps > 0):
            raise ValueError(f"HitMemory(radius={radius}, steps={steps}, reach={reach}): "
                             "expected a radius and a reach > 0 m and steps an int > 0")
        self.radius, self.steps, self.reach = radius, steps, reach
        self._hits: deque[np.ndarray] = deque(maxlen=steps)

    def reset(self) -> None:
        self._hits.clear()

    def add(self, pose: tuple[float, float, float], ranges, angles) -> None:
        """One step's hits: ``ranges`` (m, inf for none) at ``angles`` (rad) from the
        robot's centre, taken at ``pose``."""
        r, a = np.asarray(ranges, float), np.asarray(angles, float)
        seen = np.isfinite(r)
        x, y, th = pose
        r, a = r[seen], a[seen] + th
        self._hits.append(np.column_stack([x + r * np.cos(a), y + r * np.sin(a)]))

    def travel(self, pose: tuple[float, float, float]) -> float:
        """m the disc at ``pose`` can move along its heading before it touches a
        remembered hit, up to ``reach`` (0 when one is already inside its front half)."""
        if not self._hits:
            return self.reach
        pts = np.concatenate(self._hits)
        if not len(pts):
            return self.reach
        x, y, th = pose
        dx, dy = pts[:, 0] - x, pts[:, 1] - y
        c, s = math.cos(th), math.sin(th)
        ahead, side = c * dx + s * dy, c * dy - s * dx
        hit = (ahead > 0) & (np.abs(side) < self.radius)
        if not hit.any():
            return self.reach
        free = ahead[hit] - np.sqrt(self.radius ** 2 - side[hit] ** 2)
        return float(min(max(free.min(), 0.0), self.reach))

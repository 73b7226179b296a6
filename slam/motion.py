"""The odometry motion model: wheel-encoder increments to a pose change, with noise.

The noise-free motion is :func:`worlds.kinematics.odometry` (an arc at constant wheel
speeds). Sampling perturbs each wheel's travel by a Gaussian whose std grows with the
distance travelled (``alpha_*``), which is how wheel slip and encoder error show.
"""

from __future__ import annotations

import numpy as np

from worlds.kinematics import odometry


class OdometryModel:
    def __init__(self, wheel_radius: float, axle: float, alpha_wheel: float = 0.05,
                 alpha_floor: float = 1e-4):
        """``alpha_wheel``: std of a wheel's travel per unit travelled; ``alpha_floor``:
        a constant std (rad) so a standing robot still explores a little."""
        self.wheel_radius, self.axle = wheel_radius, axle
        self.alpha_wheel, self.alpha_floor = alpha_wheel, alpha_floor

    def move(self, pose, d_left: float, d_right: float):
        """The noise-free pose after wheel increments (rad)."""
        return odometry(tuple(pose), d_left, d_right, self.wheel_radius, self.axle)

    def sample(self, poses: np.ndarray, d_left: float, d_right: float,
               rng: np.random.Generator) -> np.ndarray:
        """Each particle's pose (N, 3) moved by its own noisy copy of the increments."""
        n = len(poses)
        std_l = self.alpha_wheel * abs(d_left) + self.alpha_floor
        std_r = self.alpha_wheel * abs(d_right) + self.alpha_floor
        dl = d_left + std_l * rng.standard_normal(n)
        dr = d_right + std_r * rng.standard_normal(n)
        r, b = self.wheel_radius, self.axle
        sl, sr = dl * r, dr * r
        ds, dth = (sl + sr) / 2, (sr - sl) / b
        # the arc's chord: exact for constant wheel speeds, as kinematics.odometry
        mid = poses[:, 2] + dth / 2
        chord = np.where(np.abs(dth) > 1e-12, 2 * ds / np.where(dth == 0, 1, dth)
                         * np.sin(dth / 2), ds)
        out = poses.copy()
        out[:, 0] += chord * np.cos(mid)
        out[:, 1] += chord * np.sin(mid)
        out[:, 2] = np.arctan2(np.sin(poses[:, 2] + dth), np.cos(poses[:, 2] + dth))
        return out

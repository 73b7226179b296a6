"""The deepbots CartPole tutorial task, continuous action.

Observation (4 float32 values in [-1, 1], the tutorial's scaling, clipped): cart
position / 0.4, cart velocity / 0.2 m/s, pole angle / 0.23 rad, pole angular velocity
/ 1.5 rad/s. Velocities are finite differences of the position sensors over one control
step (0 at reset). Action: one value in [-1, 1], the cart velocity in units of
``CART_SPEED``. Reward +1 per step. Terminated when the pole leans more than 15 degrees
or ``|x| > 0.39`` m; truncated at 200 steps. Each episode starts with the pole tilted
by a uniform draw in ±0.05 rad from ``np_random``.
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

CART_SPEED = 1.0  # m/s for action 1
SCALE = np.array([0.4, 0.2, 0.23, 1.5])


class CartPoleTask:
    robot_def = "ROBOT"

    def setup_task(self) -> None:
        self.observation_space = spaces.Box(-1.0, 1.0, (4,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)
        self._prev: tuple[float, float] | None = None
        self._raw = (0.0, 0.0, 0.0, 0.0)

    def positions(self) -> list[float]:
        """[cart position (m), pole angle (rad)] of this step."""
        raise NotImplementedError

    def randomize_episode(self) -> None:
        pole = float(self.np_random.uniform(-0.05, 0.05))
        self.simulator.robots[self.robot_def].set_state(0.0, pole)

    def get_observations(self) -> np.ndarray:
        x, theta = self.positions()
        dt = self.timestep / 1000.0
        if self.episode_steps == 0 or self._prev is None:
            v = w = 0.0
        else:
            v, w = (x - self._prev[0]) / dt, (theta - self._prev[1]) / dt
        self._prev = (x, theta)
        self._raw = (x, v, theta, w)
        return np.clip(np.asarray(self._raw) / SCALE, -1.0, 1.0).astype(np.float32)

    def get_reward(self, action) -> float:
        return 1.0

    def is_terminated(self) -> bool:
        x, _, theta, _ = self._raw
        return abs(theta) > math.radians(15) or abs(x) > 0.39

    def get_info(self) -> dict:
        x, v, theta, w = self._raw
        return {"cart_position": x, "pole_angle": theta, "episode_steps": self.episode_steps}

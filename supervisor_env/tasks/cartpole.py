"""The deepbots CartPole tutorial task, continuous action.

Observation (4 float32 values in [-1, 1], the tutorial's scaling, clipped): cart
position / 0.4, cart velocity / 0.2 m/s, pole angle / 0.23 rad, pole angular velocity
/ 1.5 rad/s. Velocities are finite differences of the position sensors over one control
step (0 at reset). Action: one value in [-1, 1], the cart velocity in units of
``CART_SPEED`` (the controller clamps and scales it). Reward +1 per step. Terminated when
the pole leans more than 15 degrees or ``|x| > 0.39`` m; the registered env truncates at
200 steps. Each episode starts with the pole tilted by a uniform draw in ±0.05 rad from
``np_random``.

The robot's message is ``[cart position, pole angle]`` of
:class:`~robot_controller.controllers.cartpole.CartPoleController`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from supervisor_env.task import Task

SCALE = np.array([0.4, 0.2, 0.23, 1.5])


@dataclass(frozen=True)
class CartPoleState:
    x: float
    v: float
    theta: float
    w: float
    steps: int = 0


class CartPoleTask(Task):
    controller = "robot_controller.controllers.cartpole:CartPoleController"
    default_world = "cartpole"
    robot = "ROBOT"

    def __init__(self):
        self.observation_space = spaces.Box(-1.0, 1.0, (4,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (1,), dtype=np.float32)

    def reset(self, env) -> None:
        pole = float(env.np_random.uniform(-0.05, 0.05))
        env.simulator.robots[self.robot].set_joint("cart_to_pole", pole)

    def observe(self, env, message, previous, action):
        if len(message) != 2:
            raise ValueError(f"robot sent {len(message)} values, expected [cart position, "
                             "pole angle]")
        x, theta = message
        dt = env.timestep / 1000.0
        if previous is None:
            s = CartPoleState(x, 0.0, theta, 0.0)
        else:
            s = CartPoleState(x, (x - previous.x) / dt, theta, (theta - previous.theta) / dt,
                              previous.steps + 1)
        obs = np.clip(np.asarray((s.x, s.v, s.theta, s.w)) / SCALE, -1.0, 1.0)
        return obs.astype(np.float32), s

    def reward(self, state: CartPoleState) -> float:
        return 1.0

    def terminated(self, s: CartPoleState) -> bool:
        return abs(s.theta) > math.radians(15) or abs(s.x) > 0.39

    def info(self, s: CartPoleState) -> dict:
        return {"cart_position": s.x, "pole_angle": s.theta, "episode_steps": s.steps}

"""The deepbots CartPole tutorial task, continuous action, on the tutorial's robot.

Observation (4 float32 values in [-1, 1], the tutorial's scaling, clipped): the cart's x
over 0.4 m and its x velocity over 0.2 m/s (the ``ROBOT`` node, privileged), the pole angle
over 0.23 rad (the robot's message: ``polePosSensor``), and the pole end's angular velocity
about y over 1.5 rad/s (the ``POLE_ENDPOINT`` node). Action: one value in [-1, 1], the
wheels' velocity in units of their maximum (10 rad/s: 0.4 m/s). Reward +1 per step.
Terminated when the pole leans more than 15 degrees or ``|x| > 0.39`` m; the registered env
truncates at 200 steps. Each episode starts with the pole tilted by a uniform draw in
±0.05 rad from ``np_random``.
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
        env.simulator.robots[self.robot].set_joint("pole_hinge", pole)

    def observe(self, env, message, previous, action):
        if len(message) != 1:
            raise ValueError(f"robot sent {len(message)} values, expected the pole angle")
        cart = env.getFromDef(self.robot)
        x, v = cart.getPosition()[0], cart.getVelocity()[0]
        w = env.getFromDef("POLE_ENDPOINT").getVelocity()[4]
        s = CartPoleState(x, v, message[0], w, 0 if previous is None else previous.steps + 1)
        obs = np.clip(np.asarray((s.x, s.v, s.theta, s.w)) / SCALE, -1.0, 1.0)
        return obs.astype(np.float32), s

    def reward(self, state: CartPoleState) -> float:
        return 1.0

    def terminated(self, s: CartPoleState) -> bool:
        return abs(s.theta) > math.radians(15) or abs(s.x) > 0.39

    def info(self, s: CartPoleState) -> dict:
        return {"cart_position": s.x, "pole_angle": s.theta, "episode_steps": s.steps}

"""Drive the Husky to the goal without touching anything.

Observation (8 values in [-1, 1]): the five distance sensors over their 2 m range, the
goal's distance over 6 m, and the sine and cosine of its bearing from the robot's heading
(GPS and compass, the robot's own sensors). Reward: 10 per metre gained on the goal, -0.01
a step, +10 at the goal (within 0.5 m), -10 on a collision; both end the episode."""

import math

import numpy as np
from gymnasium import spaces

from supervisor_env import Task


class HuskyGoal(Task):
    def __init__(self, radius: float = 0.5):
        self.radius = radius
        self.observation_space = spaces.Box(-1, 1, (8,), dtype=np.float32)
        self.action_space = spaces.Box(-1, 1, (2,), dtype=np.float32)

    def observe(self, env, message, previous, action):
        *ranges, x, y, north_x, north_y = message
        gx, gy, _ = env.getFromDef("GOAL").getPosition()  # privileged access
        heading = math.atan2(north_x, north_y)  # the compass: yaw from +x
        distance = math.hypot(gx - x, gy - y)
        bearing = math.atan2(gy - y, gx - x) - heading
        obs = np.array([*(r / 2.0 for r in ranges), min(distance / 6.0, 1.0),
                        math.sin(bearing), math.cos(bearing)], dtype=np.float32)
        state = {"distance": distance,
                 "previous": distance if previous is None else previous["distance"],
                 "collided": env.simulator.robots["HUSKY"].collided}
        return np.clip(obs, -1, 1), state

    def reward(self, state):
        r = 10 * (state["previous"] - state["distance"]) - 0.01
        if state["distance"] < self.radius:
            r += 10
        if state["collided"]:
            r -= 10
        return r

    def terminated(self, state):
        return state["collided"] or state["distance"] < self.radius

    def info(self, state):
        return {"success": state["distance"] < self.radius, "collision": state["collided"],
                "distance": state["distance"]}

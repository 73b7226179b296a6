import numpy as np
from gymnasium import spaces

from supervisor_env import Task


class MyTask(Task):
    """Stay near the centre without touching anything; seen through the two front IRs."""

    def __init__(self, radius: float = 0.3):
        self.radius = radius
        self.observation_space = spaces.Box(0, 5000, (2,), dtype=np.float32)
        self.action_space = spaces.Box(-1, 1, (2,), dtype=np.float32)

    def observe(self, env, message, previous, action):
        x, y, _ = env.getFromDef("ME").getPosition()  # privileged access
        state = {"distance": float(np.hypot(x, y)),
                 "collided": env.simulator.robots["ME"].collided}
        return np.array(message, dtype=np.float32), state  # the message: the robot's numbers

    def reward(self, state):
        return -state["distance"]

    def terminated(self, state):
        return state["collided"] or state["distance"] > self.radius

    def info(self, state):
        return {"collision": state["collided"]}

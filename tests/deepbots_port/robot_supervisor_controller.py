"""A deepbots 1.0 RobotSupervisorEnv of the CartPole tutorial's shape (zenbots' own code):
``self.robot = self.getSelf()``, gymnasium spaces, a bang-bang policy. No main guard."""

import sys

import numpy as np
from gymnasium.spaces import Box, Discrete

from zenbots.deepbots.supervisor.controllers.robot_supervisor_env import RobotSupervisorEnv


class CartpoleRobot(RobotSupervisorEnv):
    def __init__(self):
        super().__init__()
        self.observation_space = Box(low=np.array([-0.4, -np.inf, -1.3, -np.inf]),
                                     high=np.array([0.4, np.inf, 1.3, np.inf]),
                                     dtype=np.float64)
        self.action_space = Discrete(2)
        self.robot = self.getSelf()  # rebinds self.robot: the env must not care
        self.pole = self.getDevice("polePosSensor")
        self.pole.enable(self.timestep)
        self.pole_endpoint = self.getFromDef("POLE_ENDPOINT")
        self.wheels = [self.getDevice(f"wheel{i}") for i in range(1, 5)]
        for w in self.wheels:
            w.setPosition(float("inf"))
            w.setVelocity(0.0)
        self.episode_score = 0

    def get_observations(self):
        return [self.robot.getPosition()[0], self.robot.getVelocity()[0],
                self.pole.getValue(), self.pole_endpoint.getVelocity()[4]]

    def get_default_observation(self):
        return [0.0] * self.observation_space.shape[0]

    def get_reward(self, action=None):
        return 1

    def is_done(self):
        return abs(self.pole.getValue()) > 0.2618 or \
            abs(self.robot.getPosition()[0]) > 0.39 or self.episode_score > 195

    def get_info(self):
        return None

    def apply_action(self, action):
        speed = 5.0 if int(action[0]) == 0 else -5.0
        for w in self.wheels:
            w.setPosition(float("inf"))
            w.setVelocity(speed)


env = CartpoleRobot()
episodes = int(sys.argv[1]) if len(sys.argv) > 1 else 3
for episode in range(episodes):
    observation = env.reset()
    env.episode_score = 0
    for _ in range(200):
        x, v, angle, w = observation
        observation, reward, done, info = env.step([0 if angle - 0.45 * w > 0 else 1])
        env.episode_score += reward
        if done:
            break
    print("Episode #", episode, "score:", env.episode_score, flush=True)
env.close()

"""A deepbots 1.0 CSVSupervisorEnv of the CartPole tutorial's shape (zenbots' own code): int
spaces, gym-era returns, a bang-bang policy instead of PPO. No main guard."""

import sys

from zenbots.deepbots.supervisor.controllers.csv_supervisor_env import CSVSupervisorEnv


class CartPoleSupervisor(CSVSupervisorEnv):
    def __init__(self):
        super().__init__()
        self.observation_space = 4  # ints, as the tutorial gives them
        self.action_space = 2
        self.robot = self.getFromDef("ROBOT")
        self.pole_endpoint = self.getFromDef("POLE_ENDPOINT")
        self.message = None
        self.episode_score = 0

    def get_observations(self):
        self.message = self.handle_receiver()
        assert self.message[1] == "ok"  # the word arrived as a word
        return [self.robot.getPosition()[0], self.robot.getVelocity()[0],
                float(self.message[0]), self.pole_endpoint.getVelocity()[4]]

    def get_default_observation(self):
        return [0.0] * self.observation_space

    def get_reward(self, action=None):
        return 1

    def is_done(self):
        angle = float(self.message[0]) if self.message else 0.0
        return abs(angle) > 0.2618 or abs(self.robot.getPosition()[0]) > 0.39 or \
            self.episode_score > 195

    def get_info(self):
        return None

    def render(self, mode="human"):
        pass


env = CartPoleSupervisor()
episodes = int(sys.argv[1]) if len(sys.argv) > 1 else 3
assert env.get_timestep() == env.timestep == 32
for episode in range(episodes):
    observation = env.reset()
    assert observation == [0.0] * 4  # deepbots' reset: the default observation
    env.episode_score = 0
    for _ in range(200):
        x, v, angle, w = observation
        # Webots' stepping: the angle is a step old, so the cart's terms keep it balanced
        action = 0 if angle - 0.45 * w - 0.3 * v - 0.1 * x > 0 else 1
        observation, reward, done, info = env.step([action])
        assert info is None and reward == 1.0
        env.episode_score += reward
        if done:
            break
    print("Episode #", episode, "score:", env.episode_score, flush=True)
env.close()

"""Shared by the agents tests: small spaces, a small DDPG config, and a 1-D corridor env."""

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from agents.presets import DDPGConfig

OBS = spaces.Box(-1, 1, (3,), np.float32)


ACT = spaces.Box(-1, 1, (2,), np.float32)


SMALL = DDPGConfig(actor_hidden=(16, 16), critic_hidden=(16, 16), critic_head=(8,),
                   warmup_steps=50, buffer_size=1000)


class Corridor(gym.Env):
    """Walk right to x >= 1 (terminated), or time out after 20 steps (truncated)."""

    observation_space = spaces.Box(-5, 5, (3,), np.float32)
    action_space = ACT

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x, self.t = float(self.np_random.uniform(-0.5, 0.5)), 0
        return self._obs(), {}

    def _obs(self):
        return np.array([self.x, self.t / 20, 1.0], np.float32)

    def step(self, action):
        self.x += 0.1 * float(action[0])
        self.t += 1
        done = self.x >= 1.0
        return self._obs(), float(done) - 0.01, done, self.t >= 20 and not done, {
            "success": done}


class Bumpy(Corridor):
    """Touches a wall at step 3 without ending; reaches the end if pushed hard enough."""

    def step(self, action):
        obs, r, done, trunc, info = super().step(action)
        return obs, r, done, trunc, {**info, "collision": self.t == 3}

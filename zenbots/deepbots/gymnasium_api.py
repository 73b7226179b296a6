"""A deepbots env with gymnasium's API, for libraries that need it (Stable-Baselines3 >= 2).

deepbots' envs speak gym 0.21's API: ``reset()`` returns the observation and ``step``
returns ``(observation, reward, done, info)``. Today's Stable-Baselines3 and sb3-contrib
call ``reset(seed=..., options=...)`` and expect ``(observation, info)`` and five-tuples.
A program written for gym 0.21 and SB3 1.x therefore needs this adapter (or its own
changes) on any machine, with or without Webots:

    from zenbots.deepbots.gymnasium_api import gymnasium_api
    MyEnv = gymnasium_api(MyEnv)  # the class, once, before it is built

``done`` becomes ``terminated`` (gym 0.21 did not split it; ``truncated`` is False), a
``None`` info becomes ``{}``, and a ``Box`` observation becomes an array of its dtype.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np


def gymnasium_api(cls: type) -> type:
    """A subclass of the deepbots env class ``cls`` with gymnasium's reset and step."""

    class Gymnasium(cls):
        def reset(self, *, seed: int | None = None, options: dict | None = None):
            if seed is not None:
                gym.Env.reset(self, seed=seed)  # np_random, as gymnasium's envs seed it
            return self._gymnasium_observation(cls.reset(self)), {}

        def step(self, action):
            obs, reward, done, info = cls.step(self, action)
            return self._gymnasium_observation(obs), float(reward), bool(done), False, \
                info if info is not None else {}

        def _gymnasium_observation(self, obs):
            space = getattr(self, "observation_space", None)
            if isinstance(space, gym.spaces.Box):
                return np.asarray(obs, dtype=space.dtype)
            return obs

    Gymnasium.__name__ = Gymnasium.__qualname__ = cls.__name__
    Gymnasium.__module__ = cls.__module__
    Gymnasium.__doc__ = cls.__doc__
    return Gymnasium

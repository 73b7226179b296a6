"""N envs behind gymnasium's vector API, in either scheme.

``make_vec("zenbots/EpuckNavigation-v0", 4, world=..., scheme="two-process")`` is a
:class:`gymnasium.vector.SyncVectorEnv` of four envs, each with its own simulator (and, in
the two-process scheme, its own robot-controller process and authenticated zenoh link).
Autoreset is gymnasium's default, ``AutoresetMode.NEXT_STEP``: the step after an episode
ends returns the reset observation (reward 0, not terminated). ``reset(seed=s)`` seeds the
sub-envs with ``s, s + 1, ...``, so sub-env ``i`` is bit for bit a separate env reset with
``s + i``. Stable-Baselines3 takes the same env functions: ``DummyVecEnv(env_fns(...))``.

This is the API, not yet the speed: the sub-envs step one after the other.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym


def env_fns(env_id: str, num_envs: int, **kw) -> list[Callable[[], gym.Env]]:
    """``num_envs`` functions that each make one env (``gymnasium.make(env_id, **kw)``)."""
    if not (isinstance(num_envs, int) and not isinstance(num_envs, bool) and num_envs >= 1):
        raise ValueError(f"num_envs={num_envs!r}: expected an int >= 1")
    import zenbots  # noqa: F401  (registers the tasks)

    return [lambda: gym.make(env_id, **kw) for _ in range(num_envs)]


def make_vec(env_id: str, num_envs: int, **kw) -> gym.vector.SyncVectorEnv:
    return gym.vector.SyncVectorEnv(env_fns(env_id, num_envs, **kw))

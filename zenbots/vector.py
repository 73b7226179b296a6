"""N envs behind gymnasium's vector API, in either scheme.

``make_vec("zenbots/EpuckNavigation-v0", 4, world=..., scheme="two-process")`` is a
:class:`LockstepVectorEnv` of four envs, each with its own simulator (and, in the
two-process scheme, its own robot-controller process and authenticated zenoh link).

Autoreset is gymnasium's default, ``AutoresetMode.NEXT_STEP``: the step after an episode
ends returns the reset observation (reward 0, not terminated). ``reset(seed=s)`` seeds the
sub-envs with ``s, s + 1, ...``, so sub-env ``i`` is bit for bit a separate env reset with
``s + i``. Stable-Baselines3 takes the same env functions: ``DummyVecEnv(env_fns(...))``.

Why not :class:`gymnasium.vector.SyncVectorEnv` alone: it steps the sub-envs one after
the other, so in the two-process scheme the supervisor idles through each robot's round
trip. :class:`LockstepVectorEnv` is a SyncVectorEnv that steps in three phases: every
sub-env's action goes out first (``act_ahead``), then each world advances as its robot's
commands arrive (``advance_ahead``), then the observations are read (``step``, through
the sub-env's wrappers). The robots work while the supervisor simulates the other worlds.
Why not :class:`gymnasium.vector.AsyncVectorEnv`: its workers are ``multiprocessing``
children, which under ``spawn`` or ``forkserver`` re-import the user's ``__main__`` (a
script without a main guard starts itself again), and under ``fork`` copy a process whose
zenoh and torch threads do not survive the copy.
"""

from __future__ import annotations

from collections.abc import Callable
from copy import deepcopy

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, SyncVectorEnv
from gymnasium.vector.utils import concatenate, iterate
from gymnasium.wrappers import OrderEnforcing, PassiveEnvChecker, TimeLimit

# wrappers that hand the action to the env unchanged: a sub-env under only these may be
# stepped ahead (its step then receives the very action object act_ahead was given)
PASS_THROUGH = (TimeLimit, OrderEnforcing, PassiveEnvChecker)


def check_num_envs(num_envs) -> int:
    if not (isinstance(num_envs, int) and not isinstance(num_envs, bool) and num_envs >= 1):
        raise ValueError(f"num_envs={num_envs!r}: expected an int >= 1")
    return num_envs


class EnvFn:
    """Makes one env, ``gymnasium.make(env_id, **kw)``, in this process or another: it
    registers zenbots' tasks first, so a Stable-Baselines3 SubprocVecEnv child finds them."""

    def __init__(self, env_id: str, **kw):
        self.env_id, self.kw = env_id, kw

    def __call__(self) -> gym.Env:
        import zenbots  # noqa: F401  (registers the tasks)

        return gym.make(self.env_id, **self.kw)


def env_fns(env_id: str, num_envs: int, **kw) -> list[EnvFn]:
    """``num_envs`` functions that each make one env (``gymnasium.make(env_id, **kw)``)."""
    check_num_envs(num_envs)
    return [EnvFn(env_id, **kw) for _ in range(num_envs)]


def _steps_ahead(env: gym.Env) -> bool:
    """Whether ``env`` can be stepped in phases: a zenbots env under pass-through wrappers."""
    while isinstance(env, gym.Wrapper):
        if type(env) not in PASS_THROUGH:
            return False
        env = env.env
    return hasattr(env, "act_ahead")


class LockstepVectorEnv(SyncVectorEnv):
    """A :class:`~gymnasium.vector.SyncVectorEnv` whose zenbots sub-envs step in phases
    (see the module's docstring); the results are those of SyncVectorEnv, bit for bit."""

    def __init__(self, env_fns: list[Callable[[], gym.Env]], **kw):
        kw.setdefault("autoreset_mode", AutoresetMode.NEXT_STEP)
        if kw["autoreset_mode"] == AutoresetMode.SAME_STEP:
            raise ValueError("autoreset_mode=SAME_STEP: LockstepVectorEnv resets in NEXT_STEP "
                             "mode, or not at all (DISABLED: reset with options={'reset_mask'})")
        super().__init__(env_fns, **kw)
        self._ahead = [_steps_ahead(e) for e in self.envs]

    def step(self, actions):
        acts = list(iterate(self.action_space, actions))
        resetting = self._autoreset_envs.copy()  # NEXT_STEP: reset now, the action ignored
        if self.autoreset_mode == AutoresetMode.DISABLED and resetting.any():
            raise RuntimeError(f"sub-envs {np.flatnonzero(resetting).tolist()}: their "
                               "episodes ended; reset them (options={'reset_mask': ...}) "
                               "before stepping (AutoresetMode.DISABLED)")
        going = [i for i, ok in enumerate(self._ahead) if ok and not resetting[i]]
        for i in going:
            _named(i, self.envs[i].unwrapped.act_ahead, acts[i])
        for i in going:
            _named(i, self.envs[i].unwrapped.advance_ahead)
        infos: dict = {}
        for i, env in enumerate(self.envs):
            if resetting[i]:
                self._env_obs[i], info = _named(i, env.reset)
                self._rewards[i], self._terminations[i], self._truncations[i] = 0.0, False, False
            else:
                (self._env_obs[i], self._rewards[i], self._terminations[i],
                 self._truncations[i], info) = _named(i, env.step, acts[i])
            infos = self._add_info(infos, info, i)
        self._observations = concatenate(self.single_observation_space, self._env_obs,
                                         self._observations)
        self._autoreset_envs = np.logical_or(self._terminations, self._truncations)
        return (deepcopy(self._observations) if self.copy else self._observations,
                np.copy(self._rewards), np.copy(self._terminations),
                np.copy(self._truncations), infos)


def _named(i: int, fn, *args):
    """``fn(*args)``; a transport failure names the sub-env (a vector env is never
    silently short of one)."""
    from transport.errors import TransportError

    try:
        return fn(*args)
    except TransportError as e:
        raise type(e)(f"sub-env {i}: {e}") from e


def vec_of(make_env: Callable[[], gym.Env], num_envs: int,
           autoreset_mode: AutoresetMode = AutoresetMode.DISABLED) -> LockstepVectorEnv:
    """``num_envs`` envs from ``make_env`` (the trainer's: it resets each sub-env itself)."""
    return LockstepVectorEnv([make_env] * check_num_envs(num_envs),
                             autoreset_mode=autoreset_mode)


def make_vec(env_id: str, num_envs: int, autoreset_mode: AutoresetMode = AutoresetMode.NEXT_STEP,
             **kw) -> LockstepVectorEnv:
    """``num_envs`` envs of ``env_id`` (``gymnasium.make(env_id, **kw)`` each)."""
    return LockstepVectorEnv(env_fns(env_id, num_envs, **kw), autoreset_mode=autoreset_mode)

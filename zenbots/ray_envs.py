"""Envs on Ray workers, on one machine or many: ``zenbots train --envs N --ray W``.

Each of W Ray actors holds a share of the N envs in its own :class:`~zenbots.vector.
LockstepVectorEnv`: its own supervisor, physics and robot-controller processes over zenoh,
on whichever node Ray placed it. :class:`RayVecEnv` is a gymnasium vector env over them
(``AutoresetMode.DISABLED``, the mode :class:`~agents.vec_train.VecTrainer` takes): a
step sends every worker its actions at once and gathers the results, so all feed one
learner in the driver. Ray pickles the env factory by value; no worker imports the
driver's ``__main__``.

Install with ``pip install zenbots[ray]``. Without an address, ``ray.init`` starts a local
cluster; on a real one, start it (``ray start --head`` on one node, ``ray start
--address HEAD:6379`` on the others) and set ``RAY_ADDRESS`` (docs/scale-out.md).

A lost worker (its node gone, its process killed) is not retried: the next step raises
:class:`WorkerLostError` naming the worker and its envs. The trainer saves its checkpoint
on the way out, and ``zenbots train --resume`` continues the run exactly on a new set of
workers.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from gymnasium.vector.utils import batch_space, concatenate, create_empty_array

from transport.errors import PeerDiedError


def init_ray(**kw) -> None:
    """``ray.init`` (no dashboard, no worker logs on the driver, plus ``kw``) that keeps
    this process's SIGTERM and SIGINT handlers: Ray's own would turn a ``kill`` of
    ``zenbots train`` into ``SystemExit`` instead of the interrupt that saves its
    checkpoint (and, in a test process, end the whole test session)."""
    import contextlib
    import signal

    import ray

    saved = {s: signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)}
    ray.init(include_dashboard=False, log_to_driver=False, **kw)
    for sig, handler in saved.items():
        if handler is not None:
            with contextlib.suppress(ValueError):  # not the main thread: Ray set none
                signal.signal(sig, handler)


class WorkerLostError(PeerDiedError):
    """A Ray worker holding some of the envs is gone."""


class _Worker:
    """Ray actor body: k envs in a lockstep vector env (no autoreset)."""

    def __init__(self, make_env: Callable[[], gym.Env], k: int):
        from zenbots.vector import vec_of

        self.vec = vec_of(make_env, k)

    def spaces(self):
        return self.vec.single_observation_space, self.vec.single_action_space

    def reset(self, seeds, mask):
        if mask is None:
            return self.vec.reset(seed=seeds)
        return self.vec.reset(seed=seeds, options={"reset_mask": np.asarray(mask, bool)})

    def step(self, actions):
        return self.vec.step(np.asarray(actions))

    def step_one(self, i: int, action):
        return self.vec.envs[i].step(np.asarray(action))

    def close(self) -> None:
        self.vec.close()


class _EnvProxy:
    """``envs[i]`` of a RayVecEnv: steps that one sub-env on its worker (the trainer
    replays an interrupted episode through it)."""

    def __init__(self, owner: RayVecEnv, worker: int, index: int):
        self.owner, self.worker, self.index = owner, worker, index

    def step(self, action):
        return self.owner._get(self.worker, self.owner.workers[self.worker].step_one.remote(
            self.index, action))


class RayVecEnv(gym.vector.VectorEnv):
    """``num_envs`` envs from ``make_env``, split over ``num_workers`` Ray actors."""

    metadata = {"autoreset_mode": AutoresetMode.DISABLED}

    def __init__(self, make_env: Callable[[], gym.Env], num_envs: int, num_workers: int,
                 cpus_per_worker: float = 1.0):
        import ray

        from zenbots.vector import check_num_envs

        check_num_envs(num_envs)
        if not (isinstance(num_workers, int) and 1 <= num_workers <= num_envs):
            raise ValueError(f"num_workers={num_workers!r}: expected an int in [1, num_envs="
                             f"{num_envs}]")
        if not ray.is_initialized():
            init_ray()
        self._ray = ray
        self.num_envs = num_envs
        share = [num_envs // num_workers + (w < num_envs % num_workers)
                 for w in range(num_workers)]
        self.slices, start = [], 0
        for k in share:
            self.slices.append(range(start, start + k))
            start += k
        actor = ray.remote(num_cpus=cpus_per_worker)(_Worker)
        self.workers = [actor.remote(make_env, k) for k in share]
        self.envs = [_EnvProxy(self, w, j) for w, sl in enumerate(self.slices)
                     for j in range(len(sl))]
        obs_space, act_space = self._get(0, self.workers[0].spaces.remote())
        self.single_observation_space, self.single_action_space = obs_space, act_space
        self.observation_space = batch_space(obs_space, num_envs)
        self.action_space = batch_space(act_space, num_envs)
        self._obs = create_empty_array(obs_space, num_envs)

    def _get(self, w: int, ref):
        try:
            return self._ray.get(ref, timeout=600)
        except (self._ray.exceptions.RayActorError, self._ray.exceptions.GetTimeoutError) as e:
            sl = self.slices[w]
            raise WorkerLostError(f"Ray worker {w} (envs {sl.start}-{sl.stop - 1}) was lost: "
                                  f"{type(e).__name__}: {str(e).splitlines()[0][:200]}; "
                                  "resume the run (zenbots train --resume)") from None

    def _gather(self, refs) -> list:
        return [self._get(w, r) for w, r in enumerate(refs)]

    def reset(self, *, seed=None, options=None):
        seeds = ([seed + i for i in range(self.num_envs)] if isinstance(seed, int) else
                 seed or [None] * self.num_envs)
        mask = None if not options or "reset_mask" not in options else options["reset_mask"]
        refs, idx = [], []
        for w, sl in enumerate(self.slices):
            m = None if mask is None else mask[sl.start:sl.stop]
            if m is not None and not np.any(m):
                continue
            refs.append(self.workers[w].reset.remote(seeds[sl.start:sl.stop],
                                                     None if m is None else list(m)))
            idx.append(w)
        obs = list(self._obs)
        for w, ref in zip(idx, refs, strict=True):
            part, _ = self._get(w, ref)
            for j, i in enumerate(self.slices[w]):
                if mask is None or mask[i]:
                    obs[i] = part[j]
        self._obs = concatenate(self.single_observation_space, obs, self._obs)
        return self._obs.copy(), {}

    def step(self, actions):
        actions = np.asarray(actions)
        refs = [wk.step.remote(actions[sl.start:sl.stop])
                for wk, sl in zip(self.workers, self.slices, strict=True)]
        parts = self._gather(refs)
        obs = np.concatenate([p[0] for p in parts])
        rew, term, trunc = (np.concatenate([p[k] for p in parts]) for k in (1, 2, 3))
        infos: dict = {}
        for w, p in enumerate(parts):
            for key, v in p[4].items():
                if key.startswith("_"):
                    continue
                if key not in infos:
                    infos[key] = np.zeros(self.num_envs, dtype=np.asarray(v).dtype
                                          if np.asarray(v).dtype != object else object)
                    infos["_" + key] = np.zeros(self.num_envs, bool)
                sl = self.slices[w]
                infos[key][sl.start:sl.stop] = v
                infos["_" + key][sl.start:sl.stop] = p[4]["_" + key]
        self._obs = obs
        return obs.copy(), rew, term, trunc, infos

    def close(self, **kw) -> None:
        for wk in getattr(self, "workers", []):
            with contextlib.suppress(Exception):  # a lost worker has nothing left to close
                self._ray.get(wk.close.remote(), timeout=30)
            self._ray.kill(wk)
        self.workers = []

"""DDPG on N envs at once: one batched actor call per step, N transitions per step, and an
update-to-data ratio you set. Resumes exactly, like :class:`~agents.train.Trainer`.

The envs are a gymnasium :class:`~gymnasium.vector.SyncVectorEnv` (or a subclass, such as
zenbots' lockstep one) in ``AutoresetMode.DISABLED``: the trainer resets each sub-env
itself when its episode ends, with that episode's own seed (episodes are numbered in the
order they start, each reset with :func:`~agents.evaluate.train_seed`), so a checkpoint
can name every sub-env's episode and the actions taken in it, and a resumed run replays
them and goes on bit for bit. Each sub-env has its own exploration noise; the warm-up
actions come from one stream, sub-env by sub-env.

``utd`` is gradient updates per environment step: 1.0 (DDPG's usual) makes N updates per
vector step of N envs; 0.25 makes one per four env steps.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from gymnasium.vector import AutoresetMode

from agents.evaluate import train_seed
from agents.noise import make_noise
from agents.presets import DDPGConfig
from agents.train import TrainConfig, Trainer


@dataclass
class Slot:
    """One sub-env's episode in progress."""

    episode: int
    obs: np.ndarray | None = None
    ret: float = 0.0
    actions: list = field(default_factory=list)
    pending: deque = field(default_factory=deque)  # n-step returns not yet stored


class VecTrainer(Trainer):
    """:class:`~agents.train.Trainer` over ``vec_fn()``, a vector env of N sub-envs."""

    def __init__(self, vec_fn: Callable, run_dir: Path, ddpg: DDPGConfig, train: TrainConfig,
                 eval_env_fn: Callable, progress: bool = True):
        """``train.utd``: updates per env step (0: the preset's ``updates_per_step /
        train_every``)."""
        super().__init__(vec_fn, run_dir, ddpg, train, eval_env_fn, progress)
        self.utd = train.utd or ddpg.updates_per_step / ddpg.train_every
        self.slots: list[Slot] = []
        self.started = 0  # episodes begun so far (the next one's number)
        self.owed = 0.0  # updates earned by the env steps and not yet made

    def _build(self) -> None:
        vec = self.env = self.env_fn()
        mode = vec.metadata.get("autoreset_mode")
        if mode != AutoresetMode.DISABLED or not hasattr(vec, "envs"):
            raise ValueError(f"VecTrainer: the vector env must be a SyncVectorEnv in "
                             f"AutoresetMode.DISABLED (got {type(vec).__name__}, {mode})")
        self.n = vec.num_envs
        self._build_learner(vec.single_observation_space, vec.single_action_space)
        dim = vec.single_action_space.shape[0]  # sub-env 0 has the learner's own noise
        self.noises = [self.noise] + [make_noise(self.cfg, dim, np.random.default_rng(
            [self.tc.seed, 3, i])) for i in range(1, self.n)]

    # --- checkpoints -----------------------------------------------------------------
    def state_dict(self) -> dict:
        d = super().state_dict()
        for key in ("ep_actions", "ep_return", "pending", "noise"):
            d.pop(key)
        d.update(num_envs=self.n, started=self.started, owed=self.owed,
                 noises=[nz.state_dict() for nz in self.noises],
                 slots=[{"episode": s.episode, "ret": s.ret,
                         "actions": np.array(s.actions, np.float32),
                         "pending": [tuple(p) for p in s.pending]} for s in self.slots])
        return d

    def _load(self, ck: dict) -> None:
        if ck.get("num_envs") != self.n:
            raise ValueError(f"resume: the checkpoint was made with {ck.get('num_envs', 1)} "
                             f"envs, this run has {self.n}")
        ck = {**ck, "ep_actions": [], "ep_return": 0.0, "noise": ck["noises"][0]}
        super()._load(ck)
        for nz, state in zip(self.noises, ck["noises"], strict=True):
            nz.load_state_dict(state)
        self.started, self.owed = ck["started"], ck["owed"]
        self.slots = [Slot(s["episode"], None, s["ret"], list(s["actions"]),
                           deque(tuple(p) for p in s["pending"])) for s in ck["slots"]]

    # --- episodes ----------------------------------------------------------------------
    def _start_episode(self, replay: list | None = None, resumed: bool = False) -> None:
        """Reset every sub-env (a fresh run: episodes 0 ... N-1; a resumed one: the
        episodes in progress, each replayed to where the checkpoint left it). A vector run
        has no curriculum (TrainConfig refuses one), so ``resumed`` changes nothing."""
        if not self.slots:
            self.slots = [Slot(i) for i in range(self.n)]
            self.started = self.n
        seeds = [train_seed(self.tc.seed, s.episode) for s in self.slots]
        obs, _ = self.env.reset(seed=seeds)
        for i, s in enumerate(self.slots):
            s.obs = obs[i]
            for a in s.actions:
                s.obs = self.env.envs[i].step(a)[0]
        self.obs = np.stack([s.obs for s in self.slots])

    def _restart(self, done: np.ndarray) -> None:
        """New episodes in the sub-envs whose episodes ended, numbered in sub-env order."""
        seeds: list[int | None] = [None] * self.n
        for i in np.flatnonzero(done):
            self.slots[i] = Slot(self.started)
            seeds[i] = train_seed(self.tc.seed, self.started)
            self.started += 1
            self.noises[i].reset()
        obs, _ = self.env.reset(seed=seeds, options={"reset_mask": done.copy()})
        for i in np.flatnonzero(done):
            self.slots[i].obs = obs[i]

    # --- the loop ----------------------------------------------------------------------
    def _one_step(self) -> None:
        cfg, n = self.cfg, self.n
        obs = np.stack([s.obs for s in self.slots])
        before = (self.rng.bit_generator.state, [nz.state_dict() for nz in self.noises])
        if self.step < cfg.warmup_steps and cfg.warmup_actions == "uniform":
            actions = np.stack([self.rng.uniform(self.low, self.high) for _ in range(n)])
        else:
            noise = np.stack([nz() for nz in self.noises])
            actions = np.clip(self.agent.act_batch(obs) + noise, self.low, self.high)
        actions = actions.astype(np.float32)
        try:
            next_obs, rew, term, trunc, infos = self.env.step(actions)
        except BaseException:  # the step never happened: the checkpoint on the way out
            self.rng.bit_generator.state = before[0]  # resumes as if it had not begun
            for nz, state in zip(self.noises, before[1], strict=True):
                nz.load_state_dict(state)
            raise
        done = term | trunc
        for i, s in enumerate(self.slots):
            self.pending = s.pending
            self._store(obs[i], actions[i], float(rew[i]), next_obs[i], bool(term[i]),
                        bool(done[i]))
            self.agent.observe(next_obs[i])
            s.obs, s.ret = next_obs[i], s.ret + float(rew[i])
            s.actions.append(actions[i])
        self.step += n
        if self.step > cfg.warmup_steps:
            self.owed += n * self.utd
            while self.owed >= 1.0:
                self.owed -= 1.0
                batch = self.buffer.sample(cfg.batch_size, horizon=cfg.n_step > 1)
                for k, v in self.agent.update(*batch).items():
                    self.losses.setdefault(k, []).append(v)
        if done.any():
            for i in np.flatnonzero(done):
                s = self.slots[i]
                success = bool(_info(infos, "success", i))
                self.recent.append((s.ret, success))
                self.metrics.log("episode", self.step, episode=s.episode, env=int(i),
                                 ret=s.ret, length=len(s.actions), success=success,
                                 collision=bool(_info(infos, "collision", i)),
                                 truncated=bool(trunc[i]))
                self.episode += 1
            self._restart(done)
        self.obs = np.stack([s.obs for s in self.slots])


def _info(infos: dict, key: str, i: int):
    """Sub-env ``i``'s ``key`` in a vector env's info dict (False when it has none)."""
    mask = infos.get(f"_{key}")
    return infos[key][i] if mask is not None and mask[i] else False

"""The DDPG training loop: gymnasium in, checkpoints and metrics out. Resumes exactly.

Everything that decides a run is seeded from one seed: the networks (torch), the replay
sampling, the warm-up actions and the OU noise (numpy streams), and every episode's reset
(:func:`~agents.evaluate.train_seed`). A checkpoint holds the networks, targets,
optimisers, buffer, noise and RNG states and counters, and the actions of the episode in
progress: on resume that episode is replayed from its reset seed (the envs are
deterministic), so a resumed run continues bit for bit as an uninterrupted one would.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from agents.buffer import ReplayBuffer
from agents.checkpoint import clean_stale, resume_point, save_best, save_checkpoint
from agents.curriculum import Curriculum
from agents.ddpg import DDPG
from agents.evaluate import evaluate, train_seed
from agents.lock import RunLock
from agents.metrics import Metrics
from agents.noise import make_noise
from agents.presets import DDPGConfig, require_ints


@dataclass(frozen=True)
class TrainConfig:
    total_steps: int = 100_000
    seed: int = 0
    eval_every: int = 10_000  # 0: no periodic evaluation
    eval_episodes: int = 10
    checkpoint_every: int = 10_000
    log_every: int = 1_000  # mean losses over this many steps
    total_episodes: int = 0  # > 0: also stop after this many episodes (the seed's budget)
    num_envs: int = 1  # > 1: agents.vec_train.VecTrainer steps this many envs at once
    utd: float = 0.0  # updates per env step with num_envs > 1 (0: the preset's)
    # difficulty levels (agents.curriculum): the env's difficulty rises through them when
    # a periodic evaluation reaches promote_at success; () for none
    curriculum: tuple[float, ...] = ()
    promote_at: float = 0.9

    def __post_init__(self) -> None:
        require_ints(self, total_steps=1, total_episodes=0, seed=0, eval_every=0,
                     eval_episodes=1, checkpoint_every=1, log_every=1, num_envs=1)
        object.__setattr__(self, "curriculum", tuple(float(v) for v in self.curriculum))
        if self.curriculum:
            Curriculum(self.curriculum, self.promote_at)  # checks the levels and threshold
            if not self.eval_every:
                raise ValueError("a curriculum rises on the periodic evaluations: set "
                                 "eval_every > 0")
            if self.num_envs > 1:
                raise ValueError(f"a curriculum trains one env, not num_envs="
                                 f"{self.num_envs}: drop --envs")
        if not (type(self.utd) in (int, float) and 0 <= self.utd <= 64):
            raise ValueError(f"utd={self.utd!r}: expected updates per env step in [0, 64] "
                             "(0: the preset's)")

    @classmethod
    def from_dict(cls, d: dict) -> TrainConfig:
        unknown = set(d) - {f.name for f in dataclasses.fields(cls)}
        if unknown:
            raise ValueError(f"unknown training settings: {', '.join(sorted(unknown))}")
        return cls(**d)


def better_evaluation(ev: dict, best: dict | None) -> bool:
    """Whether evaluation ``ev`` beats ``best``: a harder curriculum level, then more
    successes, then fewer collisions, then a higher mean return (SB3's EvalCallback keeps
    the best mean return alone; here the outcome a user asks for comes first)."""
    def key(e: dict) -> tuple:  # with a curriculum, a harder level's evaluation first
        return e.get("level", 0.0), e["success_rate"], -e["collision_rate"], e["mean_return"]
    return best is None or key(ev) > key(best)


class Trainer:
    def __init__(self, env_fn: Callable, run_dir: Path, ddpg: DDPGConfig, train: TrainConfig,
                 eval_env_fn: Callable | None = None, progress: bool = True):
        self.env_fn, self.eval_env_fn = env_fn, eval_env_fn or env_fn
        self.run_dir, self.cfg, self.tc = Path(run_dir), ddpg, train
        self.progress = progress
        self.env = self.eval_env = self.agent = None
        self.obs: np.ndarray | None = None  # the env's current observation
        self._saved_at = -1
        self.step = self.episode = 0
        self.ep_return, self.ep_actions = 0.0, []
        self.pending: deque = deque()  # n-step returns: (obs, action, reward) not yet stored
        self.recent = deque(maxlen=20)  # (return, success) of the last episodes
        self.losses: dict[str, list[float]] = {}
        self.last_eval: dict | None = None
        self.eval_pending = False  # an evaluation due at this step has not finished
        self.best_eval: dict | None = None  # the evaluation whose policy is in best.pt
        self.curriculum = Curriculum(train.curriculum, train.promote_at) \
            if train.curriculum else None

    # --- set-up ----------------------------------------------------------------------
    def _build(self) -> None:
        self.env = self.env_fn()
        self._build_learner(self.env.observation_space, self.env.action_space)

    def _build_learner(self, obs_space, act_space) -> None:
        """The agent, the replay buffer, the noise and the warm-up stream, all seeded from
        the run's seed."""
        seed = self.tc.seed
        self.agent = DDPG(obs_space, act_space, self.cfg, seed)
        self.rng = np.random.default_rng([seed, 1])  # warm-up actions
        self.buffer = ReplayBuffer(obs_space.shape[0], act_space.shape[0],
                                   self.cfg.buffer_size, np.random.default_rng([seed, 2]))
        self.noise = make_noise(self.cfg, act_space.shape[0], np.random.default_rng([seed, 3]))
        self.low, self.high = act_space.low, act_space.high

    def state_dict(self) -> dict:
        return {"format": 1, "step": self.step, "ddpg": dataclasses.asdict(self.cfg),
                "train": dataclasses.asdict(self.tc), "agent": self.agent.state_dict(),
                "buffer": self.buffer.state_dict(), "noise": self.noise.state_dict(),
                "rng": self.rng.bit_generator.state, "torch_rng": torch.get_rng_state(),
                "episode": self.episode, "ep_return": self.ep_return,
                "ep_actions": np.array(self.ep_actions, np.float32), "obs": self.obs,
                "pending": [(o, a, r) for o, a, r in self.pending],
                "recent": list(self.recent), "last_eval": self.last_eval,
                "best_eval": self.best_eval, "eval_pending": self.eval_pending,
                "curriculum": self.curriculum.index if self.curriculum else None,
                "ep_level": getattr(self, "ep_level", 0),
                "losses": {k: list(v) for k, v in self.losses.items()}}

    def _load(self, ck: dict) -> None:
        self.agent.load_state_dict(ck["agent"])
        self.buffer.load_state_dict(ck["buffer"])
        self.noise.load_state_dict(ck["noise"])
        self.rng.bit_generator.state = ck["rng"]
        torch.set_rng_state(ck["torch_rng"])
        self.step, self.episode, self.ep_return = ck["step"], ck["episode"], ck["ep_return"]
        self.ep_actions = list(ck["ep_actions"])
        self.pending = deque(tuple(p) for p in ck.get("pending", ()))
        self.recent.clear()
        self.recent.extend(tuple(r) for r in ck["recent"])
        self.last_eval = ck["last_eval"]
        self.best_eval = ck.get("best_eval")
        self.eval_pending = ck.get("eval_pending", False)
        if self.curriculum is not None:
            self.curriculum.index = ck.get("curriculum") or 0
            self.ep_level = ck.get("ep_level", self.curriculum.index)
        self.losses = {k: list(v) for k, v in ck["losses"].items()}

    def _start_episode(self, replay: list | None = None, resumed: bool = False) -> None:
        self.obs = None
        if self.curriculum is not None:  # an episode keeps the level it began at
            if not resumed:
                self.ep_level = self.curriculum.index
            self.env.set_wrapper_attr("difficulty", self.curriculum.levels[self.ep_level])
        obs, info = self.env.reset(seed=train_seed(self.tc.seed, self.episode))
        # an env's per-episode randomisation (zenbots' sim-to-real effects) joins the log
        self.ep_randomization = info.get("randomization")
        for a in replay or ():  # bring the env back to where the checkpoint left it
            obs, *_ = self.env.step(a)
        self.obs = obs

    def save(self) -> None:
        """A checkpoint of this step; the metrics rows up to it reach the disk first, so a
        run killed after it resumes with every row an uninterrupted run has."""
        if self._saved_at != self.step:
            if getattr(self, "metrics", None) is not None:
                self.metrics.flush(sync=True)
            save_checkpoint(self.run_dir, self.step, self.state_dict())
            self._saved_at = self.step

    # --- the loop ------------------------------------------------------------------------
    def run(self, resume: bool = False, checkpoint: str | Path | None = None,
            on_ready: Callable[[], None] | None = None) -> dict:
        """Train to ``total_steps`` (or ``total_episodes``); returns a summary. Ctrl-C saves
        and stops cleanly.

        ``resume`` continues from ``checkpoint`` (default: the newest loadable one; with none
        at all the run starts over). The run directory is locked while training, and
        ``on_ready`` is called once the run is set up (the CLI writes run.json then, so a
        run that fails to start leaves its record as it was)."""
        with RunLock(self.run_dir):
            clean_stale(self.run_dir)
            ck = None
            self._build()
            try:
                if resume and (checkpoint is not None or any(
                        (self.run_dir / "checkpoints").glob("step_*.pt"))):
                    ck = resume_point(self.run_dir, checkpoint, use=self._load)[1]
                if on_ready is not None:
                    on_ready()
            except BaseException:
                self.close()
                raise
            return self._run(ck)

    def _run(self, ck: dict | None) -> dict:
        self.metrics = Metrics(self.run_dir, resume_step=self.step)
        t0, s0, interrupted = time.monotonic(), self.step, False
        try:
            if self.curriculum is not None and ck is None:
                self.metrics.log("curriculum", self.step, level=self.curriculum.level,
                                 index=self.curriculum.index)
            self._start_episode(self.ep_actions, resumed=ck is not None)
            if ck is not None and ck["obs"] is not None and not np.array_equal(self.obs,
                                                                               ck["obs"]):
                raise RuntimeError("resume: replaying the interrupted episode did not reach "
                                   "the checkpoint's observation; the env is not deterministic")
            self._saved_at = self.step if ck is not None else -1
            if self.eval_pending:  # stopped during its evaluation: the same policy plays it
                self._evaluate()
                self._saved_at = -1  # and the checkpoint no longer marks it pending, so a
                self.save()  # second stop before the next one does not play it twice
            while not self.finished():
                prev = self.step
                self._one_step()
                self._periodic(t0, s0, prev)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            try:
                if self.agent is not None:  # nothing is lost, however the run ends
                    self.save()
            finally:
                self.metrics.close()
                self.close()
        if self.progress:
            print(file=sys.stderr)
        return {"steps": self.step, "episodes": self.episode, "interrupted": interrupted,
                "wall_s": time.monotonic() - t0, "last_eval": self.last_eval,
                "best_eval": self.best_eval}

    def finished(self) -> bool:
        tc = self.tc
        return self.step >= tc.total_steps or 0 < tc.total_episodes <= self.episode

    def _one_step(self) -> None:
        cfg, obs = self.cfg, self.obs
        before = (self.rng.bit_generator.state, self.noise.state_dict())
        if self.step < cfg.warmup_steps and cfg.warmup_actions == "uniform":
            action = self.rng.uniform(self.low, self.high).astype(np.float32)
        else:
            action = np.clip(self.agent.act(obs) + self.noise(), self.low, self.high).astype(
                np.float32)
        try:
            next_obs, reward, terminated, truncated, info = self.env.step(action)
        except BaseException:  # a dead robot, Ctrl-C: the step never happened, so the
            self.rng.bit_generator.state = before[0]  # checkpoint saved on the way out
            self.noise.load_state_dict(before[1])  # resumes as if it had not begun
            raise
        self._store(obs, action, reward, next_obs, terminated, terminated or truncated)
        self.agent.observe(next_obs)
        self.obs = next_obs
        self.ep_actions.append(action)
        self.ep_return += float(reward)
        self.step += 1
        if self.step > cfg.warmup_steps and self.step % cfg.train_every == 0:
            for _ in range(cfg.updates_per_step):
                batch = self.buffer.sample(cfg.batch_size, horizon=cfg.n_step > 1)
                for k, v in self.agent.update(*batch).items():
                    self.losses.setdefault(k, []).append(v)
        if not (terminated or truncated):
            return
        success = bool(info.get("success", False))
        self.recent.append((self.ep_return, success))
        extra = {"randomization": self.ep_randomization} if self.ep_randomization else {}
        self.metrics.log("episode", self.step, episode=self.episode, ret=self.ep_return,
                         length=len(self.ep_actions), success=success,
                         collision=bool(info.get("collision", False)), truncated=truncated,
                         **extra)
        self.episode += 1
        self.ep_return, self.ep_actions = 0.0, []
        self.noise.reset()
        self._start_episode()

    def _store(self, obs, action, reward: float, next_obs, terminated: bool,
               done: bool) -> None:
        """Put a transition in the buffer; with ``n_step = n > 1`` the transition from n
        steps back, its reward ``sum_i gamma^i r_{t-n+1+i}`` and horizon n. At an episode's
        end the ones still pending go in with the rewards left (horizons n-1 ... 1),
        bootstrapping from the last observation (unless the episode terminated)."""
        n, gamma = self.cfg.n_step, self.cfg.gamma
        if n == 1:
            self.buffer.add(obs, action, reward, next_obs, terminated)
            return
        self.pending.append((obs, action, float(reward)))
        while len(self.pending) == n or (done and self.pending):
            ret = sum(gamma**i * r for i, (_, _, r) in enumerate(self.pending))
            horizon = len(self.pending)
            o, a, _ = self.pending.popleft()
            self.buffer.add(o, a, ret, next_obs, terminated, horizon)

    def _due(self, every: int, prev: int) -> bool:
        """Whether the steps since ``prev`` crossed a multiple of ``every`` (0: never)."""
        return bool(every) and self.step // every > prev // every

    def _periodic(self, t0: float, s0: int, prev: int) -> None:
        """Log, evaluate, checkpoint and print when the steps since ``prev`` crossed their
        periods."""
        tc, step = self.tc, self.step
        if self._due(tc.log_every, prev):
            if self.losses:  # none yet during the warm-up
                self.metrics.log("train", step, **{k: float(np.mean(v))
                                                   for k, v in self.losses.items()})
                self.losses = {}
            stats = getattr(self.env.unwrapped, "transport_stats", None)
            if stats and any(stats.values()):  # messages the transport dropped, if any,
                self.metrics.log("transport", step, **stats)  # warm-up included
            self.metrics.flush()
        if self._due(tc.eval_every, prev):
            self._evaluate()
        if self._due(tc.checkpoint_every, prev) or self.finished():
            self.save()
        if self.progress and (self._due(200, prev) or self.finished()):
            self._print_progress(t0, s0)

    def _evaluate(self) -> None:
        """The periodic evaluation of this step's policy, and best.pt if it is the best. A
        checkpoint taken while it runs (a stop) marks it pending, and the resume plays it."""
        tc, step = self.tc, self.step
        self.eval_pending = True
        if self.eval_env is None:
            self.eval_env = self.eval_env_fn()
        if self.curriculum is not None:
            self.curriculum.apply(self.eval_env)  # evaluated at the level it trains on
        self.last_eval = evaluate(self.agent.act, self.eval_env, tc.eval_episodes, tc.seed)
        if self.curriculum is not None:
            self.last_eval["level"] = self.curriculum.level
        self.metrics.log("eval", step, **self.last_eval)
        if better_evaluation(self.last_eval, self.best_eval):
            self.best_eval = {**self.last_eval, "step": step}
            save_best(self.run_dir, {"format": 1, "step": step, "eval": self.best_eval,
                                     "ddpg": dataclasses.asdict(self.cfg),
                                     "agent": self.agent.state_dict()})
        if self.curriculum is not None and self.curriculum.update(self.last_eval["success_rate"]):
            self.metrics.log("curriculum", step, level=self.curriculum.level,  # from the
                             index=self.curriculum.index)  # next episode on
        self.eval_pending = False

    def _print_progress(self, t0: float, s0: int) -> None:
        rate = (self.step - s0) / max(time.monotonic() - t0, 1e-9)
        of = f"/{self.tc.total_episodes}" if self.tc.total_episodes else ""
        parts = [f"step {self.step}/{self.tc.total_steps}", f"{rate:.0f} steps/s",
                 f"episodes {self.episode}{of}"]
        if self.recent:
            parts.append(f"return {np.mean([r for r, _ in self.recent]):.1f}")
            parts.append(f"success {np.mean([s for _, s in self.recent]):.0%}")
        losses = getattr(self, "_shown_losses", None)
        if self.losses:
            losses = {k: v[-1] for k, v in self.losses.items()}
            self._shown_losses = losses
        if losses:  # an actor loss only on the updates that moved the actor (policy_delay)
            actor = losses.get("actor_loss")
            parts.append(f"critic {losses['critic_loss']:.3g}"
                         + (f" actor {actor:.3g}" if actor is not None else ""))
        if self.last_eval:
            parts.append(f"eval success {self.last_eval['success_rate']:.0%}")
        end = "\r" if sys.stderr.isatty() else "\n"
        print(" | ".join(parts), end=end, file=sys.stderr, flush=True)

    def close(self) -> None:
        for env in (self.env, self.eval_env):
            if env is not None:
                env.close()
        self.env = self.eval_env = None

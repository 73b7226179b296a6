"""A replay buffer in preallocated float32 numpy arrays (a ring: the oldest go first).

Each transition also keeps its ``horizon``: how many environment steps its reward sums
(1, or up to ``n`` with n-step returns), so its bootstrap discount is ``gamma ** horizon``.
"""

from __future__ import annotations

import numpy as np


class ReplayBuffer:
    def __init__(self, obs_dim: int, act_dim: int, capacity: int, rng: np.random.Generator):
        if capacity <= 0:
            raise ValueError(f"buffer capacity {capacity}: expected > 0")
        self.capacity, self.rng = int(capacity), rng
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.act = np.zeros((capacity, act_dim), np.float32)
        self.rew = np.zeros(capacity, np.float32)
        self.term = np.zeros(capacity, np.float32)  # 1 only for a terminal state, not a timeout
        self.horizon = np.ones(capacity, np.float32)
        self.ptr = self.size = 0

    def __len__(self) -> int:
        return self.size

    def add(self, obs, act, rew: float, next_obs, terminated: bool, horizon: int = 1) -> None:
        i = self.ptr
        self.obs[i], self.act[i], self.rew[i] = obs, act, rew
        self.next_obs[i], self.term[i], self.horizon[i] = next_obs, float(terminated), horizon
        self.ptr = (i + 1) % self.capacity
        self.size = min(self.size + 1, self.capacity)

    def sample(self, batch: int, horizon: bool = False) -> tuple[np.ndarray, ...]:
        """``(obs, act, rew, next_obs, term)``, and the horizons last if ``horizon``."""
        idx = self.rng.integers(0, self.size, batch)
        out = self.obs[idx], self.act[idx], self.rew[idx], self.next_obs[idx], self.term[idx]
        return (*out, self.horizon[idx]) if horizon else out

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for a in (self.obs, self.next_obs, self.act, self.rew, self.term,
                                      self.horizon))

    def state_dict(self) -> dict:
        """The filled part only, in insertion slots, plus the ring pointer and the RNG."""
        n = self.size
        return {"ptr": self.ptr, "size": n, "rng": self.rng.bit_generator.state,
                "obs": self.obs[:n].copy(), "next_obs": self.next_obs[:n].copy(),
                "act": self.act[:n].copy(), "rew": self.rew[:n].copy(),
                "term": self.term[:n].copy(), "horizon": self.horizon[:n].copy()}

    def load_state_dict(self, state: dict) -> None:
        n = state["size"]
        if n > self.capacity:
            raise ValueError(f"checkpoint buffer holds {n} transitions, capacity {self.capacity}")
        for k in ("obs", "next_obs", "act", "rew", "term"):
            getattr(self, k)[:n] = state[k]
        self.horizon[:n] = state.get("horizon", 1.0)  # checkpoints before n-step: all 1
        self.ptr, self.size = state["ptr"], n
        self.rng.bit_generator.state = state["rng"]

"""Ornstein-Uhlenbeck exploration noise, one step per control step (dt = 1)."""

from __future__ import annotations

import numpy as np


class OUNoise:
    """``x <- x + theta (mu - x) + sigma N(0, 1)``; stationary std
    ``sigma / sqrt(1 - (1 - theta)^2)``, lag-1 autocorrelation ``1 - theta``."""

    def __init__(self, size: int, mu: float, theta: float, sigma: float,
                 rng: np.random.Generator):
        if not 0 < theta <= 1 or sigma < 0:
            raise ValueError(f"OU noise needs 0 < theta <= 1 and sigma >= 0, got theta={theta}, "
                             f"sigma={sigma}")
        self.mu, self.theta, self.sigma, self.rng = mu, theta, sigma, rng
        self.x = np.full(size, mu, dtype=np.float64)

    def reset(self) -> None:
        self.x[:] = self.mu

    def __call__(self) -> np.ndarray:
        self.x += self.theta * (self.mu - self.x) + self.sigma * self.rng.standard_normal(
            self.x.shape)
        return self.x.copy()

    def state_dict(self) -> dict:
        return {"x": self.x.copy(), "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict) -> None:
        self.x[:] = state["x"]
        self.rng.bit_generator.state = state["rng"]

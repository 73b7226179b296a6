"""Exploration noise: Ornstein-Uhlenbeck (time step ``dt`` in control steps) or Gaussian."""

from __future__ import annotations

import numpy as np


class OUNoise:
    """``x <- x + theta (mu - x) dt + sigma sqrt(dt) N(0, 1)`` (the Euler-Maruyama step
    of the common PyTorch DDPG code); with ``k = theta dt`` the stationary std is
    ``sigma sqrt(dt) / sqrt(1 - (1 - k)^2)`` and the lag-1 autocorrelation ``1 - k``."""

    def __init__(self, size: int, mu: float, theta: float, sigma: float,
                 rng: np.random.Generator, dt: float = 1.0):
        if not (0 < theta * dt <= 1 and dt > 0) or sigma < 0:
            raise ValueError(f"OU noise needs dt > 0, 0 < theta * dt <= 1 and sigma >= 0, got "
                             f"theta={theta}, dt={dt}, sigma={sigma}")
        self.mu, self.theta, self.sigma, self.rng = mu, theta, sigma, rng
        self.dt = dt
        self.x = np.full(size, mu, dtype=np.float64)

    def reset(self) -> None:
        self.x[:] = self.mu

    def __call__(self) -> np.ndarray:
        self.x += (self.theta * self.dt * (self.mu - self.x)
                   + self.sigma * np.sqrt(self.dt) * self.rng.standard_normal(self.x.shape))
        return self.x.copy()

    def state_dict(self) -> dict:
        return {"x": self.x.copy(), "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict) -> None:
        self.x[:] = state["x"]
        self.rng.bit_generator.state = state["rng"]


class GaussianNoise:
    """Independent ``N(0, sigma^2)`` per step (TD3's exploration)."""

    def __init__(self, size: int, sigma: float, rng: np.random.Generator):
        if sigma < 0:
            raise ValueError(f"Gaussian noise needs sigma >= 0, got {sigma}")
        self.size, self.sigma, self.rng = size, sigma, rng

    def reset(self) -> None:
        pass

    def __call__(self) -> np.ndarray:
        return self.sigma * self.rng.standard_normal(self.size)

    def state_dict(self) -> dict:
        return {"x": np.zeros(self.size), "rng": self.rng.bit_generator.state}

    def load_state_dict(self, state: dict) -> None:
        self.rng.bit_generator.state = state["rng"]


def make_noise(config, size: int, rng: np.random.Generator):
    """The exploration noise a :class:`~agents.presets.DDPGConfig` names."""
    if config.exploration == "ou":
        return OUNoise(size, config.ou_mu, config.ou_theta, config.ou_sigma, rng,
                       config.ou_dt)
    if config.exploration == "gaussian":
        return GaussianNoise(size, config.gaussian_sigma, rng)
    raise ValueError(f"exploration {config.exploration!r}: expected 'ou' or 'gaussian'")

"""Running observation normalisation: z-scores from the mean and variance of every
observation seen in training (Welford's algorithm), clipped, frozen at evaluation."""

from __future__ import annotations

import numpy as np
import torch


class RunningNorm:
    def __init__(self, size: int, clip: float = 5.0, eps: float = 1e-8):
        self.count, self.clip, self.eps = 0, clip, eps
        self.mean = np.zeros(size)
        self.m2 = np.zeros(size)
        self._tensors: tuple[torch.Tensor, torch.Tensor] | None = None

    def update(self, x: np.ndarray) -> None:
        self.count += 1
        delta = x - self.mean
        self.mean += delta / self.count
        self.m2 += delta * (x - self.mean)
        self._tensors = None

    @property
    def std(self) -> np.ndarray:
        var = self.m2 / self.count if self.count > 1 else np.ones_like(self.m2)
        return np.sqrt(var + self.eps)

    def __call__(self, x: torch.Tensor) -> torch.Tensor:
        if self._tensors is None:
            self._tensors = (torch.as_tensor(self.mean, dtype=torch.float32),
                             torch.as_tensor(self.std, dtype=torch.float32))
        mean, std = self._tensors
        return ((x - mean) / std).clamp(-self.clip, self.clip)

    def state_dict(self) -> dict:
        return {"count": self.count, "mean": self.mean.copy(), "m2": self.m2.copy()}

    def load_state_dict(self, state: dict) -> None:
        self.count, self.mean[:], self.m2[:] = state["count"], state["mean"], state["m2"]
        self._tensors = None

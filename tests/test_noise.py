"""agents/noise.py and normalize.py."""

import numpy as np
import pytest
import torch

from agents.noise import OUNoise


def test_ou_noise_statistics():
    noise = OUNoise(2, 0.0, 0.2, 0.15, np.random.default_rng(0))
    x = np.array([noise() for _ in range(200_000)])
    stationary = 0.15 / np.sqrt(1 - 0.8**2)  # 0.25
    assert np.abs(x.mean(0)).max() < 0.01
    assert x.std(0) == pytest.approx([stationary] * 2, rel=0.03)
    lag1 = [np.corrcoef(x[:-1, i], x[1:, i])[0, 1] for i in range(2)]
    assert lag1 == pytest.approx([0.8, 0.8], abs=0.01)
    noise.reset()
    assert np.all(noise.x == 0)


def test_running_norm():
    from agents.normalize import RunningNorm

    rng = np.random.default_rng(0)
    x = rng.normal([1.0, -2.0], [0.5, 3.0], size=(5000, 2))
    norm = RunningNorm(2, clip=3.0)
    for row in x:
        norm.update(row)
    assert norm.mean == pytest.approx(x.mean(0)) and norm.std == pytest.approx(x.std(0))
    z = norm(torch.tensor([[1.0, -2.0], [100.0, -2.0]]))
    assert z[0].abs().max() < 0.1 and z[1, 0] == 3.0  # clipped
    other = RunningNorm(2)
    other.load_state_dict(norm.state_dict())
    assert torch.equal(other(torch.ones(1, 2)), RunningNorm.__call__(norm, torch.ones(1, 2)))

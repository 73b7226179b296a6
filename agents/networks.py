"""The seed's actor and critic (§7.5): LeakyReLU MLPs, the action joining the critic
after its second hidden layer."""

from __future__ import annotations

import torch
from torch import nn


def mlp(sizes: list[int], batch_norm: bool = False, bn_input: bool = False,
        layer_norm: bool = False) -> nn.Sequential:
    """Linear (+ BatchNorm or LayerNorm) + LeakyReLU for each consecutive pair of ``sizes``."""
    layers: list[nn.Module] = [nn.BatchNorm1d(sizes[0])] if bn_input else []
    for a, b in zip(sizes[:-1], sizes[1:], strict=True):
        layers.append(nn.Linear(a, b))
        if batch_norm:
            layers.append(nn.BatchNorm1d(b))
        if layer_norm:
            layers.append(nn.LayerNorm(b))
        layers.append(nn.LeakyReLU())
    return nn.Sequential(*layers)


class Actor(nn.Module):
    """obs -> 400 -> 300 -> 200 -> action, squashed onto the action bounds."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: tuple[int, ...], low, high,
                 output: str = "sigmoid", batch_norm: bool = False):
        super().__init__()
        if output not in ("sigmoid", "tanh"):
            raise ValueError(f"actor output {output!r}: expected 'sigmoid' or 'tanh'")
        self.body = mlp([obs_dim, *hidden], batch_norm, bn_input=batch_norm)
        self.out = nn.Linear(hidden[-1], act_dim)
        self.output = output
        self.register_buffer("low", torch.as_tensor(low, dtype=torch.float32))
        self.register_buffer("high", torch.as_tensor(high, dtype=torch.float32))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x = self.out(self.body(obs))
        unit = torch.sigmoid(x) if self.output == "sigmoid" else (torch.tanh(x) + 1) / 2
        return self.low + (self.high - self.low) * unit


class Critic(nn.Module):
    """obs -> 400 -> 300, then [300, action] -> 200 -> Q (linear). ``layer_norm``: a
    LayerNorm after every hidden layer, which bounds the features the Q head sees and so
    how far Q can extrapolate (the late divergence of a critic on narrow data)."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: tuple[int, ...],
                 head: tuple[int, ...], batch_norm: bool = False, layer_norm: bool = False):
        super().__init__()
        self.body = mlp([obs_dim, *hidden], batch_norm, bn_input=batch_norm,
                        layer_norm=layer_norm)
        self.head = mlp([hidden[-1] + act_dim, *head], layer_norm=layer_norm)
        self.q = nn.Linear(head[-1] if head else hidden[-1] + act_dim, 1)

    def forward(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        return self.q(self.head(torch.cat([self.body(obs), act], dim=1))).squeeze(1)

"""The actor and critic networks: LeakyReLU MLPs with the action joining the critic after
its state layers (§7.5), and the find-and-avoid variant the ``seed`` preset uses."""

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
        if output not in ("sigmoid", "tanh", "sigmoid_unscaled"):
            raise ValueError(f"actor output {output!r}: expected 'sigmoid', 'tanh' or "
                             "'sigmoid_unscaled'")
        self.body = mlp([obs_dim, *hidden], batch_norm, bn_input=batch_norm)
        self.out = nn.Linear(hidden[-1], act_dim)
        self.output = output
        self.register_buffer("low", torch.as_tensor(low, dtype=torch.float32))
        self.register_buffer("high", torch.as_tensor(high, dtype=torch.float32))

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x = self.out(self.body(obs))
        if self.output == "sigmoid_unscaled":  # find-and-avoid's: (0, 1) whatever the bounds
            return torch.sigmoid(x)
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


# --- the find-and-avoid networks -----------------------------------------------------------
# deepworlds' examples/find_and_avoid/controllers/supervisor/models/networks.py, the code
# the seed report most likely ran, rebuilt from its description (sizes from DDPGConfig).

def _xavier(layer: nn.Linear, nonlinearity: str = "leaky_relu") -> nn.Linear:
    nn.init.xavier_uniform_(layer.weight, gain=nn.init.calculate_gain(nonlinearity))
    return layer


def _act_norm(sizes: list[int]) -> nn.Sequential:
    """Linear -> LeakyReLU -> LayerNorm for each consecutive pair (the norm after the
    activation, as find-and-avoid orders them)."""
    layers: list[nn.Module] = []
    for a, b in zip(sizes[:-1], sizes[1:], strict=True):
        layers += [_xavier(nn.Linear(a, b)), nn.LeakyReLU(), nn.LayerNorm(b)]
    return nn.Sequential(*layers)


class FindAndAvoidActor(Actor):
    """obs -> 400 -> 300 -> 200 (each Linear -> LeakyReLU -> LayerNorm) -> sigmoid (rescaled
    onto the action bounds, or with ``sigmoid_unscaled`` in (0, 1) as find-and-avoid sends
    it); Xavier-uniform weights (LeakyReLU's gain, tanh's on the output)."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: tuple[int, ...], low, high,
                 output: str = "sigmoid_unscaled"):
        super().__init__(obs_dim, act_dim, hidden, low, high, output)
        self.body = _act_norm([obs_dim, *hidden])
        self.out = _xavier(nn.Linear(hidden[-1], act_dim), "tanh")


class FindAndAvoidCritic(nn.Module):
    """obs -> 400 -> 300 (Linear -> LeakyReLU -> LayerNorm); the action through its own
    Linear(act -> 300) -> LeakyReLU; both concatenated -> 200 -> ReLU -> Q (linear)."""

    def __init__(self, obs_dim: int, act_dim: int, hidden: tuple[int, ...],
                 head: tuple[int, ...]):
        super().__init__()
        self.body = _act_norm([obs_dim, *hidden])
        self.action = nn.Sequential(_xavier(nn.Linear(act_dim, hidden[-1])), nn.LeakyReLU())
        layers: list[nn.Module] = []
        for a, b in zip([2 * hidden[-1], *head[:-1]], head, strict=True):
            layers += [_xavier(nn.Linear(a, b)), nn.ReLU()]
        self.head = nn.Sequential(*layers)
        self.q = nn.Linear(head[-1] if head else 2 * hidden[-1], 1)

    def forward(self, obs: torch.Tensor, act: torch.Tensor) -> torch.Tensor:
        x = torch.cat([self.action(act), self.body(obs)], dim=1)
        return self.q(self.head(x)).squeeze(1)


def build(config, obs_dim: int, act_dim: int, low, high) -> tuple[nn.Module, list[nn.Module]]:
    """The actor and the critics (two with ``twin_critics``) a DDPGConfig names."""
    n = 2 if config.twin_critics else 1
    if config.networks == "find_and_avoid":
        if config.actor_output == "tanh" or config.batch_norm or config.critic_layer_norm:
            raise ValueError("networks='find_and_avoid' has a sigmoid output and LayerNorms; "
                             "unset actor_output='tanh', batch_norm and critic_layer_norm")
        return (FindAndAvoidActor(obs_dim, act_dim, config.actor_hidden, low, high,
                                  config.actor_output),
                [FindAndAvoidCritic(obs_dim, act_dim, config.critic_hidden, config.critic_head)
                 for _ in range(n)])
    return (Actor(obs_dim, act_dim, config.actor_hidden, low, high, config.actor_output,
                  config.batch_norm),
            [Critic(obs_dim, act_dim, config.critic_hidden, config.critic_head,
                    config.batch_norm, config.critic_layer_norm) for _ in range(n)])

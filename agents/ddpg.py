"""DDPG (Lillicrap et al. 2016) as the seed uses it, readable top to bottom.

Efficient on a CPU: one thread by default, fused Adam, ``torch._foreach_lerp_`` soft
updates, and the critic's parameters frozen during the actor step (no wasted gradients).
"""

from __future__ import annotations

import copy

import numpy as np
import torch
import torch.nn.functional as F  # noqa: N812 - the PyTorch idiom
from gymnasium import spaces

from agents.networks import Actor, Critic
from agents.presets import DDPGConfig


class DDPG:
    def __init__(self, observation_space: spaces.Box, action_space: spaces.Box,
                 config: DDPGConfig, seed: int = 0):
        if not (isinstance(observation_space, spaces.Box) and len(observation_space.shape) == 1
                and isinstance(action_space, spaces.Box) and len(action_space.shape) == 1):
            raise TypeError("DDPG needs flat Box observation and action spaces, got "
                            f"{observation_space} and {action_space}")
        if not np.all(np.isfinite(action_space.low) & np.isfinite(action_space.high)):
            raise ValueError(f"DDPG needs a bounded action space, got {action_space}")
        torch.set_num_threads(config.threads)
        torch.manual_seed(seed)
        self.config = config
        obs_dim, act_dim = observation_space.shape[0], action_space.shape[0]
        self.low, self.high = action_space.low.astype(np.float32), action_space.high.astype(
            np.float32)
        self.actor = Actor(obs_dim, act_dim, config.actor_hidden, self.low, self.high,
                           config.actor_output, config.batch_norm)
        self.critic = Critic(obs_dim, act_dim, config.critic_hidden, config.critic_head,
                             config.batch_norm)
        self.actor_target = copy.deepcopy(self.actor).eval()
        self.critic_target = copy.deepcopy(self.critic).eval()
        for p in (*self.actor_target.parameters(), *self.critic_target.parameters()):
            p.requires_grad_(False)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), config.actor_lr, fused=True)
        self.critic_opt = torch.optim.Adam(self.critic.parameters(), config.critic_lr,
                                           fused=True)
        self._sources = _floats(self.actor) + _floats(self.critic)
        self._targets = _floats(self.actor_target) + _floats(self.critic_target)
        self.updates = 0
        self._training: bool | None = None

    def _mode(self, training: bool) -> None:
        """Switch train/eval mode (BatchNorm) only when it changes: the switch costs ~20 us."""
        if self._training is not training:
            self.actor.train(training)
            self.critic.train(training)
            self._training = training

    def act(self, obs: np.ndarray) -> np.ndarray:
        """The deterministic policy action (no noise) for one observation."""
        self._mode(False)
        with torch.inference_mode():
            x = torch.from_numpy(np.asarray(obs, dtype=np.float32)).unsqueeze(0)
            return self.actor(x)[0].numpy()

    def update(self, obs, act, rew, next_obs, terminated) -> dict[str, float]:
        """One gradient step of critic and actor and a soft target update.

        The TD target masks ``terminated`` only, so a time-limit truncation bootstraps.
        """
        obs, act, rew, next_obs, term = (torch.as_tensor(x) for x in
                                         (obs, act, rew, next_obs, terminated))
        self._mode(True)
        y = self.td_target(rew, next_obs, term)
        q = self.critic(obs, act)
        critic_loss = F.mse_loss(q, y)
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        self.critic_opt.step()

        for p in self.critic.parameters():
            p.requires_grad_(False)
        actor_loss = -self.critic(obs, self.actor(obs)).mean()
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward()
        self.actor_opt.step()
        for p in self.critic.parameters():
            p.requires_grad_(True)

        with torch.no_grad():
            torch._foreach_lerp_(self._targets, self._sources, self.config.tau)
        self.updates += 1
        return {"critic_loss": critic_loss.item(), "actor_loss": actor_loss.item(),
                "q": q.mean().item()}

    def td_target(self, rew, next_obs, terminated) -> torch.Tensor:
        """``r + gamma (1 - terminated) Q'(s', mu'(s'))``: a truncated transition
        (``terminated`` 0) bootstraps from its true next observation."""
        with torch.no_grad():
            next_obs = torch.as_tensor(next_obs)
            q_next = self.critic_target(next_obs, self.actor_target(next_obs))
            return torch.as_tensor(rew) + self.config.gamma * (
                1.0 - torch.as_tensor(terminated)) * q_next

    def state_dict(self) -> dict:
        return {"actor": self.actor.state_dict(), "critic": self.critic.state_dict(),
                "actor_target": self.actor_target.state_dict(),
                "critic_target": self.critic_target.state_dict(),
                "actor_opt": self.actor_opt.state_dict(),
                "critic_opt": self.critic_opt.state_dict(), "updates": self.updates}

    def load_state_dict(self, state: dict) -> None:
        self.actor.load_state_dict(state["actor"])
        self.critic.load_state_dict(state["critic"])
        self.actor_target.load_state_dict(state["actor_target"])
        self.critic_target.load_state_dict(state["critic_target"])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.updates = state["updates"]


def _floats(module: torch.nn.Module) -> list[torch.Tensor]:
    """Parameters and float buffers (BatchNorm statistics), in a fixed order."""
    return [*module.parameters(), *(b for b in module.buffers() if b.is_floating_point())]

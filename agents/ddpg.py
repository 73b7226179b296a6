"""DDPG (Lillicrap et al. 2016) as the seed uses it, readable top to bottom, with TD3's
three fixes (Fujimoto et al. 2018) as options: twin critics (the target takes their
minimum), target policy smoothing, and a delayed actor.

Efficient on a CPU: one thread by default, fused Adam, ``torch._foreach_lerp_`` soft
updates, and the critics' parameters frozen during the actor step (no wasted gradients).
"""

from __future__ import annotations

import copy

import numpy as np
import torch
import torch.nn.functional as F  # noqa: N812 - the PyTorch idiom
from gymnasium import spaces

from agents.networks import build
from agents.normalize import RunningNorm
from agents.optim import adam_step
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
        self.actor, critics = build(config, obs_dim, act_dim, self.low, self.high)
        self.critics = torch.nn.ModuleList(critics)
        self.critic = self.critics[0]  # the one the actor climbs
        self.actor_target = copy.deepcopy(self.actor).eval()
        self.critic_targets = copy.deepcopy(self.critics).eval()
        self.critic_target = self.critic_targets[0]
        for p in (*self.actor_target.parameters(), *self.critic_targets.parameters()):
            p.requires_grad_(False)
        self.actor_opt = torch.optim.Adam(self.actor.parameters(), config.actor_lr, fused=True)
        if config.critic_optimizer == "rmsprop":  # find-and-avoid's (PyTorch's defaults)
            self.critic_opt = torch.optim.RMSprop(self.critics.parameters(), config.critic_lr,
                                                  foreach=True)
        else:
            self.critic_opt = torch.optim.Adam(self.critics.parameters(), config.critic_lr,
                                               fused=True)
        self._actor_params = list(self.actor.parameters())
        self._low_t, self._high_t = torch.from_numpy(self.low), torch.from_numpy(self.high)
        # the soft update's pairs; freeze_actor_target (an ablation) leaves the actor's out
        self._sources = _floats(self.critics)
        self._targets = _floats(self.critic_targets)
        if not config.freeze_actor_target:
            self._sources, self._targets = (_floats(self.actor) + self._sources,
                                            _floats(self.actor_target) + self._targets)
        self.norm = RunningNorm(obs_dim) if config.obs_norm else None
        self.updates = 0
        self._training: bool | None = None

    def observe(self, obs: np.ndarray) -> None:
        """Count an observation seen in training into the normalisation statistics."""
        if self.norm is not None:
            self.norm.update(obs)

    def _in(self, obs: torch.Tensor) -> torch.Tensor:
        return obs if self.norm is None else self.norm(obs)

    def _mode(self, training: bool) -> None:
        """Switch train/eval mode (BatchNorm) only when it changes: the switch costs ~20 us."""
        if self._training is not training:
            self.actor.train(training)
            self.critics.train(training)
            self._training = training

    def act(self, obs: np.ndarray) -> np.ndarray:
        """The deterministic policy action (no noise) for one observation."""
        self._mode(False)
        with torch.inference_mode():
            x = torch.from_numpy(np.asarray(obs, dtype=np.float32)).unsqueeze(0)
            return self.actor(self._in(x))[0].numpy()

    def act_batch(self, obs: np.ndarray) -> np.ndarray:
        """The deterministic actions for a batch of observations ``(n, obs_dim)``: one
        actor call for n envs."""
        self._mode(False)
        with torch.inference_mode():
            x = torch.from_numpy(np.asarray(obs, dtype=np.float32))
            return self.actor(self._in(x)).numpy()

    def update(self, obs, act, rew, next_obs, terminated, horizon=None) -> dict[str, float]:
        """One gradient step of the critic(s); every ``policy_delay``-th call also one of
        the actor and a soft target update.

        The TD target masks ``terminated`` only, so a time-limit truncation bootstraps.
        ``horizon`` (n-step returns): the steps each reward sums, discounting by
        ``gamma ** horizon``; None is one step each.
        """
        cfg = self.config
        obs, act, rew, next_obs, term = (torch.as_tensor(x) for x in
                                         (obs, act, rew, next_obs, terminated))
        obs, next_obs = self._in(obs), self._in(next_obs)
        self._mode(True)
        y = self.td_target(rew, next_obs, term, horizon)
        qs = [c(obs, act) for c in self.critics]
        critic_loss = F.mse_loss(qs[0], y)
        for q in qs[1:]:
            critic_loss = critic_loss + F.mse_loss(q, y)
        self.critic_opt.zero_grad(set_to_none=True)
        critic_loss.backward()
        adam_step(self.critic_opt)
        self.updates += 1
        out = {"critic_loss": critic_loss.item(), "q": qs[0].mean().item()}
        if self.updates % cfg.policy_delay:
            return out

        actor_loss = -self.critic(obs, self.actor(obs)).mean()
        self.actor_opt.zero_grad(set_to_none=True)
        actor_loss.backward(inputs=self._actor_params)  # the critic's weights get no grad
        adam_step(self.actor_opt)

        with torch.no_grad():
            torch._foreach_lerp_(self._targets, self._sources, cfg.tau)
        out["actor_loss"] = actor_loss.item()
        return out

    def td_target(self, rew, next_obs, terminated, horizon=None) -> torch.Tensor:
        """``r + gamma^h (1 - terminated) min_i Q'_i(s', mu'(s') + eps)``: a truncated
        transition (``terminated`` 0) bootstraps from its true next observation. ``eps`` is
        TD3's clipped target noise (0 for DDPG); with one critic the min is that critic.
        ``h`` is ``horizon`` (1 if None). ``next_obs`` is as the networks see it
        (normalised, if ``obs_norm``)."""
        cfg = self.config
        with torch.no_grad():
            next_obs = torch.as_tensor(next_obs)
            a = self.actor_target(next_obs)
            if cfg.target_noise > 0:
                eps = (torch.randn_like(a) * cfg.target_noise).clamp(-cfg.target_noise_clip,
                                                                     cfg.target_noise_clip)
                a = torch.maximum(torch.minimum(a + eps, self._high_t), self._low_t)
            q_next = self.critic_targets[0](next_obs, a)
            for c in self.critic_targets[1:]:
                q_next = torch.minimum(q_next, c(next_obs, a))
            discount = cfg.gamma if horizon is None else cfg.gamma ** torch.as_tensor(horizon)
            return torch.as_tensor(rew) + discount * (1.0 - torch.as_tensor(terminated)) * q_next

    def state_dict(self) -> dict:
        return {"actor": self.actor.state_dict(), "critic": self.critics.state_dict(),
                "actor_target": self.actor_target.state_dict(),
                "critic_target": self.critic_targets.state_dict(),
                "actor_opt": self.actor_opt.state_dict(),
                "critic_opt": self.critic_opt.state_dict(), "updates": self.updates,
                "norm": None if self.norm is None else self.norm.state_dict()}

    def load_state_dict(self, state: dict) -> None:
        self.actor.load_state_dict(state["actor"])
        self.critics.load_state_dict(state["critic"])
        self.actor_target.load_state_dict(state["actor_target"])
        self.critic_targets.load_state_dict(state["critic_target"])
        self.actor_opt.load_state_dict(state["actor_opt"])
        self.critic_opt.load_state_dict(state["critic_opt"])
        self.updates = state["updates"]
        if self.norm is not None:
            self.norm.load_state_dict(state["norm"])


def _floats(module: torch.nn.Module) -> list[torch.Tensor]:
    """Parameters and float buffers (BatchNorm statistics), in a fixed order."""
    return [*module.parameters(), *(b for b in module.buffers() if b.is_floating_point())]

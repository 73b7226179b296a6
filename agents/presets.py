"""DDPG hyperparameters by name. ``seed`` is the report's Table 1 and §7.5.

Where the report is silent or ambiguous, this is what ``seed`` chooses:

- Actor output: the report ends the actor in a sigmoid. A sigmoid spans (0, 1) while
  gas and wheel span [-1, 1], so the sigmoid is rescaled onto the action bounds,
  ``low + (high - low) * sigmoid(x)``.
- Critic output: the report lists "LeakyReLU -> LeakyReLU -> LeakyReLU -> ReLU". A ReLU
  on Q would clamp the negative returns of the ``-d_target`` reward at 0 and stop all
  learning, so the three LeakyReLUs are the 400, 300 and 200 layers and Q is linear.
- OU noise: mu 0, theta 0.2, sigma 0.15 per control step (dt = 1); stationary std 0.25.
- Warm-up: not given; 1,000 uniformly random steps fill the buffer before the policy
  acts and the updates begin. One update per environment step after that.
- Weight initialisation: PyTorch's defaults (not given).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass


@dataclass(frozen=True)
class DDPGConfig:
    actor_hidden: tuple[int, ...] = (400, 300, 200)
    critic_hidden: tuple[int, ...] = (400, 300)  # on the observation; the action joins after
    critic_head: tuple[int, ...] = (200,)  # on [features, action]
    actor_output: str = "sigmoid"  # "sigmoid" (rescaled to the bounds) or "tanh"
    batch_norm: bool = False  # on the observation input and the pre-action hidden layers
    critic_layer_norm: bool = False  # LayerNorm after each hidden layer of the critic(s)
    actor_lr: float = 2.5e-4
    critic_lr: float = 2.5e-4
    batch_size: int = 64
    buffer_size: int = 1_000_000
    tau: float = 0.001
    gamma: float = 0.99
    exploration: str = "ou"  # "ou" or "gaussian"
    ou_mu: float = 0.0
    ou_theta: float = 0.2
    ou_sigma: float = 0.15
    gaussian_sigma: float = 0.1  # std of "gaussian" exploration, in action units
    twin_critics: bool = False  # TD3: the target is the minimum of two critics
    target_noise: float = 0.0  # TD3: std of the target policy smoothing noise
    target_noise_clip: float = 0.5
    policy_delay: int = 1  # TD3: actor and target updates every this many critic updates
    obs_norm: bool = False  # z-score observations by running statistics (clipped at 5)
    n_step: int = 1  # n-step returns: each stored reward sums this many steps (agents/train.py)
    train_every: int = 1  # one update round every this many environment steps
    warmup_steps: int = 1_000
    updates_per_step: int = 1
    threads: int = 1

    def replace(self, **changes) -> DDPGConfig:
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise ValueError(f"unknown DDPG settings: {', '.join(sorted(unknown))}")
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_dict(cls, d: dict) -> DDPGConfig:
        """From ``dataclasses.asdict`` output or its JSON (lists back to tuples)."""
        fields = {f.name: f for f in dataclasses.fields(cls)}
        unknown = set(d) - set(fields)
        if unknown:
            raise ValueError(f"unknown DDPG settings: {', '.join(sorted(unknown))}")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in d.items()})

    def __post_init__(self) -> None:
        if not (isinstance(self.n_step, int) and self.n_step >= 1):
            raise ValueError(f"n_step={self.n_step!r}: expected an int >= 1")


PRESETS: dict[str, DDPGConfig] = {
    "seed": DDPGConfig(),
    # TD3's fixes on a smaller, faster DDPG; used with the task options of zenbots.table2's
    # "tuned" recipe. No running obs normalisation: the task's observations are already in
    # [0, 1] / [-1, 1], and z-scores clipped at 5 saturate the sparse IR channels (std
    # ~0.01 on the raw scale: every reading nearer than ~3 cm looked the same). LayerNorm
    # in the critics: without it a critic on the narrow data of a fixed world diverged late
    # (critic loss 0.1 -> 6 between 30k and 90k steps, then the policy collapsed). 3-step
    # returns carry a collision's cost back three control steps (~0.1 s) per update.
    "tuned": DDPGConfig(actor_hidden=(256, 256), critic_hidden=(256,), critic_head=(256,),
                        actor_output="tanh", actor_lr=1e-3, critic_lr=1e-3, batch_size=128,
                        tau=0.005, exploration="gaussian", gaussian_sigma=0.2,
                        twin_critics=True, target_noise=0.2, target_noise_clip=0.5,
                        policy_delay=2, warmup_steps=5_000, critic_layer_norm=True,
                        n_step=3),
}


def preset(name: str) -> DDPGConfig:
    try:
        return PRESETS[name]
    except KeyError:
        raise ValueError(f"preset {name!r}: expected one of {', '.join(PRESETS)}") from None

"""DDPG hyperparameters by name.

``seed`` is the report's system: its Table 1 and §7.5, and where the report is silent,
the code it was built on (deepworlds' ``find_and_avoid`` supervisor, its ``networks.py``
and ``noise_generator.py``). ``docs/results/seed_recipe.md`` compares the two point by
point. In short, from the code:

- the find-and-avoid networks (:mod:`agents.networks`): LayerNorm after every hidden
  activation of the actor and of the critic's state path, the action through its own
  300-unit layer, a ReLU on the 200-unit layer and a linear Q, Xavier-uniform weights;
- the actor's sigmoid sent as it is, in (0, 1), although the robot maps its commands as
  if they spanned [-1, 1] (its comments say so): the policy alone always drives forward
  at 2-4 rad/s and turns one way, and only the noise reaches the other half;
- an RMSprop critic (the actor keeps Adam);
- OU noise with dt 0.01 (θ·dt = 0.002 per step: the noise drifts over ~500 steps);
- the noisy policy acts from the first step; updates start once the buffer holds a batch.

Not taken from the code: the actor target that never moves (a bug, kept only as the
``freeze_actor_target`` ablation), its batch of 256 (the report says 64), and its
time-outs stored as terminal (the report's Algorithm 1 bootstraps every transition).

``seed_literal`` is the report's text alone, with zenbots' own readings where it is
ambiguous (plain MLPs, Adam critic, OU per control step, 1,000 uniform warm-up steps).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass


@dataclass(frozen=True)
class DDPGConfig:
    actor_hidden: tuple[int, ...] = (400, 300, 200)
    critic_hidden: tuple[int, ...] = (400, 300)  # on the observation; the action joins after
    critic_head: tuple[int, ...] = (200,)  # on [features, action]
    actor_output: str = "sigmoid"  # "sigmoid" or "tanh" (rescaled to the bounds), or
    # "sigmoid_unscaled" (0..1 whatever the bounds: find-and-avoid's)
    networks: str = "mlp"  # "mlp" or "find_and_avoid" (agents/networks.py)
    batch_norm: bool = False  # on the observation input and the pre-action hidden layers
    critic_layer_norm: bool = False  # LayerNorm after each hidden layer of the critic(s)
    actor_lr: float = 2.5e-4
    critic_lr: float = 2.5e-4
    critic_optimizer: str = "adam"  # "adam" or "rmsprop"
    batch_size: int = 64
    buffer_size: int = 1_000_000
    tau: float = 0.001
    gamma: float = 0.99
    exploration: str = "ou"  # "ou" or "gaussian"
    ou_mu: float = 0.0
    ou_theta: float = 0.2
    ou_sigma: float = 0.15
    ou_dt: float = 1.0  # the OU time step, in control steps
    gaussian_sigma: float = 0.1  # std of "gaussian" exploration, in action units
    twin_critics: bool = False  # TD3: the target is the minimum of two critics
    target_noise: float = 0.0  # TD3: std of the target policy smoothing noise
    target_noise_clip: float = 0.5
    policy_delay: int = 1  # TD3: actor and target updates every this many critic updates
    obs_norm: bool = False  # z-score observations by running statistics (clipped at 5)
    n_step: int = 1  # n-step returns: each stored reward sums this many steps (agents/train.py)
    train_every: int = 1  # one update round every this many environment steps
    warmup_steps: int = 1_000  # no updates before; the actions are warmup_actions'
    warmup_actions: str = "uniform"  # "uniform" random, or "policy" (the noisy policy)
    updates_per_step: int = 1
    threads: int = 1
    freeze_actor_target: bool = False  # ablation only: deepworlds' bug, the target never moves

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
        require_ints(self, n_step=1, warmup_steps=0, batch_size=1, buffer_size=1, train_every=1,
                     updates_per_step=1, policy_delay=1, threads=1)
        for name, low, high in (("actor_lr", 0, math.inf), ("critic_lr", 0, math.inf),
                                ("tau", 0, 1), ("gamma", 0, 1)):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and low < v <= high):
                raise ValueError(f"{name}={v!r}: expected a number in ({low}, {high}]")
        for name, allowed in CHOICES.items():
            if getattr(self, name) not in allowed:
                raise ValueError(f"{name}={getattr(self, name)!r}: expected one of "
                                 f"{', '.join(map(repr, allowed))}")


def require_ints(obj, **least: int) -> None:
    """Each named field of ``obj`` is an int (not a bool) of at least its bound."""
    for name, low in least.items():
        v = getattr(obj, name)
        if not (isinstance(v, int) and not isinstance(v, bool) and v >= low):
            raise ValueError(f"{name}={v!r}: expected an int >= {low}")


CHOICES = {"actor_output": ("sigmoid", "tanh", "sigmoid_unscaled"),
           "networks": ("mlp", "find_and_avoid"), "critic_optimizer": ("adam", "rmsprop"),
           "exploration": ("ou", "gaussian"), "warmup_actions": ("uniform", "policy")}


PRESETS: dict[str, DDPGConfig] = {
    "seed": DDPGConfig(networks="find_and_avoid", actor_output="sigmoid_unscaled",
                       critic_optimizer="rmsprop", ou_dt=0.01, warmup_steps=64,
                       warmup_actions="policy"),
    "seed_literal": DDPGConfig(),
    # TD3's fixes on a smaller, faster DDPG, LayerNorm critics and 3-step returns; with the
    # "tuned" recipe's task options (zenbots/recipes.py). Why each ingredient, and what was
    # tried and dropped: docs/training.md (the ablations).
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

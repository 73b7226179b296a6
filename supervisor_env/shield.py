"""Safety shields: a hand-written rule that may overrule the policy's action before the
robot applies it.

``make(..., shield="ir")`` wraps a task env in :class:`ShieldAction`: each step the env
applies ``shield(obs, action)``, where ``obs`` is the observation the action answers, and
the policy, which learns from its own action, meets the shield as part of the world (a
post-posed shield: Alshiekh et al., AAAI 2018). find_and_avoid_v2 (Tsampazis et al., MLSP
2023) masks its discrete forward action near obstacles in the same spirit. A shield reads
the observation alone, the robot's own sensors, so it runs on a real robot as it does here,
and it is deterministic.

:data:`SHIELDS` names the rules. A shield is ``shield(obs, action) -> action`` on the
task's own (single-frame) observation; the wrapper sits inside ``history``'s frame stack,
and inside a ``prior``'s residual, so it has the last word on the action.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

# Where the forward gas starts to be capped and where it is a stop, in IR proximity
# (1 - distance / 7 cm): for the front pair (ps0, ps7 at +-17 degrees) 0.3 and 0.6 (4.9 and
# 2.8 cm), since a box's corner dead ahead passes between their beams, which read 0.64 as
# the body touches it; for the diagonal pair (ps1, ps6 at +-46 degrees) 0.5 and 0.8 (3.5
# and 1.4 cm), since a wall alongside 1 cm off the body already reads 0.56 there. The robot
# covers at most 5 mm in a control step, and a generated wall's gap (15 cm or more) keeps
# its edges beyond the diagonal pair's 3.5 cm.
FRONT_SLOW, FRONT_STOP = 0.3, 0.6
DIAGONAL_SLOW, DIAGONAL_STOP = 0.5, 0.8

Shield = Callable[[np.ndarray, np.ndarray], np.ndarray]


def ir_shield(obs: np.ndarray, action: np.ndarray) -> np.ndarray:
    """Cap the forward gas by the nearest obstacle the front IR sensors see, from full
    speed at the ``*_SLOW`` proximities down to a stop at ``*_STOP``; the wheel (the turn)
    is left to the policy, so a robot stopped at a wall turns away on the spot (the e-puck
    is round: turning in place touches nothing). For the e-puck navigation tasks'
    observation and forward-only drive, on which gas -1 is a stop. Returns ``action``
    itself when it leaves it."""
    front, diagonal = max(float(obs[0]), float(obs[7])), max(float(obs[1]), float(obs[6]))
    room = min(1.0, max(0.0, (FRONT_STOP - front) / (FRONT_STOP - FRONT_SLOW)),
               max(0.0, (DIAGONAL_STOP - diagonal) / (DIAGONAL_STOP - DIAGONAL_SLOW)))
    cap = 2.0 * room - 1.0
    if action[0] <= cap:
        return action
    return np.array([cap, action[1]], np.float32)


SHIELDS: dict[str, Shield] = {"ir": ir_shield}


def check_shield(name: str, task: object) -> Shield:
    """The shield called ``name``, if ``task`` (the Task instance) observes what it reads
    and drives as it commands."""
    from supervisor_env.residual import check_epuck_task

    if name not in SHIELDS:
        raise ValueError(f"shield={name!r}: expected one of {', '.join(SHIELDS)}")
    check_epuck_task(f"shield={name!r}", task)
    return SHIELDS[name]


class ShieldAction(gym.Wrapper):
    """Applies ``shield(obs, action)`` for the observation ``obs`` the action answers.

    ``info["shielded"]`` is whether the shield changed the step's action (a shield
    returns the very action it leaves alone).
    """

    def __init__(self, env: gym.Env, shield: Shield):
        super().__init__(env)
        if not isinstance(env.action_space, gym.spaces.Box):
            raise TypeError(f"ShieldAction needs a Box action space, got {env.action_space}")
        self.shield = shield
        self._obs: np.ndarray | None = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._obs = obs
        return obs, info

    def step(self, action):
        if self._obs is None:
            raise RuntimeError("ShieldAction.step before reset")
        given = np.asarray(action, np.float32)
        safe = self.shield(self._obs, given)
        obs, reward, terminated, truncated, info = self.env.step(safe)
        self._obs = obs
        return obs, reward, terminated, truncated, {**info,
                                                    "shielded": safe is not given}

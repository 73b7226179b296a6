"""Residual actions: the policy's action is added to a hand-written controller's.

``make(..., prior="follow")`` wraps a task env in :class:`ResidualAction`: each step the
env applies ``clip(prior(obs) + action)``, where ``obs`` is the observation the policy
acted on. The policy therefore starts from the controller's behaviour and learns only the
correction (residual reinforcement learning: Johannink et al., ICRA 2019; Silver et al.,
arXiv:1812.06298). Since ``action`` spans the whole action space, any final action stays
reachable. The prior reads the observation alone, so it adds no input the policy does not
perceive, and it is deterministic.

:data:`PRIORS` names the controllers. A prior is ``prior(obs) -> action`` on the task's own
(single-frame) observation; the wrapper sits inside ``history``'s frame stack.
"""

from __future__ import annotations

from collections.abc import Callable

import gymnasium as gym
import numpy as np

from worlds.epuck import IR_SENSORS

# the e-puck's IR directions (rad) and how much each steers: the side sensors fully, the
# front ones less (an obstacle dead ahead is the route's job to go round)
_IR_ANGLES = np.radians([a for *_, a in IR_SENSORS])
_IR_STEER = -np.sign(np.sin(_IR_ANGLES)) * np.abs(np.cos(_IR_ANGLES / 2))
FOLLOW_TURN, FOLLOW_AVOID = 2.0, 2.0  # wheel per unit of bearing / pi, and of proximity


def follow(obs: np.ndarray) -> np.ndarray:
    """A route follower with IR avoidance for the e-puck navigation tasks' observation
    (8 IR proximities in [0, 1], 1 touching; the distance; the bearing of the way over pi):
    turn towards the bearing and away from near obstacles, and drive forward only when
    the bearing is within 90 degrees and the front is clear. ``[gas, wheel]`` in [-1, 1]
    (the tasks' forward-only drive maps gas -1..1 onto 0..full speed)."""
    ir, bearing = obs[:8], float(obs[9])
    wheel = FOLLOW_TURN * bearing + FOLLOW_AVOID * float(ir @ _IR_STEER)
    front = max(float(ir[0]), float(ir[7]), 0.7 * float(ir[1]), 0.7 * float(ir[6]))
    speed = max(0.0, 1.0 - 2.0 * abs(bearing)) * (1.0 - min(front, 1.0))
    return np.array([2.0 * speed - 1.0, min(1.0, max(-1.0, wheel))], np.float32)


PRIORS: dict[str, Callable[[np.ndarray], np.ndarray]] = {"follow": follow}


def check_prior(name: str, task: object) -> Callable[[np.ndarray], np.ndarray]:
    """The prior called ``name``, if ``task`` (the Task instance) observes what it reads
    and drives as it commands."""
    if name not in PRIORS:
        raise ValueError(f"prior={name!r}: expected one of {', '.join(PRIORS)}")
    check_epuck_task(f"prior={name!r}", task)
    return PRIORS[name]


def check_epuck_task(option: str, task: object) -> None:
    """Refuse, naming ``option``, a task whose observation is not the e-puck navigation
    tasks' (8 IR proximities, distance, bearing over pi) or whose drive is not the
    forward-only one (on which gas -1 is a stop): the controllers here read and command
    those."""
    from supervisor_env.tasks.navigation import IR_OBS, NavigationTask

    if not (isinstance(task, NavigationTask) and task.sensors == 8
            and task.ir_obs is IR_OBS["linear"] and task.target_obs == "zenbots"):
        raise ValueError(f"{option} reads the e-puck navigation tasks' observation "
                         "with ir_obs='linear' and target_obs='zenbots' (8 IR proximities, "
                         f"distance, bearing over pi); task {type(task).__name__} observes "
                         "something else")
    if task.reverse or task.drive != "gas_wheel":
        raise ValueError(f"{option} commands the forward-only drive (reverse=False, "
                         f"drive='gas_wheel': gas -1 is a stop); the task has "
                         f"reverse={task.reverse!r}, drive={task.drive!r}")


class ResidualAction(gym.Wrapper):
    """Applies ``clip(prior(obs) + action)`` for the observation ``obs`` the action answers.

    ``info["prior_action"]`` is the controller's part of the step's action.
    """

    def __init__(self, env: gym.Env, prior: Callable[[np.ndarray], np.ndarray]):
        super().__init__(env)
        space = env.action_space
        if not isinstance(space, gym.spaces.Box):
            raise TypeError(f"ResidualAction needs a Box action space, got {space}")
        self.prior = prior
        self._low, self._high = space.low, space.high
        self._base: np.ndarray | None = None

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._base = np.asarray(self.prior(obs), np.float32)
        return obs, info

    def step(self, action):
        if self._base is None:
            raise RuntimeError("ResidualAction.step before reset")
        base = self._base
        final = np.clip(np.asarray(action, np.float32) + base, self._low, self._high)
        obs, reward, terminated, truncated, info = self.env.step(final)
        self._base = np.asarray(self.prior(obs), np.float32)
        return obs, reward, terminated, truncated, {**info, "prior_action": base}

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

import functools
from collections.abc import Callable

import gymnasium as gym
import numpy as np

from supervisor_env.tasks.mapping_navigation import SWEEP_OBS_M, TOF_OBS_MM

# Where the forward gas starts to be capped and where it is a stop, in IR proximity
# (1 - distance / 7 cm), per pair of sensors: (indices, slow, stop). The front pair (ps0,
# ps7 at +-17 degrees) stops at 3.5 cm, since a box's corner dead ahead passes between
# their beams, which read 0.64 as the body touches it (row 3's box, tests/test_shield.py);
# the diagonal pair (ps1, ps6 at +-46) at 2.1 cm, since by the beams' geometry a wall
# alongside 1 cm off the body already reads ~0.56 there; the side pair (ps2, ps5 at +-90)
# only at a scrape (1 cm from the sensor, ~0.5 cm off the body). The robot covers at most
# 5 mm in a control step. Chosen on training layouts. Blind spot: a wall's end, 2 cm
# thick, dead ahead passes between the front beams unseen (ir_tof_shield's ToF sees it).
IR_PAIRS: tuple[tuple[tuple[int, int], float, float], ...] = (
    ((0, 7), 0.2, 0.5), ((1, 6), 0.4, 0.7), ((2, 5), 0.6, 0.85))

Shield = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _capped(action: np.ndarray, room: float) -> np.ndarray:
    """``action`` with its gas capped to ``room`` of full speed (0: a stop); ``action``
    itself when it is under the cap."""
    cap = 2.0 * min(1.0, max(0.0, room)) - 1.0
    if action[0] <= cap:
        return action
    return np.array([cap, action[1]], np.float32)


def ir_shield(obs: np.ndarray, action: np.ndarray) -> np.ndarray:
    """Cap the forward gas by the nearest obstacle the front and side IR sensors see,
    from full speed at a pair's ``slow`` proximity down to a stop at its ``stop``
    (:data:`IR_PAIRS`); the wheel (the turn) is left to the policy, so a robot stopped at a
    wall turns away on the spot (the e-puck is round: turning in place sweeps no new
    ground). For the e-puck navigation tasks' observation and forward-only drive, on
    which gas -1 is a stop. Returns ``action`` itself when it leaves it."""
    room = 1.0
    for (i, j), slow, stop in IR_PAIRS:
        near = max(float(obs[i]), float(obs[j]))
        room = min(room, max(0.0, (stop - near) / (stop - slow)))
    return _capped(action, room)


# The time-of-flight reading's cap (ir_tof_shield), in mm from the sensor at the body's
# front: full gas from TOF_SLOW_MM, a stop at TOF_STOP_MM. Its one beam, dead ahead, is
# where the front IR pair is blind (a wall's 2 cm end passes between their beams).
TOF_SLOW_MM, TOF_STOP_MM = 60.0, 20.0
# The free travel's cap (ir_tof_sweep_shield), in m the body can move straight ahead
# before it touches a hit its sensors saw lately: full gas from SWEEP_SLOW_M, a stop at
# SWEEP_STOP_M. The robot covers at most ~4 mm in a control step.
SWEEP_SLOW_M, SWEEP_STOP_M = 0.015, 0.003


def ir_tof_shield(obs: np.ndarray, action: np.ndarray, tof: int = -1) -> np.ndarray:
    """:func:`ir_shield` that also caps the forward gas by the time-of-flight reading dead
    ahead, from full speed at ``TOF_SLOW_MM`` to a stop at ``TOF_STOP_MM``. Reads the
    ToF proximity (the mapping task's ``tof_obs``) at index ``tof``."""
    mm = (1.0 - float(obs[tof])) * TOF_OBS_MM
    return _capped(ir_shield(obs, action), (mm - TOF_STOP_MM) / (TOF_SLOW_MM - TOF_STOP_MM))


def ir_tof_sweep_shield(obs: np.ndarray, action: np.ndarray, tof: int = -2,
                        sweep: int = -1) -> np.ndarray:
    """:func:`ir_tof_shield` that also caps the forward gas by the body's free travel
    ahead against the hits its sensors saw lately (the mapping task's ``sweep_obs``, at
    index ``sweep``), from full speed at ``SWEEP_SLOW_M`` to a stop at ``SWEEP_STOP_M``:
    what slipped between the beams is still remembered."""
    free = (1.0 - float(obs[sweep])) * SWEEP_OBS_M
    return _capped(ir_tof_shield(obs, action, tof),
                   (free - SWEEP_STOP_M) / (SWEEP_SLOW_M - SWEEP_STOP_M))


# Where cruise (cruise_ir_tof_sweep_shield) calls the way ahead clear: the free travel at
# its observed maximum (SWEEP_OBS_M), the ToF reading past CRUISE_TOF_MM and the front IR
# pair under CRUISE_IR (the ir shield's slow point). Chosen on training-type maze layouts.
CRUISE_TOF_MM, CRUISE_IR = 100.0, 0.2


def way_clear(obs: np.ndarray, tof: int = -2, sweep: int = -1) -> bool:
    """Whether the robot's own sensors see the way ahead clear: the free travel at its
    maximum, the ToF past ``CRUISE_TOF_MM`` and the front IR pair under ``CRUISE_IR``."""
    free = (1.0 - float(obs[sweep])) * SWEEP_OBS_M
    mm = (1.0 - float(obs[tof])) * TOF_OBS_MM
    return (free >= SWEEP_OBS_M and mm > CRUISE_TOF_MM
            and max(float(obs[0]), float(obs[7])) < CRUISE_IR)


def cruise(obs: np.ndarray, action: np.ndarray, tof: int = -2, sweep: int = -1) -> np.ndarray:
    """Full forward gas where :func:`way_clear`; the turn is left to the policy. A drive
    rule, not a safety one, for a policy that eases off the gas in the open too
    (docs/results/generalisation.md). Returns ``action`` itself where it leaves it."""
    if not way_clear(obs, tof, sweep) or action[0] >= 1.0:
        return action
    return np.array([1.0, action[1]], np.float32)


def cruise_ir_tof_sweep_shield(obs: np.ndarray, action: np.ndarray, tof: int = -2,
                               sweep: int = -1) -> np.ndarray:
    """:func:`cruise`, then :func:`ir_tof_sweep_shield`, which keeps the last word."""
    return ir_tof_sweep_shield(obs, cruise(obs, action, tof, sweep), tof, sweep)


SHIELDS: dict[str, Shield] = {"ir": ir_shield, "ir+tof": ir_tof_shield,
                              "ir+tof+sweep": ir_tof_sweep_shield,
                              "cruise+ir+tof+sweep": cruise_ir_tof_sweep_shield}
# what each shield reads beside the e-puck frame: the mapping task's extras
READS: dict[str, tuple[str, ...]] = {"ir": (), "ir+tof": ("tof",),
                                     "ir+tof+sweep": ("tof", "sweep"),
                                     "cruise+ir+tof+sweep": ("tof", "sweep")}


def check_shield(name: str, task: object) -> Shield:
    """The shield called ``name``, if ``task`` (the Task instance) observes what it reads
    and drives as it commands; bound to where the task's observation holds its reads."""
    from supervisor_env.residual import check_epuck_task

    if name not in SHIELDS:
        raise ValueError(f"shield={name!r}: expected one of {', '.join(SHIELDS)}")
    check_epuck_task(f"shield={name!r}", task)
    extras = getattr(task, "extras", {})
    missing = [r for r in READS[name] if r not in extras]
    if missing:
        options = " and ".join(f"{r}_obs=True" for r in READS[name])
        raise ValueError(f"shield={name!r} reads the observation's {', '.join(missing)} "
                         f"value; give the mapping task {options} on a world whose robot "
                         f"sends them (map_nav_mixed_tof_obs, map_nav_mixed_sweep); task "
                         f"{type(task).__name__} does not observe them")
    if not READS[name]:
        return SHIELDS[name]
    return functools.partial(SHIELDS[name], **{r: extras[r] for r in READS[name]})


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

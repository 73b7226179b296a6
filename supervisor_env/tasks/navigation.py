"""The seed's task (§7): e-puck obstacle avoidance and target acquisition.

Observation (10 float32 values), normalised:

- ``ps0..ps7``: with ``ir_obs="raw"`` (the seed's) the raw IR values divided by 4095 (the
  lookup table's maximum) and clipped to [0, 1]; with ``ir_obs="linear"`` the distance
  each value implies (the inverted lookup table) as ``1 - d / 7 cm``, linear in distance.
  Either way 0 is nothing in range and 1 is touching. The raw scale crowds 2-7 cm into
  [0.016, 0.094]; the linear one spreads the whole range evenly;
- the Euclidean distance to the target divided by the arena diagonal, in [0, 1];
- the bearing of the target in the robot frame divided by pi, in [-1, 1] (positive: the
  target is to the left).

The registered env's ``history=k > 1`` stacks the last ``k`` observations with gymnasium's
``FrameStackObservation`` (oldest first, ``10 k`` values; at reset the first one fills the
older slots). One frame is memoryless, and an obstacle corner can slip between two IR rays
(ps1 and ps2, ps5 and ps6 are 44 degrees apart) in the steps before contact; the older
frames still show it.

Action: ``[gas, wheel]`` in [-1, 1]: left wheel ``gas - wheel``, right wheel
``gas + wheel``, each clipped to [-1, 1] and scaled to the motor's max velocity (so
``wheel > 0`` turns left). With ``reverse=False`` gas maps onto [0, 1] (forward only).
Reward presets are picked by name from :data:`REWARDS`; ``clearance > 0`` adds the
clearance term to any of them (how deep the nearest obstacle is inside a safety margin:
with ``clearance_from="ir"`` from the IR readings, :func:`proximity`; with ``"body"`` from
the true gap between the robot's body and the nearest wall or obstacle, which the
supervisor knows by privileged access and which also sees what slips between two IR rays,
:data:`BODY_MARGIN`), and ``smooth > 0`` the smoothness
term, ``smooth * |a_t - a_{t-1}|_1 / 2`` per step (zigzag steering costs; the episode's
first action is compared with zeros). With ``smooth > 0`` the observation also ends with
the action just applied (2 values), so the cost of the next one is known to the policy.

The robot's message is the 8 raw IR values of
:class:`~robot_controller.controllers.epuck_navigation.EpuckNavigationController`; the
task's command is ``[gas, wheel]``. One :class:`NavigationTask` runs in either scheme.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from gymnasium import spaces

from supervisor_env.task import Task
from worlds.epuck import IR_RANGE, EpuckParams, ir_distance

IR_MAX = 4095.0
CLEARANCE_MARGIN = 0.04  # m from a sensor: nearer than this, the clearance term bites
BODY_MARGIN = 0.03  # m of gap around the body: nearer than this, the body clearance term bites
CLEARANCE_FROM = ("ir", "body")


def proximity(ir: list[float], margin: float = CLEARANCE_MARGIN) -> float:
    """How far into the safety margin the nearest obstacle is, in [0, 1]: 0 when every
    sensor reads farther than ``margin`` (or nothing), 1 at contact."""
    return max(0.0, 1.0 - float(ir_distance(max(ir))) / margin)


FIND_AND_AVOID_IR_MAX = 1023.0  # find-and-avoid scales IR from [0, 1023] (unclipped)
IR_OBS = {"raw": lambda ir: np.array([min(max(v / IR_MAX, 0.0), 1.0) for v in ir]),
          "linear": lambda ir: 1.0 - ir_distance(ir) / IR_RANGE,
          "find_and_avoid": lambda ir: np.asarray(ir) / FIND_AND_AVOID_IR_MAX}
IR_OBS_HIGH = {"raw": 1.0, "linear": 1.0, "find_and_avoid": IR_MAX / FIND_AND_AVOID_IR_MAX}
TARGET_OBS = ("zenbots", "find_and_avoid")
FIND_AND_AVOID_DISTANCE = 1.5  # m: find-and-avoid scales the target distance from [0, 1.5]
DRIVES = ("gas_wheel", "find_and_avoid")
MAX_WHEEL_SPEED = EpuckParams.max_wheel_speed  # rad/s


def find_and_avoid_wheels(gas: float, wheel: float) -> tuple[float, float]:
    """find-and-avoid's robot.py: gas ``(g + 1) 2`` clipped to [0, 4] rad/s (always
    forward), turn ``2 w`` clipped to [-2, 2], left ``gas + turn`` and right ``gas - turn``,
    each clipped to [0, 6] rad/s."""
    g = min(4.0, max(0.0, (gas + 1.0) * 2.0))
    w = min(2.0, max(-2.0, wheel * 2.0))
    return min(6.0, max(0.0, g + w)), min(6.0, max(0.0, g - w))


NO_ACTION = np.zeros(2, np.float32)  # before an episode's first action
NO_ACTION.flags.writeable = False


@dataclass(frozen=True)
class StepState:
    """What one step of the task is: observed, then rewarded, ended and reported."""

    distance: float
    previous_distance: float
    collided: bool
    reached: bool
    proximity: float = 0.0  # see clearance_depth()
    action: np.ndarray = field(default_factory=lambda: NO_ACTION)  # only with smoothness
    previous_action: np.ndarray = field(default_factory=lambda: NO_ACTION)
    steps: int = 0  # of the episode
    target: tuple[float, float] = (0.0, 0.0)  # read once per episode: it does not move


def seed_reward(s: StepState) -> float:
    """Seed §7.4: -10 on collision, +500 within the threshold, else -d_target."""
    if s.collided:
        return -10.0
    if s.reached:
        return 500.0
    return -s.distance


PROGRESS = 100.0  # reward per metre of progress towards the target


def progress_reward(s: StepState) -> float:
    """Progress ``100 (d_{t-1} - d_t)`` each step (a potential-based shaping term, in the
    undiscounted sense: it sums to 100 per metre gained), +10 on arrival, -10 on collision.
    A collision also forfeits the progress still to make, so crashing never pays."""
    if s.collided:
        return -10.0
    gain = PROGRESS * (s.previous_distance - s.distance)
    return gain + 10.0 if s.reached else gain


TIME_PENALTY = 0.01  # per step: standing still forever (-6 over 600 steps) beats no crash


def progress_time_reward(s: StepState) -> float:
    """:func:`progress_reward` minus 0.01 per step, so freezing beside an obstacle is no
    longer free (a whole episode of it costs 6, still less than a crash)."""
    r = progress_reward(s)
    return r if s.collided else r - TIME_PENALTY


REWARDS: dict[str, Callable[[StepState], float]] = {"seed": seed_reward,
                                                    "progress": progress_reward,
                                                    "progress_time": progress_time_reward}


def goal_in_start_frame(env, robot: str, target: tuple[float, float]) -> tuple[float, float]:
    """``target`` in the robot's frame at the start of the episode: the goal a navigation
    stack is given."""
    x0, y0, th0 = env.getFromDef(robot).pose2d()
    dx, dy = target[0] - x0, target[1] - y0
    c, s = math.cos(th0), math.sin(th0)
    return (c * dx + s * dy, -s * dx + c * dy)


class NavigationTask(Task):
    """Observation, reward and termination of the navigation task, for both schemes."""

    controller = "robot_controller.controllers.epuck_navigation:EpuckNavigationController"
    default_world = "nav_random_empty"
    robot = "EPUCK"
    target_def = "TARGET"
    sensors, sensor_name = 8, "IR"  # the robot's message: this many values

    def __init__(self, *, threshold: float = 0.05, reward: str = "seed",
                 clearance: float = 0.0, ir_obs: str = "raw", clearance_from: str = "ir",
                 smooth: float = 0.0, terminate_on_collision: bool = True,
                 reverse: bool = True, drive: str = "gas_wheel", target_obs: str = "zenbots",
                 collision_cost: float | None = None, time_penalty: float | None = None):
        """``collision_cost``: the reward of a step in collision is minus this (default:
        the reward preset's, 10; a larger one makes a crash on the way cost more than
        the progress it risked). ``time_penalty``: what a step out of collision costs
        (default: the preset's, :data:`TIME_PENALTY` for ``progress_time``, else 0; a
        larger one makes standing still, or circling, cost more than moving on). The
        other options are described in the module docstring."""
        if reward not in REWARDS:
            raise ValueError(f"reward={reward!r}: expected one of {', '.join(REWARDS)}")
        if ir_obs not in IR_OBS:
            raise ValueError(f"ir_obs={ir_obs!r}: expected one of {', '.join(IR_OBS)}")
        if drive not in DRIVES:
            raise ValueError(f"drive={drive!r}: expected one of {', '.join(DRIVES)}")
        if target_obs not in TARGET_OBS:
            raise ValueError(f"target_obs={target_obs!r}: expected one of "
                             f"{', '.join(TARGET_OBS)}")
        if not (isinstance(threshold, (int, float)) and threshold > 0):
            raise ValueError(f"threshold={threshold}: expected a distance > 0 (m)")
        if not (math.isfinite(clearance) and clearance >= 0):
            raise ValueError(f"clearance={clearance}: expected a weight >= 0 (0: off)")
        if clearance_from not in CLEARANCE_FROM:
            raise ValueError(f"clearance_from={clearance_from!r}: expected one of "
                             f"{', '.join(CLEARANCE_FROM)}")
        if not (math.isfinite(smooth) and smooth >= 0):
            raise ValueError(f"smooth={smooth}: expected a weight >= 0 (0: off)")
        if collision_cost is not None and not (
                isinstance(collision_cost, (int, float)) and math.isfinite(collision_cost)
                and collision_cost >= 0):
            raise ValueError(f"collision_cost={collision_cost!r}: expected a cost >= 0 "
                             "(the reward of a step in collision is minus it)")
        if time_penalty is not None and not (
                isinstance(time_penalty, (int, float)) and math.isfinite(time_penalty)
                and time_penalty >= 0):
            raise ValueError(f"time_penalty={time_penalty!r}: expected a cost >= 0 a step")
        self.collision_cost = None if collision_cost is None else float(collision_cost)
        preset = TIME_PENALTY if reward == "progress_time" else 0.0
        self.time_penalty = preset if time_penalty is None else float(time_penalty)
        self._extra_time_cost = self.time_penalty - preset  # beyond what the preset takes
        self.threshold, self.reward_name = float(threshold), reward
        self.reward_fn, self.ir_obs = REWARDS[reward], IR_OBS[ir_obs]
        self.clearance, self.clearance_from = float(clearance), clearance_from
        self.smooth = float(smooth)
        self.terminate_on_collision, self.reverse = terminate_on_collision, reverse
        self.drive, self.target_obs = drive, target_obs
        bearing_low = 0.0 if target_obs == "find_and_avoid" else -1.0
        low = np.array([0.0] * self.sensors + [0.0, bearing_low]
                       + ([-1.0, -1.0] if self.smooth else []), dtype=np.float32)
        high = np.ones(len(low), np.float32)
        high[:self.sensors] = IR_OBS_HIGH.get(ir_obs, 1.0)
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)
        self.diagonal = math.sqrt(2.0)

    def sensor_obs(self, message: list[float]) -> np.ndarray:
        """The sensor part of the observation, in [0, 1] (1: touching)."""
        return self.ir_obs(message)

    def setup(self, env) -> None:
        w, h = env.world.arena.size
        self.diagonal = math.hypot(w, h)

    def command(self, action) -> list[float]:
        """The ``[gas, wheel]`` the robot applies for ``action``. With ``reverse=False``
        gas in [-1, 1] maps onto [0, 1]: the robot only drives forward (and turns). With
        ``drive="find_and_avoid"`` the wheel speeds are :func:`find_and_avoid_wheels`',
        sent as the ``[gas, wheel]`` that gives them exactly."""
        gas, wheel = float(action[0]), float(action[1])
        if self.drive == "find_and_avoid":
            left, right = find_and_avoid_wheels(gas, wheel)
            return [(left + right) / (2 * MAX_WHEEL_SPEED), (right - left) / (2 * MAX_WHEEL_SPEED)]
        return [gas if self.reverse else (gas + 1.0) / 2.0, wheel]

    def target_geometry(self, env, target: tuple[float, float]) -> tuple[float, float]:
        """(distance, bearing) of ``target`` from the robot, by privileged access."""
        x, y, yaw = env.getFromDef(self.robot).pose2d()
        tx, ty = target
        d = math.hypot(tx - x, ty - y)
        heading = math.atan2(ty - y, tx - x) - yaw
        return d, math.atan2(math.sin(heading), math.cos(heading))

    def observe(self, env, message, previous, action):
        ir = message
        if len(ir) != self.sensors:
            raise ValueError(f"robot sent {len(ir)} values, expected the {self.sensors} "
                             f"{self.sensor_name} values")
        first = previous is None
        target = (tuple(env.getFromDef(self.target_def).getPosition()[:2]) if first
                  else previous.target)
        d, bearing = self.target_geometry(env, target)
        collided = bool(env.simulator.robots[self.robot].collided)
        near = self.clearance_depth(env, ir) if self.clearance else 0.0  # only its term reads it
        # the action matters only to the smoothness term (its cost and its observation)
        act = (np.clip(np.asarray(action, np.float32), -1.0, 1.0)
               if self.smooth and not first else NO_ACTION)
        state = StepState(d, d if first else previous.distance, collided, d < self.threshold,
                          near, act, NO_ACTION if first else previous.action,
                          0 if first else previous.steps + 1, target)
        if self.target_obs == "find_and_avoid":
            where = [min(d / FIND_AND_AVOID_DISTANCE, 1.0), (bearing + math.pi) / (2 * math.pi)]
        else:
            where = [min(d / self.diagonal, 1.0), bearing / math.pi]
        sensed = np.ravel(self.sensor_obs(ir))
        n = sensed.size
        obs = np.empty(n + 2 + (len(act) if self.smooth else 0), np.float32)
        obs[:n], obs[n:n + 2] = sensed, where
        if self.smooth:
            obs[n + 2:] = act
        return obs, state

    def clearance_depth(self, env, ir: list[float]) -> float:
        """The clearance term's depth into the safety margin, in [0, 1] (see the module)."""
        if self.clearance_from == "ir":
            return proximity(ir)
        robot = env.simulator.robots[self.robot]
        return min(1.0, max(0.0, 1.0 - env.simulator.clearance(robot, BODY_MARGIN)
                            / BODY_MARGIN))

    def reward(self, s: StepState) -> float:
        """The reward preset's value, minus ``clearance * proximity`` (the clearance
        term: a cost per step for running inside the safety margin of an obstacle) and the
        smoothness term; a step in collision is worth ``-collision_cost`` if set."""
        if s.collided and self.collision_cost is not None:
            return -self.collision_cost
        r = self.reward_fn(s)
        if not s.collided:
            r -= self._extra_time_cost
        if self.clearance and not s.collided:
            r -= self.clearance * s.proximity
        if self.smooth:
            r -= self.smooth * 0.5 * float(np.abs(s.action - s.previous_action).sum())
        return float(r)

    def terminated(self, s: StepState) -> bool:
        return s.reached or (self.terminate_on_collision and s.collided)

    def info(self, s: StepState) -> dict:
        return {"distance": s.distance, "collision": s.collided, "success": s.reached,
                "episode_steps": s.steps}

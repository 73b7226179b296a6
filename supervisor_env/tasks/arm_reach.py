"""Reaching with a planar two-joint arm: bring the fingertip within 2 cm of a random target.

The robot's message is its two joint angles (encoders,
:class:`~robot_controller.controllers.arm_reach.ArmReachController`); the action is one
joint velocity per joint in [-1, 1]. Observation (10 float32 values in [-1, 1]): the sine
and cosine of each joint angle, each joint's velocity (finite differences) over 3 rad/s,
the target minus the fingertip and the target itself, both over the arm's reach. The
supervisor reads the fingertip and the target by privileged access. Reward: 10 per metre of
progress towards the target, -0.01 per step, +1 on arrival, which ends the episode; the
registered env truncates at 150 steps (4.8 s).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from supervisor_env.task import Task

REACH = 0.22  # m: upper arm 0.12 + forearm 0.10
MAX_SPEED = 3.0  # rad/s


@dataclass(frozen=True)
class ReachState:
    angles: tuple[float, float]
    distance: float
    previous_distance: float
    reached: bool
    target: tuple[float, float]
    steps: int = 0


class ArmReachTask(Task):
    controller = "robot_controller.controllers.arm_reach:ArmReachController"
    default_world = "arm_reach"
    robot = "ARM"
    tip, target_def = "tip", "TARGET"

    def __init__(self, *, threshold: float = 0.02):
        if not threshold > 0:
            raise ValueError(f"threshold={threshold}: expected a distance > 0 (m)")
        self.threshold = float(threshold)
        self.observation_space = spaces.Box(-1.0, 1.0, (10,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)

    def observe(self, env, message, previous, action):
        if len(message) != 2:
            raise ValueError(f"robot sent {len(message)} values, expected the 2 joint angles")
        q1, q2 = message
        first = previous is None
        target = (tuple(env.getFromDef(self.target_def).getPosition()[:2]) if first
                  else previous.target)
        tip = env.simulator.robots[self.robot].link_position(self.tip)[:2]
        d = math.dist(tip, target)
        dt = env.timestep / 1000.0
        w1, w2 = ((0.0, 0.0) if first else ((q1 - previous.angles[0]) / dt,
                                             (q2 - previous.angles[1]) / dt))
        state = ReachState((q1, q2), d, d if first else previous.distance,
                           d < self.threshold, target, 0 if first else previous.steps + 1)
        obs = [math.sin(q1), math.cos(q1), math.sin(q2), math.cos(q2), w1 / MAX_SPEED,
               w2 / MAX_SPEED, (target[0] - tip[0]) / REACH, (target[1] - tip[1]) / REACH,
               target[0] / REACH, target[1] / REACH]
        return np.clip(np.asarray(obs), -1.0, 1.0).astype(np.float32), state

    def reward(self, s: ReachState) -> float:
        r = 10.0 * (s.previous_distance - s.distance) - 0.01
        return r + 1.0 if s.reached else r

    def terminated(self, s: ReachState) -> bool:
        return s.reached

    def info(self, s: ReachState) -> dict:
        return {"distance": s.distance, "success": s.reached, "collision": False,
                "episode_steps": s.steps}

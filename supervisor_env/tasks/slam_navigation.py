"""The lidar navigation task with the robot's own SLAM: the potential of its map shapes the
reward, and optionally its SLAM pose replaces the privileged distance and bearing.

The robot (:class:`~robot_controller.controllers.slam_navigation.SlamNavigationController`)
maps as it drives and sends ``phi``, minus the path distance to the goal through its map;
the task adds ``slam_shaping * (gamma phi' - phi)`` (:mod:`supervisor_env.shaping`) to
the reward of :class:`~supervisor_env.tasks.lidar_navigation.LidarNavigationTask`, and
gives the robot its goal in the robot's start frame. A filter whose ``n_eff`` falls
below 1.5 is reported in ``info["slam_diverged"]`` and logged.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from supervisor_env.shaping import shaping
from supervisor_env.tasks.lidar_navigation import SECTORS, LidarNavigationTask
from supervisor_env.tasks.navigation import StepState

SLAM_FIELDS = 7  # x, y, theta, phi, n_eff, waypoint x, y
DIVERGED_N_EFF = 1.5
log = logging.getLogger("zenbots.slam")


@dataclass(frozen=True)
class SlamStepState:
    nav: StepState
    phi: float
    previous_phi: float
    pose: tuple[float, float, float]  # the robot's SLAM estimate, in its start frame
    n_eff: float
    goal: tuple[float, float]
    waypoint: tuple[float, float]  # on the robot's shortest path through its map


class SlamNavigationTask(LidarNavigationTask):
    controller = "robot_controller.controllers.slam_navigation:SlamNavigationController"
    default_world = "slam_room"

    def __init__(self, *, slam_shaping: float = 1.0, gamma: float = 0.99,
                 slam_observation: bool = False, **kw):
        if not (math.isfinite(slam_shaping) and slam_shaping >= 0):
            raise ValueError(f"slam_shaping={slam_shaping}: expected a weight >= 0 (0: off)")
        super().__init__(**kw)
        self.slam_shaping, self.gamma = float(slam_shaping), float(gamma)
        self.slam_observation = slam_observation

    def observe(self, env, message, previous, action):
        if len(message) != SECTORS + SLAM_FIELDS:
            raise ValueError(f"robot sent {len(message)} values, expected {SECTORS} lidar "
                             f"sectors and {SLAM_FIELDS} SLAM values (is its controller "
                             "SlamNavigationController?)")
        sectors, (x, y, th, phi, n_eff, wx, wy) = message[:SECTORS], message[SECTORS:]
        obs, nav = super().observe(env, sectors, None if previous is None else previous.nav,
                                   action)
        goal = self._goal(env, nav) if previous is None else previous.goal
        self.goal_now = goal  # the next command carries it to the robot
        if self.slam_observation:  # where the map puts the goal, not the simulator
            d = math.hypot(goal[0] - x, goal[1] - y)
            b = math.remainder(math.atan2(goal[1] - y, goal[0] - x) - th, math.tau)
            obs = obs.copy()
            obs[SECTORS:SECTORS + 2] = [min(d / self.diagonal, 1.0), b / math.pi]
        if n_eff < DIVERGED_N_EFF:
            log.warning("SLAM filter degenerate: n_eff %.2f at step %d", n_eff, nav.steps)
        state = SlamStepState(nav, float(phi), float(phi) if previous is None else previous.phi,
                              (float(x), float(y), float(th)), float(n_eff), goal,
                              (float(wx), float(wy)))
        return obs.astype(np.float32), state

    def _goal(self, env, nav: StepState) -> tuple[float, float]:
        """The target in the robot's start frame: the goal a navigation stack is given."""
        x0, y0, th0 = env.getFromDef(self.robot).pose2d()
        dx, dy = nav.target[0] - x0, nav.target[1] - y0
        c, s = math.cos(th0), math.sin(th0)
        return (c * dx + s * dy, -s * dx + c * dy)

    def command(self, action) -> list[float]:
        return [*super().command(action), *getattr(self, "goal_now", (0.0, 0.0))]

    def reward(self, s: SlamStepState) -> float:
        r = super().reward(s.nav)
        if self.slam_shaping and s.nav.steps > 0:
            r += self.slam_shaping * shaping(s.previous_phi, s.phi, self.gamma,
                                             self.terminated(s))
        return float(r)

    def terminated(self, s: SlamStepState) -> bool:
        return super().terminated(s.nav)

    def info(self, s: SlamStepState) -> dict:
        return {**super().info(s.nav), "slam_pose": s.pose, "slam_phi": s.phi,
                "slam_n_eff": s.n_eff, "slam_diverged": s.n_eff < DIVERGED_N_EFF,
                "slam_waypoint": s.waypoint}

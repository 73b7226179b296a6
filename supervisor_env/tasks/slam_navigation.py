"""The lidar navigation task with the robot's own SLAM: the potential of its map shapes the
reward, and optionally its SLAM pose replaces the privileged distance and bearing.

The robot (:class:`~robot_controller.controllers.slam_navigation.SlamNavigationController`)
maps as it drives and sends ``phi``, minus the path distance to the goal through its map,
for its pose now and for its pose a step before (both through the current map). The reward of
:class:`~supervisor_env.tasks.lidar_navigation.LidarNavigationTask` pays 100 per metre of
progress along the straight line to the target, which points into a wall standing in the
way; ``slam_shaping = w`` pays the share ``w`` of that progress along the map's path
instead: ``100 (gamma phi - phi_before)`` (:mod:`supervisor_env.shaping`), which points
round what the robot has mapped. With ``slam_potential="detour"`` the map supplies only
its detour: the potential is minus the true straight-line distance to the target plus the
map's excess of path over line (both from the SLAM pose to the map's goal), so near the
target, where the map shows no detour, it is the true distance, and the few centimetres
between the SLAM frame and the world do not move the goal the reward pays towards.
Both are potential-based, so every ``w`` in [0, 1]
keeps the optimal policy; as for the straight line, a collision forfeits the step's
progress, and so does a step on which the map shows no way. The task gives the robot its
goal in the robot's start frame. A filter whose ``n_eff`` falls below 1.5, or whose pose
jumps further in one step than the robot can drive (5 cm or 0.5 rad: the bundled diffbot
covers at most 1 cm and 0.14 rad in 32 ms), is reported in ``info["slam_diverged"]``
(with ``info["slam_jump"]``, the step's pose change) and logged.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from slam.geodesic import NO_WAY_M
from supervisor_env.shaping import shaping
from supervisor_env.tasks.lidar_navigation import SECTORS, LidarNavigationTask
from supervisor_env.tasks.navigation import PROGRESS, StepState, goal_in_start_frame

SLAM_FIELDS = 8  # x, y, theta, phi, phi_before, n_eff, waypoint x, y
SLAM_OBSERVATIONS = ("simulator", "pose", "path")
SLAM_POTENTIALS = ("path", "detour")
DIVERGED_N_EFF = 1.5
JUMP_M, JUMP_RAD = 0.05, 0.5  # a SLAM pose change in one step no drive can make
log = logging.getLogger("zenbots.slam")


@dataclass(frozen=True)
class SlamStepState:
    nav: StepState
    phi: float
    phi_before: float  # the pose of the step before, through the map of this step
    pose: tuple[float, float, float]  # the robot's SLAM estimate, in its start frame
    n_eff: float
    goal: tuple[float, float]
    waypoint: tuple[float, float]  # on the robot's shortest path through its map
    jump: tuple[float, float] = (0.0, 0.0)  # the SLAM pose's change since the step before
    pose_before: tuple[float, float, float] | None = None  # the step before's SLAM pose

    @property
    def diverged(self) -> bool:
        return self.n_eff < DIVERGED_N_EFF or self.jump[0] > JUMP_M or self.jump[1] > JUMP_RAD


class SlamNavigationTask(LidarNavigationTask):
    controller = "robot_controller.controllers.slam_navigation:SlamNavigationController"
    default_world = "slam_room"

    def __init__(self, *, slam_shaping: float = 1.0, gamma: float = 1.0,
                 slam_observation: str | bool = "simulator", slam_potential: str = "path",
                 **kw):
        """``slam_shaping``: the share of the progress reward paid along the map's path
        (1: all of it, 0: the straight line only); ``gamma``: the shaping's discount
        (1, as the straight-line progress is undiscounted); ``slam_observation``: what
        the distance and bearing in the observation are of: ``"simulator"`` the target
        from the true pose (privileged), ``"pose"`` (or True) the goal from the SLAM pose
        in a straight line, ``"path"`` the map's way to the goal from the SLAM pose (its
        length, and the bearing of its waypoint); ``slam_potential``: ``"path"`` (minus
        the map's path distance to the map's goal) or ``"detour"`` (minus the true
        straight-line distance plus the map's detour; see the module)."""
        slam_observation = {True: "pose", False: "simulator"}.get(slam_observation,
                                                                   slam_observation)
        if slam_observation not in SLAM_OBSERVATIONS:
            raise ValueError(f"slam_observation={slam_observation!r}: expected one of "
                             f"{', '.join(SLAM_OBSERVATIONS)}")
        if slam_potential not in SLAM_POTENTIALS:
            raise ValueError(f"slam_potential={slam_potential!r}: expected one of "
                             f"{', '.join(SLAM_POTENTIALS)}")
        if not (math.isfinite(slam_shaping) and 0 <= slam_shaping <= 1):
            raise ValueError(f"slam_shaping={slam_shaping}: expected a share in [0, 1] of "
                             "the progress reward (0: off)")
        if not 0 < gamma <= 1:
            raise ValueError(f"gamma={gamma}: expected 0 < gamma <= 1")
        super().__init__(**kw)
        if slam_shaping and self.reward_name not in ("progress", "progress_time"):
            raise ValueError(f"slam_shaping={slam_shaping} shares out the progress reward; "
                             f"reward={self.reward_name!r} has none (use 'progress_time')")
        self.slam_shaping, self.gamma = float(slam_shaping), float(gamma)
        self.slam_observation, self.slam_potential = slam_observation, slam_potential

    def observe(self, env, message, previous, action):
        if len(message) != SECTORS + SLAM_FIELDS:
            raise ValueError(f"robot sent {len(message)} values, expected {SECTORS} lidar "
                             f"sectors and {SLAM_FIELDS} SLAM values (is its controller "
                             "SlamNavigationController?)")
        sectors, (x, y, th, phi, phi_before, n_eff, wx, wy) = (message[:SECTORS],
                                                               message[SECTORS:])
        obs, nav = super().observe(env, sectors, None if previous is None else previous.nav,
                                   action)
        goal = goal_in_start_frame(env, self.robot, nav.target) if previous is None \
            else previous.goal
        self.goal_now = goal  # the next command carries it to the robot
        if self.slam_observation != "simulator":  # where the map puts the goal
            if self.slam_observation == "pose":
                d = math.hypot(goal[0] - x, goal[1] - y)
                b = math.atan2(goal[1] - y, goal[0] - x) - th
            else:  # the way round what is mapped; none known: the straight line
                known = phi > -NO_WAY_M and (wx, wy) != (x, y)
                d = -phi if known else math.hypot(goal[0] - x, goal[1] - y)
                b = math.atan2(wy - y, wx - x) - th if known else \
                    math.atan2(goal[1] - y, goal[0] - x) - th
            b = math.remainder(b, math.tau)
            obs = obs.copy()
            obs[SECTORS:SECTORS + 2] = [min(d / self.diagonal, 1.0), b / math.pi]
        jump = (0.0, 0.0) if previous is None else (
            math.hypot(x - previous.pose[0], y - previous.pose[1]),
            abs(math.remainder(th - previous.pose[2], math.tau)))
        state = SlamStepState(nav, float(phi), float(phi_before),
                              (float(x), float(y), float(th)), float(n_eff), goal,
                              (float(wx), float(wy)), jump,
                              None if previous is None else previous.pose)
        if state.diverged:
            log.warning("SLAM filter diverging at step %d: n_eff %.2f, pose jumped %.3f m, "
                        "%.2f rad", nav.steps, n_eff, *jump)
        return obs.astype(np.float32), state

    def command(self, action) -> list[float]:
        return [*super().command(action), *getattr(self, "goal_now", (0.0, 0.0))]

    def reward(self, s: SlamStepState) -> float:
        r = super().reward(s.nav)
        known = min(s.phi, s.phi_before) > -NO_WAY_M
        if self.slam_shaping and s.nav.steps > 0 and not s.nav.collided and known:
            line = PROGRESS * (s.nav.previous_distance - s.nav.distance)
            path = PROGRESS * shaping(*self._potentials(s), self.gamma)
            r += self.slam_shaping * (path - line)
        return float(r)

    def _potentials(self, s: SlamStepState) -> tuple[float, float]:
        """The potential before and after the step, both through this step's map."""
        if self.slam_potential == "path":
            return s.phi_before, s.phi
        before = s.pose_before or s.pose

        def detour(phi: float, pose: tuple[float, ...], true_distance: float) -> float:
            line = math.hypot(s.goal[0] - pose[0], s.goal[1] - pose[1])
            return phi + line - true_distance  # -(true line + (map path - map line))
        return (detour(s.phi_before, before, s.nav.previous_distance),
                detour(s.phi, s.pose, s.nav.distance))

    def terminated(self, s: SlamStepState) -> bool:
        return super().terminated(s.nav)

    def info(self, s: SlamStepState) -> dict:
        return {**super().info(s.nav), "slam_pose": s.pose, "slam_phi": s.phi,
                "slam_n_eff": s.n_eff, "slam_diverged": s.diverged, "slam_jump": s.jump,
                "slam_waypoint": s.waypoint}

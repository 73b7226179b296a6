"""The e-puck navigation task with the robot's own map: the observation's way to the target
comes from what the robot has sensed, and the reward pays progress along the true
shortest path.

The robot (:class:`~robot_controller.controllers.epuck_mapping.EpuckMappingController`)
dead-reckons its pose from its wheel encoders, maps what its IR sensors see and plans
through that map to the goal the task gives it in its start frame (the goal a navigation
stack is given). The observation has :class:`~supervisor_env.tasks.navigation.
NavigationTask`'s 10 values, with the distance and bearing taken from the robot's map:

- ``ps0..ps7`` as ``ir_obs`` says;
- the route's length through the robot's map over the arena diagonal, clipped to 1;
- the bearing of the route's waypoint (10 cm along it) from the odometry pose, over pi;
- with ``stall_obs=N``, one more value: the steps since the robot's way to the goal last
  got 1 cm shorter, over N, clipped to 1 (a way grown 5 cm past its shortest, as when the map
  finds a wall across it, restarts the count). A deterministic policy whose
  observation stops changing repeats its action; this value keeps changing while the
  robot stalls, and it is the robot's own quantity;
- with ``tof_obs=True``, one more value: the e-puck2's time-of-flight reading dead
  ahead as a proximity, ``1 - mm / TOF_OBS_MM`` clipped to [0, 1] (the robot's
  controller must send it:
  :class:`~robot_controller.controllers.epuck_mapping.EpuckTofSensingController`, world
  ``map_nav_mixed_tof_obs``);
- with ``sweep_obs=True`` as well, one more value, last: the body's free travel straight
  ahead against the hits its sensors saw lately, as ``1 - m / SWEEP_OBS_M`` clipped to
  [0, 1] (:class:`~robot_controller.controllers.epuck_mapping.
  EpuckSweepSensingController`, world ``map_nav_mixed_sweep``).

:attr:`MappingNavigationTask.extras` says where each of these values sits.

Before the robot knows the goal (the reset's message) or when its map shows no way, the
straight line from the odometry pose to the goal stands in. Nothing privileged enters
the observation: no true pose, no true map.

The reward is the navigation reward preset with its progress paid along the shortest
path through the *true* map (:class:`worlds.layout.PathField`, a disc of the robot's
radius; the supervisor's privileged access, as the body clearance term is), so going
round a wall is progress and driving into a dead end is not. It is potential-based like
the straight-line progress it replaces, so the optimal policy is unchanged; a collision
still forfeits the step's progress. ``info["distance"]`` stays the straight line, and
the target is reached within ``threshold`` of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from slam.geodesic import NO_WAY_M
from supervisor_env.tasks.navigation import (
    PROGRESS,
    NavigationTask,
    StepState,
    goal_in_start_frame,
)
from worlds.layout import PathField

MAP_FIELDS = 6  # x, y, theta, route length, waypoint x, y
SHORTER_M, LONGER_M = 0.01, 0.05  # stall_obs: progress, and a way found to be longer
TOF_OBS_MM = 300.0  # tof_obs: the reading at which its proximity is 0 (the ToF reads to 2 m)
SWEEP_OBS_M = 0.1  # sweep_obs: the free travel at which its proximity is 0


def as_proximity(value: float, far: float) -> float:
    """``1 - value / far`` clipped to [0, 1]; a value that is not a number sees nothing."""
    value = float(value)
    return min(max(1.0 - value / far, 0.0), 1.0) if math.isfinite(value) else 0.0


@dataclass(frozen=True)
class MapStepState:
    nav: StepState
    path: float  # m to the target along the true shortest path
    previous_path: float
    goal: tuple[float, float]  # the target in the robot's start frame
    route: float  # the robot's own route length (NO_WAY_M: none known)
    odometry: tuple[float, float, float]
    best_way: float = math.inf  # m: the shortest since the count began
    stalled: int = 0  # steps since best_way last fell by SHORTER_M


class MappingNavigationTask(NavigationTask):
    controller = "robot_controller.controllers.epuck_mapping:EpuckMappingController"
    default_world = "map_nav_mixed"

    def __init__(self, *, stall_obs: int = 0, tof_obs: bool = False,
                 sweep_obs: bool = False, **options):
        """``stall_obs``: 0 (off) or the steps that fill the stall value; ``tof_obs``:
        observe the time-of-flight reading; ``sweep_obs`` (with ``tof_obs``): the free
        travel ahead (see the module); the other options are :class:`NavigationTask`'s."""
        if not (type(stall_obs) is int and stall_obs >= 0):
            raise ValueError(f"stall_obs={stall_obs!r}: expected a number of steps >= 0 "
                             "(0: off)")
        for name, value in (("tof_obs", tof_obs), ("sweep_obs", sweep_obs)):
            if type(value) is not bool:
                raise ValueError(f"{name}={value!r}: expected true or false")
        if sweep_obs and not tof_obs:
            raise ValueError("sweep_obs=True needs tof_obs=True: the robot that sends its "
                             "free travel (EpuckSweepSensingController) sends its ToF first")
        super().__init__(**options)
        self.stall_obs, self.tof_obs, self.sweep_obs = stall_obs, tof_obs, sweep_obs
        base = self.observation_space.shape[0]
        names = [n for n, on in (("stall", stall_obs), ("tof", tof_obs),
                                 ("sweep", sweep_obs)) if on]
        self.extras: dict[str, int] = {n: base + i for i, n in enumerate(names)}
        """Where each optional value sits in the observation (``stall``, ``tof``,
        ``sweep``)."""
        if names:
            space = self.observation_space
            self.observation_space = type(space)(
                np.append(space.low, [0.0] * len(names)).astype(np.float32),
                np.append(space.high, [1.0] * len(names)).astype(np.float32),
                dtype=np.float32)

    def observe(self, env, message, previous, action):
        extra = [what for what, on in (("the time-of-flight reading", self.tof_obs),
                                       ("the free travel", self.sweep_obs)) if on]
        if len(message) != self.sensors + MAP_FIELDS + len(extra):
            sender = ("EpuckSweepSensingController, as world map_nav_mixed_sweep declares"
                      if self.sweep_obs else
                      "EpuckTofSensingController, as world map_nav_mixed_tof_obs declares"
                      if self.tof_obs else "EpuckMappingController")
            raise ValueError(f"robot sent {len(message)} values, expected {self.sensors} IR, "
                             f"{MAP_FIELDS} map values"
                             + "".join(f" and {e}" for e in extra)
                             + f" (is its controller {sender}?)")
        ir = message[:self.sensors]
        x, y, th, route, wx, wy = message[self.sensors:self.sensors + MAP_FIELDS]
        obs, nav = super().observe(env, ir, None if previous is None else previous.nav,
                                   action)
        if previous is None:
            self._path = PathField(env.world, env.simulator.layout, nav.target,
                                   env.world.robots[0].footprint)
            goal = goal_in_start_frame(env, self.robot, nav.target)
        else:
            goal = previous.goal
        self.goal_now = goal  # the next command carries it to the robot
        known = route < NO_WAY_M
        d = route if known else math.hypot(goal[0] - x, goal[1] - y)
        aim = (wx, wy) if known and (wx, wy) != (x, y) else goal
        bearing = math.remainder(math.atan2(aim[1] - y, aim[0] - x) - th, math.tau)
        obs = obs.copy()
        obs[self.sensors:self.sensors + 2] = [min(d / self.diagonal, 1.0), bearing / math.pi]
        if previous is None or not previous.best_way - SHORTER_M <= d \
                <= previous.best_way + LONGER_M:
            best, stalled = d, 0
        else:
            best, stalled = previous.best_way, previous.stalled + 1
        if self.stall_obs:
            obs = np.append(obs, min(stalled / self.stall_obs, 1.0))
        tail = message[self.sensors + MAP_FIELDS:]
        if self.tof_obs:
            obs = np.append(obs, as_proximity(tail[0], TOF_OBS_MM))
        if self.sweep_obs:
            obs = np.append(obs, as_proximity(tail[1], SWEEP_OBS_M))
        xy = env.getFromDef(self.robot).getPosition()[:2]
        path = self._path.at(xy)
        if not math.isfinite(path):
            path = nav.distance
        state = MapStepState(nav, path, path if previous is None else previous.path, goal,
                             float(route), (float(x), float(y), float(th)), best, stalled)
        return obs.astype(np.float32), state

    def command(self, action) -> list[float]:
        return [*super().command(action), *getattr(self, "goal_now", (0.0, 0.0))]

    def reward(self, s: MapStepState) -> float:
        r = super().reward(s.nav)
        if self.reward_name in ("progress", "progress_time") and not s.nav.collided:
            r += PROGRESS * ((s.previous_path - s.path)
                             - (s.nav.previous_distance - s.nav.distance))
        return float(r)

    def terminated(self, s: MapStepState) -> bool:
        return super().terminated(s.nav)

    def info(self, s: MapStepState) -> dict:
        return {**super().info(s.nav), "path_distance": s.path, "route": s.route,
                "odometry_pose": s.odometry}

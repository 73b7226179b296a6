"""Pure pursuit for a differential drive: steer towards the point ``lookahead`` m ahead
on the path, at a speed that slows near the goal; turn on the spot when that point is
behind. :class:`PlannedPolicy` makes a planner and the follower one policy of a
navigation env: it plans once per episode on the privileged layout (as a classical
planner is given the map) and acts through ``env.step`` like any policy, in either
scheme."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planners.problem import Plan, Problem
from worlds.epuck import EpuckParams
from worlds.kinematics import wheel_speeds


@dataclass(frozen=True)
class DriveParams:
    """A differential drive as the follower needs it (m, rad/s); ``radius`` inflates the
    map (the body's radius and a margin)."""

    radius: float
    wheel_radius: float
    axle: float
    max_wheel_speed: float


EPUCK = DriveParams(0.045, EpuckParams.wheel_radius, EpuckParams.axle_length,
                    EpuckParams.max_wheel_speed)  # body 3.7 cm
DIFFBOT = DriveParams(0.1, 0.03, 0.14, 10.0)  # worlds/data/models/diffbot.urdf, body 8 cm


def drive_params(env) -> DriveParams:
    """The bundled robot the env's task drives: the lidar diffbot or the e-puck."""
    spec = env.unwrapped.world.robot(env.unwrapped.task.robot)
    return DIFFBOT if spec.urdf and spec.urdf.endswith("diffbot.urdf") else EPUCK


def drive_action(task, v_left: float, v_right: float, p: DriveParams) -> np.ndarray:
    """The action that makes ``task`` (a navigation task) drive its wheels at
    ``v_left, v_right`` m/s: the drive is ``left = gas - wheel, right = gas + wheel`` in
    max-speed units, and with ``reverse=False`` the gas action [-1, 1] maps onto [0, 1]."""
    if getattr(task, "drive", "gas_wheel") != "gas_wheel":
        raise ValueError(f"the follower drives with gas and wheel; the task's drive is "
                         f"{task.drive!r}")
    top = p.wheel_radius * p.max_wheel_speed
    left, right = v_left / top, v_right / top
    gas, wheel = (left + right) / 2, (right - left) / 2
    if not task.reverse:
        gas = 2 * max(gas, 0.0) - 1
    return np.clip([gas, wheel], -1, 1).astype(np.float32)


def pursue(pose, path: list[tuple[float, float]], lookahead: float, v_max: float,
           axle: float, progress: int = 0) -> tuple[float, float, int]:
    """``(v_left, v_right, progress)`` (m/s) towards the lookahead point; ``progress`` is
    the index of the path point reached so far (it never goes back)."""
    x, y, th = pose
    pts = np.asarray(path)
    d = np.hypot(pts[progress:, 0] - x, pts[progress:, 1] - y)
    progress += int(np.argmin(d))
    ahead = next((i for i in range(progress, len(pts))
                  if math.dist((x, y), pts[i]) >= lookahead), len(pts) - 1)
    tx, ty = pts[ahead]
    alpha = math.remainder(math.atan2(ty - y, tx - x) - th, math.tau)
    to_goal = math.dist((x, y), pts[-1])
    if abs(alpha) > math.pi / 3:  # behind or aside: turn first
        return (*wheel_speeds(0.0, math.copysign(2.0, alpha), axle), progress)
    v = v_max * min(1.0, to_goal / (3 * lookahead) + 0.3)
    omega = 2 * v * math.sin(alpha) / max(math.dist((x, y), (tx, ty)), 1e-6)
    return (*wheel_speeds(v, omega, axle), progress)


def densify(path, spacing: float) -> list[tuple[float, float]]:
    """The path with points every ``spacing`` m along it, so that the nearest point and
    the lookahead point move forward with the robot (a sampling planner's path has few
    vertices, far apart)."""
    out = [tuple(path[0])]
    for a, b in zip(path[:-1], path[1:], strict=True):
        n = max(1, int(math.ceil(math.dist(a, b) / spacing)))
        out += [(a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n)
                for k in range(1, n + 1)]
    return out


def off_path(xy, path) -> float:
    """Distance from ``xy`` to the polyline ``path``."""
    pts = np.asarray(path, float)
    a, b = pts[:-1], pts[1:]
    ab = b - a
    t = np.clip(np.sum((np.asarray(xy) - a) * ab, 1) / np.maximum(np.sum(ab * ab, 1), 1e-12),
                0, 1)
    return float(np.min(np.hypot(*(a + t[:, None] * ab - np.asarray(xy)).T)))


class PlannedPolicy:
    """A planner and the follower as a policy of a navigation env (the e-puck's or the
    lidar robot's: :func:`drive_params`). ``lookahead`` defaults to the robot's radius,
    at least 5 cm."""

    def __init__(self, env, plan_fn, resolution: float = 0.01, lookahead: float | None = None,
                 time_limit: float = 1.0, seed: int = 0, params: DriveParams | None = None):
        self.env, self.plan_fn = env.unwrapped, plan_fn
        self.p = params or drive_params(env)
        self.resolution, self.lookahead = resolution, lookahead or max(0.05, self.p.radius)
        self.time_limit, self.seed = time_limit, seed
        self.episode = -1
        self.plans: list[Plan] = []
        self.path: list | None = None
        self.progress = 0
        self.tracking: list[float] = []  # per episode: the farthest the robot got off its path

    def _replan(self) -> None:
        env = self.env
        task = env.task
        x, y, _ = env.getFromDef(task.robot).pose2d()
        goal = tuple(env.getFromDef(task.target_def).getPosition()[:2])
        problem = Problem.from_layout(env.world, env.simulator.layout, (x, y), goal,
                                      self.p.radius, self.resolution,
                                      seed=self.seed + env.episode,
                                      time_limit=self.time_limit)
        plan = self.plan_fn(problem)
        self.plans.append(plan)
        self.path = densify(plan.path, self.resolution) if plan.path else None
        self.progress = 0
        self.tracking.append(0.0)

    def __call__(self, obs) -> np.ndarray:
        if self.env.episode != self.episode:  # a new episode: plan it
            self.episode = self.env.episode
            self._replan()
        if self.path is None:  # no plan: stand (the episode times out, a counted failure)
            return np.zeros(2, np.float32)
        pose = self.env.getFromDef(self.env.task.robot).pose2d()
        self.tracking[-1] = max(self.tracking[-1], off_path(pose[:2], self.path))
        p = self.p
        vl, vr, self.progress = pursue(pose, self.path, self.lookahead,
                                       0.9 * p.max_wheel_speed * p.wheel_radius, p.axle,
                                       self.progress)
        return drive_action(self.env.task, vl, vr, p)

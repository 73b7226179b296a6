"""Pure pursuit for a differential drive: steer towards the point ``lookahead`` m ahead
on the path, at a speed that slows near the goal; turn on the spot when that point is
behind. :class:`PlannedPolicy` makes a planner and the follower one policy of a
navigation env: it plans once per episode on the privileged layout (as a classical
planner is given the map) and acts through ``env.step`` like any policy, in either
scheme."""

from __future__ import annotations

import math

import numpy as np

from planners.problem import Plan, Problem
from worlds.kinematics import wheel_speeds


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
    """A planner and the follower as a policy of an e-puck navigation env."""

    def __init__(self, env, plan_fn, robot_radius: float = 0.045, resolution: float = 0.01,
                 lookahead: float = 0.05, time_limit: float = 1.0, seed: int = 0):
        from worlds.epuck import EpuckParams

        self.env, self.plan_fn = env.unwrapped, plan_fn
        self.radius, self.resolution, self.lookahead = robot_radius, resolution, lookahead
        self.time_limit, self.seed = time_limit, seed
        p = EpuckParams()
        self.wheel, self.axle, self.max_speed = p.wheel_radius, p.axle_length, p.max_wheel_speed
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
                                      self.radius, self.resolution,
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
        vl, vr, self.progress = pursue(pose, self.path, self.lookahead,
                                       0.9 * self.max_speed * self.wheel, self.axle,
                                       self.progress)
        left, right = vl / (self.wheel * self.max_speed), vr / (self.wheel * self.max_speed)
        # the task's drive: left = gas - wheel, right = gas + wheel (in max-speed units)
        return np.clip([(left + right) / 2, (right - left) / 2], -1, 1).astype(np.float32)

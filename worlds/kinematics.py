"""Differential-drive kinematics, as in the seed report §3 (equations 1–5, 15–16).

Pose is ``(x, y, theta)`` of the middle of the wheel axle; ``v_l`` and ``v_r`` are the
wheels' speeds along the ground (m/s) and ``axle`` the axle length (m).
"""

from __future__ import annotations

import math

Pose = tuple[float, float, float]


def icc_radius(v_l: float, v_r: float, axle: float) -> float:
    """Signed distance R from the ICC to the robot (eq. 3); ``inf`` when driving straight."""
    if v_r == v_l:
        return math.inf
    return (axle / 2.0) * (v_l + v_r) / (v_r - v_l)


def angular_rate(v_l: float, v_r: float, axle: float) -> float:
    """omega = (v_r - v_l) / axle (eq. 3)."""
    return (v_r - v_l) / axle


def icc(pose: Pose, v_l: float, v_r: float, axle: float) -> tuple[float, float]:
    """Position of the instantaneous centre of curvature (eq. 4)."""
    x, y, th = pose
    r = icc_radius(v_l, v_r, axle)
    return x - r * math.sin(th), y + r * math.cos(th)


def straight(pose: Pose, v: float, dt: float) -> Pose:
    """Case v_l = v_r = v (eq. 15)."""
    x, y, th = pose
    return x + v * math.cos(th) * dt, y + v * math.sin(th) * dt, th


def spin(pose: Pose, v: float, dt: float, axle: float) -> Pose:
    """Case -v_l = v_r = v: turn on the spot (eq. 16)."""
    x, y, th = pose
    return x, y, th + 2.0 * v * dt / axle


def forward(pose: Pose, v_l: float, v_r: float, axle: float, dt: float) -> Pose:
    """Exact pose after ``dt`` at constant wheel speeds: rotation about the ICC (eq. 5)."""
    if v_l == v_r:
        return straight(pose, v_l, dt)
    if v_l == -v_r:
        return spin(pose, v_r, dt, axle)
    x, y, th = pose
    w = angular_rate(v_l, v_r, axle)
    cx, cy = icc(pose, v_l, v_r, axle)
    c, s = math.cos(w * dt), math.sin(w * dt)
    dx, dy = x - cx, y - cy
    return c * dx - s * dy + cx, s * dx + c * dy + cy, th + w * dt


def odometry(pose: Pose, d_left: float, d_right: float, wheel_radius: float, axle: float) -> Pose:
    """Dead reckoning from wheel encoder increments (rad) over one step.

    Exact for constant wheel speeds within the step: the arc travelled is the same
    as :func:`forward` with ``v * dt = increment * wheel_radius``.
    """
    return forward(pose, d_left * wheel_radius, d_right * wheel_radius, axle, 1.0)


def wheel_speeds(v: float, omega: float, axle: float) -> tuple[float, float]:
    """Inverse of eq. 3: ground speeds (v_l, v_r) for a body speed and turn rate."""
    return v - omega * axle / 2.0, v + omega * axle / 2.0


def wrap_angle(a: float) -> float:
    """Angle in (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))

"""Simulator-side device models: what each sensor reads, and how actuators are driven.

A robot's devices are described by :class:`DeviceInfo` (name, kind and static facts
that the controller side needs, such as a motor's max velocity). Readings are plain
floats or tuples of floats, keyed by device name: the cache a controller reads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

# Device kinds, named after the Webots node types.
DISTANCE_SENSOR = "DistanceSensor"
MOTOR = "Motor"
POSITION_SENSOR = "PositionSensor"
GPS = "GPS"
COMPASS = "Compass"
LIDAR = "Lidar"
TOUCH_SENSOR = "TouchSensor"


@dataclass(frozen=True)
class DeviceInfo:
    name: str
    kind: str
    params: dict = field(default_factory=dict)


class LookupTable:
    """Webots-style lookup table: linear interpolation of value and relative noise.

    Beyond the last row the value saturates at the last row's value, as Webots does
    when a ray hits nothing within range.
    """

    def __init__(self, rows):
        a = np.asarray(rows, dtype=float)
        if a.ndim != 2 or a.shape[1] != 3 or len(a) < 2 or np.any(np.diff(a[:, 0]) <= 0):
            raise ValueError("lookup table needs >= 2 rows of (distance, value, noise) "
                             "with increasing distances")
        self.distance, self.value, self.noise = a[:, 0].copy(), a[:, 1].copy(), a[:, 2].copy()
        self.max_range = float(self.distance[-1])

    def ideal(self, d):
        """Noise-free value for distance(s) ``d``."""
        return np.interp(d, self.distance, self.value)

    def __call__(self, d, rng: np.random.Generator | None):
        """Value(s) with Gaussian noise of std ``relative_noise * value``."""
        v = np.interp(d, self.distance, self.value)
        if rng is None:
            return v
        sigma = np.interp(d, self.distance, self.noise) * v
        return v + sigma * rng.standard_normal(np.shape(v))


def compass_north(yaw: float) -> tuple[float, float, float]:
    """Webots Compass value: world north (+y, ENU) expressed in the robot frame.

    The robot's heading follows as ``atan2(n[0], n[1])``.
    """
    return (math.sin(yaw), math.cos(yaw), 0.0)


def heading_from_compass(n) -> float:
    """Yaw (rad, CCW from world +x) from a compass reading."""
    return math.atan2(n[0], n[1])


def lidar_directions(beams: int, fov: float) -> np.ndarray:
    """Unit beam directions in the sensor frame, from +fov/2 (left) to -fov/2, as Webots."""
    if fov >= 2 * math.pi - 1e-9:
        angles = math.pi - np.arange(beams) * (2 * math.pi / beams)
    elif beams == 1:
        angles = np.zeros(1)
    else:
        angles = np.linspace(fov / 2, -fov / 2, beams)
    return np.stack([np.cos(angles), np.sin(angles), np.zeros(beams)], axis=1)


def clamp(v: float, limit: float) -> float:
    """Clamp to ``[-limit, limit]``."""
    return max(-limit, min(limit, v))


# --- the simulated devices ------------------------------------------------------------
# Webots node types of the devices a world can declare, with the world file's short names.
ROTATIONAL_MOTOR = "RotationalMotor"
LINEAR_MOTOR = "LinearMotor"
INERTIAL_UNIT = "InertialUnit"
GYRO = "Gyro"
ACCELEROMETER = "Accelerometer"
CAMERA = "Camera"
KIND_NAMES = {
    "motor": None,  # rotational or linear, from the joint's type
    "rotational_motor": ROTATIONAL_MOTOR, "linear_motor": LINEAR_MOTOR,
    "position_sensor": POSITION_SENSOR, "distance_sensor": DISTANCE_SENSOR, "lidar": LIDAR,
    "gps": GPS, "compass": COMPASS, "inertial_unit": INERTIAL_UNIT, "gyro": GYRO,
    "accelerometer": ACCELEROMETER, "touch_sensor": TOUCH_SENSOR, "camera": CAMERA,
}
JOINT_KINDS = (ROTATIONAL_MOTOR, LINEAR_MOTOR, POSITION_SENSOR, MOTOR)
# A motor's limits when neither the world file nor the URDF's <limit> gives one: Webots'
# RotationalMotor defaults (maxVelocity 10 rad/s, maxTorque 10 N m; LinearMotor: m/s, N).
DEFAULT_MAX_VELOCITY = 10.0
DEFAULT_MAX_FORCE = 10.0

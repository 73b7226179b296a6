"""The e-puck: physical parameters, IR sensor layout and lookup table, and its PyBullet body.

Figures follow Webots' ``E-puck.proto`` and ``E-puckDistanceSensor.proto``
(see ``shared/reference/epuck-and-pybullet.md``). The robot frame is x forward,
y left, z up, with its origin on the ground under the middle of the wheel axle.
"""

from __future__ import annotations

import functools
import hashlib
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class EpuckParams:
    wheel_radius: float = 0.020
    axle_length: float = 0.052
    wheel_width: float = 0.004
    wheel_mass: float = 0.005
    body_radius: float = 0.037
    body_height: float = 0.045
    body_bottom: float = 0.0025
    body_mass: float = 0.14  # 0.15 kg in all with the wheels
    body_inertia: tuple[float, float, float] = (9.79e-5, 8.64e-5, 8.75e-5)
    com_height: float = 0.015
    caster_radius: float = 0.005
    caster_offset: float = 0.025  # casters at x = ±this
    caster_lift: float = 0.0005  # casters clear the floor, so the wheels carry the weight
    max_wheel_speed: float = 6.28  # rad/s
    max_wheel_torque: float = 0.1  # N m; traction, not torque, limits acceleration
    sensor_height: float = 0.033

    @property
    def max_speed(self) -> float:
        """Linear speed at the rim at max wheel speed (m/s)."""
        return self.max_wheel_speed * self.wheel_radius


EPUCK = EpuckParams()

# ps0..ps7: (x, y) in metres and heading in degrees CCW from forward.
IR_SENSORS: tuple[tuple[str, float, float, float], ...] = (
    ("ps0", 0.030, -0.010, -17.2),
    ("ps1", 0.022, -0.025, -45.9),
    ("ps2", 0.000, -0.031, -90.0),
    ("ps3", -0.030, -0.015, -151.5),
    ("ps4", -0.030, 0.015, 151.2),
    ("ps5", 0.000, 0.031, 90.0),
    ("ps6", 0.022, 0.025, 45.8),
    ("ps7", 0.030, 0.010, 17.1),
)

# Webots E-puckDistanceSensor lookupTable: distance (m), raw value, relative noise.
IR_LOOKUP: tuple[tuple[float, float, float], ...] = (
    (0.000, 4095.00, 0.002),
    (0.005, 2133.33, 0.003),
    (0.010, 1465.73, 0.007),
    (0.015, 601.46, 0.0406),
    (0.020, 383.84, 0.01472),
    (0.030, 234.93, 0.0241),
    (0.040, 158.03, 0.0287),
    (0.050, 120.00, 0.04225),
    (0.060, 104.09, 0.03065),
    (0.070, 67.19, 0.04897),
)
IR_RANGE = IR_LOOKUP[-1][0]  # 7 cm: beyond it a sensor reads its floor value


def ir_distance(raw):
    """The distance (m) a raw IR value implies: the lookup table inverted, noise-free
    (``IR_RANGE`` for nothing in range)."""
    import numpy as np

    return np.interp(raw, _IR_BY_VALUE[0], _IR_BY_VALUE[1])


_IR_BY_VALUE = ([row[1] for row in IR_LOOKUP[::-1]],  # the table ascending in raw value,
                [row[0] for row in IR_LOOKUP[::-1]])  # for np.interp


def _cylinder_inertia(m: float, r: float, h: float) -> tuple[float, float, float]:
    """Inertia of a solid cylinder about its centre, axis along z: (ixx, iyy, izz)."""
    side = m * (3 * r * r + h * h) / 12.0
    return side, side, 0.5 * m * r * r


def urdf_text(p: EpuckParams = EPUCK) -> str:
    """The e-puck as URDF: a body with two caster spheres and two driven wheels."""
    bz = p.body_bottom + p.body_height / 2
    ixx, iyy, izz = p.body_inertia
    wxx, _, wzz = _cylinder_inertia(p.wheel_mass, p.wheel_radius, p.wheel_width)
    casters = "".join(
        f"""
    <collision><origin xyz="{sx * p.caster_offset} 0 {p.caster_radius + p.caster_lift}"/>
      <geometry><sphere radius="{p.caster_radius}"/></geometry></collision>"""
        for sx in (1, -1)
    )

    def wheel(name: str, y: float) -> str:
        # A wheel cylinder's axis is z in URDF; roll it by 90 degrees onto the y axle.
        geo = f'<geometry><cylinder radius="{p.wheel_radius}" length="{p.wheel_width}"/></geometry>'
        return f"""
  <link name="{name}">
    <inertial><origin rpy="1.5707963267948966 0 0"/><mass value="{p.wheel_mass}"/>
      <inertia ixx="{wxx}" iyy="{wxx}" izz="{wzz}" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/>{geo}
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/>{geo}</collision>
  </link>
  <joint name="{name} joint" type="continuous">
    <parent link="body"/><child link="{name}"/>
    <origin xyz="0 {y} {p.wheel_radius}"/><axis xyz="0 1 0"/>
  </joint>"""

    return f"""<?xml version="1.0"?>
<robot name="e-puck">
  <link name="body">
    <inertial><origin xyz="0 0 {p.com_height}"/><mass value="{p.body_mass}"/>
      <inertia ixx="{ixx}" iyy="{iyy}" izz="{izz}" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 {bz}"/>
      <geometry><cylinder radius="{p.body_radius}" length="{p.body_height}"/></geometry>
      <material name="green"><color rgba="0.2 0.7 0.3 1"/></material></visual>
    <collision><origin xyz="0 0 {bz}"/>
      <geometry><cylinder radius="{p.body_radius}" length="{p.body_height}"/></geometry>
    </collision>{casters}
  </link>{wheel("left wheel", p.axle_length / 2)}{wheel("right wheel", -p.axle_length / 2)}
</robot>
"""


@functools.lru_cache(maxsize=4)
def urdf_path(p: EpuckParams = EPUCK) -> Path:
    """The generated URDF's path: one file per distinct URDF text, shared by every process
    of this user (``<tmp>/zenbots-<uid>/epuck-<hash>.urdf``, written atomically), so no
    process leaves a folder of its own behind."""
    text = urdf_text(p)
    folder = Path(tempfile.gettempdir()) / f"zenbots-{os.getuid()}"
    folder.mkdir(mode=0o700, exist_ok=True)
    path = folder / f"epuck-{hashlib.sha256(text.encode()).hexdigest()[:16]}.urdf"
    if not (path.is_file() and path.read_text(encoding="utf-8") == text):
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".epuck-", suffix=".urdf")
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    return path


def ir_rays_local(p: EpuckParams = EPUCK) -> tuple[list, list]:
    """Start and end points of the eight IR rays in the robot frame."""
    rng = IR_LOOKUP[-1][0]
    starts, ends = [], []
    for _, x, y, heading in IR_SENSORS:
        a = math.radians(heading)
        starts.append((x, y, p.sensor_height - p.com_height))
        ends.append((x + rng * math.cos(a), y + rng * math.sin(a), p.sensor_height - p.com_height))
    return starts, ends

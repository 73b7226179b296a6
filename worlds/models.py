"""Robot models: how a ``[[robot]]`` table becomes a body and its devices.

A :class:`RobotModel` names a URDF and the devices on it; the simulator loads the one and
builds the others from it (:mod:`worlds.robots`). A URDF robot declared in a world file
(``urdf = "..."`` and ``[[robot.device]]`` tables) is a plain :class:`RobotModel`; a model
that needs code subclasses it and is named by the world file as ``model = "module:Class"``:

- :meth:`~RobotModel.devices` adds devices in Python (the e-puck's eight IR sensors);
- :meth:`~RobotModel.configure` changes the body's dynamics once it is loaded;
- :meth:`~RobotModel.before_step` applies forces or custom dynamics each control step;
- :meth:`~RobotModel.after_sense` post-processes the readings (a sensor model).

The e-puck and the cart-pole are two such models. This module does not import PyBullet:
the world-file reader uses a model's :attr:`~RobotModel.footprint` and :meth:`devices`
without the simulator; the hooks get the simulator's robot, which has it.
"""

from __future__ import annotations

import importlib
import math
from pathlib import Path
from typing import TYPE_CHECKING

from worlds.spec import DeviceSpec, RobotSpec

if TYPE_CHECKING:
    import numpy as np

    from worlds.robots import SimRobot


class RobotModel:
    """A robot from a URDF with the devices its world file declares.

    Class attributes a subclass may set: ``urdf`` (a path or pybullet_data name, when
    the world file gives none), ``footprint`` (m, the radius the layout keeps clear),
    ``fixed_base``, ``spawn_height`` (m of the base origin above the ground; None: from the
    collision shapes, so the robot stands on the floor), ``wheels`` (a differential
    drive's left and right motor and their position sensors, for the wheel-radius and
    axle randomisation).
    """

    urdf: str | None = None
    wheels: tuple[str, str, str | None, str | None] | None = None
    footprint: float | None = None
    fixed_base: bool = False
    spawn_height: float | None = None

    def __init__(self, spec: RobotSpec):
        self.spec = spec

    def urdf_path(self) -> str:
        """The URDF to load (the world file's ``urdf``, else the model's)."""
        path = self.spec.urdf or self.urdf
        if path is None:
            raise ValueError(f"robot {self.spec.def_name!r}: no urdf given")
        return str(path)

    def devices(self) -> list[DeviceSpec]:
        """The robot's devices: by default the world file's ``[[robot.device]]`` tables."""
        return list(self.spec.devices)

    def configure(self, robot: SimRobot) -> None:
        """Called once the body is loaded (``robot.client``, ``robot.body``): friction,
        damping, disabled joint motors."""

    def before_step(self, robot: SimRobot) -> None:
        """Called each control step after the motor commands and before the physics."""

    def after_sense(self, robot: SimRobot, rng: np.random.Generator) -> None:
        """Called after the sensor cache (``robot.readings``) is filled."""


class EpuckModel(RobotModel):
    """The e-puck (Webots' E-puck.proto): its generated URDF, ps0..ps7 with the Webots
    lookup table, two wheel motors and encoders, GPS, compass, touch, an optional lidar."""

    footprint = 0.037
    spawn_height = 0.0  # its origin is the ground point under the axle
    wheels = ("left wheel motor", "right wheel motor", "left wheel sensor",
              "right wheel sensor")

    def urdf_path(self) -> str:
        from worlds.epuck import urdf_path

        return str(urdf_path())

    def devices(self) -> list[DeviceSpec]:
        from worlds.epuck import EPUCK, IR_LOOKUP, IR_SENSORS

        table = [list(row) for row in IR_LOOKUP]
        out = [DeviceSpec(name, "DistanceSensor", link="base",
                          position=(x, y, EPUCK.sensor_height),
                          rpy=(0.0, 0.0, math.radians(heading)), params={"lookup": table})
               for name, x, y, heading in IR_SENSORS]
        for side in ("left", "right"):
            out.append(DeviceSpec(f"{side} wheel motor", "RotationalMotor",
                                  joint=f"{side} wheel joint",
                                  params={"max_velocity": EPUCK.max_wheel_speed,
                                          "max_force": EPUCK.max_wheel_torque}))
        for side in ("left", "right"):
            out.append(DeviceSpec(f"{side} wheel sensor", "PositionSensor",
                                  joint=f"{side} wheel joint"))
        out += [DeviceSpec("gps", "GPS"), DeviceSpec("compass", "Compass"),
                DeviceSpec("touch", "TouchSensor")]
        ls = self.spec.lidar
        if ls is not None:
            out.append(DeviceSpec(ls.name, "Lidar", position=(0.0, 0.0, ls.height), params={
                "beams": ls.beams, "fov": ls.fov, "max_range": ls.max_range,
                "min_range": ls.min_range, "noise": ls.noise}))
        return out + list(self.spec.devices)

    def configure(self, robot: SimRobot) -> None:
        import pybullet as pb

        c = robot.client
        pb.changeDynamics(robot.body, -1, lateralFriction=0.0, rollingFriction=0.0,
                          spinningFriction=0.0, linearDamping=0.0, angularDamping=0.0,
                          physicsClientId=c)
        for j in range(pb.getNumJoints(robot.body, physicsClientId=c)):
            pb.changeDynamics(robot.body, j, lateralFriction=1.0, rollingFriction=0.0,
                              spinningFriction=0.0, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=c)


class CartPoleModel(RobotModel):
    """PyBullet's cart-pole: a velocity-driven cart on a fixed rail and a free pole hinge."""

    urdf = "cartpole.urdf"
    fixed_base = True
    footprint = 0.0
    spawn_height = 0.1  # the rail

    def devices(self) -> list[DeviceSpec]:
        return [DeviceSpec("cart motor", "LinearMotor", joint="slider_to_cart",
                           params={"max_velocity": 5.0, "max_force": 10.0}),
                DeviceSpec("cart sensor", "PositionSensor", joint="slider_to_cart"),
                DeviceSpec("pole sensor", "PositionSensor", joint="cart_to_pole"),
                *self.spec.devices]

    def configure(self, robot: SimRobot) -> None:
        import pybullet as pb

        for link in (-1, 0, 1):
            pb.changeDynamics(robot.body, link, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=robot.client)


MODELS: dict[str, type[RobotModel]] = {"urdf": RobotModel, "epuck": EpuckModel,
                                       "cartpole": CartPoleModel}


def model_class(name: str) -> type[RobotModel]:
    """A bundled model's class, or a ``"module:Class"`` RobotModel subclass."""
    if name in MODELS:
        return MODELS[name]
    module, _, attr = name.partition(":")
    if not module or not attr:
        raise ValueError(f"model {name!r}: expected one of {', '.join(MODELS)} or a "
                         "RobotModel class 'module:Class'")
    try:
        cls = getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as e:
        raise ValueError(f"model {name!r}: cannot import it ({e})") from None
    if not (isinstance(cls, type) and issubclass(cls, RobotModel)):
        raise ValueError(f"model {name!r}: {cls!r} is not a RobotModel subclass")
    return cls


def data_path(name: str) -> Path:
    """A file of the bundled models (``worlds/data/models/``)."""
    return Path(__file__).parent / "data" / "models" / name

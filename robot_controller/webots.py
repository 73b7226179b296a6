"""Webots' ``controller`` module, backed by zenbots.

Programs started by ``zenbots run`` (and controllers started by a supervisor or by
``zenbots robot``) import it as ``controller``, so ``from controller import Robot,
Supervisor, Keyboard`` works unchanged. Elsewhere, import it as
``robot_controller.webots``.

- :class:`Robot` is the controller's robot: ``getDevice``, ``getBasicTimeStep``,
  ``step(ms)`` and the rest of :class:`robot_controller.Robot`, which it wraps.
- :class:`Supervisor` is what ``zenbots.deepbots``' supervisor classes derive from, as
  deepbots' derive from Webots' own, so ``super(Supervisor, self).step(ms)`` advances the
  world. A supervisor program builds one of those classes (or a ``supervisor_env`` env),
  which owns the physics; ``Supervisor()`` on its own is refused with that advice.
- :class:`Keyboard` is headless: ``getKey()`` returns -1, as Webots' does with no key
  pressed.
- The device classes are zenbots' (:mod:`robot_controller.devices`).
"""

from __future__ import annotations

from robot_controller import robot as _robot
from robot_controller.devices import (
    GPS,
    Accelerometer,
    Camera,
    Compass,
    Device,
    DistanceSensor,
    Gyro,
    InertialUnit,
    Lidar,
    Motor,
    PositionSensor,
    TouchSensor,
)
from transport import Emitter, Receiver

RotationalMotor = LinearMotor = Motor


class Robot:
    """Webots' ``Robot``: the robot this controller process serves.

    Every call is the wrapped :class:`robot_controller.Robot`'s. Subclasses (deepbots'
    robots) may set ``_webots_robot`` themselves before ``__init__`` would.
    """

    def __init__(self) -> None:
        self._webots_robot = _robot.hosted() or _robot.Robot()

    def step(self, duration: int | None = None) -> int:
        """Advance ``duration`` ms (default: the basic time step); -1 at the end."""
        return self._webots_step(duration)

    def _webots_step(self, duration: int | None) -> int:
        return self.__dict__["_webots_robot"].step(duration)

    def __getattr__(self, name: str):
        robot = self.__dict__.get("_webots_robot")
        if robot is None or name.startswith("__"):
            raise AttributeError(f"{type(self).__name__!s} has no attribute {name!r}")
        return getattr(robot, name)


class Supervisor(Robot):
    """Webots' ``Supervisor``, as the base of ``zenbots.deepbots``' supervisor classes."""

    def __init__(self) -> None:
        raise TypeError(
            "Supervisor(): a zenbots supervisor owns the physics through an env; subclass "
            "zenbots.deepbots' CSVSupervisorEnv / RobotSupervisorEnv (deepbots' classes, "
            "which are Supervisors) or build a supervisor_env env")


class Keyboard:
    """Webots' keyboard, headless: no key is ever pressed."""

    END, HOME, LEFT, UP, RIGHT, DOWN = 312, 313, 314, 315, 316, 317
    PAGEUP, PAGEDOWN = 366, 367
    NUMPAD_HOME, NUMPAD_LEFT, NUMPAD_UP, NUMPAD_RIGHT, NUMPAD_DOWN = 375, 376, 377, 378, 379
    NUMPAD_END = 382
    KEY, SHIFT, CONTROL, ALT = 0x0000FFFF, 0x00010000, 0x00020000, 0x00040000

    def __init__(self, name: str = "keyboard") -> None:
        self._period = 0

    def enable(self, sampling_period: int) -> None:
        self._period = int(sampling_period)

    def disable(self) -> None:
        self._period = 0

    def getSamplingPeriod(self) -> int:
        return self._period

    def getKey(self) -> int:
        """-1: no key (zenbots runs headless)."""
        return -1


__all__ = ["GPS", "Accelerometer", "Camera", "Compass", "Device", "DistanceSensor",
           "Emitter", "Gyro", "InertialUnit", "Keyboard", "Lidar", "LinearMotor", "Motor",
           "PositionSensor", "Receiver", "Robot", "RotationalMotor", "Supervisor",
           "TouchSensor"]

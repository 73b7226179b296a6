"""Webots-style devices of a controller. Sensors read the cache that ``Robot.step`` fills;
actuator calls are collected and sent with the next ``Robot.step``."""

from __future__ import annotations

import base64
import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from robot_controller.robot import Robot


class Device:
    def __init__(self, robot: Robot, name: str, info: dict):
        self._robot, self._name, self._info = robot, name, info

    def getName(self) -> str:
        return self._name

    def getNodeType(self) -> str:
        return self._info.get("kind", "")

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._name!r})"


class _Sensor(Device):
    """A sampled sensor: ``enable(period)`` first; values appear after the next step."""

    def __init__(self, robot: Robot, name: str, info: dict):
        super().__init__(robot, name, info)
        self._period = 0

    def enable(self, sampling_period: int) -> None:
        if sampling_period <= 0:
            raise ValueError(f"{self._name}: enable({sampling_period}): the sampling period "
                             "must be a positive number of milliseconds")
        self._period = int(sampling_period)
        self._robot._pending["enable"][self._name] = self._period

    def disable(self) -> None:
        self._period = 0
        self._robot._pending["enable"][self._name] = 0

    def getSamplingPeriod(self) -> int:
        return self._period

    def _read(self):
        if not self._period:
            raise RuntimeError(f"device {self._name!r} is not enabled; call "
                               f"enable(timestep) and step() before reading it")
        return self._robot._readings.get(self._name)  # None until the first step


class DistanceSensor(_Sensor):
    def getValue(self) -> float:
        v = self._read()
        return math.nan if v is None else v

    def getMaxValue(self) -> float:
        return self._info["max_value"]

    def getMinValue(self) -> float:
        return self._info["min_value"]


class PositionSensor(_Sensor):
    def getValue(self) -> float:
        v = self._read()
        return math.nan if v is None else v


class TouchSensor(_Sensor):
    def getValue(self) -> float:
        v = self._read()
        return math.nan if v is None else v


class _VectorSensor(_Sensor):
    def getValues(self) -> list[float]:
        v = self._read()
        return [math.nan] * 3 if v is None else list(v)


class GPS(_VectorSensor):
    """The device's position in the world (m)."""


class Compass(_VectorSensor):
    """World north (+y) in the device frame."""


class Gyro(_VectorSensor):
    """Angular velocity in the device frame (rad/s)."""


class Accelerometer(_VectorSensor):
    """Proper acceleration in the device frame (m/s²): +9.81 up at rest."""


class InertialUnit(_Sensor):
    def getRollPitchYaw(self) -> list[float]:
        v = self._read()
        return [math.nan] * 3 if v is None else list(v)

    def getQuaternion(self) -> list[float]:
        """(x, y, z, w) of the roll, pitch, yaw."""
        r, p, y = (a / 2 for a in self.getRollPitchYaw())
        cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                                  math.cos(y), math.sin(y))
        return [sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy]


class Camera(_Sensor):
    """An RGB camera rendered by PyBullet's software renderer (costly: see the README)."""

    def _rgb(self) -> bytes | None:
        v = self._read()
        return None if v is None else base64.b64decode(v)

    def getImage(self) -> bytes | None:
        """The frame as Webots gives it: BGRA bytes, row by row (None before a step)."""
        rgb = self._rgb()
        if rgb is None:
            return None
        out = bytearray(len(rgb) // 3 * 4)
        out[0::4], out[1::4], out[2::4] = rgb[2::3], rgb[1::3], rgb[0::3]
        out[3::4] = b"\xff" * (len(rgb) // 3)
        return bytes(out)

    def getImageArray(self) -> list[list[list[int]]] | None:
        """``image[x][y] == [r, g, b]``, column by column as Webots' ``getImageArray``."""
        rgb = self._rgb()
        if rgb is None:
            return None
        w, h = self.getWidth(), self.getHeight()
        return [[list(rgb[3 * (y * w + x):3 * (y * w + x) + 3]) for y in range(h)]
                for x in range(w)]

    def getWidth(self) -> int:
        return self._info["width"]

    def getHeight(self) -> int:
        return self._info["height"]

    def getFov(self) -> float:
        return self._info["fov"]

    def getNear(self) -> float:
        return self._info["near"]


class Lidar(_Sensor):
    def getRangeImage(self) -> list[float]:
        v = self._read()
        return [math.inf] * self.getHorizontalResolution() if v is None else list(v)

    def getHorizontalResolution(self) -> int:
        return self._info["beams"]

    def getNumberOfLayers(self) -> int:
        return 1

    def getFov(self) -> float:
        return self._info["fov"]

    def getMaxRange(self) -> float:
        return self._info["max_range"]

    def getMinRange(self) -> float:
        return self._info["min_range"]


class Motor(Device):
    """A rotational or linear motor. ``setPosition(inf)`` switches to velocity control,
    ``setTorque`` (``setForce`` for a linear one) to torque control until the next
    ``setPosition`` or ``setVelocity``, as Webots does."""

    def __init__(self, robot: Robot, name: str, info: dict):
        super().__init__(robot, name, info)
        self._position, self._velocity, self._torque = math.inf, 0.0, None

    def _send(self) -> None:
        pos = None if math.isinf(self._position) else self._position
        self._robot._pending["motors"][self._name] = [pos, self._velocity, self._torque]

    def setPosition(self, position: float) -> None:
        position = float(position)
        if math.isnan(position):
            raise ValueError(f"{self._name}: setPosition(nan)")
        self._position, self._torque = position, None
        self._send()

    def setTorque(self, torque: float) -> None:
        """Torque (N m; N for a linear motor), clamped to ``[-max, max]``."""
        torque = float(torque)
        if not math.isfinite(torque):
            raise ValueError(f"{self._name}: setTorque({torque}) needs a finite value")
        m = self.getMaxTorque()
        self._torque = max(-m, min(m, torque))
        self._send()

    setForce = setTorque

    def getMaxTorque(self) -> float:
        return self._info.get("max_force", math.inf)

    getMaxForce = getMaxTorque

    def setVelocity(self, velocity: float) -> None:
        """Target velocity, clamped to ``[-max, max]`` as Webots does."""
        velocity = float(velocity)
        if not math.isfinite(velocity):
            raise ValueError(f"{self._name}: setVelocity({velocity}) needs a finite value")
        m = self.getMaxVelocity()
        self._velocity, self._torque = max(-m, min(m, velocity)), None
        self._send()

    def getVelocity(self) -> float:
        return self._velocity

    def getTargetPosition(self) -> float:
        return self._position

    def getMaxVelocity(self) -> float:
        return self._info["max_velocity"]


KINDS: dict[str, type[Device]] = {
    "DistanceSensor": DistanceSensor, "PositionSensor": PositionSensor,
    "TouchSensor": TouchSensor, "GPS": GPS, "Compass": Compass, "Lidar": Lidar,
    "Motor": Motor, "RotationalMotor": Motor, "LinearMotor": Motor,
    "InertialUnit": InertialUnit, "Gyro": Gyro, "Accelerometer": Accelerometer,
    "Camera": Camera,
}

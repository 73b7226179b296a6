"""Webots-style devices of a controller. Sensors read the cache that ``Robot.step`` fills;
actuator calls are collected and sent with the next ``Robot.step``."""

from __future__ import annotations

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
    pass


class Compass(_VectorSensor):
    pass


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
    """A rotational or linear motor. ``setPosition(inf)`` switches to velocity control."""

    def __init__(self, robot: Robot, name: str, info: dict):
        super().__init__(robot, name, info)
        self._position, self._velocity = math.inf, 0.0

    def _send(self) -> None:
        pos = None if math.isinf(self._position) else self._position
        self._robot._pending["motors"][self._name] = [pos, self._velocity]

    def setPosition(self, position: float) -> None:
        position = float(position)
        if math.isnan(position):
            raise ValueError(f"{self._name}: setPosition(nan)")
        self._position = position
        self._send()

    def setVelocity(self, velocity: float) -> None:
        """Target velocity, clamped to ``[-max, max]`` as Webots does."""
        velocity = float(velocity)
        if not math.isfinite(velocity):
            raise ValueError(f"{self._name}: setVelocity({velocity}) needs a finite value")
        m = self.getMaxVelocity()
        self._velocity = max(-m, min(m, velocity))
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
    "Motor": Motor,
}

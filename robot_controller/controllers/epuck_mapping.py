"""An e-puck that maps its room with its own IR sensors and wheel encoders, and plans its
way to the goal through that map (:class:`slam.mapper.RouteMapper`), in its own process.

The heading comes from an inertial unit named ``imu`` if the robot has one (the e-puck2's
9-axis IMU, whose magnetometer fuses to a heading; ``map_nav_mixed`` declares one), else
from a ``gyro``'s yaw rate, else from the wheels; the wheels always give the distance.
Spinning on the spot slips: the wheels' heading alone drifts by tens of degrees in an
episode, and a gyro read once a control step by about half that, as the rate changes
within the step (docs/results/generalisation.md).

Message: the 8 raw IR values (as
:class:`~robot_controller.controllers.epuck_navigation.EpuckNavigationController`'s),
then its dead-reckoned pose ``x, y, theta`` in its start frame, the route's length to the
goal through its map (its cost, with ``route_margin``; ``slam.geodesic.NO_WAY_M`` when
none is known, or no goal yet), and
the route's waypoint ``x, y`` 10 cm along it (:class:`EpuckTofSensingController` adds its
time-of-flight reading, :class:`EpuckSweepSensingController` then its free travel ahead).
Command: ``[gas, wheel, goal_x, goal_y]``,
the goal in the start frame. A world reset (the simulated time going back) starts a new
map. Nothing here reads the simulator: only the robot's own devices.
"""

from __future__ import annotations

import math

import numpy as np

from robot_controller.controllers.epuck_navigation import (
    EpuckNavigationController,
    GoalCommand,
)
from slam.clearance import HitMemory
from slam.geodesic import NO_WAY_M
from slam.mapper import RouteMapper
from worlds.epuck import EPUCK, IR_RANGE, IR_SENSORS, ir_distance

HIT_M = 0.06  # m: an IR reading nearer than this marks an obstacle (7 cm is its floor)
MAP_SIZE = 2.0  # m: the map at the start, centred on it; it grows to hold the goal and the pose
# The e-puck2's time-of-flight sensor (ST VL53L0X): one reading ahead, in mm, to 2 m
TOF_NAME, TOF_MAX_MM, TOF_X = "tof", 2000.0, 0.035  # TOF_X: m ahead of the robot's centre
# EpuckSweepSensingController: its hit memory's margin round the body, span and reach
SWEEP_MARGIN_M, SWEEP_STEPS, SWEEP_REACH_M = 0.005, 90, 0.1


def ir_beams(distances) -> tuple[np.ndarray, np.ndarray, float]:
    """IR distances (m, from each sensor) as ranges and angles from the robot's centre;
    a sensor that sees nothing within ``HIT_M`` gives a range past the returned maximum."""
    ranges, angles = [], []
    max_range = 0.0
    for (_, sx, sy, heading), d in zip(IR_SENSORS, distances, strict=True):
        h = math.radians(heading)
        reach = min(float(d), IR_RANGE)
        ex, ey = sx + reach * math.cos(h), sy + reach * math.sin(h)
        ranges.append(math.hypot(ex, ey) if d < HIT_M else math.inf)
        angles.append(math.atan2(ey, ex))
        max_range = max(max_range, math.hypot(sx + HIT_M * math.cos(h),
                                              sy + HIT_M * math.sin(h)))
    return np.array(ranges), np.array(angles), max_range


class EpuckMappingController(GoalCommand, EpuckNavigationController):
    """8 IR values, the odometry pose and the route out; ``[gas, wheel, goal]`` in."""

    route_margin = 0.0  # m: the route keeps this far off mapped walls where it can

    def __init__(self):
        super().__init__()
        self.encoders = [self.robot.getDevice(n) for n in ("left wheel sensor",
                                                          "right wheel sensor")]
        for e in self.encoders:
            e.enable(self.timestep)
        names = self.robot.getDeviceNames()
        self.imu = self.robot.getDevice("imu") if "imu" in names else None
        self.gyro = self.robot.getDevice("gyro") if "gyro" in names and not self.imu else None
        for d in (self.imu, self.gyro):
            if d is not None:
                d.enable(self.timestep)
        self.mapper = RouteMapper(EPUCK.wheel_radius, EPUCK.axle_length, size=MAP_SIZE,
                                  radius=EPUCK.body_radius, margin=self.route_margin)
        self.goal: tuple[float, float] | None = None
        self._last_time = math.inf
        self._enc: list[float] = [0.0, 0.0]
        self._yaw = 0.0

    def create_message(self) -> list[float]:
        ir = self.ir()
        enc = [e.getValue() for e in self.encoders]
        yaw = self.imu.getRollPitchYaw()[2] if self.imu is not None else 0.0
        if self.robot.getTime() < self._last_time:  # a new episode: a new start frame
            self.mapper.reset()
            self.goal = None
        else:
            self.mapper.move(enc[0] - self._enc[0], enc[1] - self._enc[1], self._turn(yaw))
        self._yaw = yaw
        self._last_time, self._enc = self.robot.getTime(), enc
        self.map_readings(ir)
        x, y, th = self.mapper.pose
        d, (wx, wy) = (NO_WAY_M, (x, y)) if self.goal is None else self.mapper.route(self.goal)
        return [*ir, float(x), float(y), float(th), float(d), float(wx), float(wy)]

    def map_readings(self, ir: list[float]) -> None:
        """Fold this step's range readings, taken from the pose just reckoned, into the
        map: the IR's here."""
        ranges, angles, max_range = ir_beams(ir_distance(ir))
        self.mapper.sense(np.minimum(ranges, max_range), angles, max_range)

    def _turn(self, yaw: float) -> float | None:
        """The heading's change over the step (None: the wheels' own)."""
        if self.imu is not None:
            return math.remainder(yaw - self._yaw, math.tau)
        if self.gyro is not None:
            return self.gyro.getValues()[2] * self.timestep / 1000.0
        return None


class EpuckMarginMappingController(EpuckMappingController):
    """:class:`EpuckMappingController` whose route keeps 5 cm (two cells) off what its map
    shows where it can (:class:`slam.mapper.RouteMapper`'s ``margin``): through the middle
    of a gap, round a corner with room (world ``map_nav_mixed_margin``)."""

    route_margin = 0.05


class EpuckTofMappingController(EpuckMarginMappingController):
    """:class:`EpuckMarginMappingController` that also maps with the e-puck2's
    time-of-flight sensor: a ``tof`` distance sensor looking ahead, read in mm up to 2 m
    (world ``map_nav_mixed_tof``). A wall ahead enters the map, and the route bends round
    it, up to 2 m away instead of at the IR's 7 cm. The message is unchanged: the policy
    sees the ToF only through the route."""

    def __init__(self):
        super().__init__()
        if TOF_NAME not in self.robot.getDeviceNames():
            raise LookupError(f"{type(self).__name__}: the robot has no {TOF_NAME!r} "
                              "distance sensor; declare one as map_nav_mixed_tof does")
        self.tof = self.robot.getDevice(TOF_NAME)
        if self.tof.getMaxValue() != TOF_MAX_MM:
            raise ValueError(f"{type(self).__name__}: {TOF_NAME!r} reads up to "
                             f"{self.tof.getMaxValue()}; expected millimetres to "
                             f"{TOF_MAX_MM:g} (lookup [[0, 0, n], [2.0, 2000, n]])")
        self.tof.enable(self.timestep)

    def map_readings(self, ir: list[float]) -> None:
        super().map_readings(ir)
        mm = self.tof.getValue()
        if math.isfinite(mm):
            reach = TOF_X + TOF_MAX_MM / 1000.0
            hit = TOF_X + mm / 1000.0 if mm < 0.99 * TOF_MAX_MM else reach
            self.mapper.sense([hit], [0.0], reach)


class EpuckTofSensingController(EpuckTofMappingController):
    """:class:`EpuckTofMappingController` whose message ends with the time-of-flight
    reading itself, in mm (world ``map_nav_mixed_tof_obs``; the task's ``tof_obs``): the
    one reading dead ahead, between the front IR beams, for the task's observation and
    for a shield (``shield="ir+tof"``, :mod:`supervisor_env.shield`)."""

    def create_message(self) -> list[float]:
        return [*super().create_message(), float(self.tof.getValue())]


class EpuckSweepSensingController(EpuckTofSensingController):
    """:class:`EpuckTofSensingController` whose message also ends with the body's free
    travel straight ahead, in m up to ``SWEEP_REACH_M``, against the IR and ToF hits of
    its last ``SWEEP_STEPS`` control steps (:class:`slam.clearance.HitMemory`, the body's
    radius and ``SWEEP_MARGIN_M``): it remembers a wall's end that has slipped between its
    beams (world ``map_nav_mixed_sweep``; the task's ``sweep_obs``, the shield
    ``"ir+tof+sweep"``)."""

    def __init__(self):
        super().__init__()
        self.hits = HitMemory(EPUCK.body_radius + SWEEP_MARGIN_M, SWEEP_STEPS, SWEEP_REACH_M)

    def create_message(self) -> list[float]:
        if self.robot.getTime() < self._last_time:
            self.hits.reset()  # a new episode: super() starts a new map and frame
        message = super().create_message()
        return [*message, self.hits.travel(self.mapper.pose)]

    def map_readings(self, ir: list[float]) -> None:
        super().map_readings(ir)
        ranges, angles, _ = ir_beams(ir_distance(ir))
        mm = self.tof.getValue()
        if math.isfinite(mm) and mm < 0.99 * TOF_MAX_MM:
            ranges, angles = np.append(ranges, TOF_X + mm / 1000.0), np.append(angles, 0.0)
        self.hits.add(self.mapper.pose, ranges, angles)


if __name__ == "__main__":
    EpuckMappingController().run()

"""The e-puck's devices as both schemes use them: 8 IR sensors and two wheel motors."""

from __future__ import annotations

from robot_controller import Robot
from supervisor_env.tasks.navigation import IR_NAMES, wheel_velocities


class EpuckDrive:
    def __init__(self, robot: Robot, timestep: int):
        self.sensors = [robot.getDevice(n) for n in IR_NAMES]
        for s in self.sensors:
            s.enable(timestep)
        self.left = robot.getDevice("left wheel motor")
        self.right = robot.getDevice("right wheel motor")
        for m in (self.left, self.right):
            m.setPosition(float("inf"))
            m.setVelocity(0.0)

    def ir(self) -> list[float]:
        return [s.getValue() for s in self.sensors]

    def drive(self, gas: float, wheel: float) -> None:
        left, right = wheel_velocities(gas, wheel, self.left.getMaxVelocity())
        self.left.setVelocity(left)
        self.right.setVelocity(right)

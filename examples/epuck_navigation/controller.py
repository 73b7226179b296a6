"""Robot process: sends the 8 IR values, applies [gas, wheel]."""

from __future__ import annotations

from examples.epuck_navigation.drive import EpuckDrive
from robot_controller import RobotEmitterReceiverCSV


class EpuckNavigationController(RobotEmitterReceiverCSV):
    def __init__(self):
        super().__init__()
        self.epuck = EpuckDrive(self.robot, self.timestep)

    def create_message(self) -> list[float]:
        return self.epuck.ir()

    def use_message_data(self, message: list[float]) -> None:
        gas, wheel = message
        self.epuck.drive(gas, wheel)

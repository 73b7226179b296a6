"""deepbots' robot classes on zenbots' robot side: no simulator, no gymnasium, so a
robot host with only ``pip install zenbots`` runs them. The run's stepping is the
supervisor's (``zenbots.deepbots`` supervisors have Webots'), and ``run()`` follows it."""

from __future__ import annotations

import warnings
from collections.abc import Iterable

from robot_controller import robot as _robot
from robot_controller.emitter_receiver import RobotEmitterReceiver as _NativeRobotER
from robot_controller.webots import Robot as _WebotsRobot
from transport import MalformedMessageError


class _Timestep:
    """deepbots' ``timestep`` (an int property) and its deprecated getter."""

    @property
    def timestep(self) -> int:
        return self._timestep

    @timestep.setter
    def timestep(self, value) -> None:
        self._timestep = int(value)

    def get_timestep(self) -> int:
        warnings.warn("get_timestep is deprecated, use .timestep instead", DeprecationWarning,
                      stacklevel=2)
        return self.timestep


def _csv(values, what: str) -> str:
    """deepbots' CSV: ``",".join(map(str, values))``, or a str as it is."""
    if isinstance(values, str):
        return values
    if not isinstance(values, Iterable):
        raise TypeError(f"{what} must be a comma-separated str or an iterable of values, "
                        f"got {type(values).__name__}")
    parts = [str(v) for v in getattr(values, "tolist", lambda: values)()]
    for i, p in enumerate(parts):
        if "," in p:
            raise MalformedMessageError(f"{what}: value {i} ({p[:40]!r}) holds a comma")
    return ",".join(parts)


# --- the robots --------------------------------------------------------------------------
class EmitterReceiverRobot(_Timestep, _WebotsRobot, _NativeRobotER):
    """deepbots 1.0's robot, which *is* a Webots Robot (``controller.Robot``):
    ``self.getDevice``, ``self.step`` and every other Robot call are the robot's. ``run()``
    is deepbots' loop under Webots' stepping."""

    def __init__(self, emitter_name: str = "emitter", receiver_name: str = "receiver",
                 timestep: int | None = None):
        self._webots_robot = _robot.hosted() or _robot.Robot()
        _NativeRobotER.__init__(self, emitter_name, receiver_name, timestep,
                                robot=self._webots_robot)

    def initialize_comms(self, emitter_name: str, receiver_name: str):
        raise NotImplementedError

    def handle_emitter(self) -> None:
        raise NotImplementedError

    def handle_receiver(self) -> None:
        raise NotImplementedError


class _CSVRobot:
    def initialize_comms(self, emitter_name: str = "emitter", receiver_name: str = "receiver"):
        emitter = self.robot.getDevice(emitter_name)
        receiver = self.robot.getDevice(receiver_name)
        receiver.enable(self.timestep)
        return emitter, receiver

    def handle_emitter(self) -> None:
        self.emitter.send(_csv(self.create_message(), "create_message()"))

    def handle_receiver(self) -> None:
        """Every queued message, in order, as a list of str."""
        while self.receiver.getQueueLength():
            text = self.receiver.getString()
            self.receiver.nextPacket()
            self.use_message_data(text.split(","))

    def create_message(self):
        raise NotImplementedError

    def use_message_data(self, message: list[str]) -> None:
        raise NotImplementedError


class CSVRobot(_CSVRobot, EmitterReceiverRobot):
    """deepbots 1.0's CSV robot: ``create_message()`` returns a list (tuple, numpy array)
    or a str; ``use_message_data`` receives a list of str."""


class RobotEmitterReceiver(_Timestep, _NativeRobotER):
    """deepbots 0.1's robot controller, which holds its Webots Robot in ``self.robot``."""


class RobotEmitterReceiverCSV(_CSVRobot, RobotEmitterReceiver):
    """deepbots 0.1's CSV robot controller (messages are lists of str)."""

"""deepbots' robot-side classes: a controller that talks to its supervisor by radio.

``run()`` follows the run's stepping (:attr:`Robot.stepping`, set by the supervisor):

- ``"lockstep"`` (zenbots' native envs), without delay: each round the controller steps
  the simulation, emits what its sensors read *after* the last action, then blocks until
  the supervisor's next action (or a new episode) arrives and applies it;
- ``"webots"`` (``zenbots.deepbots``, Webots' semantics): deepbots' own loop, ``step``,
  ``handle_receiver``, ``handle_emitter``, which never waits for a packet: the step is the
  barrier, and packets queue.
"""

from __future__ import annotations

import abc
import logging

from robot_controller.robot import Robot, hosted
from transport import Emitter, MalformedMessageError, Receiver, format_csv, parse_csv

log = logging.getLogger("zenbots.robot")


class RobotEmitterReceiver(abc.ABC):
    """A controller with an emitter and a receiver. Subclass and write the three hooks."""

    def __init__(self, emitter_name: str = "emitter", receiver_name: str = "receiver",
                 timestep: int | None = None, robot: Robot | None = None):
        self.robot = robot or hosted() or Robot()
        self.timestep = int(timestep or self.robot.getBasicTimeStep())
        self.emitter, self.receiver = self.initialize_comms(emitter_name, receiver_name)

    @abc.abstractmethod
    def initialize_comms(self, emitter_name: str, receiver_name: str) -> tuple:
        """Return the (emitter, receiver) devices, the receiver enabled."""

    @abc.abstractmethod
    def handle_emitter(self) -> None:
        """Send this step's observation to the supervisor."""

    @abc.abstractmethod
    def handle_receiver(self) -> None:
        """Read the supervisor's action from the receiver queue and apply it."""

    def run(self) -> None:
        """Step until the simulation ends (``step`` returns -1)."""
        if self.robot.stepping == "webots":
            while self.robot.step(self.timestep) != -1:
                self.handle_receiver()
                self.handle_emitter()
            return
        while self.robot.step(self.timestep) != -1:
            self.handle_emitter()
            if self.robot.wait_for_packet(self.receiver):
                self.handle_receiver()


class RobotEmitterReceiverCSV(RobotEmitterReceiver):
    """Observations out and actions in as CSV numbers that round-trip exactly.

    Write ``create_message()`` (a list, tuple, numpy array or str) and
    ``use_message_data(message)`` (receives a list of floats, and of str for words).
    """

    def initialize_comms(self, emitter_name: str = "emitter",
                         receiver_name: str = "receiver") -> tuple[Emitter, Receiver]:
        emitter = self.robot.getDevice(emitter_name)
        receiver = self.robot.getDevice(receiver_name)
        receiver.enable(self.timestep)
        return emitter, receiver

    @abc.abstractmethod
    def create_message(self):
        """This step's observation: list, tuple, numpy array of numbers, or a str."""

    @abc.abstractmethod
    def use_message_data(self, message: list[float]) -> None:
        """Apply the supervisor's action."""

    def handle_emitter(self) -> None:
        self.emitter.send(format_csv(self.create_message()))

    def handle_receiver(self) -> None:
        """Apply every queued message in order (the queue is drained; none lingers)."""
        while self.receiver.getQueueLength():
            p = self.receiver.getPacket()
            self.receiver.nextPacket()
            try:
                values = parse_csv(p.payload, where=f"{self.receiver.key} from "
                                   f"{p.sender or 'an unnamed sender'!r}", words=True)
            except MalformedMessageError as e:
                self.receiver.rejects(e, "csv")
                continue
            self.use_message_data(values)


EmitterReceiverRobot = RobotEmitterReceiver  # deepbots 1.0 names
CSVRobot = RobotEmitterReceiverCSV

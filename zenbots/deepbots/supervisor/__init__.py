from zenbots.deepbots._classes import (
    CSVSupervisorEnv,
    DeepbotsSupervisorEnv,
    EmitterReceiverSupervisorEnv,
    RobotSupervisorEnv,
)
from zenbots.deepbots.supervisor.wrappers import KeyboardPrinter, TensorboardLogger

__all__ = ["CSVSupervisorEnv", "DeepbotsSupervisorEnv", "EmitterReceiverSupervisorEnv",
           "KeyboardPrinter", "RobotSupervisorEnv", "TensorboardLogger"]

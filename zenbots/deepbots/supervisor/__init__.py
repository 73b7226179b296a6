from zenbots.deepbots._classes import (
    CSVSupervisorEnv,
    DeepbotsSupervisorEnv,
    EmitterReceiverSupervisorEnv,
    RobotSupervisorEnv,
)

__all__ = ["CSVSupervisorEnv", "DeepbotsSupervisorEnv", "EmitterReceiverSupervisorEnv",
           "RobotSupervisorEnv"]

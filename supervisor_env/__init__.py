"""What runs in the supervisor process: the gymnasium SupervisorEnv hierarchy and tasks."""

from supervisor_env.emitter_receiver import (
    CSVSupervisorEnv,
    EmitterReceiverSupervisorEnv,
    SupervisorCSV,
    SupervisorEmitterReceiver,
)
from supervisor_env.env import DeepbotsSupervisorEnv, SupervisorEnv
from supervisor_env.robot_supervisor import RobotSupervisor, RobotSupervisorEnv

__all__ = ["CSVSupervisorEnv", "DeepbotsSupervisorEnv", "EmitterReceiverSupervisorEnv",
           "RobotSupervisor", "RobotSupervisorEnv", "SupervisorCSV", "SupervisorEmitterReceiver",
           "SupervisorEnv"]

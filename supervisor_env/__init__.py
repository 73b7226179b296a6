"""What runs in the supervisor process: the gymnasium SupervisorEnv hierarchy and tasks.

Names are imported on first use, so ``import zenbots`` (which registers the tasks with
gymnasium) does not load the simulator.
"""

import importlib

_NAMES = {
    "CSVSupervisorEnv": "supervisor_env.emitter_receiver",
    "EmitterReceiverSupervisorEnv": "supervisor_env.emitter_receiver",
    "SupervisorCSV": "supervisor_env.emitter_receiver",
    "SupervisorEmitterReceiver": "supervisor_env.emitter_receiver",
    "DeepbotsSupervisorEnv": "supervisor_env.env",
    "SupervisorEnv": "supervisor_env.env",
    "RobotSupervisor": "supervisor_env.robot_supervisor",
    "RobotSupervisorEnv": "supervisor_env.robot_supervisor",
    "Task": "supervisor_env.task",
    "TaskRobotSupervisor": "supervisor_env.task_env",
    "TaskSupervisor": "supervisor_env.task_env",
    "make_task_env": "supervisor_env.task_env",
    "make": "supervisor_env.registration",
}

__all__ = sorted(_NAMES)


def __getattr__(name: str):
    if name in _NAMES:
        return getattr(importlib.import_module(_NAMES[name]), name)
    raise AttributeError(f"module 'supervisor_env' has no attribute {name!r}")

"""Single process: the same task with the robot's devices read directly."""

from __future__ import annotations

from examples.epuck_navigation.drive import EpuckDrive
from supervisor_env import RobotSupervisor
from supervisor_env.tasks.navigation import NavigationTask


class EpuckNavigationRobotSupervisor(NavigationTask, RobotSupervisor):
    """One-process e-puck navigation, with the options of the two-process supervisor."""

    def __init__(self, world="nav_random_empty", **kw):
        super().__init__(world, **kw)
        self.epuck = EpuckDrive(self.robot, self.timestep)

    def ir_values(self) -> list[float]:
        return self.epuck.ir()

    def apply_action(self, action) -> None:
        gas, wheel = (float(a) for a in action)
        self.epuck.drive(gas, wheel)

"""Single process: the same task with the robot's devices read directly."""

from __future__ import annotations

from examples.epuck_navigation.drive import EpuckDrive
from supervisor_env import RobotSupervisor
from supervisor_env.tasks.navigation import NavigationTask


class EpuckNavigationRobotSupervisor(NavigationTask, RobotSupervisor):
    def __init__(self, world="nav_random_empty", *, threshold: float = 0.05,
                 reward: str = "seed", terminate_on_collision: bool = True,
                 max_episode_steps: int = 600, **kw):
        super().__init__(world, max_episode_steps=max_episode_steps, **kw)
        self.setup_task(threshold=threshold, reward=reward,
                        terminate_on_collision=terminate_on_collision)
        self.epuck = EpuckDrive(self.robot, self.timestep)

    def ir_values(self) -> list[float]:
        return self.epuck.ir()

    def apply_action(self, action) -> None:
        gas, wheel = (float(a) for a in action)
        self.epuck.drive(gas, wheel)

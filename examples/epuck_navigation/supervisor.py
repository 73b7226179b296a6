"""Supervisor process: physics, the navigation task, and the robot over zenoh."""

from __future__ import annotations

from supervisor_env import SupervisorCSV
from supervisor_env.tasks.navigation import NavigationTask


class EpuckNavigationSupervisor(NavigationTask, SupervisorCSV):
    """Two-process e-puck navigation. Task options: ``threshold`` (m), ``reward``
    (a :data:`~supervisor_env.tasks.navigation.REWARDS` name), ``terminate_on_collision``,
    ``max_episode_steps``; the rest goes to :class:`~supervisor_env.SupervisorCSV`."""

    def ir_values(self) -> list[float]:
        values = self.handle_receiver()
        if len(values) != 8:
            raise ValueError(f"robot sent {len(values)} values, expected the 8 IR values")
        return values

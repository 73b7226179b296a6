"""Supervisor process: physics, the navigation task, and the robot over zenoh."""

from __future__ import annotations

from supervisor_env import SupervisorCSV
from supervisor_env.tasks.navigation import NavigationTask


class EpuckNavigationSupervisor(NavigationTask, SupervisorCSV):
    """Two-process e-puck navigation. Task options: ``threshold`` (m), ``reward``
    (a :data:`~supervisor_env.tasks.navigation.REWARDS` name), ``terminate_on_collision``."""

    def __init__(self, world="nav_random_empty", *, threshold: float = 0.05,
                 reward: str = "seed", terminate_on_collision: bool = True,
                 max_episode_steps: int = 600, **kw):
        super().__init__(world, max_episode_steps=max_episode_steps, **kw)
        self.setup_task(threshold=threshold, reward=reward,
                        terminate_on_collision=terminate_on_collision)

    def ir_values(self) -> list[float]:
        values = self.handle_receiver()
        if len(values) != 8:
            raise ValueError(f"robot sent {len(values)} values, expected the 8 IR values")
        return values

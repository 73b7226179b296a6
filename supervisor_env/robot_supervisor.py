"""The single-process scheme: one class is both the robot's controller and the supervisor.

The env's ``robot`` is a :class:`~robot_controller.Robot` on the local step link, so a
``RobotSupervisor`` reads and drives devices with the same calls as a controller in its
own process, and the simulator executes identical calls in both schemes.
"""

from __future__ import annotations

import abc
import os
from pathlib import Path

from robot_controller.robot import Robot
from supervisor_env.env import SupervisorEnv
from supervisor_env.world_host import WorldHost
from transport import LocalBus
from transport.steplink import LocalStepLink
from worlds import World


class RobotSupervisor(SupervisorEnv):
    """Write ``apply_action(action)`` with the device API, and the task methods.

    Stepping: ``step(a)`` applies ``a``, then advances one control step, then observes, as
    Webots' robot-supervisor does: with one controller and no radio, Webots' barrier and
    the zero-delay lockstep are the same thing."""

    def __init__(self, world: str | Path | World | None = None, timestep: int | None = None, *,
                 robot: str | None = None, seed: int | None = None,
                 render_mode: str | None = None, gui: bool = False,
                 max_episode_steps: int | None = None, check: bool = True):
        super().__init__(world, timestep=timestep, seed=seed, render_mode=render_mode,
                         gui=gui, max_episode_steps=max_episode_steps, check=check)
        name = robot or os.environ.get("ZENBOTS_ROBOT") or self.world.robots[0].def_name
        if name not in self.simulator.robots:
            raise ValueError(f"robot={name!r}: world {self.world.name!r} has no such robot; "
                             f"its robots: {', '.join(self.simulator.robots)}")
        self.robot_name = name
        self.host = WorldHost(self.simulator)
        self._link = LocalStepLink(self.host.round, name, self.host.clock)
        # The env's own handle; ``self.robot`` is the same object and yours to rebind
        # (deepbots code assigns ``self.robot = self.getSelf()``).
        self._local_robot = self.robot = Robot(
            name, link=self._link, bus=LocalBus(f"zenbots/local/{name}"),
            info=self.host.info(name))

    def getDevice(self, name: str):
        return self._local_robot.getDevice(name)

    def getSelf(self):
        """This robot's node (Webots ``Supervisor.getSelf``)."""
        return self.getFromDef(self.robot_name)

    @abc.abstractmethod
    def apply_action(self, action) -> None:
        """Set the actuators for ``action`` (they act during the next control step)."""

    def _begin_episode(self) -> None:
        self._link.episode = self.episode
        self._local_robot.step(0)  # the reset round: pending commands applied, no advance

    def _act(self, action) -> None:
        self.apply_action(action)

    def _advance(self) -> None:
        self._local_robot.step(self.timestep)


RobotSupervisorEnv = RobotSupervisor  # deepbots 1.0 name

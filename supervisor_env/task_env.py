"""A :class:`~supervisor_env.task.Task` in either scheme: the two deepbots faces over it.

- ``"two-process"``: :class:`TaskSupervisor`, a :class:`~supervisor_env.SupervisorCSV`.
  The robot's controller runs in its own process; the task's command goes to it by
  radio and its message comes back as CSV.
- ``"single-process"``: :class:`TaskRobotSupervisor`, a
  :class:`~supervisor_env.RobotSupervisor`. The *same* controller class is built in this
  process on the local step link, and its ``use_message_data`` / ``create_message`` are
  called directly, the messages converted exactly as the CSV codec would
  (:func:`~transport.codec.as_values`). The simulator therefore
  executes identical device calls in both schemes, and the two are bit-identical.

Both take ``stepping``: ``"lockstep"`` (the default: ``step(a)`` observes the state that
``a`` produced) or ``"webots"`` (Webots' barrier and queued radio: the command of
``step(a)`` reaches the controller when that step's round ends, and the observation is the
controller's message of the round before). With Webots' stepping a reset takes a second
zero-length round, so that the first observation is the controller's own message of the
reset state. Each semantics is bit-identical across the schemes.
"""

from __future__ import annotations

import collections
from pathlib import Path

from robot_controller.launch import load_controller_class
from robot_controller.robot import hosting
from supervisor_env.emitter_receiver import SupervisorCSV
from supervisor_env.env import resolve_world
from supervisor_env.robot_supervisor import RobotSupervisor
from supervisor_env.task import DEFAULT_MAX_EPISODE_STEPS, Task
from transport.codec import as_values
from worlds.spec import World

SCHEMES = ("two-process", "single-process")


class _TaskFace:
    """The deepbots methods of a scheme, answered by the task."""

    task: Task

    @staticmethod
    def _limit(task: Task, world: World, kw: dict) -> dict:
        """``kw`` with the episode step limit: the argument, else the world file's, else
        the task's, else DEFAULT_MAX_EPISODE_STEPS."""
        if kw.get("max_episode_steps") is None:
            kw["max_episode_steps"] = (world.max_episode_steps or task.max_episode_steps
                                       or DEFAULT_MAX_EPISODE_STEPS)
        return kw

    def _bind(self, task: Task) -> None:
        self.task = task
        task.setup(self)
        self.observation_space, self.action_space = task.observation_space, task.action_space
        self.state = None  # the task's state of the current step
        self._action = None
        self._observed: tuple | None = None  # ((episode, step), obs): one observe per step

    def randomize_episode(self) -> None:
        self.task.reset(self)

    def get_observations(self):
        key = (self.episode, self.episode_steps)
        if self._observed is not None and self._observed[0] == key:
            return self._observed[1]
        first = self.episode_steps == 0
        self._message = self.robot_message()
        obs, self.state = self.task.observe(self, self._message,
                                            None if first else self.state,
                                            None if first else self._action)
        self._observed = (key, obs)
        return obs

    def _describe_observation(self) -> str:
        n = len(self._message) if getattr(self, "_message", None) is not None else "?"
        robot = self.world.robot(self.task.robot).def_name
        return (f"task {type(self.task).__name__}.observe (robot {robot!r} sent {n} values)")

    def get_reward(self, action) -> float:
        return self.task.reward(self.state)

    def is_terminated(self) -> bool:
        return bool(self.task.terminated(self.state))

    def get_info(self) -> dict:
        return self.task.info(self.state)


def _controller_ref(task: Task, world: World) -> str:
    spec = world.robot(task.robot)
    ref = spec.controller or task.controller
    if ref is None:
        raise ValueError(f"world {world.name!r}: robot {spec.def_name!r} names no controller "
                         f"and task {type(task).__name__} has none; set controller = "
                         f"'module:Class' in its [[robot]] table")
    return ref


class TaskSupervisor(_TaskFace, SupervisorCSV):
    """The two-process scheme of a task. Keyword arguments are SupervisorCSV's."""

    def __init__(self, task: Task, world: str | Path | World | None = None, **kw):
        w = resolve_world(world, task.default_world)
        spec = w.robot(task.robot)
        controllers = dict(kw.pop("controllers", None) or {})
        if spec.controller is None and task.controller is not None:
            controllers.setdefault(spec.def_name, task.controller)
        super().__init__(w, controllers=controllers, **self._limit(task, w, kw))
        self._bind(task)

    def _begin_episode(self) -> None:
        super()._begin_episode()
        if self.stepping == "webots":
            self._round(0, "reset")  # brings the controller's message of the reset state

    def _act(self, action) -> None:
        self._action = action
        super()._act(self.task.command(action))

    def robot_message(self) -> list[float]:
        message = self.receive_values(words=False)  # a task's message is numbers
        if message is None:  # Webots' stepping only; its second reset round prevents it
            raise RuntimeError(f"{type(self).__name__}: no message from robot "
                               f"{self.world.robot(self.task.robot).def_name!r} is queued (Webots' "
                               "stepping: a message arrives with the step after it is sent)")
        return message


class TaskRobotSupervisor(_TaskFace, RobotSupervisor):
    """The single-process scheme of a task: its controller runs in this process. With
    Webots' stepping the radio's queues are kept here, as the two-process scheme's
    step link carries them."""

    def __init__(self, task: Task, world: str | Path | World | None = None, *,
                 stepping: str = "lockstep", **kw):
        from supervisor_env.emitter_receiver import SupervisorEmitterReceiver

        if stepping not in SupervisorEmitterReceiver.STEPPINGS:
            raise ValueError(f"stepping={stepping!r}: expected one of "
                             f"{', '.join(SupervisorEmitterReceiver.STEPPINGS)}")
        w = resolve_world(world, task.default_world)
        super().__init__(w, robot=w.robot(task.robot).def_name, **self._limit(task, w, kw))
        self.stepping = stepping
        self._commands: list = []  # sent to the controller, carried by the next round
        self._messages: list = []  # sent by the controller, carried by the next round
        self._queued: collections.deque = collections.deque()  # arrived, not yet read
        cls = load_controller_class(_controller_ref(task, w))
        with hosting(self._local_robot):
            self.controller = cls()
        self._bind(task)

    def apply_action(self, action) -> None:
        self._action = action
        command = as_values(self.task.command(action))
        if self.stepping == "webots":
            self._commands.append(command)
        else:
            self.controller.use_message_data(command)

    def robot_message(self) -> list[float]:
        if self.stepping == "webots":
            return self._queued.popleft()
        return as_values(self.controller.create_message())

    def _begin_episode(self) -> None:
        super()._begin_episode()
        if self.stepping == "webots":
            self._commands.clear()
            self._queued.clear()
            self._messages = [as_values(self.controller.create_message())]
            self._webots_round(0)  # the second reset round, as in the two-process scheme

    def _advance(self) -> None:
        if self.stepping == "webots":
            self._webots_round(self.timestep)
        else:
            super()._advance()

    def _webots_round(self, ms: int) -> None:
        """One round of the two-process scheme's step link, and then the controller's
        deepbots loop: it receives what the round carried to it, then emits."""
        self._local_robot.step(ms)
        self._queued.extend(self._messages)
        for command in self._commands:
            self.controller.use_message_data(command)
        self._commands.clear()
        self._messages = [as_values(self.controller.create_message())]


def make_task_env(task: Task, world: str | Path | World | None = None,
                  scheme: str = "two-process", **kw):
    """The env of ``task`` in ``scheme``; ``kw`` goes to the scheme's class."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme={scheme!r}: expected one of {', '.join(SCHEMES)}")
    cls = TaskSupervisor if scheme == "two-process" else TaskRobotSupervisor
    return cls(task, world, **kw)

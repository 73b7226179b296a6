"""A task, written once: what the supervisor observes, rewards and ends, in either scheme.

A :class:`Task` never talks to the robot itself. Each step the scheme hands it the
robot's message (the numbers its controller's ``create_message`` produced: over zenoh in
the two-process scheme, by a direct call in the single-process one) and the task returns
the observation and a *state*: the facts of this step that reward, termination and info
are computed from. The state is passed to them explicitly, so nothing depends on the
order in which they are called; the previous step's state and the action that led here
come into :meth:`Task.observe`, so a task keeps no hidden memory between steps.

Privileged access (``env.getFromDef``, ``env.simulator``) is available in every method
that receives the env, as a deepbots supervisor has it.
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from typing import Any

import gymnasium as gym

# The step limit of a task env when nothing sets one: no episode runs forever.
DEFAULT_MAX_EPISODE_STEPS = 1000


class Task(abc.ABC):
    """Subclass, set the two spaces, write :meth:`observe` and :meth:`reward`.

    Attributes:
        controller: the robot controller class (``"module:Class"``) used when the world
            file names none for the robot. The single-process scheme builds it in-process.
        robot: the DEF name of the robot the task drives; None: the world's first robot.
        default_world: the world used when none is given (and ``ZENBOTS_WORLD`` is unset).
        max_episode_steps: the task's episode step limit, used when neither the env's
            ``max_episode_steps`` argument nor the world file's ``[supervisor]
            max_episode_steps`` sets one; None: :data:`DEFAULT_MAX_EPISODE_STEPS`.
    """

    controller: str | None = None
    robot: str | None = None
    default_world: str | None = None
    max_episode_steps: int | None = None
    observation_space: gym.Space
    action_space: gym.Space

    def setup(self, env) -> None:  # noqa: B027 - optional hook
        """Called once the env exists and its world is loaded (set world-dependent spaces
        here)."""

    def reset(self, env) -> None:  # noqa: B027 - optional hook
        """Randomise a new episode after the world's reset, with ``env.np_random`` and
        privileged access."""

    def command(self, action) -> Sequence[float]:
        """What the robot's controller receives for ``action`` (``use_message_data``)."""
        return action

    @abc.abstractmethod
    def observe(self, env, message: list[float], previous: Any | None,
                action: Any | None) -> tuple[Any, Any]:
        """``(observation, state)`` of this step from the robot's ``message``.

        ``previous`` is the last step's state and ``action`` the action just applied;
        both are None on the first observation of an episode.
        """

    @abc.abstractmethod
    def reward(self, state) -> float:
        """The reward of the step that led to ``state``."""

    def terminated(self, state) -> bool:
        """True when ``state`` is terminal (goal reached, crash)."""
        return False

    def info(self, state) -> dict:
        """Diagnostics of ``state`` (``success`` and ``collision`` are read by evaluation)."""
        return {}

"""``SupervisorEnv``: a gymnasium environment with a supervisor's privileged world access.

The supervisor process owns the PyBullet :class:`~worlds.Simulator`. Subclasses define
the spaces and write ``get_observations``, ``get_reward(action)`` and ``get_info``;
termination comes from ``is_terminated`` (or deepbots' ``is_done``) and truncation from
``is_truncated`` (by default ``max_episode_steps``).

``step(action)`` is a template: ``_act(action)`` delivers the action (by radio in
:class:`SupervisorEmitterReceiver`, by ``apply_action`` in :class:`RobotSupervisor`),
``_advance()`` moves the world one control step in lockstep with its controllers, then
the observation, reward, flags and info of the new state are returned.
"""

from __future__ import annotations

import abc
import logging
import math
import os
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np

from worlds import Simulator, World, load_world
from worlds.node import Node

log = logging.getLogger("zenbots.env")

WORLD_VARIABLE = "ZENBOTS_WORLD"  # set by ``zenbots run`` for the supervisor it starts


def resolve_world(world: str | Path | World | None, default: str | None = None) -> World:
    """The world to build: ``world``, else the one ``zenbots run`` started this process
    in (``ZENBOTS_WORLD``), else ``default``. The world file's folder joins the end of
    ``sys.path``, so the controllers and tasks it names beside it import (as Webots finds
    a world's controllers)."""
    if not isinstance(world, World):
        if world is None:
            world = os.environ.get(WORLD_VARIABLE) or default
        if world is None:
            raise ValueError("no world given: pass world= (a bundled world's name or a .toml "
                             "path), or start this supervisor with 'zenbots run WORLD'")
        world = load_world(world)
    if world.path is not None and str(world.path.parent) not in sys.path:
        sys.path.append(str(world.path.parent))
    return world


class SupervisorEnv(gym.Env, abc.ABC):
    """deepbots' ``SupervisorEnv`` as a real ``gymnasium.Env``."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, world: str | Path | World | None = None, *, timestep: int | None = None,
                 seed: int | None = None, render_mode: str | None = None, gui: bool = False,
                 max_episode_steps: int | None = None, check: bool = True):
        """``check``: each observation is checked against ``observation_space`` (shape,
        finiteness; values outside declared bounds are counted in
        ``observations_out_of_bounds`` and warned about once)."""
        self._closed = False
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode={render_mode!r}: expected None or 'rgb_array'")
        self.world = resolve_world(world)
        self.render_mode = render_mode
        self.simulator = Simulator(self.world, gui=gui, seed=seed)
        self.supervisor = self.simulator  # deepbots 0.1 code reads self.supervisor
        basic = self.simulator.getBasicTimeStep()
        self.timestep = int(timestep or basic)
        if self.timestep <= 0 or self.timestep % basic:
            raise ValueError(f"timestep={self.timestep}: expected a positive multiple of the "
                             f"world's basic time step {basic} ms")
        if max_episode_steps is not None and max_episode_steps <= 0:
            raise ValueError(f"max_episode_steps={max_episode_steps}: expected a positive int")
        self.max_episode_steps = max_episode_steps
        self.episode = 0  # 0 until the first reset; every reset starts a new episode id
        self._ahead: tuple[str, object] | None = None  # a step begun by act_ahead
        self.episode_steps = 0
        self.metadata = {**self.metadata, "render_fps": 1000.0 / self.timestep}
        self.check = check
        self.actions_clipped = self.observations_out_of_bounds = 0

    # --- what a task writes ----------------------------------------------------------
    @abc.abstractmethod
    def get_observations(self):
        """The observation of the current state (an element of ``observation_space``)."""

    @abc.abstractmethod
    def get_reward(self, action) -> float:
        """The reward for the step that ``action`` just made."""

    @abc.abstractmethod
    def get_info(self) -> dict:
        """Diagnostics of the current state."""

    def is_done(self) -> bool:
        """deepbots' termination test; override ``is_terminated`` in new code."""
        return False

    def is_terminated(self) -> bool:
        """True when the episode has reached a terminal state (goal, crash)."""
        return bool(self.is_done())

    def is_truncated(self) -> bool:
        """True when the episode is cut short, by default at ``max_episode_steps``."""
        return self.max_episode_steps is not None and \
            self.episode_steps >= self.max_episode_steps

    def randomize_episode(self) -> None:
        """Hook after the world reset and before the first observation: perturb the
        initial state here with ``self.np_random`` and privileged access."""

    # --- gymnasium API ---------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Reset the world (its randomisation seeded by ``seed``) and return the real
        first observation and an info dict."""
        for attr in ("observation_space", "action_space"):
            space = getattr(self, attr, None)
            if not isinstance(space, gym.Space):
                what = "is not set" if space is None else \
                    f"is {space!r} ({type(space).__module__}.{type(space).__name__})"
                raise TypeError(f"{type(self).__name__}.{attr} {what}: assign a "
                                "gymnasium.spaces object in __init__ (zenbots.deepbots' "
                                "classes take deepbots' ints)")
        self._check_open("reset")
        self._ahead = None
        super().reset(seed=seed)
        self.simulator.reset(seed, sense=False)
        self.randomize_episode()
        self.episode += 1
        self.episode_steps = 0
        self._begin_episode()
        obs = self._checked(self.get_observations())
        info = self._info()
        if self.simulator.randomization:  # the episode's drawn dynamics, per robot
            info = {**info, "randomization": self.simulator.randomization}
        return obs, info

    def step(self, action):
        ahead, self._ahead = self._ahead, None
        if ahead is None:
            self._check_stepping()
            self._act(self._check_action(action))
            self._advance()
        elif ahead[1] is not action:
            raise RuntimeError(f"{type(self).__name__}.step(): an action was sent ahead "
                               "(act_ahead) and step() got another")
        elif ahead[0] == "acted":
            self._advance()
        self.episode_steps += 1
        obs = self._checked(self.get_observations())
        reward = float(self.get_reward(action))
        terminated = bool(self.is_terminated())
        truncated = not terminated and bool(self.is_truncated())
        return obs, reward, terminated, truncated, self._info()

    def act_ahead(self, action) -> None:
        """Deliver ``action`` now; the next ``step(action)``, with this very object, does
        the rest. A vector env sends every sub-env's action first, so that their robot
        processes work at once (:mod:`zenbots.vector`)."""
        self._check_stepping()
        if self._ahead is not None:
            raise RuntimeError(f"{type(self).__name__}: an action was already sent ahead")
        self._act(self._check_action(action))
        self._ahead = ("acted", action)

    def advance_ahead(self) -> None:
        """After :meth:`act_ahead`: move the world its control step now."""
        if self._ahead is None or self._ahead[0] != "acted":
            raise RuntimeError(f"{type(self).__name__}.advance_ahead() without act_ahead()")
        ahead, self._ahead = self._ahead, None  # a failed advance leaves no step begun
        self._advance()
        self._ahead = ("advanced", ahead[1])

    def _check_stepping(self) -> None:
        self._check_open("step")
        if self.episode == 0:
            raise RuntimeError(f"{type(self).__name__}.step() before reset()")

    def render(self):
        """A top-view RGB frame when ``render_mode="rgb_array"``, else None."""
        if self.render_mode != "rgb_array":
            return None
        return self.simulator.render()

    def close(self) -> None:
        self._closed = True
        sim = getattr(self, "simulator", None)
        if sim is not None:
            sim.close()

    def _check_open(self, what: str) -> None:
        if getattr(self, "_closed", False):
            raise RuntimeError(f"{type(self).__name__}.{what}(): the env is closed; make a "
                               "new one")

    def _describe_observation(self) -> str:
        """What made the observation, for an error about it (a task env names its robot)."""
        return f"{type(self).__name__}.get_observations()"

    def _checked(self, obs):
        space = getattr(self, "observation_space", None)  # deepbots code may never set it
        if not (self.check and isinstance(space, gym.spaces.Box)):
            return obs
        b = self._bounds("observation", space)
        if (type(obs) is np.ndarray and obs.dtype == space.dtype and obs.shape == space.shape
                and b.finite and b.holds(obs)):
            return obs  # the common case: in finite bounds, so finite too
        try:
            x = np.asarray(obs, dtype=space.dtype)
        except (TypeError, ValueError) as e:
            raise ValueError(f"{self._describe_observation()} returned {type(obs).__name__} "
                             f"that is not a {space.dtype} array: {e}") from None
        if x.shape != space.shape:
            raise ValueError(f"{self._describe_observation()} gave an observation of shape "
                             f"{x.shape}; observation_space is {space.shape}")
        if not np.isfinite(x).all():
            raise ValueError(f"{self._describe_observation()} gave a non-finite "
                             f"observation: {x.tolist()!r:.200}")
        if not b.holds(x):
            self.observations_out_of_bounds += 1
            if self.observations_out_of_bounds == 1:
                log.warning("%s: observation outside observation_space's bounds (counted in "
                            "observations_out_of_bounds): %r", self._describe_observation(),
                            x.tolist())
        return obs

    def _bounds(self, role: str, space: gym.spaces.Box) -> _Bounds:
        """The bounds of ``space``, the env's ``role`` space ("action" or
        "observation"), made anew when the space or its bounds are replaced."""
        slot = f"_{role}_bounds"
        b = self.__dict__.get(slot)
        if b is None or not b.of(space):
            b = self.__dict__[slot] = _Bounds(space)
        return b

    # --- Webots supervisor calls --------------------------------------------------------
    def getFromDef(self, name: str) -> Node | None:
        return self.simulator.getFromDef(name)

    def getTime(self) -> float:
        return self.simulator.getTime()

    def getBasicTimeStep(self) -> int:
        return self.simulator.getBasicTimeStep()

    # --- the step template ----------------------------------------------------------------
    def _begin_episode(self) -> None:
        """Bring the controllers into the new episode; the sensors read the reset state
        exactly once, after the controllers' pending commands (enables) are applied."""
        self.simulator.sense()

    def _act(self, action) -> None:
        raise NotImplementedError(f"{type(self).__name__}: a plain SupervisorEnv has no "
                                  "robot link; subclass SupervisorEmitterReceiver or "
                                  "RobotSupervisor, or override _act")

    def _advance(self) -> None:
        for _ in range(self.timestep // self.simulator.getBasicTimeStep()):
            self.simulator.step()

    def _check_action(self, action):
        space = getattr(self, "action_space", None)
        if isinstance(space, gym.spaces.Box):
            b = self._bounds("action", space)
            if (type(action) is np.ndarray and action.shape == space.shape and b.finite
                    and b.holds(action)):
                return action  # the common case: in finite bounds, so finite too
            a = np.asarray(action, dtype=np.float64)
            if a.shape != space.shape:
                raise ValueError(f"{type(self).__name__}.step: action of shape {a.shape}, "
                                 f"expected {space.shape}")
            if not math.isfinite(a.sum()):  # a NaN or an inf anywhere makes the sum one
                raise ValueError(f"{type(self).__name__}.step: action {a.tolist()} is not finite")
            if not b.holds(a):  # clipped, and counted
                self.actions_clipped += 1
                return np.clip(a, space.low, space.high).astype(space.dtype)
        return action

    @property
    def difficulty(self) -> float | None:
        """A family world's difficulty (None for a world that generates no layouts)."""
        family = self.simulator.world.randomization.family
        return None if family is None else family.difficulty

    @difficulty.setter
    def difficulty(self, value: float | str) -> None:
        """From the next reset on, layouts at this difficulty (a curriculum sets it)."""
        from supervisor_env.registration import with_difficulty

        self.simulator.world = self.world = with_difficulty(self.simulator.world, value)

    def _info(self) -> dict:
        """The task's info; ``is_success`` (Stable-Baselines3's key) mirrors ``success``."""
        info = self.get_info()
        if info is None:
            return {}
        if not isinstance(info, dict):
            raise TypeError(f"{type(self).__name__}.get_info() returned "
                            f"{type(info).__name__}; expected a dict")
        if "success" in info and "is_success" not in info:
            info = {**info, "is_success": bool(info["success"])}
        return info


DeepbotsSupervisorEnv = SupervisorEnv


class _Bounds:
    """A Box's bounds, made once per space: the per-step check of a small action or
    observation is a comparison of Python floats, not a NumPy reduction per test."""

    __slots__ = ("space", "source", "low", "high", "small", "finite")

    def __init__(self, space: gym.spaces.Box):
        self.space, self.source = space, (space.low, space.high)
        low = np.broadcast_to(space.low, space.shape).ravel()
        high = np.broadcast_to(space.high, space.shape).ravel()
        self.finite = bool(np.isfinite(low).all() and np.isfinite(high).all())
        self.small = low.size <= 64
        self.low, self.high = (low.tolist(), high.tolist()) if self.small else (low, high)

    def of(self, space: gym.spaces.Box) -> bool:
        """Whether these are ``space``'s bounds as they are now."""
        return (self.space is space and self.source[0] is space.low
                and self.source[1] is space.high)

    def holds(self, x: np.ndarray) -> bool:
        """Every element within the bounds (False where one is NaN)."""
        if self.small:
            return all(lo <= v <= hi for v, lo, hi in zip(x.ravel().tolist(), self.low,
                                                          self.high, strict=True))
        x = x.ravel()
        return bool((x >= self.low).all() and (x <= self.high).all())

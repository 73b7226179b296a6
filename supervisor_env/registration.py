"""The bundled tasks as registered gymnasium environments, in the ``zenbots/`` namespace.

    import gymnasium, zenbots  # importing zenbots registers them
    env = gymnasium.make("zenbots/EpuckNavigation-v0", world="nav_all_random",
                         scheme="two-process", reward="progress_time", history=3)

Keyword arguments: ``world`` (a bundled world's name, a .toml path or a World; default: the
world ``zenbots run`` started this process in, else the task's), ``scheme``
(``"two-process"`` or ``"single-process"``), ``history`` (stack the last k observations
with gymnasium's ``FrameStackObservation``), ``effects`` (sim-to-real effects over the
world's: a dict in the world file's syntax, ``{"latency": {...}, "dynamics": {...}}``, or
a :class:`~worlds.effects.Effects`), ``difficulty`` (of a generated family's layouts:
``world="family:clutter", difficulty="hard"``), ``prior`` (the policy's action is a residual
on a hand-written controller's, :mod:`supervisor_env.residual`), ``shield`` (a rule on the
robot's own readings that may overrule the action, :mod:`supervisor_env.shield`), the
scheme env's own options (:data:`ENV_KEYS`), and the rest to the task.
``max_episode_steps`` is gymnasium's ``TimeLimit``: the id's default (:data:`TASKS`), or
``gymnasium.make``'s argument, longer or shorter; a world file's ``[supervisor]
max_episode_steps`` caps it (:func:`make_registered`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import gymnasium as gym
from gymnasium.wrappers import FlattenObservation, FrameStackObservation

from supervisor_env.task import Task
from worlds.spec import World

# Options of the scheme envs (SupervisorEnv, SupervisorEmitterReceiver, RobotSupervisor;
# gymnasium.make takes max_episode_steps itself, for its TimeLimit);
# every other keyword argument is the task's.
ENV_KEYS = frozenset({"max_episode_steps", "timestep", "seed", "render_mode", "gui", "check",
                      "transport", "controllers", "external", "join_timeout", "emitter_name",
                      "receiver_name", "stepping"})
# make's own options, which wrap or alter the env rather than reach the task
MAKE_KEYS = frozenset({"history", "effects", "difficulty", "prior", "shield"})

# id -> (task class, max_episode_steps)
TASKS = {
    "zenbots/EpuckNavigation-v0": ("supervisor_env.tasks.navigation:NavigationTask", 600),
    "zenbots/CartPole-v0": ("supervisor_env.tasks.cartpole:CartPoleTask", 200),
    "zenbots/LidarNavigation-v0": ("supervisor_env.tasks.lidar_navigation:LidarNavigationTask",
                                   600),
    "zenbots/ArmReach-v0": ("supervisor_env.tasks.arm_reach:ArmReachTask", 150),
    "zenbots/SlamNavigation-v0": ("supervisor_env.tasks.slam_navigation:SlamNavigationTask",
                                  600),
    # 1,000 steps (32 s, 4 m at the e-puck's top speed): a maze's way is long
    "zenbots/EpuckMapping-v0": ("supervisor_env.tasks.mapping_navigation:"
                                "MappingNavigationTask", 1000),
}


def make(task: str | type[Task], world: str | Path | World | None = None,
         scheme: str = "two-process", history: int = 1, effects=None,
         difficulty: float | str | None = None, prior: str | None = None,
         shield: str | None = None, **kw) -> gym.Env:
    """The env of ``task`` (a Task class or ``"module:Class"``) in ``scheme``."""
    from robot_controller.launch import import_ref
    from supervisor_env.env import WORLD_VARIABLE, resolve_world
    from supervisor_env.task_env import make_task_env  # the simulator: only when built

    given = world if world is not None else os.environ.get(WORLD_VARIABLE)
    w = resolve_world(given) if given is not None else None  # its folder joins sys.path,
    cls = import_ref(task, "task class") if isinstance(task, str) else task  # for the task
    world = w or resolve_world(None, cls.default_world)
    if effects is not None:
        world = with_effects(world, effects)
    if difficulty is not None:
        world = with_difficulty(world, difficulty)
    if not (isinstance(history, int) and not isinstance(history, bool) and history >= 1):
        raise ValueError(f"history={history!r}: expected a number of frames >= 1")
    env_kw = {k: kw.pop(k) for k in list(kw) if k in ENV_KEYS}
    if env_kw.get("max_episode_steps") is _GYMNASIUM_LIMIT:
        env_kw["max_episode_steps"] = world.max_episode_steps or math.inf
    task = cls(**kw)
    # a prior or a shield the task cannot feed is refused before a simulator or a robot
    # process is started
    if prior is not None:
        from supervisor_env.residual import ResidualAction, check_prior

        base = check_prior(prior, task)
    if shield is not None:
        from supervisor_env.shield import ShieldAction, check_shield

        rule = check_shield(shield, task)
    env = make_task_env(task, world, scheme, **env_kw)
    if shield is not None:  # innermost: it has the last word on the action
        env = ShieldAction(env, rule)
    if prior is not None:
        env = ResidualAction(env, base)
    if history > 1:
        env = FlattenObservation(FrameStackObservation(env, history, padding_type="reset"))
    return env


# make_registered's step limit: gymnasium's TimeLimit's, and the world file's if it has one
_GYMNASIUM_LIMIT = object()


def make_registered(task: str, **kw) -> gym.Env:
    """``gymnasium.make``'s entry point for the ids of :data:`TASKS`: :func:`make`, whose env
    keeps no step limit of its own but the world file's, since gymnasium wraps it in its
    ``TimeLimit`` (the id's default, or ``make``'s ``max_episode_steps``, which never
    reaches the entry point): a limit longer than the task's default is not cut at it."""
    if "max_episode_steps" in kw:
        raise TypeError("make_registered: max_episode_steps is gymnasium.make's own "
                        "argument; pass it there")
    return make(task, **kw, max_episode_steps=_GYMNASIUM_LIMIT)


def with_effects(world: World, effects) -> World:
    """``world`` with ``effects`` (an Effects, or a dict in the world file's syntax whose
    sections replace the world's)."""
    import dataclasses

    from worlds.effects import Effects, effects_from

    if not isinstance(effects, Effects):
        if not isinstance(effects, dict):
            raise TypeError(f"effects={effects!r}: expected a dict of the world file's "
                            "[effects] sections (and 'dynamics'), or an Effects")
        effects = effects_from(effects, f"effects over world {world.name!r}",
                               world.simulation.basic_time_step_ms, world.effects)
    from worlds.loader import wheelless

    world = dataclasses.replace(world, effects=effects)
    bare = [r.def_name for _, r in wheelless(world)]
    if bare:
        raise ValueError(f"effects over world {world.name!r}: the wheel radius and axle "
                         f"errors and the encoder bias need robots with wheels; "
                         f"{', '.join(bare)} have none")
    return world


def with_difficulty(world: World, difficulty: float | str) -> World:
    """A family world (``world="family:NAME"`` or ``[randomize.family]``) at another
    difficulty (0-1, or easy / medium / hard)."""
    import dataclasses

    from worlds.families import difficulty_value

    rz = world.randomization
    if rz.family is None:
        raise ValueError(f"difficulty={difficulty!r}: world {world.name!r} generates no "
                         "layouts; use world='family:NAME' (clutter, corridor, wall_gap, "
                         "utrap, maze, mixed) or a world with [randomize.family]")
    family = dataclasses.replace(rz.family, difficulty=difficulty_value(difficulty))
    return dataclasses.replace(world, randomization=dataclasses.replace(rz, family=family))


def register_envs() -> None:
    """Register the bundled tasks (once; importing :mod:`zenbots` calls this)."""
    for env_id, (task, steps) in TASKS.items():
        if env_id not in gym.registry:
            gym.register(env_id, entry_point="supervisor_env.registration:make_registered",
                         max_episode_steps=steps, kwargs={"task": task})

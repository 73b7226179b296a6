import dataclasses
import math

import pytest

from worlds import Simulator, load_world
from worlds.epuck import IR_SENSORS

IR_NAMES = [name for name, *_ in IR_SENSORS]


def bare_world(**robot):
    """An empty 1 m arena with one e-puck at the origin facing +x, and no target."""
    w = load_world("nav_fixed_empty")
    spec = dataclasses.replace(w.robots[0], position=(0.0, 0.0), yaw=0.0)
    spec = dataclasses.replace(spec, **robot)
    return dataclasses.replace(w, robots=(spec,), target=None)


def drive(sim, left, right, steps=1):
    r = next(iter(sim.robots.values()))
    r.set_motor("left wheel motor", math.inf, left)
    r.set_motor("right wheel motor", math.inf, right)
    for _ in range(steps):
        sim.step()


@pytest.fixture
def empty_sim():
    with Simulator(bare_world()) as sim:
        robot = sim.robots["EPUCK"]
        robot.enabled.update(IR_NAMES + ["gps", "compass", "touch", "left wheel sensor",
                                         "right wheel sensor"])
        sim.reset(seed=0)
        yield sim


def nav_single(world="nav_random_empty", **kw):
    """The e-puck navigation task in the single-process scheme (600 steps by default)."""
    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask

    return make(NavigationTask, world, "single-process", **{"max_episode_steps": 600, **kw})


def nav_two(world="nav_random_empty", **kw):
    """The e-puck navigation task in the two-process scheme (600 steps by default)."""
    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask

    return make(NavigationTask, world, "two-process", **{"max_episode_steps": 600, **kw})


def cartpole(scheme="single-process", **kw):
    """The CartPole task (200 steps by default)."""
    from supervisor_env.registration import make
    from supervisor_env.tasks import CartPoleTask

    return make(CartPoleTask, "cartpole", scheme, **{"max_episode_steps": 200, **kw})


def recipe_changes(name: str, base: str) -> set[str]:
    """The settings (task options, ``agent.X`` fields and the budget) in which recipe
    ``name`` differs from recipe ``base``: an ablation's test that it changes what it says."""
    from agents.presets import preset
    from zenbots.recipes import RECIPES

    def settings(n: str) -> dict:
        r = RECIPES[n]
        cfg = preset(r["preset"]).replace(**r.get("overrides", {}))
        return {**r["env"], **{f"agent.{k}": v for k, v in vars(cfg).items()},
                **{f"train.{k}": v for k, v in r.get("train", {}).items()}}

    a, b = settings(name), settings(base)
    return {k for k in a.keys() | b.keys() if a.get(k) != b.get(k)}

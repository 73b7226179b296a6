"""examples/husky, a robot from pybullet_data built from docs/own-robot.md: its world
loads, its task passes gymnasium's checker in both schemes, and the schemes agree."""

import sys
from pathlib import Path

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from supervisor_env import make
from worlds import load_world

WORLD = Path(__file__).resolve().parents[1] / "examples" / "husky" / "world.toml"


@pytest.fixture(autouse=True)
def _own_modules():
    """The example's task.py and controller.py are imported by these names; take them
    out again, so that another test's task.py is not hidden."""
    yield
    for name in ("task", "controller"):
        sys.modules.pop(name, None)
    while str(WORLD.parent) in sys.path:
        sys.path.remove(str(WORLD.parent))


def rollout(scheme: str, steps: int = 40) -> list:
    env = make("task:HuskyGoal", WORLD, scheme=scheme)
    try:
        check_env(env, skip_render_check=True)
        obs, _ = env.reset(seed=5)
        out, rng = [obs], np.random.default_rng(0)
        for _ in range(steps):
            obs, r, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2).astype(
                np.float32))
            out.append((obs, r))
            if terminated or truncated:
                break
        return out
    finally:
        env.close()


def test_the_husky_world_declares_its_devices_and_limits():
    w = load_world(WORLD)
    (husky,) = w.robots
    assert w.max_episode_steps == 400
    names = [d.name for d in husky.devices]
    assert len([n for n in names if n.endswith("wheel")]) == 4 and "compass" in names


def test_the_husky_task_runs_the_same_in_both_schemes():
    one, two = rollout("single-process"), rollout("two-process")
    assert len(one) == len(two) > 1
    for a, b in zip(one[1:], two[1:], strict=True):
        assert np.array_equal(a[0], b[0]) and a[1] == b[1]

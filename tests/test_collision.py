import dataclasses
import math

import numpy as np
import pytest

from conftest import bare_world, drive
from worlds import Simulator
from worlds.epuck import EPUCK
from worlds.spec import Obstacle

BOX = Obstacle("BOX", "box", (0.1, 0.1, 0.1), (0.0, 0.0))
FACE = 0.05  # the box's faces are at ±0.05


def sim_with_box():
    w = dataclasses.replace(bare_world(position=(-0.3, -0.3)), obstacles=(BOX,))
    return Simulator(w)


def place(sim, x, y, yaw):
    sim.reset(seed=0)
    sim.robots["EPUCK"].reset_pose(x, y, yaw)
    sim.step()
    return sim.robots["EPUCK"]


@pytest.mark.parametrize("depth", [0.001, 0.003, 0.01])
def test_penetrating_poses_are_collisions(depth):
    with sim_with_box() as sim:
        r = place(sim, -(FACE + EPUCK.body_radius - depth), 0.0, 0.0)
        assert sim.in_collision(r) and r.collided


def test_near_contacts_are_not_collisions():
    """PyBullet reports points up to ~0.8 mm apart; none of 400 such poses may flag."""
    rng = np.random.default_rng(0)
    with sim_with_box() as sim:
        flagged = 0
        for _ in range(400):
            side = rng.integers(4)
            gap = rng.uniform(0.0002, 0.003)
            along = rng.uniform(-0.04, 0.04)
            d = FACE + EPUCK.body_radius + gap
            x, y = [(-d, along), (d, along), (along, -d), (along, d)][side]
            r = place(sim, x, y, rng.uniform(-math.pi, math.pi))
            flagged += sim.in_collision(r)
        assert flagged == 0


def test_driving_into_a_wall_collides_and_sets_touch():
    w = bare_world(position=(0.4, 0.0))
    with Simulator(w) as sim:
        r = sim.robots["EPUCK"]
        r.enabled.add("touch")
        sim.reset(seed=0)
        assert r.readings["touch"] == 0.0
        touched = []
        for _ in range(40):
            drive(sim, 6.0, 6.0)
            touched.append(r.readings["touch"])
        assert touched[0] == 0.0 and touched[-1] == 1.0
        assert r.pose2d()[0] < 0.5 - EPUCK.body_radius + 0.002  # the wall holds


def test_ground_contact_is_not_a_collision(empty_sim):
    drive(empty_sim, 3.0, 2.0, steps=50)
    assert not empty_sim.in_collision(empty_sim.robots["EPUCK"])


def test_clearance_is_the_true_gap_to_the_nearest_obstacle_or_wall():
    """The body clearance (privileged, for the reward) of poses at known gaps from the box
    and a wall, 'within' when nothing is that near, negative when penetrating."""
    rng = np.random.default_rng(1)
    with sim_with_box() as sim:
        for _ in range(20):
            gap = rng.uniform(0.001, 0.02)
            r = place(sim, -(FACE + EPUCK.body_radius + gap), rng.uniform(-0.03, 0.03),
                      rng.uniform(-math.pi, math.pi))
            assert sim.clearance(r, 0.03) == pytest.approx(gap, abs=2e-4)
        r = place(sim, 0.5 - EPUCK.body_radius - 0.007, 0.3, 1.0)  # beside the east wall
        assert sim.clearance(r, 0.03) == pytest.approx(0.007, abs=2e-4)
        r = place(sim, -0.25, 0.25, 0.0)  # 0.25 m from the box, 0.21 m from the walls
        assert sim.clearance(r, 0.03) == 0.03
        r = place(sim, -(FACE + EPUCK.body_radius - 0.003), 0.0, 0.0)
        assert sim.clearance(r, 0.03) < 0

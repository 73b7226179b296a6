import math
from pathlib import Path

import numpy as np
import pytest

from worlds import LayoutError, load_world, sample_layout
from worlds.epuck import EPUCK
from worlds.layout import Layout, footprint_distance, reachable
from worlds.spec import Obstacle

GENERATED = Path(__file__).parent / "data" / "generated_obstacles.toml"
RANDOM_WORLDS = ["nav_random_empty", "nav_random_obstacles", "nav_all_random", str(GENERATED)]


def test_footprint_distance_box_and_cylinder():
    box = Obstacle("B", "box", (0.2, 0.1, 0.1), (0.0, 0.0))
    d = footprint_distance([(0.3, 0.0), (0.0, 0.15), (0.2, 0.1), (0.0, 0.0)], box)
    assert np.allclose(d, [0.2, 0.1, math.hypot(0.1, 0.05), 0.0])
    turned = Obstacle("B", "box", (0.2, 0.1, 0.1), (0.0, 0.0), math.pi / 2)
    assert np.allclose(footprint_distance([(0.0, 0.3)], turned), [0.2])
    cyl = Obstacle("C", "cylinder", (0.1, 0.1, 0.1), (1.0, 1.0))
    assert np.allclose(footprint_distance([(1.0, 1.25)], cyl), [0.2])


@pytest.mark.parametrize("name", RANDOM_WORLDS)
def test_random_layouts_are_always_feasible(name):
    world = load_world(name)
    rz = world.randomization
    rng = np.random.default_rng(1234)
    r = EPUCK.body_radius
    seen_positions = set()
    for _ in range(150):
        lay = sample_layout(world, rng)
        (x, y, yaw), target = lay.robots[0], lay.target
        seen_positions.add((x, target[0], *(o.position for o in lay.obstacles)))
        if rz.robot:
            assert rz.robot.x.lo <= x <= rz.robot.x.hi and rz.robot.y.lo <= y <= rz.robot.y.hi
            assert -math.pi <= yaw <= math.pi
        assert math.dist((x, y), target) >= rz.min_robot_target_distance
        clearance = rz.obstacles.clearance if rz.obstacles else 0.0
        for i, ob in enumerate(lay.obstacles):
            assert footprint_distance([(x, y)], ob)[0] >= r + clearance - 1e-12
            assert footprint_distance([target], ob)[0] >= r + clearance - 1e-12
            for q in lay.obstacles[i + 1:]:
                assert math.dist(ob.position, q.position) >= ob.radius + q.radius + clearance
        assert reachable(world, lay, (x, y), target)
    assert len(seen_positions) > 100  # it really randomises


def test_generated_obstacles_follow_count_and_size_ranges():
    world = load_world(GENERATED)
    rng = np.random.default_rng(7)
    counts = set()
    for _ in range(100):
        lay = sample_layout(world, rng)
        counts.add(len(lay.obstacles))
        for ob in lay.obstacles:
            assert ob.shape in ("box", "cylinder") and ob.height == 0.08
            assert all(0.05 <= s <= 0.15 for s in ob.size[:2])
    assert counts <= {3, 4, 5, 6} and len(counts) >= 3


def test_same_seed_same_layout_and_fixed_world_is_declared():
    world = load_world("nav_all_random")
    a = sample_layout(world, np.random.default_rng(42))
    b = sample_layout(world, np.random.default_rng(42))
    c = sample_layout(world, np.random.default_rng(43))
    assert a == b and a != c
    fixed = load_world("nav_fixed_obstacles")
    assert sample_layout(fixed, np.random.default_rng(0)) == Layout.declared(fixed)


def test_random_obstacles_keep_shapes_robot_and_target():
    world = load_world("nav_random_obstacles")
    lay = sample_layout(world, np.random.default_rng(3))
    assert lay.robots == Layout.declared(world).robots and lay.target == world.target.position
    assert [(o.def_name, o.shape, o.size) for o in lay.obstacles] == \
        [(o.def_name, o.shape, o.size) for o in world.obstacles]
    assert [o.position for o in lay.obstacles] != [o.position for o in world.obstacles]


def test_infeasible_randomisation_raises_a_clear_error(tmp_path):
    text = GENERATED.read_text().replace("count = [3, 6]", "count = [40, 40]")
    text = text.replace("[randomize]", "[randomize]\nmax_tries = 20")
    p = tmp_path / "crowded.toml"
    p.write_text(text)
    world = load_world(p)
    with pytest.raises(LayoutError, match="no feasible layout in 20 tries"):
        sample_layout(world, np.random.default_rng(0))


def test_reachability_sees_a_closed_wall():
    world = load_world("nav_fixed_empty")
    wall = tuple(Obstacle(f"W{i}", "box", (0.1, 0.05, 0.1), (-0.45 + 0.1 * i, 0.0))
                 for i in range(10))
    lay = Layout(((-0.3, -0.3, 0.0),), (0.3, 0.3), wall)
    assert not reachable(world, lay, (-0.3, -0.3), (0.3, 0.3))
    gap = wall[:4] + wall[6:]  # a 0.2 m gap: wide enough for the 7.4 cm robot
    assert reachable(world, Layout(lay.robots, lay.target, gap), (-0.3, -0.3), (0.3, 0.3))

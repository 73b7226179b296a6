"""slam.mapper.RouteMapper: dead reckoning, a map from range readings, and the route
through it, replanned only when a new wall could be on the way."""

import math

import numpy as np
import pytest

from slam.geodesic import NO_WAY_M, blocked
from slam.mapper import RouteMapper
from worlds.kinematics import odometry


def mapper(**kw) -> RouteMapper:
    return RouteMapper(0.02, 0.052, size=2.0, resolution=0.025, radius=0.037, **kw)


def wall_readings(m: RouteMapper, x_wall: float, y_lo: float, y_hi: float):
    """Readings of a wall at ``x = x_wall`` from ``y_lo`` to ``y_hi``, as beams from the
    mapper's pose (the wall's points, each one beam)."""
    x, y, th = m.pose
    pts = [(x_wall, v) for v in np.arange(y_lo, y_hi, 0.01)]
    ranges = [math.hypot(px - x, py - y) for px, py in pts]
    angles = [math.atan2(py - y, px - x) - th for px, py in pts]
    return np.array(ranges), np.array(angles), max(ranges) + 0.1


def test_an_empty_map_routes_straight_to_the_goal():
    m = mapper()
    d, (wx, wy) = m.route((0.6, 0.0))
    assert d == pytest.approx(0.6, abs=0.03)
    assert wx == pytest.approx(0.1, abs=0.03) and abs(wy) < 0.02  # 10 cm along, straight


def test_a_wall_seen_in_the_way_sends_the_route_round_it():
    m = mapper()
    straight = m.route((0.6, 0.0))[0]
    m.sense(*wall_readings(m, 0.3, -0.3, 0.2))  # a wall across, open above y = 0.2
    d, (wx, wy) = m.route((0.6, 0.0))
    assert straight < 0.62
    assert d >= 2 * math.hypot(0.3, 0.2)  # no shorter than round the wall's open end
    assert wy > 0.03  # the waypoint turns towards the open end
    assert m.replans == 2


def test_a_wall_off_the_route_does_not_replan():
    m = mapper()
    m.route((0.6, 0.0))
    m.sense(*wall_readings(m, -0.5, -0.3, 0.3))  # behind the robot
    d, _ = m.route((0.6, 0.0))
    assert m.replans == 1 and d == pytest.approx(0.6, abs=0.03)
    m.sense(*wall_readings(m, 0.3, -0.3, 0.3))  # in the way: replanned
    assert m.route((0.6, 0.0))[0] > 0.8 and m.replans == 2


def box_readings(m: RouteMapper, centre: tuple[float, float], half: float):
    """Readings of a square box's four walls round ``centre``, as beams from the pose."""
    x, y, th = m.pose
    side = np.arange(-half, half + 1e-9, 0.01)
    pts = [(centre[0] + a, centre[1] + b) for v in side
           for a, b in ((v, -half), (v, half), (-half, v), (half, v))]
    ranges = [math.hypot(px - x, py - y) for px, py in pts]
    angles = [math.atan2(py - y, px - x) - th for px, py in pts]
    return np.array(ranges), np.array(angles), max(ranges) + 0.1


def test_a_walled_in_goal_has_no_way_and_the_pose_is_the_waypoint():
    m = mapper()
    m.sense(*box_readings(m, (0.6, 0.0), 0.15))  # a closed box round the goal
    d, way = m.route((0.6, 0.0))
    assert d == NO_WAY_M and way == (0.0, 0.0)


def test_dead_reckoning_is_the_kinematics_odometry_and_reset_forgets_everything():
    m = mapper()
    pose = (0.0, 0.0, 0.0)
    for dl, dr in [(1.0, 1.0), (0.5, 1.5), (2.0, 2.0)]:
        pose = odometry(pose, dl, dr, 0.02, 0.052)
        assert m.move(dl, dr) == pytest.approx(pose)
    m.sense(*wall_readings(m, 0.3, -0.3, 0.3))
    m.reset()
    assert m.pose == (0.0, 0.0, 0.0) and not (m.grid.log_odds != 0).any() and m.replans == 0


def test_a_goal_beyond_the_map_grows_it_and_what_was_mapped_stays_put():
    """The 2 m map grows to hold a goal 5 m off (a route, not "no way"); its cells keep
    their places in the start frame, and the wall seen before still bends the route."""
    m = mapper()
    m.sense(*wall_readings(m, 0.3, -0.3, 0.3))
    before = m.grid.log_odds[m.grid.log_odds != 0].copy()
    wall_cell = m.grid.cells(np.array([[0.3, 0.0]]))
    assert m.grid.log_odds[wall_cell[0][0], wall_cell[1][0]] > 0
    d, _ = m.route((5.0, 0.0))
    assert m.grid.shape[1] * m.grid.resolution >= 5.0 + 1.0 + 0.15
    assert m.grid.shape[0] == 80  # grown along x only
    np.testing.assert_array_equal(m.grid.log_odds[m.grid.log_odds != 0], before)
    row, col, inside = m.grid.cells(np.array([[0.3, 0.0]]))
    assert inside[0] and m.grid.log_odds[row[0], col[0]] > 0
    assert 5.0 + 0.05 < d < NO_WAY_M  # round the wall
    # the pose driven towards the map's edge grows it too, and its readings are mapped
    m = mapper()
    m.pose = (-0.95, 0.0, math.pi)
    m.sense(*wall_readings(m, -1.02, -0.1, 0.1))
    row, col, inside = m.grid.cells(np.array([[-1.02, 0.0]]))
    assert inside[0] and m.grid.log_odds[row[0], col[0]] > 0


@pytest.mark.parametrize("goal", [(20.0, 0.0), (math.nan, 0.0), (0.0, -math.inf)])
def test_a_goal_beyond_the_largest_map_or_not_a_point_has_no_way(goal):
    m = mapper()
    assert m.route(goal) == (NO_WAY_M, (0.0, 0.0))
    assert m.grid.shape == (80, 80)  # not grown


def test_bad_sizes_are_named():
    with pytest.raises(ValueError, match="resolution=0"):
        RouteMapper(0.02, 0.052, resolution=0.0)


def test_the_partial_wavefront_is_exact_below_its_bound():
    from slam.geodesic import wavefront, wavefront_to

    rng = np.random.default_rng(0)
    for _ in range(5):
        walls = rng.random((60, 60)) < 0.25
        d = np.full(walls.shape, np.inf)
        goal, robot = (30, 30), tuple(int(v) for v in rng.integers(0, 60, 2))
        walls[goal] = walls[robot] = False
        d[goal] = 0.0
        full = wavefront(d, 0.025, walls)
        part, exact_below = wavefront_to(d, 0.025, walls, robot)
        known = part < exact_below
        assert np.array_equal(part[known], full[known])
        assert np.all(part >= full)  # the rest: over-estimates, never under
        if np.isfinite(full[robot]):
            assert known[robot] or not np.isfinite(exact_below)


def test_a_heading_source_turns_the_pose_and_the_wheels_give_only_the_distance():
    m = mapper()
    m.move(2.0, 2.0, 0.0)  # 4 cm straight on
    assert m.pose == pytest.approx((0.04, 0.0, 0.0))
    m.move(1.0, -1.0, math.pi / 2)  # the wheels spin it one way, the IMU says a left turn
    assert m.pose == pytest.approx((0.04, 0.0, math.pi / 2))
    m.move(1.0, 1.0, 0.0)
    assert m.pose == pytest.approx((0.04, 0.02, math.pi / 2))


def test_the_partial_wavefront_with_cell_costs_is_exact_below_its_bound():
    from slam.geodesic import wavefront, wavefront_to

    rng = np.random.default_rng(1)
    for _ in range(5):
        walls = rng.random((60, 60)) < 0.2
        cost = 1.0 + 2.0 * rng.random(walls.shape)
        d = np.full(walls.shape, np.inf)
        goal, robot = (30, 30), tuple(int(v) for v in rng.integers(0, 60, 2))
        walls[goal] = walls[robot] = False
        d[goal] = 0.0
        full = wavefront(d, 0.025, walls, cell_cost=cost)
        part, exact_below = wavefront_to(d, 0.025, walls, robot, cost)
        known = part < exact_below
        assert np.array_equal(part[known], full[known]) and np.all(part >= full)
        if np.isfinite(full[robot]):
            assert known[robot] or not np.isfinite(exact_below)


def gap_wall(m: RouteMapper, x: float, gap: tuple[float, float]) -> None:
    """A wall across ``x = x`` from y = -0.5 to 0.5, open between ``gap``'s two y."""
    m.sense(*wall_readings(m, x, -0.5, gap[0]))
    m.sense(*wall_readings(m, x, gap[1], 0.5))


def test_a_margin_routes_through_the_middle_of_a_gap():
    """A 30 cm gap (y -0.02 to 0.28) in a wall across the way to a goal straight ahead:
    the plain route skims the gap's near edge, the margin's keeps off it."""
    crossing = {}
    for margin in (0.0, 0.05):
        m = mapper(margin=margin, waypoint_m=0.3)  # the waypoint: where the route meets x=0.3
        gap_wall(m, 0.3, (-0.02, 0.28))
        d, (wx, wy) = m.route((0.6, 0.0))
        assert wx == pytest.approx(0.3, abs=0.04) and d < NO_WAY_M
        crossing[margin] = wy
    edge = -0.02 + 0.037  # the near edge, grown by the robot's radius
    assert crossing[0.0] - edge < 0.03  # within about a cell of it
    assert crossing[0.05] >= crossing[0.0] + 0.025 - 1e-9  # a cell farther off it


@pytest.mark.parametrize("margin", [0.0, 0.05])
def test_the_lazy_route_is_the_full_plans_as_walls_appear(margin):
    """However the walls appear, the replanned-only-when-stale route's length is the one
    a full plan of the same map gives (the margin's costs rise near new walls too)."""
    from slam.geodesic import distance_at, margin_cost, wavefront

    rng = np.random.default_rng(2)
    for _ in range(3):
        m = mapper(margin=margin)
        goal = (0.6, 0.0)
        m.route(goal)
        for _ in range(12):
            x, y = rng.uniform(-0.4, 0.7), rng.uniform(-0.4, 0.4)
            m.sense(*wall_readings(m, x, y, y + rng.uniform(0.05, 0.3)))
            m.move(0.5, 0.5)
            d, _ = m.route(goal)
            row, col, _ = m.grid.cells(np.asarray(goal)[None])
            assert not m.thin  # these walls never close every way (the gap test's do)
            wall = blocked(m.grid, m.radius)
            cost = margin_cost(wall, 0.025, margin) if margin else None
            wall[int(row[0]), int(col[0])] = False
            src = np.full(wall.shape, np.inf)
            src[int(row[0]), int(col[0])] = 0.0
            full = distance_at(wavefront(src, 0.025, wall, cell_cost=cost), m.grid,
                               m.pose[:2])
            if np.isfinite(full) and d < NO_WAY_M:
                assert d == pytest.approx(full, rel=1e-9, abs=1e-9)


def test_a_negative_margin_is_named():
    with pytest.raises(ValueError, match="margin=-0.1"):
        RouteMapper(0.02, 0.052, margin=-0.1)


def test_a_wall_behind_the_robot_within_the_margin_replans_its_costs():
    """The new wall's cells are all farther from the goal than the robot (no way runs
    through them), but within 7.5 cm (three cells) of them the cells ahead of the robot
    cost more: replanned, the route's cost is the full plan's, higher than before."""
    from slam.geodesic import distance_at, margin_cost, wavefront

    m = mapper(margin=0.075)
    before = m.route((0.6, 0.0))[0]
    m.sense(*wall_readings(m, -0.06, -0.3, 0.3))
    d = m.route((0.6, 0.0))[0]
    row, col, _ = m.grid.cells(np.asarray([(0.6, 0.0)]))
    src = np.full(m.grid.shape, np.inf)
    src[int(row[0]), int(col[0])] = 0.0
    wall = blocked(m.grid, m.radius)
    cost = margin_cost(wall, 0.025, 0.075)
    full = distance_at(wavefront(src, 0.025, wall, cell_cost=cost), m.grid, (0.0, 0.0))
    assert d == pytest.approx(full) and d > before + 0.005 and m.replans == 2


def test_grown_is_the_union_of_the_cells_shifted_over_a_disc():
    """``slam.geodesic.grown`` against its definition: the OR of ``cells`` rolled by every
    offset within the disc (the map's edges wrap), on random grids of any size."""
    from slam.geodesic import grown

    def rolled(cells, k):
        out = cells.copy()
        for dr in range(-k, k + 1):
            for dc in range(-k, k + 1):
                if dr * dr + dc * dc <= k * k:
                    out |= np.roll(np.roll(cells, dr, 0), dc, 1)
        return out

    rng = np.random.default_rng(0)
    for _ in range(200):
        shape, k = tuple(rng.integers(1, 60, 2)), int(rng.integers(0, 6))
        cells = rng.random(shape) < rng.uniform(0.0, 0.1)
        assert np.array_equal(grown(cells, k), rolled(cells, k))


@pytest.mark.parametrize("gap, thin", [(0.30, False), (0.12, True), (0.04, None)])
def test_a_gap_the_radius_closes_is_routed_through_on_thin_walls_only(gap, thin):
    """A wall across the whole map with one gap: 30 cm is open with the occupied cells grown
    by the radius rounded up (2 cells); 12 cm, which the 7.4 cm robot passes, only with it
    rounded to the nearest cell (1); 4 cm with neither (None: no way)."""
    m = mapper()
    m.sense(*wall_readings(m, 0.3, -1.0, 0.0))
    m.sense(*wall_readings(m, 0.3, gap, 1.0))
    d, _ = m.route((0.6, 0.0))
    if thin is None:
        assert d == NO_WAY_M and not m.thin
    else:
        assert m.thin is thin and d < 0.75  # through the gap, 6 cm off the straight line
        # the length is a full plan's on the walls it took: grown by 2 cells, or by 1
        from slam.geodesic import distance_at, grown, wavefront

        row, col, _ = m.grid.cells(np.asarray([(0.6, 0.0)]))
        wall = grown(m.grid.log_odds > 0, 1 if thin else 2)
        wall[int(row[0]), int(col[0])] = False
        src = np.full(wall.shape, np.inf)
        src[int(row[0]), int(col[0])] = 0.0
        full = distance_at(wavefront(src, 0.025, wall), m.grid, (0.0, 0.0))
        assert d == pytest.approx(full, rel=1e-9)
    # the thin walls' way is cached as the full walls' is: no new wavefront a step
    replans = m.replans
    m.move(0.2, 0.2)
    m.route((0.6, 0.0))
    assert m.replans - replans <= 1


def test_route_mapper_bench_runs_a_world_whose_robot_sends_more(capsys):
    """bench/route_mapper.py with the mapping task's options for map_nav_mixed_sweep (its
    robot also sends the ToF reading and the free travel), and a bad --task-options."""
    import json
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))
    try:
        import route_mapper
    finally:
        sys.path.pop(0)
    assert route_mapper.main(["--world", "map_nav_mixed_sweep", "--task-options",
                              '{"tof_obs": true, "sweep_obs": true}', "--episodes", "1",
                              "--steps", "5"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["family"] for r in rows] == ["clutter", "wall_gap", "maze"]
    assert all(r["world"] == "map_nav_mixed_sweep" and r["steps"] == 5 for r in rows)
    with pytest.raises(SystemExit):
        route_mapper.main(["--task-options", "[1]"])

"""planners/: each planner on hand-made maps with known answers."""

import math

import numpy as np
import pytest

from planners import PLANNERS, Problem, planner

RES = 0.01


def room(walls=(), start=(-0.4, 0.0), goal=(0.4, 0.0), **kw) -> Problem:
    """A 1 x 1 m free square; ``walls`` are blocked rectangles (x0, y0, x1, y1)."""
    n = int(1.0 / RES)
    blocked = np.zeros((n, n), bool)
    blocked[[0, -1], :] = blocked[:, [0, -1]] = True
    for x0, y0, x1, y1 in walls:
        c0, c1 = int((x0 + 0.5) / RES), int((x1 + 0.5) / RES)
        r0, r1 = int((y0 + 0.5) / RES), int((y1 + 0.5) / RES)
        blocked[r0:r1, c0:c1] = True
    return Problem(blocked, RES, (-0.5, -0.5), start, goal, **kw)


WALL = [(-0.02, -0.49, 0.02, 0.3)]  # a wall across the middle, open at the top
DETOUR = 2 * math.hypot(0.4, 0.3)  # start -> the wall's end -> goal


def valid(p: Problem, path) -> bool:
    return path[0] == p.start and path[-1] == p.goal and all(
        p.segment_free(a, b) for a, b in zip(path[:-1], path[1:], strict=True))


def test_astar_equals_dijkstra_and_goes_round_the_wall():
    p = room(WALL)
    a, d = planner("astar")(p), planner("dijkstra")(p)
    assert valid(p, a.path) and valid(p, d.path)
    assert a.cost == pytest.approx(d.cost, abs=1e-9)  # both optimal on the grid (ties
    # between equal-cost cell paths may differ)
    assert DETOUR < a.length < DETOUR * 1.09  # 8-connected: at most ~8 % over the true one
    assert planner("astar")(room()).length == pytest.approx(0.8, abs=0.02)


def test_rrtstar_approaches_the_shortest_path_given_time():
    p = room(WALL, time_limit=3.0, seed=1)
    r = planner("rrtstar")(p)
    assert valid(p, r.path)
    assert r.length < DETOUR * 1.3  # how close depends on the CPU time it got: 3 s here
    for name in ("prm", "rrt"):
        q = planner(name)(room(WALL, time_limit=0.5, seed=1))
        assert q.path is not None and valid(room(WALL), q.path), name


def test_the_potential_field_stalls_in_a_u_trap_and_works_in_the_open():
    open_ = planner("potential_field")(room())
    assert open_.path is not None and open_.length == pytest.approx(0.8, abs=0.05)
    trap = [(0.05, -0.2, 0.1, 0.2), (-0.2, 0.15, 0.1, 0.2), (-0.2, -0.2, 0.1, -0.15)]
    stuck = planner("potential_field")(room(trap, start=(-0.05, 0.0)))
    assert stuck.path is None and "local minimum" in stuck.reason


def test_the_genetic_planner_finds_a_valid_path():
    p = room(WALL, seed=0)
    g = planner("genetic")(p)
    assert g.path is not None and valid(p, g.path)
    assert g.length < DETOUR * 1.5


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="expected one of dijkstra, astar"):
        planner("bogus")
    with pytest.raises(ValueError, match="the start .* is inside an obstacle"):
        room(WALL, start=(0.0, 0.0))
    walled = room([(-0.02, -0.49, 0.02, 0.49)])  # no way through
    assert planner("astar")(walled).path is None
    assert set(PLANNERS) == {"dijkstra", "astar", "prm", "rrt", "rrtstar", "potential_field",
                             "genetic"}


def test_the_follower_drives_a_planned_path_in_pybullet():
    from zenbots.plan import run

    r = run("nav_fixed_obstacles", "astar", episodes=3, seed=1)
    assert r["success_rate"] == 1.0 and r["collision_rate"] == 0.0
    assert 1.0 <= r["path_ratio"] < 1.3 and r["plan_ms"] > 0
    assert r["max_off_path_m"] < 0.03  # pure pursuit keeps within a few cm of the path
    sparse = run("nav_fixed_obstacles", "rrt", episodes=2, seed=1, time_limit=0.5)
    assert sparse["success_rate"] == 1.0  # a path of few vertices is followed forward


def test_zenbots_plan_json_list_and_gif(capsys, tmp_path):
    import json

    from zenbots.cli import main

    assert main(["plan", "--list"]) == 0
    assert capsys.readouterr().out.split() == [*PLANNERS, "slam"]
    for name in PLANNERS:
        assert main(["plan", "--world", "nav_all_random", "--planner", name, "--episodes",
                     "1", "--time-limit", "0.3", "--json"]) == 0
        r = json.loads(capsys.readouterr().out)
        assert {"planner", "episodes", "success_rate", "collision_rate", "timeout_rate",
                "path_ratio", "mean_steps_to_target", "plan_ms"} <= set(r), name
    gif = tmp_path / "astar.gif"
    assert main(["plan", "--world", "nav_fixed_obstacles", "--planner", "astar", "--episodes",
                 "1", "--json", "--gif", str(gif)]) == 0
    assert json.loads(capsys.readouterr().out)["gif"]["success"] and gif.stat().st_size > 1000
    assert main(["plan", "--world", "nav_all_random", "--planner", "nope"]) == 2
    assert "expected one of dijkstra" in capsys.readouterr().err


def test_descend_follows_the_wavefront_round_a_wall_and_entry_leaves_an_inflated_cell():
    from slam.geodesic import descend, distance_field, entry
    from slam.grid import OccupancyGrid

    g = OccupancyGrid((1.0, 1.0), 0.02)
    wall = g.cells(np.array([[0.0, y] for y in np.arange(-0.5, 0.3, 0.01)]))
    g.log_odds[wall[0], wall[1]] = 5.0  # a wall at x = 0 from the bottom to y = 0.3
    field = distance_field(g, (0.3, -0.3), radius=0.04)
    d, r, c = entry(field, g, (-0.3, -0.3), 0.04)
    assert d > 0.6 + 2 * 0.04  # round the wall's end, not through it
    wx, wy = descend(field, g, (r, c), 0.2)
    assert wy > -0.3 + 0.1  # the path's first 20 cm head up towards the gap
    inside = (-0.03, -0.3)  # within the wall's inflation: the field is inf there
    rr, cc, _ = g.cells(np.array([inside]))
    assert not np.isfinite(field[rr[0], cc[0]])
    way = entry(field, g, inside, 0.06)
    assert way is not None and np.isfinite(way[0])
    assert entry(field, g, inside, 0.0) is None


def test_zenbots_plan_slam_plans_on_the_robots_own_map(capsys):
    import json

    from zenbots.cli import main

    assert main(["plan", "--world", "slam_nav_detour_wall", "--planner", "slam", "--episodes",
                 "1", "--json"]) == 0
    r = json.loads(capsys.readouterr().out)
    assert r["success_rate"] == 1.0 and r["collision_rate"] == 0.0
    assert r["path_ratio"] > 1.2  # it went round the wall, through the gap
    assert r["plan_ms"] is None  # planned in the robot process
    assert main(["plan", "--world", "nav_all_random", "--planner", "slam", "--episodes",
                 "1"]) == 2
    assert "'nav_all_random' has no SLAM task" in capsys.readouterr().err

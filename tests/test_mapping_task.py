"""zenbots/EpuckMapping-v0: the way to the target from the e-puck's own map and odometry,
nothing privileged in the observation, progress paid along the true shortest path."""

import math

import gymnasium as gym
import numpy as np
import pytest

import zenbots  # noqa: F401  (registers the envs)
from worlds.families import family_world, generate, metrics
from worlds.layout import PathField
from worlds.loader import load_world
from zenbots.generalisation import failure_mode, on_case


def make(family: str = "wall_gap", difficulty: str = "medium", world: str = "map_nav_mixed",
         **kw):
    return gym.make("zenbots/EpuckMapping-v0", world=world,
                    scheme="single-process", difficulty=difficulty, ir_obs="linear",
                    reverse=False, reward="progress_time", **kw)


def straight_routes(env, seed: int, steps: int) -> list[float]:
    """The robot's route length each step of driving straight ahead from the reset."""
    env.reset(seed=seed)
    routes = []
    for _ in range(steps):
        _, _, term, _, info = env.step(np.array([1.0, 0.0], np.float32))
        routes.append(info["route"])
        if term:
            break
    return routes


def test_the_observation_is_the_robots_own_not_the_true_pose():
    env = make()
    try:
        obs, _ = env.reset(seed=5)
        u = env.unwrapped
        assert obs.shape == (10,) and env.action_space.shape == (2,)
        for _ in range(20):
            obs, *_ = env.step(np.array([1.0, 0.2], np.float32))
        message = u.robot_message()
        before = u.task.observe(u, message, u.state, np.zeros(2))[0]
        node = u.getFromDef("EPUCK")
        x, y, _ = node.getPosition()
        node.getField("translation").setSFVec3f([x + 0.1, y - 0.1, 0.0])  # a true pose moved
        after = u.task.observe(u, message, u.state, np.zeros(2))[0]
        assert np.array_equal(before, after)
    finally:
        env.close()


def test_dead_reckoning_follows_the_true_pose_in_the_start_frame():
    env = make("clutter", "easy")
    try:
        env.reset(seed=3)
        node = env.unwrapped.getFromDef("EPUCK")
        x0, y0, th0 = node.pose2d()
        for i in range(120):
            _, _, term, _, info = env.step(np.array([0.6, 0.4 * math.sin(i / 15)], np.float32))
            if term:
                break
        x, y, th = node.pose2d()
        c, s = math.cos(th0), math.sin(th0)
        true = (c * (x - x0) + s * (y - y0), -s * (x - x0) + c * (y - y0))
        ox, oy, oth = info["odometry_pose"]
        assert math.dist(true, (ox, oy)) < 0.02 and math.hypot(*true) > 0.1
        assert abs(math.remainder(oth - (th - th0), math.tau)) < 0.05
    finally:
        env.close()


def test_a_goal_beyond_the_robots_first_map_has_a_route_from_the_first_step():
    """A hard layout whose target lies more than 1 m off the start along the start frame's
    y axis, beyond the e-puck's first 2 m map: the map grows to hold it and the route is
    known from the step that brings the goal (before, "no way" all episode long)."""
    from slam.geodesic import NO_WAY_M

    env = make("maze", "hard")
    try:
        env.reset(seed=29)
        still = np.array([-1.0, 0.0], np.float32)
        env.step(still)  # the reset's message carried no goal; this command carries it
        info = env.step(still)[-1]
        goal = env.unwrapped.task.goal_now
        mapper = env.unwrapped.controller.mapper
        assert abs(goal[1]) > 1.0 and info["route"] < NO_WAY_M
        assert info["route"] == pytest.approx(math.hypot(*goal), abs=0.1)
        assert mapper.grid.shape == (100, 80)  # 0.5 m more along y
    finally:
        env.close()


def test_the_route_of_the_robots_map_grows_as_it_meets_the_wall():
    """Driving straight into a wall_gap layout's wall: the route shortens as the robot
    drives along the straight line, then lengthens once the IR has seen the wall."""
    env = make("wall_gap", "hard")
    try:
        routes = straight_routes(env, 9, 400)
        assert env.unwrapped.controller.mapper.replans >= 2
        low = int(np.argmin(routes))
        assert routes[low] < routes[0] - 0.1 and max(routes[low:]) > routes[low] + 0.04
    finally:
        env.close()


def test_the_stall_value_counts_the_steps_since_the_way_last_got_shorter():
    """``stall_obs=N``: one more observed value, 0 at the reset, rising by 1/N a step
    while the robot stands still (its way does not change) up to 1, and back to 0 when
    the way shortens by 1 cm, or grows 5 cm past its shortest as the map meets a wall."""
    env = make("wall_gap", "hard", stall_obs=50)
    try:
        assert env.observation_space.shape == (11,) and env.observation_space.high[-1] == 1
        obs, _ = env.reset(seed=9)
        assert obs[-1] == 0
        still = np.array([-1.0, 0.0], np.float32)  # no gas: reverse=False stands still
        values = [env.step(still)[0][-1] for _ in range(60)]
        assert np.allclose(values[:50], np.arange(1, 51) / 50) and values[-1] == 1.0
        states, grew = [env.unwrapped.state], 0
        for _ in range(400):
            obs, _, term, _, _ = env.step(np.array([1.0, 0.0], np.float32))
            s, prev = env.unwrapped.state, states[-1]
            if s.best_way != prev.best_way:  # a new shortest way, or a longer one
                assert s.stalled == 0 and obs[-1] == 0
                grew += s.best_way > prev.best_way
            else:
                assert s.stalled == prev.stalled + 1
                assert obs[-1] == np.float32(min(s.stalled / 50, 1.0))
            states.append(s)
            if term:
                break
        assert grew >= 1  # the wall lengthened the way, and the count began again
        assert sum(s.stalled == 0 for s in states[1:]) >= 10  # driving on shortens it
    finally:
        env.close()
    with pytest.raises(ValueError, match=r"stall_obs=-1: expected a number of steps >= 0"):
        make(stall_obs=-1)


def test_the_margin_world_routes_with_its_margin_and_costs_more_by_walls():
    """map_nav_mixed_margin's controller plans with a 5 cm margin: on the same episode as
    map_nav_mixed's, its route is never shorter (a cost of at least the length) and grows
    more once the wall is seen."""
    def routes(world):
        env = make("wall_gap", "hard", world=world)
        try:
            return straight_routes(env, 9, 150), env.unwrapped.controller.mapper.margin
        finally:
            env.close()

    plain, no_margin = routes("map_nav_mixed")
    kept, margin = routes("map_nav_mixed_margin")
    assert (no_margin, margin) == (0.0, 0.05) and len(plain) == len(kept)
    assert all(k >= p - 1e-9 for p, k in zip(plain, kept, strict=True))
    assert max(k - p for p, k in zip(plain, kept, strict=True)) > 0.01


def test_the_reward_pays_progress_along_the_true_shortest_path():
    world = family_world("wall_gap", 0.8)
    layout = generate("wall_gap", 0.8, np.random.default_rng(4), world)
    (x, y, _), target = layout.robots[0], layout.target
    path = PathField(world, layout, target, world.robots[0].footprint)
    straight = math.dist((x, y), target)
    expected = metrics(layout, world)["path_ratio"] * straight
    assert path.at((x, y)) == pytest.approx(expected, abs=0.02) and expected > straight + 0.05
    assert path.at(target) < 0.02


def test_a_case_room_gets_the_runs_robot_stack():
    run = load_world("map_nav_mixed")
    room = on_case(load_world("nav_detour_wall"), run)
    assert room.task == "zenbots/EpuckMapping-v0"
    assert room.robots[0].controller == run.robots[0].controller
    assert room.obstacles == load_world("nav_detour_wall").obstacles
    with pytest.raises(ValueError, match="robot 'EPUCK' .* is not the run's"):
        on_case(load_world("nav_detour_wall"), load_world("slam_nav_detour_wall"))


def test_failure_modes():
    still = [(0.1, 0.1)] * 400
    loop = [(0.05 * math.cos(t / 10), 0.05 * math.sin(t / 10)) for t in range(400)]
    wander = [(t / 400, 0.0) for t in range(400)]
    assert failure_mode("success", wander) is None
    assert failure_mode("collision", still) == "collision"
    assert [failure_mode("timeout", t) for t in (still, loop, wander)] == [
        "stuck", "circling", "timeout"]


def test_both_schemes_give_the_same_episode():
    """The mapping runs in the robot's process in the two-process scheme and in this one
    in the single-process scheme; the episode is the same."""
    runs = []
    for scheme in ("single-process", "two-process"):
        env = gym.make("zenbots/EpuckMapping-v0", world="map_nav_mixed", scheme=scheme,
                       difficulty="medium", ir_obs="linear", reverse=False)
        try:
            obs, _ = env.reset(seed=7)
            seen = [obs]
            for i in range(30):
                obs, r, term, _, info = env.step(np.array([0.5, 0.3 * math.sin(i / 5)],
                                                          np.float32))
                seen.append(obs)
                if term:
                    break
            runs.append((np.array(seen), info["odometry_pose"], info["route"]))
        finally:
            env.close()
    (a, pose_a, route_a), (b, pose_b, route_b) = runs
    assert np.array_equal(a, b) and pose_a == pose_b and route_a == route_b


def test_the_tof_reads_the_distance_ahead_in_millimetres():
    """map_nav_mixed_tof's e-puck2 time-of-flight sensor: one reading ahead in mm, within
    its 3 % noise (4 sigma here) of the true distance."""
    env = make("wall_gap", "hard", world="map_nav_mixed_tof")
    try:
        env.reset(seed=9)
        readings, truths = [], []
        for _ in range(10):
            env.step(np.array([1.0, 0.0], np.float32))
            readings.append(env.unwrapped.controller.tof.getValue() / 1000)
            robot = next(iter(env.unwrapped.simulator.robots.values()))
            truths.append(robot.ray_distances()["tof"])
        assert 0.1 < truths[0] < 1.0  # the wall is ahead, beyond the IR's 7 cm
        for got, true in zip(readings, truths, strict=True):
            assert abs(got - true) < 4 * 0.03 * true
        assert len(set(readings)) == len(readings)  # noisy, as the real sensor is
    finally:
        env.close()


def test_the_tof_maps_the_wall_ahead_long_before_the_ir_can():
    """On the same episode, after one step the ToF world's map holds the wall ahead
    (~0.4 m away) and its route bends round it; the IR-only margin world's map is
    empty."""
    def first_step(world):
        env = make("wall_gap", "hard", world=world)
        try:
            env.reset(seed=9)
            env.step(np.array([1.0, 0.0], np.float32))
            mapper = env.unwrapped.controller.mapper
            grid = mapper.grid
            _, cols = np.nonzero(grid.log_odds > 0)
            return [float(grid.origin[0] + (c + 0.5) * grid.resolution) for c in cols]
        finally:
            env.close()

    assert first_step("map_nav_mixed_margin") == []
    seen = first_step("map_nav_mixed_tof")
    assert seen and all(0.3 < x < 0.5 for x in seen)  # ahead, along the start frame's x


def test_the_tof_controller_names_the_missing_sensor():
    import dataclasses

    world = load_world("map_nav_mixed_margin")
    robot = dataclasses.replace(world.robots[0], controller=(
        "robot_controller.controllers.epuck_mapping:EpuckTofMappingController"))
    with pytest.raises(LookupError, match="no 'tof' distance sensor"):
        gym.make("zenbots/EpuckMapping-v0", world=dataclasses.replace(world, robots=(robot,)),
                 scheme="single-process")


def test_tof_obs_observes_the_reading_dead_ahead_as_a_proximity():
    """tof_obs=True: one more value, last, 1 - mm / TOF_OBS_MM clipped, from the reading
    EpuckTofSensingController sends; 0 while the wall ahead is beyond TOF_OBS_MM."""
    from supervisor_env.tasks.mapping_navigation import TOF_OBS_MM

    env = make("wall_gap", "hard", world="map_nav_mixed_tof_obs", stall_obs=300,
               tof_obs=True)
    try:
        obs, _ = env.reset(seed=9)
        assert obs.shape == (12,) and env.observation_space.contains(obs)
        seen = []
        for _ in range(60):
            obs, _, term, _, _ = env.step(np.array([1.0, 0.0], np.float32))
            mm = env.unwrapped.controller.tof.getValue()
            assert obs[-1] == pytest.approx(min(max(1 - mm / TOF_OBS_MM, 0.0), 1.0), abs=1e-6)
            seen.append(float(obs[-1]))
            if term:
                break
        assert seen[0] == 0.0 and max(seen) > 0.3  # the wall ~0.4 m ahead comes near
    finally:
        env.close()


def test_tof_obs_names_the_controller_that_sends_the_reading():
    env = make("wall_gap", "hard", world="map_nav_mixed_tof", tof_obs=True)
    try:
        with pytest.raises(ValueError, match=r"robot sent 14 values, expected 8 IR, 6 map "
                           r"values and the time-of-flight reading \(is its controller "
                           r"EpuckTofSensingController"):
            env.reset(seed=0)
    finally:
        env.close()
    with pytest.raises(ValueError, match=r"tof_obs='yes': expected true or false"):
        make(tof_obs="yes")


def test_sweep_obs_observes_the_free_travel_the_robot_reckons():
    """sweep_obs=True: one more value, last, 1 - m / SWEEP_OBS_M of the free travel the
    robot's hit memory gives at its own pose; it falls as the robot nears the wall."""
    from supervisor_env.tasks.mapping_navigation import SWEEP_OBS_M

    env = make("wall_gap", "hard", world="map_nav_mixed_sweep", tof_obs=True,
               sweep_obs=True)
    try:
        obs, _ = env.reset(seed=9)
        u = env.unwrapped
        assert obs.shape == (12,) and u.task.extras == {"tof": 10, "sweep": 11}
        seen = []
        for _ in range(80):
            obs, _, term, _, _ = env.step(np.array([1.0, 0.0], np.float32))
            free = u.controller.hits.travel(u.controller.mapper.pose)
            assert obs[-1] == pytest.approx(1 - free / SWEEP_OBS_M, abs=1e-6)
            seen.append(float(obs[-1]))
            if term:
                break
        assert seen[0] == 0.0 and max(seen) > 0.5
    finally:
        env.close()


def test_sweep_obs_needs_the_tof_and_the_controller_that_sends_it():
    with pytest.raises(ValueError, match=r"sweep_obs=True needs tof_obs=True"):
        make(sweep_obs=True)
    env = make("wall_gap", "hard", world="map_nav_mixed_tof_obs", tof_obs=True,
               sweep_obs=True)
    try:
        with pytest.raises(ValueError, match=r"robot sent 15 values, expected 8 IR, 6 map "
                           r"values and the time-of-flight reading and the free travel "
                           r"\(is its controller EpuckSweepSensingController"):
            env.reset(seed=0)
    finally:
        env.close()

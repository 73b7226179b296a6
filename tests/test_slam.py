"""slam/: each part on its own, then the filter, on a synthetic room (numpy ray casting;
no simulator)."""

import math

import numpy as np
import pytest

from slam import RBPF, OccupancyGrid, OdometryModel
from slam.measurement import blurred
from slam.scan_match import match
from worlds.kinematics import odometry

RES, MAX_RANGE = 0.02, 3.0
ANGLES = np.linspace(-math.pi, math.pi, 180, endpoint=False)
WHEEL, AXLE = 0.033, 0.16
# a 2 x 2 m room with a box and a pillar-like square: wall segments (x0, y0, x1, y1)
SEGMENTS = np.array([
    [-1, -1, 1, -1], [1, -1, 1, 1], [1, 1, -1, 1], [-1, 1, -1, -1],
    [0.2, 0.2, 0.5, 0.2], [0.5, 0.2, 0.5, 0.4], [0.5, 0.4, 0.2, 0.4], [0.2, 0.4, 0.2, 0.2],
    [-0.6, -0.5, -0.4, -0.5], [-0.4, -0.5, -0.4, -0.3], [-0.4, -0.3, -0.6, -0.3],
    [-0.6, -0.3, -0.6, -0.5]], float)


def scan(pose, noise=0.0, rng=None):
    """Ranges of the 180 beams from ``pose`` against SEGMENTS (max range if no hit)."""
    x, y, th = pose
    d = np.stack([np.cos(th + ANGLES), np.sin(th + ANGLES)], -1)  # (B, 2)
    p, q = SEGMENTS[:, :2], SEGMENTS[:, 2:] - SEGMENTS[:, :2]  # (S, 2)
    o = np.array([x, y])
    denom = d[:, None, 0] * q[None, :, 1] - d[:, None, 1] * q[None, :, 0]
    w = p[None] - o
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * q[None, :, 1] - w[..., 1] * q[None, :, 0]) / denom
        u = (w[..., 0] * d[:, None, 1] - w[..., 1] * d[:, None, 0]) / denom
    t = np.where((np.abs(denom) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1), t, np.inf)
    r = np.minimum(t.min(1), MAX_RANGE)
    if noise:
        r = np.where(r < MAX_RANGE, r + noise * rng.standard_normal(len(r)), r)
    return r


def true_grid(size=2.2):
    """The cells the segments pass through: the ground truth for map scores."""
    g = OccupancyGrid((size, size), RES)
    occ = np.zeros(g.shape, bool)
    for x0, y0, x1, y1 in SEGMENTS:
        n = int(math.hypot(x1 - x0, y1 - y0) / (RES / 4)) + 2
        pts = np.stack([np.linspace(x0, x1, n), np.linspace(y0, y1, n)], -1)
        row, col, inside = g.cells(pts)
        occ[row[inside], col[inside]] = True
    return g, occ


def test_motion_model_without_noise_is_the_kinematics():
    model = OdometryModel(WHEEL, AXLE, alpha_wheel=0.0, alpha_floor=0.0)
    rng = np.random.default_rng(0)
    poses = np.array([[0.1, -0.2, 0.3], [0.0, 0.0, -2.9]])
    for dl, dr in ((1.0, 1.0), (0.4, 1.3), (-0.5, 0.5), (2.0, -0.1)):
        out = model.sample(poses, dl, dr, rng)
        for p, o in zip(poses, out, strict=True):
            x, y, th = odometry(tuple(p), dl, dr, WHEEL, AXLE)
            assert o[:2] == pytest.approx([x, y], abs=1e-12)
            assert math.remainder(o[2] - th, math.tau) == pytest.approx(0, abs=1e-12)
    noisy = OdometryModel(WHEEL, AXLE, alpha_wheel=0.1).sample(np.zeros((500, 3)), 1.0, 1.0,
                                                               rng)
    assert 0.01 < noisy[:, 2].std() < 0.1  # the wheels' noise turns the particles a little


def test_a_static_robot_map_converges():
    g, occ = true_grid()
    grid = OccupancyGrid((2.2, 2.2), RES)
    pose = (-0.2, -0.1, 0.4)
    for _ in range(10):
        grid.update(pose, scan(pose), ANGLES, MAX_RANGE)
    p = grid.probability()
    seen_walls = occ & (grid.log_odds != 0)
    assert seen_walls.sum() > 150
    assert np.mean(p[seen_walls] > 0.9) > 0.7  # most wall cells it sees are sure
    free = (grid.log_odds < 0)
    assert free.sum() > 2000 and not np.any(free & (p > 0.5))
    row, col, _ = grid.cells(np.array([pose[:2]]))
    assert p[row[0], col[0]] < 0.1  # where the robot stands is free


def test_the_scan_matcher_recovers_a_known_offset():
    grid = OccupancyGrid((2.2, 2.2), RES)
    truth = np.array([0.05, -0.25, 0.7])
    for _ in range(5):
        grid.update(truth, scan(truth), ANGLES, MAX_RANGE)
    field = blurred(grid)
    ranges = scan(truth)
    for offset in ([0.06, -0.04, 0.05], [-0.05, 0.05, -0.08]):
        found, _ = match(field, grid, truth + offset, ranges, ANGLES, MAX_RANGE)
        assert np.hypot(*(found[:2] - truth[:2])) < 0.01
        assert abs(math.remainder(found[2] - truth[2], math.tau)) < math.radians(1.0)


def drive(slip: float, steps: int = 120, seed: int = 0):
    """A loop through the room: the true poses, and the encoder increments the robot
    reads (the left wheel slips: it reports ``1 + slip`` times what it travelled)."""
    pose = (-0.7, 0.6, -0.3)
    truth, incs = [np.array(pose)], []
    for k in range(steps):
        dl, dr = (0.55, 0.45) if k % 60 < 40 else (0.2, 0.7)
        pose = odometry(pose, dl, dr, WHEEL, AXLE)
        truth.append(np.array(pose))
        incs.append((dl * (1 + slip), dr))
    return truth, incs


def run_filter(slip: float, seed: int = 0, particles: int = 10):
    truth, incs = drive(slip)
    rng = np.random.default_rng(100 + seed)
    f = RBPF(OdometryModel(WHEEL, AXLE, alpha_wheel=0.08), (2.2, 2.2), RES,
             particles=particles, max_range=MAX_RANGE, pose=truth[0], seed=seed)
    f.update(0.0, 0.0, scan(truth[0], 0.005, rng), ANGLES)
    est = [f.pose()]
    for (dl, dr), t in zip(incs, truth[1:], strict=True):
        f.update(dl, dr, scan(t, 0.005, rng), ANGLES)
        est.append(f.pose())
    return f, truth, np.array(est)


def test_the_filter_beats_pure_odometry_where_the_wheels_slip():
    f, truth, est = run_filter(slip=0.15)
    _, incs = drive(0.15)
    dead = [truth[0]]
    for dl, dr in incs:
        dead.append(np.array(odometry(tuple(dead[-1]), dl, dr, WHEEL, AXLE)))
    truth = np.array(truth)
    err = lambda p: np.sqrt(np.mean(np.sum((p[:, :2] - truth[:, :2]) ** 2, 1)))  # noqa: E731
    assert err(np.array(dead)) > 0.1  # the slipping wheel drags dead reckoning away
    assert err(est) < 0.03  # the scans hold the filter on the true path
    assert err(est) < err(np.array(dead)) / 4
    assert min(f.n_eff_history) >= 1.0


def test_the_same_seed_gives_the_same_map():
    a, _, ea = run_filter(0.1, seed=3, particles=4)
    b, _, eb = run_filter(0.1, seed=3, particles=4)
    assert np.array_equal(ea, eb) and np.array_equal(a.map().log_odds, b.map().log_odds)
    c, _, ec = run_filter(0.1, seed=4, particles=4)
    assert not np.array_equal(ea, ec)


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="particles=0"):
        RBPF(OdometryModel(WHEEL, AXLE), (1, 1), particles=0)
    with pytest.raises(ValueError, match="resolution"):
        OccupancyGrid((1, 1), 0.0)


def test_zenbots_slam_scores_against_the_ground_truth(tmp_path, capsys):
    import json

    from zenbots.cli import main

    png, gif = tmp_path / "map.png", tmp_path / "growing.gif"
    assert main(["slam", "--world", "slam_room", "--steps", "150", "--particles", "3",
                 "--json", "--png", str(png), "--gif", str(gif)]) == 0
    r = json.loads(capsys.readouterr().out)
    assert {"ate_m", "heading_err_deg", "map_f1", "updates_per_s", "particles",
            "beams"} <= set(r)
    assert r["beams"] == 180 and r["particles"] == 3
    assert r["ate_m"] < 0.03 and r["heading_err_deg"] < 3 and r["map_f1"] > 0.5
    assert r["ate_m"] < r["odometry_ate_m"]  # the biased encoders drift; the scans hold it
    assert png.stat().st_size > 1000
    from PIL import Image

    assert Image.open(gif).n_frames == 6  # one frame every 25 steps


def test_the_wanderer_keeps_turning_one_way_until_the_way_ahead_is_clear():
    from zenbots.slam_eval import wander

    n = 180  # beam k looks at pi - 2 pi k / n: ahead at n / 2, left at n / 4, right 3n / 4
    scan = np.full(n, 2.0)
    assert wander(scan, 0.0) == 0.0  # clear: drive on
    scan[n // 2 - 5: n // 2 + 5] = 0.2  # a wall ahead, more room on the left
    scan[3 * n // 4 - 10: 3 * n // 4 + 10] = 1.0
    assert wander(scan, 0.0) == 1.0
    turned = np.full(n, 2.0)  # part way round a corner: now the right has more room
    turned[n // 2 - 5: n // 2 + 5] = 0.2
    turned[n // 4 - 10: n // 4 + 10] = 1.0
    assert wander(turned, 0.0) == -1.0  # a fresh choice would turn back
    assert wander(turned, 1.0) == 1.0  # it keeps its side, not back and forth
    assert wander(np.full(n, 2.0), 1.0) == 0.0  # clear again: drive, and choose afresh


def test_slam_on_a_world_without_a_lidar_names_what_to_add(capsys):
    from zenbots.cli import main

    assert main(["slam", "--world", "nav_fixed_empty", "--steps", "5"]) == 2
    err = capsys.readouterr().err
    assert "nav_fixed_empty" in err and "'lidar'" in err and "type = 'lidar'" in err


def test_geodesic_distance_goes_round_a_wall():
    from slam.geodesic import geodesic

    g = OccupancyGrid((2.0, 2.0), 0.02)
    assert geodesic(g, (-0.5, 0.0), (0.5, 0.0)) == pytest.approx(1.0, abs=0.03)
    # a wall across x = 0 from y = -0.8 to y = 1 (the map knows it): the way is round its end
    row, col, _ = g.cells(np.stack([np.zeros(90), np.linspace(-0.8, 0.99, 90)], -1))
    g.log_odds[row, col] = 3.0
    d = geodesic(g, (-0.5, 0.0), (0.5, 0.0))
    detour = 2 * math.hypot(0.5, 0.8)
    assert detour - 0.03 < d < detour * 1.09  # 8-connected paths: at most ~8 % longer
    assert geodesic(g, (-0.5, 0.0), (0.5, 0.0), radius=0.1) > d  # inflated: wider berth
    with pytest.raises(ValueError, match="outside the map"):
        geodesic(g, (0, 0), (5, 5))


def _walled_room_map() -> OccupancyGrid:
    """A 4 x 4 m map whose seen part is a 1.6 m room (walls occupied, inside free) with a
    wall across it and one gap: the rest of the map was never seen."""
    g = OccupancyGrid((4.0, 4.0), 0.04)
    xs = np.arange(-0.8, 0.8, 0.01)
    inside = np.stack(np.meshgrid(xs, xs), -1).reshape(-1, 2)
    r, c, _ = g.cells(inside)
    g.log_odds[r, c] = -2.0
    ring = np.concatenate([np.stack([xs, np.full_like(xs, e)], -1) for e in (-0.8, 0.8)]
                          + [np.stack([np.full_like(xs, e), xs], -1) for e in (-0.8, 0.8)])
    across = np.stack([np.zeros(120), np.linspace(-0.8, 0.4, 120)], -1)
    r, c, _ = g.cells(np.concatenate([ring, across]))
    g.log_odds[r, c] = 3.0
    return g


def test_the_cropped_field_is_the_whole_grids_on_a_walled_in_map_and_the_cache_keeps_it():
    from slam.geodesic import FieldCache, distance_field

    g = _walled_room_map()
    full = distance_field(g, (0.5, -0.5), radius=0.08)
    cropped = distance_field(g, (0.5, -0.5), radius=0.08, crop=True)
    np.testing.assert_array_equal(np.isfinite(full), np.isfinite(cropped))
    np.testing.assert_allclose(cropped[np.isfinite(full)], full[np.isfinite(full)])
    cache = FieldCache(radius=0.08)
    first = cache(g, (0.5, -0.5))
    assert cache(g, (0.5, -0.5)) is first  # nothing changed: no new wavefront
    g.log_odds[g.cells(np.array([[0.0, 0.6]]))[:2]] = 3.0  # the gap is seen to close
    closed = cache(g, (0.5, -0.5))
    assert closed is not first
    r, c, _ = g.cells(np.array([[-0.5, -0.5]]))
    assert np.isfinite(first[r[0], c[0]]) and not np.isfinite(closed[r[0], c[0]])
    assert cache(g, (0.5, -0.4)) is not closed  # a new goal: a new field


def test_a_margin_cost_keeps_the_path_off_the_corners_of_a_gap():
    from slam.geodesic import descend, distance_field, entry

    g = OccupancyGrid((2.0, 2.0), 0.04)
    ys = np.arange(-1, 1, 0.01)
    wall = np.stack([np.zeros(ys.size), ys], -1)[(ys < 0.3) | (ys > 0.6)]  # a 30 cm gap
    r, c, _ = g.cells(wall)
    g.log_odds[r, c] = 3.0
    closest = {}
    for margin in (0.0, 0.1):
        field = distance_field(g, (0.5, -0.5), 0.1, margin=margin)
        x, y, gaps = -0.5, -0.5, []
        for _ in range(80):  # walk the path 4 cm at a time
            x, y = descend(field, g, entry(field, g, (x, y), 0.1)[1:], 0.04)
            gaps.append(np.hypot(*(wall - (x, y)).T).min())
        closest[margin] = min(gaps)
        assert math.dist((x, y), (0.5, -0.5)) < 0.05  # through the gap to the goal
    assert closest[0.0] < 0.12 < 0.14 < closest[0.1], closest  # 15 cm: the gap's middle


def test_distance_at_changes_smoothly_within_a_cell():
    from slam.geodesic import distance_at, distance_field

    g = OccupancyGrid((2.0, 2.0), 0.04)
    field = distance_field(g, (0.5, 0.02))
    xs = np.arange(-0.5, -0.3, 0.005)  # 5 mm steps along the line to the goal
    d = np.array([distance_at(field, g, (x, 0.02)) for x in xs])
    assert np.all(np.diff(d) < 0)  # every 5 mm closer reads closer (a cell is 40 mm)
    np.testing.assert_allclose(-np.diff(d), 0.005, atol=0.002)
    assert distance_at(field, g, (5.0, 5.0)) == math.inf


def _slam_state(**nav):
    from supervisor_env.tasks.navigation import StepState
    from supervisor_env.tasks.slam_navigation import SlamStepState

    phi, phi_before = nav.pop("phi", -1.9), nav.pop("phi_before", -2.0)
    base = dict(distance=1.01, previous_distance=1.0, collided=False, reached=False, steps=5)
    return SlamStepState(StepState(**{**base, **nav}), phi, phi_before, (0, 0, 0), 30.0,
                         (1, 0), (0, 0))


def test_a_collapsed_filter_or_a_jumping_pose_is_reported_as_diverged():
    from dataclasses import replace

    from supervisor_env.tasks.slam_navigation import SlamNavigationTask

    task, s = SlamNavigationTask(), _slam_state()
    assert not task.info(s)["slam_diverged"]
    for bad in (replace(s, n_eff=1.2), replace(s, jump=(0.08, 0.0)),
                replace(s, jump=(0.0, 0.9))):
        info = task.info(bad)
        assert info["slam_diverged"] and info["slam_jump"] == bad.jump


def test_slam_shaping_pays_the_progress_along_the_map_path_instead_of_the_line():
    from supervisor_env.tasks.slam_navigation import SlamNavigationTask

    line, path = SlamNavigationTask(slam_shaping=0.0), SlamNavigationTask(slam_shaping=1.0)
    half = SlamNavigationTask(slam_shaping=0.5)
    # along a wall towards its gap: 1 cm further from the target in a straight line,
    # 10 cm nearer along the map's way round
    s = _slam_state()
    assert line.reward(s) == pytest.approx(-1.0 - 0.01)  # 100 per metre, less the time
    assert path.reward(s) == pytest.approx(10.0 - 0.01)
    assert half.reward(s) == pytest.approx((line.reward(s) + path.reward(s)) / 2)
    for same in (_slam_state(collided=True), _slam_state(phi=-10.0), _slam_state(steps=0)):
        assert path.reward(same) == line.reward(same)  # forfeited, or no way known
    with pytest.raises(ValueError, match="share in \\[0, 1\\]"):
        SlamNavigationTask(slam_shaping=2.0)
    with pytest.raises(ValueError, match="reward='seed' has none"):
        SlamNavigationTask(slam_shaping=1.0, reward="seed")


def test_the_detour_potential_pays_the_true_target_where_the_map_goal_is_off():
    """The SLAM frame a few cm off: at the map's goal the path potential pays the robot
    for staying there, the detour potential for the last centimetres to the true target;
    at a wall both pay the way round."""
    from dataclasses import replace

    from supervisor_env.tasks.navigation import StepState
    from supervisor_env.tasks.slam_navigation import SlamNavigationTask, SlamStepState

    path = SlamNavigationTask(slam_shaping=1.0)
    detour = SlamNavigationTask(slam_shaping=1.0, slam_potential="detour")
    # the map's goal at (1, 0); the robot there by its SLAM pose, 8 cm short by the truth;
    # it drives 1 cm on: past the map's goal, nearer the target
    nav = StepState(0.07, 0.08, False, False, steps=40)
    s = SlamStepState(nav, -0.01, 0.0, (1.01, 0.0, 0.0), 30.0, (1.0, 0.0), (1.0, 0.0),
                      pose_before=(1.0, 0.0, 0.0))
    assert path.reward(s) == pytest.approx(-1.0 - 0.01)
    assert detour.reward(s) == pytest.approx(1.0 - 0.01)
    # at the wall, no SLAM error: 1 cm further in a line, 10 cm nearer round the wall
    wall = SlamStepState(replace(nav, distance=1.01, previous_distance=1.0), -1.9, -2.0,
                         (0.0, -0.01, 0.0), 30.0, (1.0, 0.0), (0.0, 0.0),
                         pose_before=(0.0, 0.0, 0.0))
    wall = replace(wall, nav=replace(wall.nav, distance=math.hypot(1.0, 0.01)))
    assert detour.reward(wall) == pytest.approx(path.reward(wall)) == pytest.approx(
        10.0 - 0.01)
    with pytest.raises(ValueError, match="slam_potential='map'"):
        SlamNavigationTask(slam_potential="map")


def test_potential_shaping_telescopes_on_a_closed_loop():
    from supervisor_env.shaping import shaping

    rng = np.random.default_rng(0)
    phi = rng.normal(size=12)
    phi[-1] = phi[0]  # back where it began
    for gamma in (1.0, 0.9):
        total = sum(gamma**t * shaping(phi[t], phi[t + 1], gamma) for t in range(11))
        assert total == pytest.approx(gamma**11 * phi[0] - phi[0], abs=1e-12)
    assert shaping(-2.0, -1.0, 0.99, terminal=True) == 2.0  # the terminal potential is 0


def test_the_slam_task_runs_the_robots_own_filter_in_both_schemes():
    from supervisor_env.registration import make
    from supervisor_env.tasks.slam_navigation import SlamNavigationTask

    for scheme in ("single-process", "two-process"):
        env = make(SlamNavigationTask, "slam_room", scheme, max_episode_steps=600)
        try:
            obs, info = env.reset(seed=0)
            assert obs.shape == env.observation_space.shape
            x0, y0, th0 = env.unwrapped.getFromDef("BOT").pose2d()
            rewards, infos = [], []
            for _ in range(25):
                obs, r, term, trunc, info = env.step(np.array([0.6, 0.0], np.float32))
                rewards.append(r)
                infos.append(info)
            x, y, th = env.unwrapped.getFromDef("BOT").pose2d()
            c, s = math.cos(th0), math.sin(th0)
            truth = (c * (x - x0) + s * (y - y0), -s * (x - x0) + c * (y - y0))
            est = infos[-1]["slam_pose"]
            assert math.dist(truth, est[:2]) < 0.03, (truth, est)  # no privileged pose
            assert math.dist(truth, (0, 0)) > 0.1  # it did drive
            phis = [i["slam_phi"] for i in infos]
            assert all(-10 < p < 0 for p in phis) and phis[-1] > phis[0]  # closer
            assert not any(i["slam_diverged"] for i in infos)
        finally:
            env.close()


def test_the_path_observation_points_round_the_wall_to_its_gap():
    from supervisor_env.registration import make
    from supervisor_env.tasks.lidar_navigation import SECTORS
    from supervisor_env.tasks.slam_navigation import SlamNavigationTask

    seen = {}
    for mode in ("simulator", "path"):
        env = make(SlamNavigationTask, "slam_nav_detour_wall", "single-process",
                   max_episode_steps=600, slam_observation=mode)
        try:
            env.reset(seed=0)
            for _ in range(3):  # the robot has the goal and a map from its first scans
                obs, *_ = env.step(np.zeros(2, np.float32))
            seen[mode] = obs[SECTORS:SECTORS + 2].astype(float)
        finally:
            env.close()
    (line_d, line_b), (path_d, path_b) = seen["simulator"], seen["path"]
    assert path_d > 1.2 * line_d  # the way through the gap is longer than the line
    turn = abs(math.remainder((path_b - line_b) * math.pi, math.tau))
    assert turn > math.radians(20), (seen, math.degrees(turn))  # towards the gap
    with pytest.raises(ValueError, match="slam_observation='map'"):
        SlamNavigationTask(slam_observation="map")


def test_steering_by_the_path_observation_alone_goes_through_the_gap():
    from supervisor_env.registration import make
    from supervisor_env.tasks.lidar_navigation import SECTORS
    from supervisor_env.tasks.slam_navigation import SlamNavigationTask

    outcome = {}
    for mode in ("path", "simulator"):
        env = make(SlamNavigationTask, "slam_nav_detour_wall", "single-process",
                   max_episode_steps=800, slam_observation=mode)
        try:
            obs, _ = env.reset(seed=100)
            for _ in range(800):  # turn towards the observed bearing, drive when facing it
                b = float(obs[SECTORS + 1])
                obs, _, term, trunc, info = env.step(np.array(
                    [0.5 if abs(b) < 0.25 else 0.0, np.clip(3 * b, -1, 1)], np.float32))
                if term or trunc:
                    break
            outcome[mode] = info
        finally:
            env.close()
    assert outcome["path"]["success"] and not outcome["path"]["collision"], outcome["path"]
    assert not outcome["simulator"]["success"]  # the straight line leads into the wall

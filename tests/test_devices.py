import dataclasses
import math

import numpy as np
import pytest

from conftest import IR_NAMES, bare_world, drive
from worlds import Simulator
from worlds.devices import LookupTable, compass_north, heading_from_compass, lidar_directions
from worlds.epuck import EPUCK, IR_LOOKUP, IR_SENSORS
from worlds.spec import LidarSpec, Obstacle


def test_ir_lookup_curve_matches_the_webots_table():
    lut = LookupTable(IR_LOOKUP)
    for d, v, _ in IR_LOOKUP:
        assert lut.ideal(d) == pytest.approx(v)
    assert lut.ideal(0.0125) == pytest.approx((1465.73 + 601.46) / 2)  # linear between rows
    assert lut.ideal(0.5) == pytest.approx(67.19)  # saturates beyond the 7 cm range
    assert np.all(np.diff(lut.ideal(np.linspace(0, 0.07, 200))) < 0)  # monotone


@pytest.mark.parametrize("d", [0.0, 0.015, 0.045, 0.07])
def test_ir_noise_is_gaussian_with_relative_std(d):
    lut = LookupTable(IR_LOOKUP)
    rng = np.random.default_rng(0)
    samples = lut(np.full(20000, d), rng)
    v, rel = lut.ideal(d), np.interp(d, lut.distance, lut.noise)
    assert samples.mean() == pytest.approx(v, rel=2e-3)
    assert samples.std() == pytest.approx(rel * v, rel=0.05)
    assert lut(d, None) == lut.ideal(d)


def test_lookup_table_rejects_bad_rows():
    with pytest.raises(ValueError, match="increasing distances"):
        LookupTable([(0.0, 1, 0), (0.0, 2, 0)])


def _expected_wall_distance(robot_x, wall_x=0.5):
    """Distance along each IR ray of a robot at (robot_x, 0) facing +x to the wall x=wall_x."""
    out = []
    for _, sx, _sy, heading in IR_SENSORS:
        c = math.cos(math.radians(heading))
        d = (wall_x - robot_x - sx) / c if c > 1e-9 else math.inf
        out.append(d if 0 <= d <= 0.07 else 0.07)
    return np.array(out)


@pytest.mark.parametrize("gap", [0.002, 0.01, 0.02, 0.035])
def test_ir_rays_against_the_arena_wall(gap):
    x = 0.5 - EPUCK.body_radius - gap
    with Simulator(bare_world(position=(x, 0.0))) as sim:
        sim.reset(seed=0)
        got = np.array(list(sim.robots["EPUCK"].ray_distances().values()))
    assert np.allclose(got, _expected_wall_distance(x), atol=2e-4), got


@pytest.mark.parametrize("shape", ["box", "cylinder"])
def test_ir_rays_against_an_obstacle_at_known_distance(shape):
    w = bare_world()
    gap = 0.015
    if shape == "box":
        ob = Obstacle("B", "box", (0.1, 0.4, 0.1), (EPUCK.body_radius + gap + 0.05, 0.0))
    else:
        ob = Obstacle("C", "cylinder", (0.1, 0.1, 0.1), (0.0, EPUCK.body_radius + gap + 0.05))
    with Simulator(dataclasses.replace(w, obstacles=(ob,))) as sim:
        sim.reset(seed=0)
        d = np.array(list(sim.robots["EPUCK"].ray_distances().values()))
    if shape == "box":  # ps0/ps7 face the box face at x = 0.037 + gap
        expect = _expected_wall_distance(0.0, wall_x=EPUCK.body_radius + gap)
        assert np.allclose(d, expect, atol=2e-4), d
    else:  # ps5 points straight at the cylinder's centre (+y)
        assert d[5] == pytest.approx(EPUCK.body_radius + gap - 0.031, abs=2e-4)
        assert d[2] == pytest.approx(0.07)  # ps2 looks away


def test_ir_readings_through_the_cache(empty_sim):
    r = empty_sim.robots["EPUCK"]
    assert set(IR_NAMES) <= set(r.readings)
    far = LookupTable(IR_LOOKUP).ideal(0.07)
    assert all(abs(r.readings[n] - far) < 6 * 0.049 * far for n in IR_NAMES)
    r.enabled.discard("ps3")
    r.readings.clear()
    empty_sim.step()
    assert "ps3" not in r.readings and "ps2" in r.readings  # only enabled devices are filled


def test_gps_compass_and_encoders(empty_sim):
    r = empty_sim.robots["EPUCK"]
    assert r.readings["gps"] == pytest.approx((0, 0, 0), abs=1e-3)
    assert heading_from_compass(r.readings["compass"]) == pytest.approx(0, abs=1e-3)
    drive(empty_sim, -3.0, 3.0, steps=20)  # spin left
    yaw = r.pose2d()[2]
    assert yaw > 0.5
    # the compass is 3-D (north in the body frame): the body's sub-milliradian tilt shows
    assert heading_from_compass(r.readings["compass"]) == pytest.approx(yaw, abs=1e-5)
    assert r.readings["left wheel sensor"] < -1.5 and r.readings["right wheel sensor"] > 1.5
    assert compass_north(math.pi / 2) == pytest.approx((1.0, 0.0, 0.0), abs=1e-12)


def test_motor_velocity_is_clamped_to_the_max(empty_sim):
    r = empty_sim.robots["EPUCK"]
    r.set_motor("left wheel motor", math.inf, 100.0)
    r.set_motor("right wheel motor", math.inf, -100.0)
    assert r.motors["left wheel motor"].velocity == EPUCK.max_wheel_speed
    assert r.motors["right wheel motor"].velocity == -EPUCK.max_wheel_speed
    drive(empty_sim, 100.0, 100.0, steps=30)
    x = r.readings["gps"][0]
    assert x / (30 * 0.032) <= EPUCK.max_speed * 1.001


def test_position_control_reaches_the_target_angle(empty_sim):
    r = empty_sim.robots["EPUCK"]
    r.set_motor("left wheel motor", position=2.0, velocity=3.0)
    r.set_motor("right wheel motor", position=2.0, velocity=3.0)
    for _ in range(60):
        empty_sim.step()
    assert r.readings["left wheel sensor"] == pytest.approx(2.0, abs=0.02)


def test_lidar_ranges_to_the_walls():
    spec = LidarSpec(beams=4, fov=2 * math.pi, max_range=2.0, height=0.05)
    with Simulator(bare_world(position=(0.1, -0.2), lidar=spec)) as sim:
        r = sim.robots["EPUCK"]
        r.enabled.add("lidar")
        sim.reset(seed=0)
        ranges = r.readings["lidar"]
    # beams point back (pi), left (pi/2), forward (0), right (-pi/2), as Webots orders them
    assert np.allclose(ranges, [0.6, 0.7, 0.4, 0.3], atol=1e-3), ranges
    d = lidar_directions(3, math.pi)
    assert np.allclose(d[:, :2], [[0, 1], [1, 0], [0, -1]], atol=1e-12)


def test_lidar_noise_and_no_hit_reads_max_range():
    spec = LidarSpec(beams=8, max_range=0.2, noise=0.01)
    with Simulator(bare_world(lidar=spec)) as sim:
        r = sim.robots["EPUCK"]
        r.enabled.add("lidar")
        sim.reset(seed=0)
        assert r.readings["lidar"] == (0.2,) * 8  # nothing within 0.2 m: exact max range
    spec = dataclasses.replace(spec, max_range=2.0)
    with Simulator(bare_world(lidar=spec)) as sim:
        r = sim.robots["EPUCK"]
        r.enabled.add("lidar")
        sim.reset(seed=0)
        noisy = np.array(r.readings["lidar"])
    assert np.all(np.abs(noisy - 0.5 / np.maximum(np.abs(np.cos(np.arange(8) * np.pi / 4)),
                                                   np.abs(np.sin(np.arange(8) * np.pi / 4))))
                  < 0.05)
    assert len(set(noisy.tolist())) == 8

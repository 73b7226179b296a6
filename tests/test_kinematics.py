import math

import pytest

from conftest import bare_world
from worlds import Simulator
from worlds import kinematics as kin
from worlds.epuck import EPUCK

L, R = EPUCK.axle_length, EPUCK.wheel_radius


def test_icc_radius_and_rate_special_cases():
    assert kin.icc_radius(0.1, 0.1, L) == math.inf  # case 1: straight
    assert kin.icc_radius(-0.1, 0.1, L) == 0.0  # case 2: spin about the axle middle
    assert kin.icc_radius(0.0, 0.1, L) == pytest.approx(L / 2)  # case 3: pivot on left wheel
    assert kin.icc_radius(0.1, 0.0, L) == pytest.approx(-L / 2)
    assert kin.angular_rate(0.0, 0.1, L) == pytest.approx(0.1 / L)
    # eq. 1 and 2: omega (R ± l/2) gives back the wheel speeds
    vl, vr = 0.03, 0.08
    rad, w = kin.icc_radius(vl, vr, L), kin.angular_rate(vl, vr, L)
    assert w * (rad + L / 2) == pytest.approx(vr) and w * (rad - L / 2) == pytest.approx(vl)


def test_icc_lies_to_the_left_when_turning_left():
    cx, cy = kin.icc((1.0, 2.0, 0.0), 0.0, 0.1, L)
    assert (cx, cy) == pytest.approx((1.0, 2.0 + L / 2))


def test_forward_kinematics_cases():
    pose = (0.1, -0.2, 0.3)
    assert kin.forward(pose, 0.1, 0.1, L, 2.0) == pytest.approx(kin.straight(pose, 0.1, 2.0))
    assert kin.straight((0, 0, math.pi / 2), 0.1, 1.0) == pytest.approx((0, 0.1, math.pi / 2))
    assert kin.spin((0, 0, 0), 0.1, 1.0, L) == pytest.approx((0, 0, 2 * 0.1 / L))
    assert kin.forward(pose, -0.1, 0.1, L, 1.0) == pytest.approx(kin.spin(pose, 0.1, 1.0, L))
    # a full circle about the ICC returns to the start
    vl, vr = 0.02, 0.06
    period = 2 * math.pi / kin.angular_rate(vl, vr, L)
    x, y, th = kin.forward(pose, vl, vr, L, period)
    assert (x, y, kin.wrap_angle(th)) == pytest.approx(pose)
    # the exact step equals many small midpoint steps of eqs. 9-11
    p, h = pose, 1e-4
    v, w = (vl + vr) / 2, (vr - vl) / L
    for _ in range(20000):
        mid = p[2] + w * h / 2
        p = (p[0] + v * math.cos(mid) * h, p[1] + v * math.sin(mid) * h, p[2] + w * h)
    assert kin.forward(pose, vl, vr, L, 2.0) == pytest.approx(p, abs=1e-6)


def test_odometry_and_wheel_speeds():
    assert kin.odometry((0, 0, 0), 1.0, 1.0, R, L) == pytest.approx((R, 0, 0))
    assert kin.wheel_speeds(0.1, 0.0, L) == (0.1, 0.1)
    vl, vr = kin.wheel_speeds(0.05, 1.0, L)
    assert kin.angular_rate(vl, vr, L) == pytest.approx(1.0)


MANOEUVRES = {  # wheel speeds in rad/s (left, right)
    "straight": (3.0, 3.0),
    "spin": (-3.0, 3.0),
    "pivot": (0.0, 3.0),
    "arc": (2.0, 4.0),
    "reverse arc": (-4.0, -1.5),
}


@pytest.mark.parametrize("name", MANOEUVRES)
def test_pybullet_epuck_follows_the_ideal_model_over_5_s(name):
    wl, wr = MANOEUVRES[name]
    with Simulator(bare_world()) as sim:
        robot = sim.robots["EPUCK"]
        robot.enabled.update(["left wheel sensor", "right wheel sensor"])
        sim.reset(seed=0)
        ideal = odo = robot.pose2d()
        last = (0.0, 0.0)
        robot.set_motor("left wheel motor", math.inf, wl)
        robot.set_motor("right wheel motor", math.inf, wr)
        for _ in range(round(5.0 / 0.032)):
            sim.step()
            ideal = kin.forward(ideal, wl * R, wr * R, L, 0.032)
            enc = (robot.readings["left wheel sensor"], robot.readings["right wheel sensor"])
            odo = kin.odometry(odo, enc[0] - last[0], enc[1] - last[1], R, L)
            last = enc
        pose = robot.pose2d()
    # Physics against the seed's equations: within 5 mm and 3 degrees after 5 s.
    assert math.dist(pose[:2], ideal[:2]) < 0.005, (pose, ideal)
    assert abs(math.degrees(kin.wrap_angle(pose[2] - ideal[2]))) < 3.0, (pose, ideal)
    # Encoder odometry cannot see wheel slip (largest in the pivot): 5 mm and 6 degrees.
    assert math.dist(pose[:2], odo[:2]) < 0.005, (pose, odo)
    assert abs(math.degrees(kin.wrap_angle(pose[2] - odo[2]))) < 6.0, (pose, odo)
    travelled = math.dist(pose[:2], (0, 0))
    assert name in ("spin",) or travelled > 0.01  # it really moved

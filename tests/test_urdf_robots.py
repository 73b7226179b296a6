"""Robots from a URDF with devices declared in the world file: each device kind against
known geometry, bad declarations named, a RobotModel subclass's hooks, and the two bundled
URDF robots in both schemes."""

import math
import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import zenbots  # noqa: F401
from worlds import Simulator, WorldError, load_world
from worlds.models import RobotModel, data_path

DIFFBOT = data_path("diffbot.urdf")

WORLD = """
name = "sensors"
[arena]
size = [2.0, 2.0]
walls = true
wall_height = 0.3

[[obstacle]]
def = "RED"
shape = "box"
size = [0.1, 1.0, 0.3]
position = [0.55, 0.0]

[[robot]]
def = "BOT"
urdf = "diffbot.urdf"
position = [0.0, 0.0]
{extra}

[[robot.device]]
name = "front"
type = "distance_sensor"
pose = [0.08, 0.0, 0.05]
max_range = 1.0

[[robot.device]]
name = "ir"
type = "distance_sensor"
pose = [0.08, 0.0, 0.05]
lookup = [[0.0, 1000.0, 0.0], [0.5, 0.0, 0.0]]

[[robot.device]]
name = "left wheel motor"
type = "motor"
joint = "left_wheel_joint"

[[robot.device]]
name = "right wheel motor"
type = "motor"
joint = "right_wheel_joint"
max_velocity = 5.0

[[robot.device]]
name = "left wheel sensor"
type = "position_sensor"
joint = "left_wheel_joint"

[[robot.device]]
name = "imu"
type = "inertial_unit"

[[robot.device]]
name = "gyro"
type = "gyro"

[[robot.device]]
name = "accelerometer"
type = "accelerometer"

[[robot.device]]
name = "gps"
type = "gps"
pose = [0.0, 0.0, 0.1]

[[robot.device]]
name = "compass"
type = "compass"

[[robot.device]]
name = "wheel touch"
type = "touch_sensor"
link = "left_wheel"

[[robot.device]]
name = "lidar"
type = "lidar"
pose = [0.0, 0.0, 0.05]
beams = 4
fov_deg = 360
max_range = 1.5
min_range = 0.09

[[robot.device]]
name = "camera"
type = "camera"
pose = [0.081, 0.0, 0.05]
width = 32
height = 24
fov_deg = 40
"""


def write_world(tmp_path, extra: str = "", text: str = WORLD) -> Path:
    shutil.copy(DIFFBOT, tmp_path / "diffbot.urdf")
    p = tmp_path / "w.toml"
    p.write_text(text.replace("{extra}", extra))
    return p


@pytest.fixture
def sim(tmp_path):
    with Simulator(load_world(write_world(tmp_path)), seed=0) as s:
        robot = s.robots["BOT"]
        robot.enabled.update(robot.devices)
        s.reset(seed=0)
        yield s


def test_distance_sensor_reads_a_wall_at_a_known_distance(sim):
    # the red box's face is at x = 0.55 - 0.05 = 0.5; the sensor at x = 0.08
    r = sim.robots["BOT"].readings
    assert r["front"] == pytest.approx(0.42, abs=1e-3)  # no lookup: metres
    assert r["ir"] == pytest.approx(1000.0 * (1 - 0.42 / 0.5), abs=3.0)  # its lookup table


def test_lidar_beams_read_the_walls_and_the_box(sim):
    front, left, back, right = sim.robots["BOT"].readings["lidar"]  # from +180 deg, Webots
    assert back == pytest.approx(0.5, abs=2e-3)  # beam 0 points at +x: the box at 0.5
    assert left == pytest.approx(1.0, abs=2e-3) and right == pytest.approx(1.0, abs=2e-3)
    assert front == pytest.approx(1.0, abs=2e-3)  # -x: the wall at -1.0


def test_motor_reaches_its_velocity_and_the_encoder_follows_the_joint(sim):
    robot = sim.robots["BOT"]
    robot.set_motor("left wheel motor", math.inf, 4.0)
    robot.set_motor("right wheel motor", math.inf, 99.0)  # clamped to max_velocity 5
    assert robot.motors["right wheel motor"].velocity == 5.0
    for _ in range(20):
        sim.step()
    assert robot.joint_state("left_wheel_joint")[1] == pytest.approx(4.0, abs=0.05)
    assert robot.joint_state("right_wheel_joint")[1] == pytest.approx(5.0, abs=0.05)
    angle = robot.joint_state("left_wheel_joint")[0]
    assert robot.readings["left wheel sensor"] == angle
    assert angle == pytest.approx(4.0 * 20 * 0.032, rel=0.05)  # about v t


def test_position_and_torque_control(sim):
    robot = sim.robots["BOT"]
    robot.set_motor("left wheel motor", 1.0, 2.0)  # a position, reached at 2 rad/s
    for _ in range(40):
        sim.step()
    assert robot.readings["left wheel sensor"] == pytest.approx(1.0, abs=0.01)
    robot.set_motor("left wheel motor", torque=0.05)
    start = robot.readings["left wheel sensor"]
    for _ in range(10):
        sim.step()
    assert robot.readings["left wheel sensor"] > start + 0.1  # the torque turned it


def test_imu_reads_gravity_and_no_rotation_at_rest(sim):
    for _ in range(5):
        sim.step()
    r = sim.robots["BOT"].readings
    assert r["accelerometer"] == pytest.approx((0.0, 0.0, 9.81), abs=0.05)
    assert r["gyro"] == pytest.approx((0.0, 0.0, 0.0), abs=1e-3)
    assert r["imu"] == pytest.approx((0.0, 0.0, 0.0), abs=1e-3)
    assert r["gps"] == pytest.approx((0.0, 0.0, 0.1), abs=1e-3)
    assert r["compass"] == pytest.approx((0.0, 1.0, 0.0), abs=1e-3)


def test_imu_follows_a_turn(sim):
    robot = sim.robots["BOT"]
    robot.set_motor("left wheel motor", math.inf, -4.0)
    robot.set_motor("right wheel motor", math.inf, 4.0)  # spin left
    for _ in range(15):
        sim.step()
    yaw = robot.pose2d()[2]
    assert yaw > 0.3
    assert robot.readings["imu"][2] == pytest.approx(yaw, abs=1e-6)
    assert robot.readings["gyro"][2] > 1.0  # turning left about +z


def test_touch_sensor_on_a_link(tmp_path):
    w = load_world(write_world(tmp_path, "yaw_deg = -90"))  # its left wheel towards +x
    with Simulator(w, seed=0) as s:
        robot = s.robots["BOT"]
        robot.enabled.add("wheel touch")
        s.reset(seed=0)
        assert robot.readings["wheel touch"] == 0.0
        s.step()
        assert robot.readings["wheel touch"] == 0.0
        s.getFromDef("BOT").setPosition([0.5 - 0.07, 0.0, 0.0])  # the wheel into the box
        s.step()
        assert robot.readings["wheel touch"] == 1.0


def test_camera_image_shape_and_a_known_pixel(sim):
    from robot_controller.devices import Camera

    raw = sim.robots["BOT"].readings["camera"]
    info = {"kind": "Camera", **sim.robots["BOT"].devices["camera"].params}

    class FakeRobot:  # the controller side's device reads the same cache
        _pending = {"enable": {}}
        _readings = {"camera": raw}

    cam = Camera(FakeRobot(), "camera", info)
    cam.enable(32)
    image = cam.getImageArray()
    assert len(image) == 32 and len(image[0]) == 24 and len(image[0][0]) == 3  # [x][y][rgb]
    r, g, b = image[16][12]  # the middle: the obstacle's face, blue-grey (0.3, 0.3, 0.8)
    assert b > r + 40 and b > g + 40
    assert len(cam.getImage()) == 32 * 24 * 4  # BGRA as Webots


@pytest.mark.parametrize("edit, key, words", [
    (('joint = "left_wheel_joint"\n\n[[robot.device]]\nname = "right wheel motor"',
      'joint = "left_axle"\n\n[[robot.device]]\nname = "right wheel motor"'),
     "robot[0].device[2].joint", "left_wheel_joint, right_wheel_joint"),
    (('name = "wheel touch"\ntype = "touch_sensor"\nlink = "left_wheel"',
      'name = "wheel touch"\ntype = "touch_sensor"\nlink = "bumper"'),
     "robot[0].device[10].link", "'base' or one of its links: base, left_wheel, right_wheel"),
    (('type = "gyro"', 'type = "sonar"'), "robot[0].device[6].type", "'gyro'"),
    (('urdf = "diffbot.urdf"', 'urdf = "nothere.urdf"'), "robot[0].urdf", "pybullet_data"),
    (('max_range = 1.0\n', 'max_range = 1.0\nbeams = 3\n'), "robot[0].device[0].beams",
     "one of"),
    (('lookup = [[0.0, 1000.0, 0.0], [0.5, 0.0, 0.0]]', 'lookup = [[0.5, 0.0, 0.0]]'),
     "robot[0].device[1].lookup", "rows of [distance, value, noise]"),
    (('pose = [0.0, 0.0, 0.1]', 'pose = [0.0, 0.1]'), "robot[0].device[8].pose",
     "[x, y, z]"),
])
def test_bad_device_declarations_name_file_key_and_the_valid_names(tmp_path, edit, key, words):
    old, new = edit
    assert old in WORLD
    p = write_world(tmp_path, text=WORLD.replace(old, new, 1))
    with pytest.raises(WorldError) as e:
        load_world(p)
    msg = str(e.value)
    assert msg.startswith(str(p)) and f": {key}:" in msg and words in msg, msg


def test_a_motor_on_a_fixed_joint_is_refused(tmp_path):
    text = data_path("arm2.urdf").read_text()
    (tmp_path / "arm2.urdf").write_text(text)
    w = tmp_path / "arm.toml"
    w.write_text('[arena]\nwalls = false\n[[robot]]\nurdf = "arm2.urdf"\nfixed_base = true\n'
                 'position = [0, 0]\n[[robot.device]]\nname = "m"\ntype = "motor"\n'
                 'joint = "tip_joint"\n')
    with pytest.raises(WorldError, match=r"device\[0\]\.joint: a fixed joint, not a moving "
                                         r"one, is 'tip_joint'.*shoulder, elbow"):
        load_world(w)


class DraggedBot(RobotModel):
    """A model with code: a drag force each step and a biased GPS (a sensor model)."""

    drag = 2.0

    def before_step(self, robot):
        import pybullet as pb

        pb.applyExternalForce(robot.body, -1, [-self.drag, 0, 0], [0, 0, 0], pb.LINK_FRAME,
                              physicsClientId=robot.client)

    def after_sense(self, robot, rng):
        if "gps" in robot.readings:
            x, y, z = robot.readings["gps"]
            robot.readings["gps"] = (x + 1.0, y, z)


def test_a_robot_model_subclass_adds_dynamics_and_a_sensor_model(tmp_path):
    ref = f'model = "{__name__}:DraggedBot"'
    with Simulator(load_world(write_world(tmp_path, ref)), seed=0) as s:
        robot = s.robots["BOT"]
        assert isinstance(robot.model, DraggedBot)
        robot.enabled.add("gps")
        s.reset(seed=0)
        for _ in range(10):
            s.step()
        x = robot.pose2d()[0]
        assert x < -1e-3  # dragged backwards (against its braked wheels)
        assert robot.readings["gps"][0] == pytest.approx(x + 1.0, abs=1e-3)


def test_each_robot_has_its_own_footprint_and_spawn_height():
    nav, arm = load_world("lidar_nav"), load_world("arm_reach")
    assert nav.robots[0].footprint == pytest.approx(0.083, abs=1e-3)  # wheels at 7.75 cm
    assert load_world("nav_all_random").robots[0].footprint == 0.037
    assert arm.robots[0].fixed_base
    with Simulator(nav, seed=0) as s:
        s.reset(seed=1)
        x, y, z = s.getFromDef("BOT").getPosition()
        assert abs(z) < 2e-3  # its origin on the floor: it stands on its wheels
        assert s.layout.robots[0][:2] == pytest.approx((x, y), abs=1e-9)


@pytest.mark.parametrize("env_id", ["zenbots/LidarNavigation-v0", "zenbots/ArmReach-v0"])
def test_the_urdf_robots_run_bit_identically_in_both_schemes(env_id):
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (120, 2)).astype(np.float32)
    runs = []
    for scheme in ("single-process", "two-process"):
        env = gym.make(env_id, scheme=scheme)
        try:
            check_env(env.unwrapped, skip_render_check=True)
            out = [env.reset(seed=3)[0]]
            for a in actions:
                obs, r, term, trunc, _ = env.step(a)
                out.append((obs, r, term, trunc))
                if term or trunc:
                    out.append(env.reset()[0])
        finally:
            env.close()
        runs.append(out)
    a, b = runs
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        if isinstance(x, tuple):
            assert np.array_equal(x[0], y[0]) and x[1:] == y[1:]
        else:
            assert np.array_equal(x, y)


def test_devices_read_through_the_controller_api_in_one_process():
    """The Webots-style calls of robot_controller read the URDF robot's new kinds."""
    from supervisor_env import RobotSupervisor

    class Probe(RobotSupervisor):
        observation_space = gym.spaces.Box(-1, 1, (1,))
        action_space = gym.spaces.Box(-1, 1, (1,))

        def get_observations(self):
            return np.zeros(1, np.float32)

        def get_reward(self, action):
            return 0.0

        def get_info(self):
            return {}

        def apply_action(self, action):
            pass

    env = Probe("lidar_nav")
    try:
        devs = {n: env.getDevice(n) for n in ("imu", "gyro", "accelerometer", "camera")}
        for d in devs.values():
            d.enable(32)
        env.reset(seed=0)
        env.step(np.zeros(1, np.float32))
        assert len(devs["imu"].getRollPitchYaw()) == 3
        assert devs["accelerometer"].getValues()[2] == pytest.approx(9.81, abs=0.3)
        q = devs["imu"].getQuaternion()
        assert sum(v * v for v in q) == pytest.approx(1.0)
        cam = devs["camera"]
        assert (cam.getWidth(), cam.getHeight()) == (64, 48)
        assert len(cam.getImage()) == 64 * 48 * 4
        assert type(env.getDevice("left wheel motor")).__name__ == "Motor"
        assert env.getDevice("left wheel motor").getNodeType() == "RotationalMotor"
    finally:
        env.close()


def test_a_world_file_renames_a_models_devices(tmp_path):
    text = load_world("nav_fixed_empty").path.read_text().replace(
        'model = "epuck"', 'model = "epuck"\nrename = { ps0 = "ds0", "left wheel motor" = "left"}')
    p = tmp_path / "w.toml"
    p.write_text(text)
    with Simulator(load_world(p), seed=0) as s:
        devices = s.robots["EPUCK"].devices
        assert "ds0" in devices and "left" in devices and "ps0" not in devices
        assert "left" in s.robots["EPUCK"].motors
    p.write_text(text.replace('ps0 = "ds0"', 'ps9 = "x"'))
    with pytest.raises(WorldError, match=r"robot\[0\]\.rename\.ps9: no such device.*ps0, ps1"):
        load_world(p)


def test_a_linear_motor_drives_a_prismatic_joint(tmp_path):
    """pybullet_data's cart-pole as a model with code (CartPoleModel): its rail's slider is
    a LinearMotor (m/s), velocity then force control."""
    w = tmp_path / "rail.toml"
    w.write_text('[arena]\nwalls = false\nsize = [4.0, 4.0]\n[[robot]]\ndef = "CART"\n'
                 'model = "cartpole"\nposition = [0, 0]\n')
    with Simulator(load_world(w), seed=0) as s:
        robot = s.robots["CART"]
        assert robot.devices["cart motor"].kind == "LinearMotor"
        assert robot.devices["cart motor"].params["linear"] is True
        robot.enabled.add("cart sensor")
        s.reset(seed=0)
        robot.set_motor("cart motor", math.inf, 1.0)
        for _ in range(10):
            s.step()
        assert robot.readings["cart sensor"] == pytest.approx(0.32, abs=0.02)  # 1 m/s
        robot.set_motor("cart motor", torque=-10.0)  # force control: pushed back
        for _ in range(10):
            s.step()
        assert robot.joint_state("slider_to_cart")[1] < 0.5


def test_device_frames_are_as_the_docs_say(tmp_path):
    """docs/own-robot.md "Frames": a robot at yaw 30 deg; the compass heading from +x, the
    IMU's yaw, the GPS in the world frame, and lidar beam 0 on the left."""
    with Simulator(load_world(write_world(tmp_path, "yaw_deg = 30")), seed=0) as s:
        robot = s.robots["BOT"]
        robot.enabled.update(robot.devices)
        s.reset(seed=0)
        s.step()
        r = robot.readings
        theta = math.radians(30)
        assert r["compass"] == pytest.approx((math.sin(theta), math.cos(theta), 0), abs=1e-3)
        assert math.atan2(r["compass"][0], r["compass"][1]) == pytest.approx(theta, abs=1e-3)
        assert r["imu"][2] == pytest.approx(theta, abs=1e-3)
        x, y, _ = r["gps"]
        assert (x, y) == pytest.approx(robot.pose2d()[:2], abs=1e-3)
    from worlds.devices import lidar_directions

    left = lidar_directions(3, math.radians(90))
    assert left[0] == pytest.approx((math.cos(math.pi / 4), math.sin(math.pi / 4), 0))
    assert left[2][1] < 0  # beam 0 on the left (+y), the last on the right
    behind = lidar_directions(4, 2 * math.pi)
    assert behind[0] == pytest.approx((-1, 0, 0), abs=1e-9)  # 360 deg: straight behind
    assert behind[1] == pytest.approx((0, 1, 0), abs=1e-9)  # then clockwise: left, front

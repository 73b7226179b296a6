"""Sim-to-real effects (worlds/effects.py, worlds/reality.py, issue 35): each changes what
it should and only that, a seed gives one trajectory in both schemes with every effect on,
and a bad range is an error naming the file, the key and the allowed range."""

import dataclasses
import math

import numpy as np
import pytest

from tests.conftest import IR_NAMES, bare_world
from worlds import Simulator, load_world
from worlds.effects import (
    Actuators,
    Distribution,
    DynamicsRandomization,
    Effects,
    Latency,
    SensorEffects,
)
from worlds.loader import parse_world
from worlds.spec import WorldError

ENCODERS = ["left wheel sensor", "right wheel sensor"]
U = Distribution.fixed


def everything() -> Effects:
    d = Distribution("uniform", 0.8, 1.2)
    return Effects(Latency(3, 1, 1, 1, 0.1, 0.1), Actuators(0.05, 60.0, 0.05, 0.00628),
                   SensorEffects(2.0, 1.0, 0.05, 12, 0.00628),
                   DynamicsRandomization(d, d, d, Distribution("uniform", -0.05, 0.05),
                                         Distribution("uniform", -0.05, 0.05),
                                         Distribution("uniform", 0.9, 1.1),
                                         Distribution("normal", 1.0, 0.05)))


def run(fx: Effects, steps: int = 40, seed: int = 3, world=None):
    """Readings (IR, encoders), true poses and the velocities sent to PyBullet, per step,
    under a fixed command sequence."""
    world = dataclasses.replace(world or load_world("nav_all_random"), effects=fx)
    sent = []
    with Simulator(world) as sim:
        sim.reset(seed=seed, sense=False)
        r = sim.robots["EPUCK"]
        r.enabled.update(IR_NAMES + ENCODERS)
        sim.sense()
        original = r.apply_motors

        def record(states=None):
            sent.append([m.velocity for m in (states or r.motors).values()])
            original(states)
        r.apply_motors = record
        rows = []
        for t in range(steps):
            r.set_motor("left wheel motor", velocity=3.0 + 2 * math.sin(t / 4))
            r.set_motor("right wheel motor", velocity=2.0 - t / 20)
            sim.step()
            rows.append(([r.readings[n] for n in IR_NAMES + ENCODERS], r.pose2d()))
        values = sim.randomization
    reads = np.array([x for x, _ in rows])
    poses = np.array([p for _, p in rows])
    return reads, poses, np.array(sent), values


@pytest.mark.parametrize("k", [1, 3])
def test_an_observation_delay_of_k_steps_shifts_the_readings_by_exactly_k(k):
    base, poses, sent, _ = run(Effects())
    late, late_poses, late_sent, _ = run(Effects(latency=Latency(observation_steps=k)))
    assert np.array_equal(late[k:], base[:-k])  # exactly k steps late
    assert np.array_equal(late_poses, poses) and np.array_equal(late_sent, sent)  # only that


def test_an_action_delay_of_k_steps_shifts_the_commands_by_exactly_k():
    _, _, sent, _ = run(Effects())
    _, _, late, _ = run(Effects(latency=Latency(action_steps=2)))
    assert np.array_equal(late[2:], sent[:-2]) and not late[:2].any()  # stopped until then


def test_jitter_keeps_the_readings_in_order_within_the_declared_delays():
    base, *_ = run(Effects(), steps=80)
    late, *_ = run(Effects(latency=Latency(observation_steps=3, observation_jitter_steps=2)),
                   steps=80)
    ages = [next(a for a in range(0, 6) if t - a >= 0 and np.array_equal(late[t], base[t - a]))
            for t in range(5, 80)]
    assert set(ages) <= {1, 2, 3, 4, 5} and len(set(ages)) > 1  # 3 +- 2, and it varies
    stamps = [t - a for t, a in zip(range(5, 80), ages, strict=True)]
    assert stamps == sorted(stamps)  # never out of order


def test_packet_loss_holds_the_last_command_that_arrived():
    _, _, sent, _ = run(Effects(), steps=200)
    _, _, lossy, _ = run(Effects(latency=Latency(packet_loss=0.3)), steps=200)
    held = (lossy != sent).any(axis=1)
    assert 0.2 < held.mean() < 0.4  # about 30 % of the commands were lost
    for t in np.flatnonzero(held):  # each lost one left an older command in force
        assert any(np.array_equal(lossy[t], sent[s]) for s in range(t)) or not lossy[t].any()


def test_actuators_lag_limit_round_and_ignore_small_commands():
    tau, dt = 0.1, 0.032
    _, _, sent, _ = run(Effects(actuators=Actuators(time_constant_s=tau)), steps=5)
    _, _, raw, _ = run(Effects(), steps=5)
    alpha = 1 - math.exp(-dt / tau)
    assert sent[0] == pytest.approx(raw[0] * alpha)  # first-order lag from rest
    assert sent[1] == pytest.approx(sent[0] + (raw[1] - sent[0]) * alpha)
    _, _, limited, _ = run(Effects(actuators=Actuators(max_acceleration=10.0)), steps=5)
    assert np.abs(np.diff(np.vstack([[0, 0], limited]), axis=0)).max() <= 10.0 * dt + 1e-12
    _, _, rounded, _ = run(Effects(actuators=Actuators(resolution=0.5, dead_band=2.5)))
    assert np.allclose(rounded / 0.5, np.round(rounded / 0.5))
    assert not ((np.abs(rounded) > 0) & (np.abs(rounded) < 2.5)).any()


def test_the_adc_the_bias_and_dropout_change_the_ir_values_only():
    base, poses, *_ = run(Effects(), steps=60)
    adc, adc_poses, *_ = run(Effects(sensors=SensorEffects(bits=4)), steps=60)
    lo, hi = 67.19, 4095.0  # the e-puck table's span, on 16 levels
    levels = lo + np.arange(16) * (hi - lo) / 15
    assert np.isclose(adc[:, :8, None], levels).any(axis=2).all()
    assert np.array_equal(adc[:, 8:], base[:, 8:]) and np.array_equal(adc_poses, poses)
    biased, *_ = run(Effects(sensors=SensorEffects(bias=50.0)), steps=60)
    assert np.allclose(biased[:, :8], base[:, :8] + 50.0)
    lost, *_ = run(Effects(sensors=SensorEffects(dropout=0.5)), steps=60)
    far = 67.19
    changed = lost[1:, :8] != base[1:, :8]
    assert 0.4 < changed.mean() < 0.6 and np.all(lost[1:, :8][changed] == far)


def test_more_noise_spreads_the_ir_values_around_the_same_mean():
    world = bare_world()
    w = dataclasses.replace(world, obstacles=load_world("nav_fixed_obstacles").obstacles)
    spread = []
    for scale in (1.0, 4.0):
        reads, *_ = run(Effects(sensors=SensorEffects(noise_scale=scale)), 200, world=w)
        spread.append(reads[:, :8].std(axis=0).max())
    assert spread[1] > 1.5 * spread[0]


def test_the_episode_values_are_drawn_in_range_per_seed_and_applied():
    import pybullet as pb

    fx = everything()
    w = dataclasses.replace(load_world("nav_all_random"), effects=fx)
    with Simulator(w) as sim:
        sim.reset(seed=1)
        first = dict(sim.randomization["EPUCK"])
        r = sim.robots["EPUCK"]
        mass = pb.getDynamicsInfo(r.body, -1, physicsClientId=sim.client)[0]
        assert mass == pytest.approx(0.14 * first["mass"])
        floor = pb.getDynamicsInfo(sim.ground, -1, physicsClientId=sim.client)[1]
        assert floor == pytest.approx(sim.randomization["world"]["floor_friction"])
        assert all(0.8 <= first[k] <= 1.2 for k in ("mass", "wheel_friction"))
        assert sorted(k for k in first if k.startswith("motor_gain")) == [
            "motor_gain[left wheel motor]", "motor_gain[right wheel motor]"]
        sim.reset()
        second = sim.randomization["EPUCK"]
        assert second != first  # drawn anew each episode
        sim.reset(seed=1)
        assert sim.randomization["EPUCK"] == first  # and the same from the same seed


def test_a_wheel_radius_error_moves_the_robot_further_and_the_encoders_see_their_wheels():
    def straight(error):
        fx = Effects(dynamics=DynamicsRandomization(wheel_radius=U(error)))
        reads, poses, *_ = run(fx, world=bare_world())
        return reads, poses
    r0, p0 = straight(0.0)
    r5, p5 = straight(0.05)
    d0, d5 = (np.hypot(*p[-1, :2]) for p in (p0, p5))
    assert d5 == pytest.approx(1.05 * d0, rel=0.02)  # 5 % more ground per turn
    assert r5[-1, 8:] == pytest.approx(r0[-1, 8:], rel=0.02)  # the wheels turned as before


def test_a_longer_axle_turns_slower():
    def heading(error):
        fx = Effects(dynamics=DynamicsRandomization(axle_length=U(error)))
        return run(fx, world=bare_world())[1]
    h0, h10 = heading(0.0), heading(0.10)
    turn0, turn10 = (np.unwrap(h[:, 2])[-1] - np.unwrap(h[:, 2])[0] for h in (h0, h10))
    assert turn10 == pytest.approx(turn0 / 1.10, rel=0.05)


def test_every_effect_on_is_reproducible_and_differs_from_none():
    a = run(everything())
    b = run(everything())
    assert all(np.array_equal(x, y) for x, y in zip(a[:3], b[:3], strict=True))
    assert a[3] == b[3]
    assert not np.array_equal(a[0], run(Effects())[0])


def test_the_same_seed_gives_one_trajectory_in_both_schemes_with_every_effect_on():
    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask

    world = dataclasses.replace(load_world("nav_all_random"), effects=everything())
    actions = np.random.default_rng(0).uniform(-1, 1, (150, 2)).astype(np.float32)
    runs = []
    for scheme in ("single-process", "two-process"):
        env = make(NavigationTask, world, scheme, max_episode_steps=60)
        try:
            obs, info = env.reset(seed=4)
            out = [obs, info["randomization"]]
            for a in actions:
                obs, r, term, trunc, info = env.step(a)
                out.append((obs.tolist(), r, term, trunc))
                if term or trunc:
                    obs, info = env.reset()
                    out += [obs, info["randomization"]]
        finally:
            env.close()
        runs.append(out)
    assert len(runs[0]) == len(runs[1])
    for x, y in zip(*runs, strict=True):
        assert np.array_equal(x, y) if isinstance(x, np.ndarray) else x == y
    masses = [x["EPUCK"]["mass"] for x in runs[0] if isinstance(x, dict)]
    assert len(masses) >= 3 and len(set(masses)) == len(masses)  # drawn anew per episode


WORLD = """
name = "fx"
[[robot]]
model = "epuck"
def = "EPUCK"
controller = "robot_controller.controllers.epuck_navigation:EpuckNavigationController"
position = [0.0, 0.0]
"""


def parse(extra: str):
    import tomllib

    return parse_world(tomllib.loads(WORLD + extra), "fx.toml")


@pytest.mark.parametrize("extra, message", [
    ("[randomize.dynamics]\nmass = [1.2, 0.8]",
     "fx.toml: randomize.dynamics.mass: got [1.2, 0.8]; expected [lo, hi] with lo <= hi"),
    ("[randomize.dynamics]\nwheel_radius = [-0.6, 0.05]",
     "fx.toml: randomize.dynamics.wheel_radius: uniform [-0.6, 0.05] reaches [-0.6, 0.05]; "
     "expected values within [-0.5, 0.5]"),
    ("[randomize.dynamics]\nsensor_gain = {normal = [1.0, 0.5]}",
     "fx.toml: randomize.dynamics.sensor_gain: normal [1, 0.5] 3 std around the mean reach "
     "[-0.5, 2.5]; expected values within [0, 10]"),
    ("[randomize.dynamics]\nfriction = [0.5, 1.5]",
     "fx.toml: randomize.dynamics.friction: unknown key; expected one of mass, floor_friction"),
    ("[effects.latency]\npacket_loss = 1.5",
     "fx.toml: effects.latency.packet_loss: got 1.5; expected a number <= 1.0"),
    ("[effects.latency]\nobservation_ms = 40",
     "fx.toml: effects.latency.observation_ms: 40 is not a multiple of "
     "basic_time_step_ms=32; expected a multiple of 32 (or observation_steps)"),
    ("[effects.latency]\nobservation_steps = 1\nobservation_jitter_steps = 2",
     "fx.toml: effects.latency.observation_jitter_steps: 2 steps of jitter around a delay "
     "of 1; expected a jitter of at most the delay (1 steps)"),
    ("[effects.sensors]\nbits = 40", "fx.toml: effects.sensors.bits: got 40; expected an ADC"),
    ("[effects.actuators]\ndead_band = -1",
     "fx.toml: effects.actuators.dead_band: got -1; expected a number >= 0.0"),
])
def test_a_bad_effect_is_an_error_naming_the_file_the_key_and_the_allowed_range(extra, message):
    with pytest.raises(WorldError) as e:
        parse(extra)
    assert str(e.value).startswith(message), str(e.value)


def test_wheel_errors_need_a_robot_with_wheels():
    from worlds.loader import load_world as load

    cartpole = load("cartpole").path.read_text()
    import tomllib

    data = tomllib.loads(cartpole)
    data.setdefault("randomize", {})["dynamics"] = {"wheel_radius": [-0.05, 0.05]}
    with pytest.raises(WorldError, match=r"randomize.dynamics.wheel_radius: robot\[0\] .* has "
                       "no wheels declared"):
        parse_world(data, "cartpole.toml")


def test_the_world_file_keys_parse_into_the_effects():
    w = parse("""
[effects.latency]
observation_ms = 96
observation_jitter_steps = 1
packet_loss = 0.1
[effects.actuators]
resolution = 0.00628
[effects.sensors]
bits = 12
[randomize.dynamics]
floor_friction = [0.5, 1.5]
sensor_gain = {loguniform = [0.9, 1.1]}
""")
    fx = w.effects
    assert fx.latency == Latency(observation_steps=3, observation_jitter_steps=1,
                                 packet_loss=0.1)
    assert fx.actuators.resolution == 0.00628 and fx.sensors.bits == 12
    assert fx.dynamics.floor_friction == Distribution("uniform", 0.5, 1.5)
    assert fx.dynamics.sensor_gain == Distribution("loguniform", 0.9, 1.1)


def test_an_encoder_bias_in_the_world_reads_as_zenbots_slam_applies_its_flag():
    """The calibration error of ``zenbots slam --encoder-bias`` moved into the world file:
    the left encoder reads 1 + b of its turns, the right 1 - b."""
    fx = Effects(sensors=SensorEffects(encoder_bias=0.02))
    base, poses, *_ = run(Effects(), world=bare_world())
    biased, biased_poses, *_ = run(fx, world=bare_world())
    assert biased[:, 8] == pytest.approx(base[:, 8] * 1.02)
    assert biased[:, 9] == pytest.approx(base[:, 9] * 0.98)
    assert np.array_equal(biased_poses, poses)  # the motion is the same


def test_a_urdf_robot_declares_its_wheels_in_the_world_file():
    import tomllib

    text = load_world("slam_room").path.read_text()
    data = tomllib.loads(text)
    robot = data["robot"][0]
    assert robot.pop("wheels")  # the bundled lidar robot's worlds declare them
    data["effects"] = {"sensors": {"encoder_bias": 0.02}}
    with pytest.raises(WorldError, match="effects.sensors.encoder_bias: robot.* has no wheels"):
        parse_world(dict(data), str(load_world("slam_room").path))
    robot["wheels"] = ["left wheel motor", "right wheel motor", "left wheel sensor",
                       "right wheel sensor"]
    w = parse_world(data, str(load_world("slam_room").path))
    assert w.robots[0].wheels[2] == "left wheel sensor"
    robot["wheels"] = ["left wheel motor", "right wheel motor", "left wheel sensor", "lidar"]
    with pytest.raises(WorldError, match=r"robot\[0\].wheels: a Lidar, not a PositionSensor"):
        parse_world(data, str(load_world("slam_room").path))


def test_control_jitter_varies_the_physics_per_step_and_not_the_clock():
    import pybullet as pb

    w = dataclasses.replace(load_world("nav_all_random"),
                            effects=Effects(latency=Latency(control_jitter=0.2)))
    with Simulator(w) as sim:
        sim.reset(seed=0)
        steps = []
        for _ in range(20):
            sim.step()
            steps.append(pb.getPhysicsEngineParameters(physicsClientId=sim.client)
                         ["fixedTimeStep"])
        assert sim.getTime() == pytest.approx(20 * 0.032)  # the controller's clock: nominal
    assert all(0.032 * 0.8 <= s <= 0.032 * 1.2 for s in steps) and len(set(steps)) == 20
    _, poses, *_ = run(Effects())
    _, jittered, *_ = run(Effects(latency=Latency(control_jitter=0.2)))
    assert not np.array_equal(poses, jittered)  # the robot moved for other durations


def test_a_randomised_light_changes_the_camera_image_and_nothing_else():
    import base64

    from worlds.loader import load_world as load

    def frames(fx):
        w = dataclasses.replace(load("lidar_nav"), effects=fx)
        out = []
        with Simulator(w) as sim:
            for seed in (1, 2):
                sim.reset(seed=seed, sense=False)
                r = next(iter(sim.robots.values()))
                r.enabled.update({"camera", "lidar"})
                sim.sense()
                img = np.frombuffer(base64.b64decode(r.readings["camera"]), np.uint8)
                out.append((img.astype(float).mean(), r.readings["lidar"],
                            sim.randomization))
        return out
    plain = frames(Effects())
    dark = frames(Effects(dynamics=DynamicsRandomization(light=Distribution.fixed(0.3))))
    bright = frames(Effects(dynamics=DynamicsRandomization(light=Distribution.fixed(2.0))))
    for p, d, b in zip(plain, dark, bright, strict=True):
        assert d[0] < p[0] and d[0] < b[0]  # darker with less light
        assert d[1] == p[1] == b[1]  # the lidar sees the same
    r = next(iter(dark[0][2].values()))
    assert r["light"] == 0.3 and -180 <= r["light_azimuth_deg"] <= 180


def test_make_takes_wheel_effects_for_a_robot_whose_world_declares_its_wheels():
    """The lidar robot's [[robot]] table names its wheels: make() accepts wheel errors for
    it, as its world file would, and still refuses them for the cart-pole."""
    from supervisor_env.registration import with_effects

    fx = {"dynamics": {"wheel_radius": [-0.05, 0.05]}}
    assert with_effects(load_world("lidar_nav"), fx).effects.needs_wheels
    with pytest.raises(ValueError, match="need robots with wheels; .* have none"):
        with_effects(load_world("cartpole"), fx)

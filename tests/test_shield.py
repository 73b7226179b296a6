"""Safety shields (supervisor_env/shield.py): a rule on the robot's own IR readings caps the
forward gas before the robot applies the action, in both schemes."""

import gymnasium as gym
import numpy as np
import pytest

import zenbots  # noqa: F401  (registers the envs)
from supervisor_env.shield import (
    CRUISE_IR,
    CRUISE_TOF_MM,
    IR_PAIRS,
    SWEEP_SLOW_M,
    SWEEP_STOP_M,
    TOF_SLOW_MM,
    TOF_STOP_MM,
    ShieldAction,
    cruise,
    cruise_ir_tof_sweep_shield,
    ir_shield,
    ir_tof_shield,
    ir_tof_sweep_shield,
)
from supervisor_env.tasks.mapping_navigation import SWEEP_OBS_M, TOF_OBS_MM


def frame(ir=(0.0,) * 8, distance=0.5, bearing=0.0):
    return np.array([*ir, distance, bearing], np.float32)


def near(sensor: int, proximity: float) -> np.ndarray:
    ir = [0.0] * 8
    ir[sensor] = proximity
    return frame(ir)


def test_the_ir_shield_caps_the_gas_by_the_nearest_front_obstacle_and_keeps_the_turn():
    full = np.array([1.0, 0.4], np.float32)
    assert ir_shield(frame(), full) is full  # nothing near: the action itself
    for sensor in (3, 4):  # the back does not stop a forward drive
        assert ir_shield(near(sensor, 1.0), full) is full
    for sensors, slow, stop in IR_PAIRS:
        for sensor in sensors:
            assert ir_shield(near(sensor, slow - 0.01), full) is full  # short of the cap
            stopped = ir_shield(near(sensor, stop + 0.001), full)
            np.testing.assert_array_equal(stopped, np.float32([-1.0, 0.4]))  # turning
            np.testing.assert_array_equal(ir_shield(near(sensor, 1.0), full),
                                          np.float32([-1.0, 0.4]))
        halfway = ir_shield(near(sensors[0], (slow + stop) / 2), full)
        np.testing.assert_allclose(halfway, [0.0, 0.4], atol=1e-6)  # half of full speed
    # the nearest pair rules: the front one stopped, the side one at the same reading not
    (front, _, front_stop), (side, side_slow, _) = IR_PAIRS[0], IR_PAIRS[2]
    assert side_slow > front_stop
    assert ir_shield(near(front[0], front_stop + 0.001), full)[0] == -1.0
    assert ir_shield(near(side[0], front_stop), full) is full
    slow = np.array([-0.5, -1.0], np.float32)  # already under the cap: left alone
    assert ir_shield(near(0, sum(IR_PAIRS[0][1:]) / 2), slow) is slow


def tof_frame(mm: float, ir=(0.0,) * 8) -> np.ndarray:
    """The mapping task's frame with stall_obs and tof_obs: ..., stall, ToF proximity."""
    return np.array([*ir, 0.5, 0.0, 0.0, 1.0 - mm / TOF_OBS_MM], np.float32)


def test_the_tof_shield_also_caps_the_gas_by_the_reading_dead_ahead():
    full = np.array([1.0, -0.3], np.float32)
    assert ir_tof_shield(tof_frame(TOF_OBS_MM), full) is full  # nothing ahead
    assert ir_tof_shield(tof_frame(TOF_SLOW_MM + 1), full) is full
    for mm in (TOF_STOP_MM - 1, 0.0):
        np.testing.assert_array_equal(ir_tof_shield(tof_frame(mm), full),
                                      np.float32([-1.0, -0.3]))  # stopped, turning
    np.testing.assert_allclose(ir_tof_shield(tof_frame((TOF_SLOW_MM + TOF_STOP_MM) / 2),
                                             full), [0.0, -0.3], atol=1e-5)
    # the IR pairs still rule when they see nearer
    ir = [0.0] * 8
    ir[7] = 1.0
    np.testing.assert_array_equal(ir_tof_shield(tof_frame(TOF_OBS_MM, ir), full),
                                  np.float32([-1.0, -0.3]))


def test_the_sweep_shield_also_caps_the_gas_by_the_free_travel_ahead():
    def frame(free_m, mm=TOF_OBS_MM, ir=(0.0,) * 8):
        return np.array([*ir, 0.5, 0.0, 1.0 - mm / TOF_OBS_MM, 1.0 - free_m / SWEEP_OBS_M],
                        np.float32)

    full = np.array([1.0, 0.6], np.float32)
    assert ir_tof_sweep_shield(frame(SWEEP_OBS_M), full) is full
    assert ir_tof_sweep_shield(frame(SWEEP_SLOW_M + 0.001), full) is full
    for free in (SWEEP_STOP_M - 0.001, 0.0):
        np.testing.assert_array_equal(ir_tof_sweep_shield(frame(free), full),
                                      np.float32([-1.0, 0.6]))
    np.testing.assert_allclose(ir_tof_sweep_shield(frame((SWEEP_SLOW_M + SWEEP_STOP_M) / 2),
                                                   full), [0.0, 0.6], atol=1e-5)
    np.testing.assert_array_equal(ir_tof_sweep_shield(frame(SWEEP_OBS_M, mm=0.0), full),
                                  np.float32([-1.0, 0.6]))  # the ToF still rules


def sweep_frame(free_m=SWEEP_OBS_M, mm=TOF_OBS_MM, ir=(0.0,) * 8) -> np.ndarray:
    """The mapping task's frame with stall, ToF and sweep: ..., ToF, free travel."""
    return np.array([*ir, 0.5, 0.0, 0.0, 1.0 - mm / TOF_OBS_MM, 1.0 - free_m / SWEEP_OBS_M],
                    np.float32)


def test_cruise_gives_full_gas_only_where_every_sensor_ahead_sees_clear():
    eased = np.array([0.2, -0.4], np.float32)
    np.testing.assert_array_equal(cruise(sweep_frame(), eased), np.float32([1.0, -0.4]))
    full = np.array([1.0, 0.3], np.float32)
    assert cruise(sweep_frame(), full) is full  # at full gas already: the action itself
    side = [0.0] * 8
    side[2] = side[5] = 0.9  # a corridor's walls alongside do not stop the cruise
    np.testing.assert_array_equal(cruise(sweep_frame(ir=side), eased), np.float32([1.0, -0.4]))
    front = [0.0] * 8
    front[7] = CRUISE_IR
    for frame_ in (sweep_frame(free_m=SWEEP_OBS_M - 0.005), sweep_frame(mm=CRUISE_TOF_MM),
                   sweep_frame(ir=front)):
        assert cruise(frame_, eased) is eased  # anything seen ahead: the policy's gas


def test_behind_cruise_the_shield_keeps_the_last_word():
    eased = np.array([-0.5, 0.1], np.float32)
    np.testing.assert_array_equal(cruise_ir_tof_sweep_shield(sweep_frame(), eased),
                                  np.float32([1.0, 0.1]))
    # the free travel short, so no cruise, and the sweep shield stops it
    stopped = cruise_ir_tof_sweep_shield(sweep_frame(free_m=SWEEP_STOP_M / 2), eased)
    np.testing.assert_array_equal(stopped, np.float32([-1.0, 0.1]))
    # the side pair at a scrape: cruise would go, the IR shield stops it
    side = [0.0] * 8
    side[2] = IR_PAIRS[2][2] + 0.01
    np.testing.assert_array_equal(cruise_ir_tof_sweep_shield(sweep_frame(ir=side), eased),
                                  np.float32([-1.0, 0.1]))


def test_a_shield_is_bound_to_where_the_task_keeps_what_it_reads():
    from supervisor_env.shield import check_shield
    from supervisor_env.tasks.mapping_navigation import MappingNavigationTask

    task = MappingNavigationTask(ir_obs="linear", reverse=False, stall_obs=300, tof_obs=True,
                                 sweep_obs=True)
    assert task.extras == {"stall": 10, "tof": 11, "sweep": 12}
    rule = check_shield("ir+tof+sweep", task)
    assert rule.keywords == {"tof": 11, "sweep": 12}
    obs = np.zeros(13, np.float32)
    obs[12] = 1.0  # the free travel used up; the stall value and the ToF clear
    assert rule(obs, np.array([1.0, 0.0], np.float32))[0] == -1.0
    assert check_shield("ir+tof", task).keywords == {"tof": 11}
    assert check_shield("cruise+ir+tof+sweep", task).keywords == {"tof": 11, "sweep": 12}
    with pytest.raises(ValueError, match=r"shield='ir\+tof\+sweep' reads the observation's "
                                         r"sweep value; give the mapping task tof_obs=True "
                                         r"and sweep_obs=True"):
        check_shield("ir+tof+sweep", MappingNavigationTask(ir_obs="linear", reverse=False,
                                                           tof_obs=True))


def wall_end_world(tmp_path) -> str:
    """map_nav_mixed_tof_obs's robot facing the 2 cm end of a 30 cm wall dead ahead,
    the target beyond it: the end passes between the front IR beams."""
    from worlds.loader import DATA_DIR

    text = (DATA_DIR / "map_nav_mixed_tof_obs.toml").read_text().split("[randomize")[0]
    text = text.replace("position = [0.35, 0.35]", "position = [0.40, 0.0]").replace(
        "position = [-0.35, -0.35]\nyaw_deg = 45", "position = [-0.35, 0.0]\nyaw_deg = 0")
    text = text.replace("[target]", "[[obstacle]]\ndef = \"WALL_END\"\nshape = \"box\"\n"
                        "size = [0.30, 0.02, 0.10]\nposition = [0.0, 0.0]\n\n[target]")
    path = tmp_path / "wall_end.toml"
    path.write_text(text + '[supervisor]\ntask = "zenbots/EpuckMapping-v0"\n'
                    'controller = "supervisor_env.controllers.episodes"\n')
    return str(path)


def drive_straight(world: str, shield, steps: int = 120, scheme="single-process") -> dict:
    env = gym.make("zenbots/EpuckMapping-v0", world=world, scheme=scheme,
                   ir_obs="linear", reverse=False, tof_obs=True, shield=shield)
    try:
        obs, _ = env.reset(seed=0)
        seen = {"collision": False, "front": 0.0, "tof": 0.0, "observations": [obs]}
        for _ in range(steps):
            obs, _, term, trunc, info = env.step(np.array([1.0, 0.0], np.float32))
            seen["observations"].append(obs)
            seen["front"] = max(seen["front"], float(obs[[0, 7]].max()))
            seen["tof"] = max(seen["tof"], float(obs[-1]))
            if term or trunc:
                seen["collision"] = bool(info["collision"])
                break
        return seen
    finally:
        env.close()


def test_the_tof_shield_stops_at_a_wall_end_the_ir_shield_drives_into(tmp_path):
    world = wall_end_world(tmp_path)
    ir_only = drive_straight(world, "ir")
    assert ir_only["collision"] and ir_only["front"] < 0.2  # the front beams never saw it
    with_tof = drive_straight(world, "ir+tof")
    assert not with_tof["collision"]
    assert with_tof["tof"] > 1.0 - TOF_SLOW_MM / TOF_OBS_MM  # stopped within its slow zone
    # the reading crosses the wire as it is: the two-process run is bit-identical
    remote = drive_straight(world, "ir+tof", scheme="two-process")
    assert len(remote["observations"]) == len(with_tof["observations"])
    for x, y in zip(with_tof["observations"], remote["observations"], strict=True):
        np.testing.assert_array_equal(x, y)


class Recorder(gym.Env):
    """Observations are the e-puck frame with ps0 at 0, 1, 0, 1, ...; records actions."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (10,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    def __init__(self):
        self.actions, self.t = [], 0

    def reset(self, *, seed=None, options=None):
        self.t = 0
        return near(0, 0.0), {}

    def step(self, action):
        self.actions.append(np.array(action))
        self.t += 1
        return near(0, float(self.t % 2)), 0.0, False, False, {}


def test_the_shield_reads_the_observation_the_action_answers():
    env = ShieldAction(Recorder(), ir_shield)
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(np.zeros(2, np.float32))
    env.reset()
    go = np.array([1.0, 0.0], np.float32)
    _, _, _, _, info = env.step(go)  # answers a clear front
    assert not info["shielded"] and env.unwrapped.actions[-1][0] == 1.0
    _, _, _, _, info = env.step(go)  # answers ps0 touching
    assert info["shielded"] and env.unwrapped.actions[-1][0] == -1.0
    env.reset()
    _, _, _, _, info = env.step(go)  # a reset's observation starts again
    assert not info["shielded"]


def drive_at_the_target(shield, scheme="single-process", steps=400) -> dict:
    """Full gas, turning towards the target, on row 3's world: its box stands on the
    straight line to the target."""
    env = gym.make("zenbots/EpuckNavigation-v0", world="nav_fixed_obstacles", scheme=scheme,
                   ir_obs="linear", reverse=False, shield=shield)
    try:
        obs, _ = env.reset(seed=0)
        seen = {"observations": [obs], "collision": False, "shielded": 0, "front": 0.0}
        for _ in range(steps):
            obs, _, term, trunc, info = env.step(
                np.array([1.0, np.clip(3.0 * obs[9], -1, 1)], np.float32))
            seen["observations"].append(obs)
            seen["shielded"] += info.get("shielded", False)
            seen["front"] = max(seen["front"], float(obs[[0, 1, 6, 7]].max()))
            if term or trunc:
                seen["collision"] = bool(info["collision"])
                break
        return seen
    finally:
        env.close()


def test_behind_the_shield_a_robot_driven_at_a_box_stops_short_of_it():
    assert drive_at_the_target(None)["collision"]  # without it, the robot hits the box
    shielded = drive_at_the_target("ir")
    assert not shielded["collision"]
    assert shielded["shielded"] > 0 and shielded["front"] < 1.0  # stopped near, not on it


def test_the_shield_is_bit_identical_in_both_schemes():
    a = drive_at_the_target("ir", "single-process", steps=150)["observations"]
    b = drive_at_the_target("ir", "two-process", steps=150)["observations"]
    assert len(a) == len(b) == 151
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)


def test_a_shield_the_task_cannot_feed_is_refused_by_name():
    with pytest.raises(ValueError, match=r"shield='nope': expected one of ir"):
        gym.make("zenbots/EpuckNavigation-v0", scheme="single-process", ir_obs="linear",
                 reverse=False, shield="nope")
    with pytest.raises(ValueError, match=r"shield='ir' reads .* task CartPoleTask"):
        gym.make("zenbots/CartPole-v0", scheme="single-process", shield="ir")
    with pytest.raises(ValueError, match=r"shield='ir\+tof' reads the observation's tof "
                                         r"value; give the mapping task tof_obs=True"):
        gym.make("zenbots/EpuckMapping-v0", scheme="single-process", ir_obs="linear",
                 reverse=False, shield="ir+tof")
    with pytest.raises(ValueError, match=r"shield='ir' commands the forward-only drive"):
        gym.make("zenbots/EpuckNavigation-v0", scheme="single-process", ir_obs="linear",
                 shield="ir")


def test_the_drive_probe_at_full_gas_where_clear_is_the_cruise_rule():
    """experiments/drive_probe.py's ``--floor 1 --gate clear`` raises the gas as
    :func:`cruise` does, on the newest frame of a 3-frame stack."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "experiments" / "drive_probe.py"
    spec = importlib.util.spec_from_file_location("drive_probe", path)
    probe = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(probe)
    rng = np.random.default_rng(0)
    raised_count = 0
    for _ in range(200):
        frames = [sweep_frame(free_m=rng.choice([SWEEP_OBS_M, 0.05]),
                              mm=rng.choice([TOF_OBS_MM, 50.0]),
                              ir=rng.choice([0.0, 0.3], 8)) for _ in range(3)]
        action = rng.uniform(-1, 1, 2).astype(np.float32)
        raised = probe.raised(lambda obs, a=action: a, 1.0, "clear", 9.0)
        got = raised(np.concatenate(frames))
        np.testing.assert_array_equal(got, cruise(frames[-1], action))
        raised_count += bool(got[0] != action[0])
    assert 0 < raised_count < 200  # both clear and seen-ahead frames were drawn

"""Safety shields (supervisor_env/shield.py): a rule on the robot's own IR readings caps the
forward gas before the robot applies the action, in both schemes."""

import gymnasium as gym
import numpy as np
import pytest

import zenbots  # noqa: F401  (registers the envs)
from supervisor_env.shield import IR_PAIRS, ShieldAction, ir_shield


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
    with pytest.raises(ValueError, match=r"shield='ir' commands the forward-only drive"):
        gym.make("zenbots/EpuckNavigation-v0", scheme="single-process", ir_obs="linear",
                 shield="ir")

"""Several robots in one world, two-process: one step server, every robot's packet read
by name, and the death of any robot ends the wait (issue 20)."""

import time

import numpy as np
import pytest
from gymnasium import spaces

from supervisor_env import SupervisorCSV
from transport import PeerDiedError

WORLD = """
name = "two_epucks"
[simulation]
basic_time_step_ms = 32
physics_step_ms = 4
[arena]
size = [1.0, 1.0]
[[robot]]
def = "LEFT"
model = "epuck"
controller = "robot_controller.controllers.epuck_navigation:EpuckNavigationController"
position = [-0.25, 0.0]
[[robot]]
def = "RIGHT"
model = "epuck"
controller = "robot_controller.controllers.epuck_navigation:EpuckNavigationController"
position = [0.25, 0.0]
yaw_deg = 180
"""


class TwoRobots(SupervisorCSV):
    """Both robots get the same [gas, wheel]; the observation is both IR rings."""

    def __init__(self, world, **kw):
        super().__init__(world, **kw)
        self.observation_space = spaces.Box(0, 4095, (16,), np.float32)
        self.action_space = spaces.Box(-1, 1, (2,), np.float32)

    def get_observations(self):
        return np.array([*self.receive_values(False, "LEFT"),
                         *self.receive_values(False, "RIGHT")], np.float32)

    def get_reward(self, action):
        return 0.0

    def is_terminated(self):
        return False

    def get_info(self):
        return {}


@pytest.fixture
def world(tmp_path):
    path = tmp_path / "two_epucks.toml"
    path.write_text(WORLD)
    return path


def test_two_robots_step_in_lockstep_and_each_is_read_by_name(world):
    env = TwoRobots(world)
    try:
        first, _ = env.reset(seed=0)
        assert first.shape == (16,)
        for _ in range(50):  # drive both forward: they face each other and close in
            obs, *_ = env.step(np.array([1.0, 0.0], np.float32))
        front = [0, 7, 8, 15]  # ps0 and ps7 of each ring
        assert np.all(obs[front] > 1.5 * first[front])  # each sees the other coming
        x_left = env.getFromDef("LEFT").getPosition()[0]
        x_right = env.getFromDef("RIGHT").getPosition()[0]
        assert -0.25 < x_left < x_right < 0.25  # both moved, in the same steps
        assert abs(x_left + x_right) < 0.005  # the same distance: the steps were shared
        assert env.stale == 0
        with pytest.raises(ValueError, match="no such robot"):
            env.wait_packet(robot="MIDDLE")
    finally:
        env.close()


def test_the_death_of_the_second_robot_ends_the_wait_named(world):
    env = TwoRobots(world)
    try:
        env.reset(seed=0)
        env.step(np.zeros(2, np.float32))  # both packets of this step read: none will come
        env.processes["RIGHT"].popen.kill()
        t = time.monotonic()
        with pytest.raises(PeerDiedError, match="RIGHT"):
            env.wait_packet(timeout=20)  # from any robot: RIGHT's death ends it
        assert time.monotonic() - t < 10  # its lease, not the 20 s timeout
        with pytest.raises(PeerDiedError, match="RIGHT"):
            env.step(np.zeros(2, np.float32))
    finally:
        env.close()

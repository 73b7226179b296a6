"""The two-process scheme with real controller processes: equivalence with the
single-process scheme, the timing contract, gymnasium's checker and peer failures."""

import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from conftest import cartpole, nav_single, nav_two
from transport import MalformedMessageError, PeerDiedError, PeerTimeoutError, TransportConfig
from transport.auth import write_credentials

RESET = "reset"


def rollout(env, actions, seed, resets=()):
    """(obs, reward, terminated, truncated) of every step; resets on episode end and at
    the step indices in ``resets``."""
    obs, _ = env.reset(seed=seed)
    out = [(RESET, obs)]
    for i, a in enumerate(actions):
        if i in resets:
            obs, _ = env.reset()
            out.append((RESET, obs))
        obs, r, term, trunc, _ = env.step(a)
        out.append((obs, r, term, trunc))
        if term or trunc:
            obs, _ = env.reset()
            out.append((RESET, obs))
    return out


def assert_identical(a, b):
    assert len(a) == len(b)
    for i, (x, y) in enumerate(zip(a, b, strict=True)):
        assert np.array_equal(x[1], y[1]), f"step {i}: {x[1]} != {y[1]}"
        assert (x[0] is RESET and y[0] is RESET) or (
            np.array_equal(x[0], y[0]) and x[2:] == y[2:]), i


@pytest.mark.parametrize("world", ["nav_all_random", "nav_random_obstacles"])
def test_two_process_equals_single_process(world):
    rng = np.random.default_rng(7)  # mostly forward, so some episodes end in a collision
    actions = np.stack([rng.uniform(0.3, 1, 700), rng.uniform(-0.3, 0.3, 700)], 1)
    actions = actions.astype(np.float32)
    kw = dict(max_episode_steps=120)
    single = nav_single(world, **kw)
    a = rollout(single, actions, seed=11, resets=(30, 31))
    single.close()
    two = nav_two(world, **kw)
    try:
        b = rollout(two, actions, seed=11, resets=(30, 31))
        stale = two.stale
    finally:
        two.close()
    assert_identical(a, b)
    assert sum(1 for x in a if x[0] is RESET) >= 6  # several full episodes
    assert any(x[2] for x in a if x[0] is not RESET)  # some terminated
    assert stale == 0


def test_cartpole_two_process_equals_single_process():
    actions = np.random.default_rng(3).uniform(-1, 1, (300, 1)).astype(np.float32)
    single = cartpole()
    a = rollout(single, actions, seed=2)
    single.close()
    two = cartpole("two-process")
    try:
        b = rollout(two, actions, seed=2)
    finally:
        two.close()
    assert_identical(a, b)


def test_the_observation_answers_this_steps_action():
    """No delay: the first spinning step already turns the bearing to the target."""
    env = nav_two("nav_fixed_empty")
    try:
        env.reset(seed=0)
        bearings = [env.step(np.zeros(2, np.float32))[0][9] for _ in range(5)]
        turned = env.step(np.array([0.0, 1.0], np.float32))[0][9]
    finally:
        env.close()
    still = max(abs(b - bearings[0]) for b in bearings)
    assert abs(turned - bearings[-1]) > 0.005 > still * 10


@pytest.mark.parametrize("make", [lambda: nav_two("nav_all_random"),
                                  lambda: cartpole("two-process")])
def test_check_env_two_process(make):
    env = make()
    try:
        check_env(env, skip_render_check=True)
    finally:
        env.close()


def test_close_ends_the_controller_cleanly():
    env = nav_two("nav_fixed_empty")
    env.reset(seed=0)
    env.step(np.zeros(2, np.float32))
    proc = env.processes["EPUCK"]
    env.close()
    assert proc.exitcode == 0


def test_killed_robot_gives_a_named_error_within_two_seconds():
    env = nav_two("nav_fixed_empty")
    try:
        env.reset(seed=0)
        for _ in range(10):
            env.step(np.array([0.5, 0.0], np.float32))
        os.kill(env.processes["EPUCK"].pid, signal.SIGKILL)
        t = time.monotonic()
        with pytest.raises(PeerDiedError, match="'EPUCK' died"):
            for _ in range(1000):
                env.step(np.array([0.5, 0.0], np.float32))
        assert time.monotonic() - t < 2.0
    finally:
        env.close()


def test_hung_robot_times_out():
    env = nav_two("nav_fixed_empty", transport=TransportConfig.listener(
        timeout_s=1.0), controllers={"EPUCK": "controllers:HangController"})
    try:
        env.reset(seed=0)
        t = time.monotonic()
        with pytest.raises(PeerTimeoutError, match="within 1 s"):
            for _ in range(10):
                env.step(np.zeros(2, np.float32))
        assert time.monotonic() - t < 3.0
    finally:
        env.close()


def test_controller_that_crashes_at_start_is_reported_at_once():
    t = time.monotonic()
    with pytest.raises(PeerDiedError, match="CrashAtStartController.*exited with code 1"):
        nav_two("nav_fixed_empty",
                                  controllers={"EPUCK": "controllers:CrashAtStartController"})
    assert time.monotonic() - t < 15.0


@pytest.mark.parametrize("ref, error, words", [
    ("controllers:GarbageController", MalformedMessageError,
     r"field 2 of message on zenbots/\w+/radio/EPUCK from 'EPUCK' \(episode 1, step 0\) is "
         "not a number"),
    ("controllers:WrongCountController", ValueError, "robot sent 5 values"),
])
def test_malformed_observation_is_a_clear_error(ref, error, words):
    env = nav_two("nav_fixed_empty", controllers={"EPUCK": ref})
    try:
        with pytest.raises(error, match=words):
            env.reset(seed=0)
    finally:
        env.close()


def test_external_controller_joins_with_zenbots_robot():
    cfg = TransportConfig.listener()
    robot = subprocess.Popen(
        [sys.executable, "-m", "zenbots", "robot", "--world", "nav_fixed_empty",
         "--credentials", str(write_credentials(cfg.connector("EPUCK"))), "--timeout", "30"],
        stderr=subprocess.PIPE, text=True)
    try:  # a peer whose endpoint is not up yet keeps retrying, so the robot may start first
        env = nav_two("nav_fixed_empty", transport=cfg, external=True,
                                        join_timeout=60)
        try:
            assert env.processes == {}  # nothing launched: the robot is external
            obs, _ = env.reset(seed=0)
            for _ in range(20):
                obs, *_ = env.step(np.array([1.0, 0.0], np.float32))
            assert obs[8] < 0.68  # it drove towards the target
        finally:
            env.close()
        _, err = robot.communicate(timeout=20)
    finally:
        robot.kill()
    assert robot.returncode == 0, err
    assert "EPUCK" in err and "the simulation ended" in err


def test_sb3_trains_on_the_two_process_env():
    from stable_baselines3 import DDPG

    env = nav_two("nav_random_empty", max_episode_steps=200)
    try:
        model = DDPG("MlpPolicy", env, learning_starts=300, batch_size=64, seed=0,
                     policy_kwargs={"net_arch": [64, 64]}, verbose=0)
        model.learn(total_timesteps=1500)
        assert model.num_timesteps == 1500 and model.replay_buffer.size() == 1500
        action, _ = model.predict(env.reset(seed=1)[0], deterministic=True)
        assert env.action_space.contains(action)
    finally:
        env.close()


LEAKY = """
import numpy as np
import gymnasium as gym
import zenbots
from transport import TransportConfig, ZenohBus
bus = ZenohBus(TransportConfig.listener())
bus.subscribe(bus.prefix + "/x", lambda data, key: None)  # a callback subscriber, never closed
env = gym.make("zenbots/EpuckNavigation-v0", world="nav_fixed_empty")
env.reset(seed=0)
env.step(np.zeros(2, np.float32))
print("done", flush=True)
"""


def test_no_hang_at_exit_even_without_close():
    """zenoh hangs an exit with an open callback session; zenbots closes it at exit."""
    r = subprocess.run([sys.executable, "-c", LEAKY], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == "done", r.stderr


class DeepbotsStyle:
    """A deepbots-style supervisor written by hand against the bundled controller."""

    def __init__(self, world="nav_fixed_empty", **kw):
        from gymnasium import spaces

        super().__init__(world, **kw)
        self.observation_space = spaces.Box(0.0, 5000.0, (8,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), dtype=np.float32)

    def get_reward(self, action):
        return -float(np.hypot(*self.getFromDef("EPUCK").getPosition()[:2]))

    def is_done(self):
        return bool(self.simulator.robots["EPUCK"].collided)

    def get_info(self):
        return None


def test_the_deepbots_style_still_works_in_both_schemes():
    """Subclass SupervisorCSV (or RobotSupervisor) and write the methods: the task is then
    the user's, the controller the world's."""
    from robot_controller.controllers.epuck_navigation import IR_NAMES
    from supervisor_env import RobotSupervisor, SupervisorCSV

    class Two(DeepbotsStyle, SupervisorCSV):
        def get_observations(self):
            return np.array(self.handle_receiver(), np.float32)

    class One(DeepbotsStyle, RobotSupervisor):
        def __init__(self, *a, **kw):
            super().__init__(*a, **kw)
            self.ir = [self.getDevice(n) for n in IR_NAMES]
            for s in self.ir:
                s.enable(self.timestep)
            self.wheels = [self.getDevice(f"{s} wheel motor") for s in ("left", "right")]
            for m in self.wheels:
                m.setPosition(float("inf"))

        def get_observations(self):
            return np.array([s.getValue() for s in self.ir], np.float32)

        def apply_action(self, action):
            left, right = (float(a) * 6.28 for a in (action[0] - action[1],
                                                      action[0] + action[1]))
            self.wheels[0].setVelocity(max(-6.28, min(6.28, left)))
            self.wheels[1].setVelocity(max(-6.28, min(6.28, right)))

    for cls in (Two, One):
        env = cls(max_episode_steps=50)
        try:
            check_env(env, skip_render_check=True)
            obs, info = env.reset(seed=0)
            assert info == {} and obs.shape == (8,)
            r0 = env.step(np.array([1.0, 0.0], np.float32))[1]
            for _ in range(10):
                _, r, *_ = env.step(np.array([1.0, 0.0], np.float32))
            assert r != r0  # the robot moved
        finally:
            env.close()

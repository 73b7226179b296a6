"""Residual actions (supervisor_env/residual.py): the policy's action on top of a
hand-written controller's, in both schemes, from the observation alone."""

import gymnasium as gym
import numpy as np
import pytest

import zenbots  # noqa: F401  (registers the envs)
from supervisor_env.residual import ResidualAction, follow


def frame(ir=(0.0,) * 8, distance=0.5, bearing=0.0):
    return np.array([*ir, distance, bearing], np.float32)


def test_the_follower_turns_to_the_way_and_away_from_what_is_near():
    gas, wheel = follow(frame(bearing=0.2))
    assert wheel > 0 and gas > -1  # way to the left: turn left, driving on
    assert follow(frame(bearing=-0.2))[1] < 0
    left = [0.0] * 8
    left[5] = left[6] = 0.8  # ps5, ps6: the left side near a wall
    assert follow(frame(ir=left))[1] < 0  # turns right, away from it
    right = [0.0] * 8
    right[1] = right[2] = 0.8
    assert follow(frame(ir=right))[1] > 0
    front = [0.0] * 8
    front[0] = front[7] = 1.0  # touching ahead: no forward drive
    assert follow(frame(ir=front))[0] == -1.0
    assert follow(frame(bearing=0.6))[0] == -1.0  # way behind: turn on the spot
    assert follow(frame())[0] == 1.0 and follow(frame())[1] == 0.0  # clear and aligned


class Recorder(gym.Env):
    """Observations 0, 1, 2, ...; records the actions it is given."""

    observation_space = gym.spaces.Box(-np.inf, np.inf, (1,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)

    def __init__(self):
        self.actions, self.t = [], 0

    def reset(self, *, seed=None, options=None):
        self.t = 0
        return np.array([0.0], np.float32), {}

    def step(self, action):
        self.actions.append(np.array(action))
        self.t += 1
        return np.array([self.t], np.float32), 0.0, False, False, {}


def test_the_action_is_added_to_the_prior_of_the_observation_it_answers():
    env = ResidualAction(Recorder(), lambda obs: np.array([0.1 * obs[0], -0.5], np.float32))
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(np.zeros(2))
    env.reset()
    _, _, _, _, info = env.step(np.array([0.2, 0.1], np.float32))  # answers obs 0
    np.testing.assert_allclose(env.unwrapped.actions[-1], [0.2, -0.4], atol=1e-6)
    np.testing.assert_allclose(info["prior_action"], [0.0, -0.5])
    env.step(np.array([0.0, 0.0], np.float32))  # answers obs 1
    np.testing.assert_allclose(env.unwrapped.actions[-1], [0.1, -0.5], atol=1e-6)
    env.step(np.array([1.0, -1.0], np.float32))  # the sum is clipped onto the space
    np.testing.assert_allclose(env.unwrapped.actions[-1], [1.0, -1.0])
    env.reset()
    env.step(np.zeros(2, np.float32))  # a reset's observation starts again
    np.testing.assert_allclose(env.unwrapped.actions[-1], [0.0, -0.5])


def make(scheme="single-process", **kw):
    return gym.make("zenbots/EpuckMapping-v0", world="map_nav_mixed_tof", scheme=scheme,
                    difficulty="easy", ir_obs="linear", reverse=False,
                    reward="progress_time", history=3, prior="follow", **kw)


def rollout(env, seed: int, steps: int, action) -> list:
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for _ in range(steps):
        obs, r, term, trunc, info = env.step(action)
        out.append((obs, r, info["prior_action"]))
        if term or trunc:
            break
    return out


def test_make_wraps_the_task_env_inside_the_frame_stack_in_both_schemes():
    zero = np.zeros(2, np.float32)
    runs = {}
    for scheme in ("single-process", "two-process"):
        env = make(scheme)
        try:
            inner = env.env
            while not isinstance(inner, ResidualAction):
                inner = inner.env
            assert type(inner.env).__name__.startswith("Task")  # on the task env itself
            runs[scheme] = rollout(env, 3, 40, zero)
            # with a zero residual the env applies the follower's action for the latest
            # frame of the stacked observation (10 values: stall_obs is off here)
            for (obs, _, _), (_, _, base) in zip(runs[scheme][1:], runs[scheme][2:], strict=False):
                np.testing.assert_array_equal(base, follow(obs[-10:]))
        finally:
            env.close()
    a, b = runs["single-process"], runs["two-process"]
    assert len(a) == len(b) > 10
    # the schemes are bit-identical
    for (oa, ra, pa), (ob, rb, pb) in zip(a[1:], b[1:], strict=True):
        np.testing.assert_array_equal(oa, ob)
        assert ra == rb
        np.testing.assert_array_equal(pa, pb)


def test_the_same_seed_gives_the_same_residual_episode():
    env = make()
    try:
        act = np.array([0.3, -0.2], np.float32)
        first, second = rollout(env, 7, 60, act), rollout(env, 7, 60, act)
        assert len(first) == len(second)
        for (oa, ra, _), (ob, rb, _) in zip(first[1:], second[1:], strict=True):
            np.testing.assert_array_equal(oa, ob)
            assert ra == rb
    finally:
        env.close()


def test_a_prior_the_task_cannot_feed_is_refused_by_name():
    with pytest.raises(ValueError, match=r"prior='nope': expected one of follow"):
        gym.make(
            "zenbots/EpuckMapping-v0", world="map_nav_mixed_tof", scheme="single-process",
            ir_obs="linear", prior="nope")
    with pytest.raises(ValueError, match=r"prior='follow' reads .* task CartPoleTask"):
        gym.make("zenbots/CartPole-v0", scheme="single-process", prior="follow")
    with pytest.raises(ValueError, match=r"ir_obs='linear'"):  # raw IR is not proximity
        gym.make("zenbots/EpuckMapping-v0", world="map_nav_mixed_tof",
                 scheme="single-process", prior="follow", reverse=False)
    # with reverse on, the follower's gas -1 (a stop) would drive backwards at full speed
    with pytest.raises(ValueError, match=r"forward-only drive .* reverse=True"):
        gym.make("zenbots/EpuckMapping-v0", world="map_nav_mixed_tof",
                 scheme="single-process", prior="follow", ir_obs="linear")

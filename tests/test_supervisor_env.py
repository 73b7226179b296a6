"""The supervisor side in one process: the SupervisorEnv contract, RobotSupervisor, tasks."""

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from conftest import cartpole, nav_single
from robot_controller.controllers.epuck_navigation import wheel_velocities
from supervisor_env import (
    CSVSupervisorEnv,
    DeepbotsSupervisorEnv,
    EmitterReceiverSupervisorEnv,
    RobotSupervisor,
    RobotSupervisorEnv,
    SupervisorCSV,
    SupervisorEmitterReceiver,
    SupervisorEnv,
)
from supervisor_env.tasks.navigation import REWARDS, StepState


class Bare(SupervisorEnv):
    """A supervisor without spaces and with deepbots' None info."""

    def get_observations(self):
        return np.zeros(1, np.float32)

    def get_reward(self, action):
        return 0.0

    def get_info(self):
        return None


def test_deepbots_aliases():
    assert DeepbotsSupervisorEnv is SupervisorEnv
    assert EmitterReceiverSupervisorEnv is SupervisorEmitterReceiver
    assert CSVSupervisorEnv is SupervisorCSV and RobotSupervisorEnv is RobotSupervisor


def test_spaces_are_required_and_step_needs_reset():
    env = Bare("nav_fixed_empty")
    with pytest.raises(RuntimeError, match="before reset"):
        env.step(np.zeros(1))
    with pytest.raises(TypeError, match="observation_space is not set"):
        env.reset()
    env.observation_space = 4  # deepbots' int: named, with where it is accepted
    with pytest.raises(TypeError, match=r"observation_space is 4 \(builtins.int\).*"
                                        "zenbots.deepbots"):
        env.reset()
    env.observation_space = gym.spaces.Box(-1, 1, (1,))
    env.action_space = gym.spaces.Box(-1, 1, (2,))
    obs, info = env.reset(seed=0)
    assert info == {}  # None from get_info becomes a valid info dict
    with pytest.raises(NotImplementedError, match="no robot link"):
        env.step(np.zeros(2))
    env.close()


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="render_mode='human'"):
        Bare("nav_fixed_empty", render_mode="human")
    with pytest.raises(ValueError, match="timestep=40"):
        Bare("nav_fixed_empty", timestep=40)


@pytest.fixture
def nav():
    env = nav_single("nav_fixed_empty", render_mode="rgb_array")
    yield env
    env.close()


def test_reset_returns_a_real_observation(nav):
    obs, info = nav.reset(seed=0)
    assert obs.shape == (10,) and obs.dtype == np.float32 and nav.observation_space.contains(obs)
    assert np.all(obs[:8] > 0)  # real IR values, not a placeholder of zeros
    # robot (-0.35, -0.35) facing 45 deg, target (0.35, 0.35): straight ahead, 0.99 m away
    assert obs[8] == pytest.approx(math.hypot(0.7, 0.7) / math.hypot(1, 1), abs=1e-3)
    assert obs[9] == pytest.approx(0.0, abs=1e-3)
    assert info["distance"] == pytest.approx(0.99, abs=1e-2) and info["success"] is False


def test_driving_straight_reaches_the_target_with_the_seed_reward(nav):
    nav.reset(seed=0)
    rewards = []
    for _ in range(400):
        obs, r, terminated, truncated, info = nav.step(np.array([1.0, 0.0], np.float32))
        rewards.append(r)
        if terminated or truncated:
            break
    assert terminated and not truncated and info["success"]
    assert rewards[-1] == 500.0 and all(-1.0 < r < 0 for r in rewards[:-1])
    assert info["distance"] < nav.task.threshold
    assert 200 < info["episode_steps"] < 320  # ~0.94 m at 0.128 m/s = 230 steps


def _drive_into_the_box(**options):
    """Full gas straight ahead on row 3 until the episode ends: its last reward, whether it
    terminated, its info."""
    env = nav_single("nav_fixed_obstacles", **options)
    env.reset(seed=0)
    for _ in range(600):
        _, r, terminated, truncated, info = env.step(np.array([1.0, 0.0], np.float32))
        if terminated or truncated:
            break
    env.close()
    return r, terminated, info


def test_collision_terminates_with_minus_ten():
    r, terminated, info = _drive_into_the_box()
    assert terminated and info["collision"] and r == -10.0


def test_collision_cost_sets_the_reward_of_a_crash():
    rewards = {}
    for cost in (None, 100.0, 0):
        r, _, info = _drive_into_the_box(reward="progress_time", clearance=0.4, **(
            {} if cost is None else {"collision_cost": cost}))
        assert info["collision"]
        rewards[cost] = r
    assert rewards == {None: -10.0, 100.0: -100.0, 0: 0.0}
    for bad in (-1.0, float("nan"), "high"):
        with pytest.raises(ValueError, match="collision_cost=.*expected a cost >= 0"):
            nav_single("nav_fixed_empty", collision_cost=bad)


def test_time_penalty_sets_what_a_step_costs():
    """A step out of collision costs ``time_penalty`` in place of the preset's 0.01 (0 for
    the other presets); bad values are refused by name."""
    def first_reward(**options) -> float:
        env = nav_single("nav_fixed_empty", reward="progress_time", **options)
        env.reset(seed=0)
        r = env.step(np.zeros(2, np.float32))[1]
        env.close()
        return r

    base = first_reward()
    assert first_reward(time_penalty=0.05) == pytest.approx(base - 0.04, abs=1e-9)
    assert first_reward(time_penalty=0.0) == pytest.approx(base + 0.01, abs=1e-9)
    for bad in (-0.1, float("inf"), "slow"):
        with pytest.raises(ValueError, match="time_penalty=.*expected a cost >= 0"):
            nav_single("nav_fixed_empty", time_penalty=bad)


def test_truncation_at_the_step_limit():
    env = nav_single("nav_fixed_empty", max_episode_steps=5)
    env.reset(seed=0)
    flags = [env.step(np.zeros(2, np.float32))[2:4] for _ in range(5)]
    env.close()
    assert flags == [(False, False)] * 4 + [(False, True)]


def test_collision_need_not_terminate():
    env = nav_single("nav_fixed_obstacles", terminate_on_collision=False,
                                         max_episode_steps=400)
    env.reset(seed=0)
    hits = 0
    for _ in range(400):
        _, r, terminated, truncated, info = env.step(np.array([1.0, 0.0], np.float32))
        hits += info["collision"]
        assert not terminated or info["success"]
        if truncated:
            break
    env.close()
    assert hits > 1


def test_action_mapping_and_reward_presets():
    assert wheel_velocities(1.0, 0.0, 6.28) == (6.28, 6.28)
    assert wheel_velocities(0.0, 1.0, 6.28) == (-6.28, 6.28)  # wheel > 0 turns left
    assert wheel_velocities(1.0, 1.0, 2.0) == (0.0, 2.0)  # clipped per wheel
    seed = REWARDS["seed"]
    assert seed(StepState(0.3, 0.3, True, False)) == -10.0
    assert seed(StepState(0.01, 0.02, False, True)) == 500.0
    assert seed(StepState(0.3, 0.31, False, False)) == -0.3
    with pytest.raises(ValueError, match="reward='nope'"):
        nav_single("nav_fixed_empty", reward="nope")


def test_action_shape_is_checked(nav):
    nav.reset(seed=0)
    with pytest.raises(ValueError, match=r"action of shape \(3,\), expected \(2,\)"):
        nav.step(np.zeros(3))
    with pytest.raises(ValueError, match="not finite"):
        nav.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="not finite"):
        nav.step(np.array([np.inf, 0.0], np.float32))


def test_the_checks_follow_a_reassigned_space(nav):
    """The per-step checks keep each space's bounds; a new space, or new bounds on the
    same space, are checked as they now are."""
    import gymnasium as gym

    env = nav.unwrapped
    nav.reset(seed=0)
    nav.step(np.array([0.5, 0.5], np.float32))
    assert env.actions_clipped == 0
    env.action_space = gym.spaces.Box(-0.25, 0.25, (2,), np.float32)
    nav.step(np.array([0.5, 0.5], np.float32))
    assert env.actions_clipped == 1
    env.action_space.high = np.full(2, 1.0, np.float32)
    nav.step(np.array([0.5, 0.5], np.float32))
    assert env.actions_clipped == 1
    before = env.observations_out_of_bounds
    space = env.observation_space
    env.observation_space = gym.spaces.Box(space.low, space.low, space.shape, space.dtype)
    nav.step(np.array([0.5, 0.5], np.float32))
    assert env.observations_out_of_bounds == before + 1


def test_render_is_a_top_view_with_the_target(nav):
    nav.reset(seed=0)
    frame = nav.render()
    assert frame.shape == (320, 320, 3) and frame.dtype == np.uint8
    red = (frame[:, :, 0] > 200) & (frame[:, :, 1] < 80) & (frame[:, :, 2] < 80)
    rows, cols = np.nonzero(red)
    assert red.sum() > 20
    from worlds.render import world_to_pixel
    col, row = world_to_pixel(0.35, 0.35, (1.0, 1.0))
    assert abs(cols.mean() - col) < 4 and abs(rows.mean() - row) < 4


def test_same_seed_same_episode():
    def run(seed):
        env = nav_single("nav_all_random")
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(1)
        out = [obs]
        for _ in range(80):
            out.append(env.step(rng.uniform(-1, 1, 2).astype(np.float32))[0])
        env.close()
        return np.array(out)
    a, b, c = run(5), run(5), run(6)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


@pytest.mark.parametrize("make", [
    lambda: nav_single("nav_all_random"),
    lambda: cartpole(),
])
def test_check_env_single_process(make):
    env = make()
    check_env(env, skip_render_check=True)
    env.close()


def test_cartpole_task():
    env = cartpole()
    obs, info = env.reset(seed=0)
    assert obs.shape == (4,) and obs[1] == 0.0 and obs[3] == 0.0
    assert abs(info["pole_angle"]) <= 0.05 and info["pole_angle"] != 0.0
    steps = 0
    while True:  # no action: the tilted pole falls
        obs, r, terminated, truncated, info = env.step(np.zeros(1, np.float32))
        steps += 1
        assert r == 1.0
        if terminated or truncated:
            break
    env.close()
    assert terminated and abs(info["pole_angle"]) > math.radians(15) and steps < 200


class Minimal(RobotSupervisor):
    def __init__(self):
        super().__init__("nav_fixed_empty")
        self.observation_space = gym.spaces.Box(0, 5000, (1,))
        self.action_space = gym.spaces.Box(-1, 1, (1,))
        self.ps0 = self.getDevice("ps0")
        self.ps0.enable(self.timestep)
        self.motor = self.getDevice("left wheel motor")

    def get_observations(self):
        return np.array([self.ps0.getValue()], np.float32)

    def get_reward(self, action):
        return 0.0

    def get_info(self):
        return {}

    def apply_action(self, action):
        self.motor.setPosition(float("inf"))
        self.motor.setVelocity(float(action[0]) * 6.0)


def test_robot_supervisor_uses_the_device_api():
    env = Minimal()
    obs, _ = env.reset(seed=0)
    assert obs[0] > 0  # sensors enabled in __init__ are read at reset
    env.step(np.array([1.0]))
    assert env.simulator.robots["EPUCK"].motors["left wheel motor"].velocity == 6.0
    with pytest.raises(KeyError, match="no device 'lidar'"):
        env.getDevice("lidar")
    env.close()


def test_a_seeded_episode_is_the_same_in_a_fresh_env_and_after_others():
    def episode(env, seed):
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for a in np.random.default_rng(0).uniform(-1, 1, (40, 2)).astype(np.float32):
            out.append(env.step(a)[0])
        return np.array(out)

    fresh = nav_single("nav_random_obstacles")
    a = episode(fresh, 9)
    fresh.close()
    used = nav_single("nav_random_obstacles")
    episode(used, 1)
    episode(used, 2)
    b = episode(used, 9)
    used.close()
    assert np.array_equal(a, b)


def test_forward_only_drive_never_reverses():
    env = nav_single("nav_fixed_empty", reverse=False)
    assert env.task.command(np.array([-1.0, 0.5], np.float32)) == [0.0, 0.5]
    assert env.task.command([1.0, 0.0]) == [1.0, 0.0]
    env.reset(seed=0)
    x0 = env.getFromDef("EPUCK").getPosition()[:2]
    for _ in range(20):
        env.step(np.array([-1.0, 0.0], np.float32))  # full "reverse": stands still
    x1 = env.getFromDef("EPUCK").getPosition()[:2]
    env.close()
    assert math.dist(x0, x1) < 1e-3


def test_proximity_inverts_the_ir_lookup_table():
    from supervisor_env.tasks.navigation import CLEARANCE_MARGIN, proximity
    from worlds.epuck import IR_LOOKUP

    far = IR_LOOKUP[-1][1]  # the value at the end of the range: nothing there
    assert proximity([far] * 8) == 0.0
    assert proximity([far] * 7 + [4095.0]) == 1.0  # one sensor touching decides
    at = {d: raw for d, raw, _ in IR_LOOKUP}
    assert proximity([at[0.02]] + [far] * 7) == pytest.approx(1 - 0.02 / CLEARANCE_MARGIN)
    assert proximity([at[0.05]] + [far] * 7) == 0.0  # outside the margin
    values = [proximity([v]) for v in np.linspace(far, 4095.0, 50)]
    assert values == sorted(values)  # nearer never costs less


def test_clearance_term_costs_exactly_weight_times_proximity():
    """Same seed, same actions: the two rewards differ by 0.5 * proximity on every step
    that does not collide, and the robot does run into the margin."""
    from supervisor_env.tasks.navigation import proximity

    envs = [nav_single("nav_fixed_obstacles", reward="progress_time",
                                           clearance=c, terminate_on_collision=False,
                                           max_episode_steps=300) for c in (0.0, 0.5)]
    for env in envs:
        env.reset(seed=3)
    near = 0
    for _ in range(300):
        (_, r0, *_, info), (_, r1, *_) = (env.step(np.array([1.0, 0.0], np.float32))
                                          for env in envs)
        p = proximity(envs[0].controller.ir())
        near += p > 0
        assert r0 - r1 == pytest.approx(0.0 if info["collision"] else 0.5 * p, abs=1e-9)
    for env in envs:
        env.close()
    assert near > 5
    with pytest.raises(ValueError, match="clearance=-1"):
        nav_single("nav_fixed_empty", clearance=-1.0)


def test_linear_ir_observation_is_linear_in_distance():
    from supervisor_env.tasks.navigation import IR_OBS
    from worlds.epuck import IR_LOOKUP

    raws = [raw for _, raw, _ in IR_LOOKUP]
    np.testing.assert_allclose(IR_OBS["linear"](raws), [1 - d / 0.07 for d, _, _ in IR_LOOKUP],
                               atol=1e-12)
    assert IR_OBS["linear"]([0.0])[0] == 0.0 and IR_OBS["linear"]([5000.0])[0] == 1.0
    env = nav_single("nav_fixed_obstacles", ir_obs="linear")
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    np.testing.assert_allclose(obs[:8], IR_OBS["linear"](env.controller.ir()), atol=1e-6)
    env.close()
    with pytest.raises(ValueError, match="ir_obs='log'"):
        nav_single("nav_fixed_empty", ir_obs="log")


def test_history_stacks_the_last_frames_with_gymnasiums_wrapper():
    env = nav_single("nav_fixed_obstacles", ir_obs="linear", history=3)
    one = nav_single("nav_fixed_obstacles", ir_obs="linear")
    assert env.observation_space.shape == (30,)
    obs, _ = env.reset(seed=2)
    ref, _ = one.reset(seed=2)
    np.testing.assert_array_equal(obs, np.tile(ref, 3))  # reset fills the older slots
    frames = [ref, ref]
    for t in range(5):
        a = np.array([1.0, 0.3 * (-1) ** t], np.float32)
        obs, *_ = env.step(a)
        ref, *_ = one.step(a)
        frames.append(ref)  # oldest first, as FrameStackObservation stacks
        assert env.observation_space.contains(obs)
        np.testing.assert_array_equal(obs, np.concatenate(frames[-3:]))
    obs, _ = env.reset(seed=4)  # a new episode forgets the old one
    ref, _ = one.reset(seed=4)
    np.testing.assert_array_equal(obs, np.tile(ref, 3))
    env.close()
    one.close()
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match="history="):
            nav_single("nav_fixed_empty", history=bad)


def test_smoothness_term_costs_the_action_change_and_shows_the_last_action():
    """Same seed, same random actions: the rewards differ by exactly
    smooth * |a_t - a_t-1|_1 / 2 (zeros before the first), and the observation ends with
    the action just applied."""
    kw = {"reward": "progress_time", "ir_obs": "linear", "terminate_on_collision": False}
    env = nav_single("nav_fixed_obstacles", smooth=0.1, **kw)
    ref = nav_single("nav_fixed_obstacles", **kw)
    assert env.observation_space.shape == (12,)
    obs, _ = env.reset(seed=5)
    o_ref, _ = ref.reset(seed=5)
    np.testing.assert_array_equal(obs, np.concatenate([o_ref, [0.0, 0.0]]))
    rng, previous = np.random.default_rng(0), np.zeros(2)
    for _ in range(40):
        a = rng.uniform(-1, 1, 2).astype(np.float32)
        (obs, r, *_), (o_ref, r_ref, *_) = env.step(a), ref.step(a)
        np.testing.assert_array_equal(obs, np.concatenate([o_ref, a]))
        assert r_ref - r == pytest.approx(0.05 * np.abs(a - previous).sum(), abs=1e-6)
        previous = a
    obs, _ = env.reset(seed=6)  # a new episode starts from zeros again
    np.testing.assert_array_equal(obs[-2:], [0.0, 0.0])
    env.close()
    ref.close()
    with pytest.raises(ValueError, match="smooth=-0.1"):
        nav_single("nav_fixed_empty", smooth=-0.1)


def test_body_clearance_term_uses_the_true_gap():
    from supervisor_env.tasks.navigation import BODY_MARGIN

    kw = {"reward": "progress_time", "terminate_on_collision": False, "max_episode_steps": 300}
    env = nav_single("nav_fixed_obstacles", clearance=0.5,
                                         clearance_from="body", **kw)
    ref = nav_single("nav_fixed_obstacles", **kw)
    env.reset(seed=3)
    ref.reset(seed=3)
    near = 0
    for _ in range(300):
        (_, r, *_, info), (_, r_ref, *_) = (e.step(np.array([1.0, 0.0], np.float32))
                                            for e in (env, ref))
        sim = env.simulator
        gap = sim.clearance(sim.robots["EPUCK"], BODY_MARGIN)
        near += gap < BODY_MARGIN
        cost = 0.0 if info["collision"] else 0.5 * min(1.0, 1.0 - gap / BODY_MARGIN)
        assert r_ref - r == pytest.approx(cost, abs=1e-9)
    assert near > 5
    env.close()
    ref.close()
    with pytest.raises(ValueError, match="clearance_from='lidar'"):
        nav_single("nav_fixed_empty", clearance_from="lidar")

"""zenbots.deepbots: deepbots programs run with import changes only. Each element of the
migration guide (docs/deepbots.md), in both schemes where it applies, with zenbots' own
code of the tutorials' shape (tests/deepbots_port/)."""

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

from transport import MalformedMessageError, format_csv, parse_csv
from worlds import Simulator, bundled_worlds, load_world

PORT = Path(__file__).parent / "deepbots_port"


@pytest.mark.parametrize("world", ["world.toml", "world_rs.toml"])
def test_tutorial_shaped_programs_run_under_zenbots_run(world):
    """The emitter-receiver pair (a robot_controller.py beside it) and the robot-supervisor
    program, named in copies of the bundled cartpole world, run to the end."""
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", str(PORT / world), "--", "3"],
                       capture_output=True, text=True, timeout=240, cwd=PORT)
    assert r.returncode == 0, r.stderr
    scores = [float(line.split()[-1]) for line in r.stdout.splitlines()
              if line.startswith("Episode #")]
    assert len(scores) == 3 and min(scores) > 150  # the bang-bang policy balances


class _Task:
    """The tutorial's task methods, shared by the deepbots-style envs below."""

    def get_default_observation(self):
        return [0.0] * 4

    def get_reward(self, action=None):
        return 1

    def is_done(self):
        return abs(self.angle()) > 0.2618

    def get_info(self):
        return None


@pytest.fixture
def er_env(monkeypatch):
    from zenbots.deepbots.supervisor import CSVSupervisorEnv

    monkeypatch.setenv("ZENBOTS_WORLD", str(PORT / "world.toml"))

    class Sup(_Task, CSVSupervisorEnv):
        def __init__(self):
            super().__init__()
            self.observation_space, self.action_space = 4, 2
            self.robot = self.getFromDef("ROBOT")
            self.message = None

        def get_observations(self):
            self.message = self.handle_receiver()
            return [self.robot.getPosition()[0], 0.0, self.angle(), 0.0]

        def angle(self):
            return float(self.message[0]) if self.message else 0.0

    env = Sup()
    yield env
    env.close()


@pytest.fixture
def rs_env(monkeypatch):
    from zenbots.deepbots.supervisor import RobotSupervisorEnv

    monkeypatch.setenv("ZENBOTS_WORLD", str(PORT / "world_rs.toml"))

    class One(_Task, RobotSupervisorEnv):
        def __init__(self):
            super().__init__(time_step=64)
            self.observation_space, self.action_space = 4, 2
            self.robot = self.getSelf()
            self.pole = self.getDevice("polePosSensor")
            self.pole.enable(self.timestep)
            self.wheels = [self.getDevice(f"wheel{i}") for i in range(1, 5)]

        def get_observations(self):
            return [self.robot.getPosition()[0], 0.0, self.angle(), 0.0]

        def angle(self):
            return self.pole.getValue()

        def apply_action(self, action):
            for w in self.wheels:
                w.setPosition(float("inf"))
                w.setVelocity(5.0 if int(action[0]) == 0 else -5.0)

    env = One()
    yield env
    env.close()


@pytest.mark.parametrize("which", ["er_env", "rs_env"])
def test_gym_era_step_and_reset(which, request):
    env = request.getfixturevalue(which)
    assert env.reset() == [0.0] * 4  # get_default_observation, as deepbots
    out = env.step([0])
    assert len(out) == 4
    obs, reward, done, info = out
    assert len(obs) == 4 and reward == 1.0 and done is False and info is None
    assert isinstance(env.timestep, int)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        assert env.get_timestep() == env.timestep
    assert any(issubclass(x.category, DeprecationWarning) for x in w)
    x0 = env.getFromDef("ROBOT").getPosition()[0]
    for _ in range(10):
        env.step([0])
    assert env.getFromDef("ROBOT").getPosition()[0] != x0  # the cart follows its wheels
    assert env.getFromDef("POLE_ENDPOINT").getPosition()[2] > 0.9
    assert env.render(mode="rgb_array").shape[2] == 3 and env.render(mode="human") is None
    env.simulationResetPhysics()
    assert np.allclose(env.getFromDef("ROBOT").getVelocity(), 0.0)
    field = env.getFromDef("ROBOT").getField("translation")
    field.setSFVec3f([0.1, 0.05, 0.04])
    assert field.getSFVec3f() == pytest.approx([0.1, 0.05, 0.04], abs=1e-9)
    rotation = env.getFromDef("ROBOT").getField("rotation")
    rotation.setSFRotation([0, 0, 1, 0.5])
    assert rotation.getSFRotation()[3] == pytest.approx(0.5, abs=1e-6)
    env.simulationReset()
    assert env.getFromDef("ROBOT").getPosition() == pytest.approx([0.0, 0.0, 0.04], abs=1e-6)


def test_robot_supervisor_keeps_its_robot_when_self_robot_is_rebound(rs_env):
    assert rs_env.timestep == 64  # time_step=, deepbots 0.1's spelling
    assert rs_env.robot.getDef() == "ROBOT"  # the node getSelf() gave
    rs_env.reset()
    rs_env.step([1])
    assert rs_env.pole.getValue() == rs_env.pole.getValue()  # a real reading, not NaN


def test_robots_are_robots_and_messages_are_strings():
    from robot_controller.robot import hosting
    from supervisor_env import RobotSupervisor
    from zenbots.deepbots.robots import CSVRobot
    from zenbots.deepbots.robots.controllers.robot_emitter_receiver_csv import (
        RobotEmitterReceiverCSV,
    )

    got = []

    class New(CSVRobot):
        def create_message(self):
            return (1.5, "word", np.float32(2.0))  # a tuple and numpy: accepted

        def use_message_data(self, message):
            got.append(message)

    class Old(RobotEmitterReceiverCSV):
        def create_message(self):
            return "3,4"

        def use_message_data(self, message):
            got.append(message)

    class Host(RobotSupervisor):
        observation_space = action_space = None

        def get_observations(self):
            return None

        def get_reward(self, action):
            return 0.0

        def get_info(self):
            return {}

        def apply_action(self, action):
            pass

    host = Host("cartpole")
    try:
        with hosting(host._local_robot):
            new, old = New(), Old()
        assert new.getDevice("polePosSensor").getNodeType() == "PositionSensor"  # a Robot
        assert old.robot.getPositionSensor("polePosSensor") is not None  # 0.1: self.robot
        assert old.robot.getEmitter("emitter") is old.emitter
        from transport import Emitter

        new.receiver.queue.clear()
        Emitter(host._local_robot._bus, node="supervisor").send(b"7,go")  # from elsewhere
        new.handle_receiver()
        assert got == [["7", "go"]]
        from zenbots.deepbots._classes import _csv

        assert _csv(new.create_message(), "m") == "1.5,word,2.0"
        with pytest.raises(MalformedMessageError, match="value 1"):
            _csv(["a", "b,c"], "m")
    finally:
        host.close()


def test_words_travel_as_words_in_the_native_csv():
    assert parse_csv(format_csv([1.25, "left", 3]), words=True) == [1.25, "left", 3.0]
    with pytest.raises(MalformedMessageError, match="field 1 of message is not a number"):
        parse_csv("1,left")
    with pytest.raises(MalformedMessageError, match="value 1"):
        format_csv([1.0, "a,b"])
    with pytest.raises(MalformedMessageError, match="value 0"):
        format_csv([object()])


def test_wrappers(tmp_path, er_env, capsys):
    from zenbots.deepbots.supervisor.wrappers.keyboard_printer import KeyboardPrinter
    from zenbots.deepbots.supervisor.wrappers.tensorboard_wrapper import TensorboardLogger

    env = TensorboardLogger(KeyboardPrinter(er_env), log_dir=str(tmp_path), v_action=2,
                            v_observation=2, v_reward=2)
    env.reset()
    assert "RESET" in capsys.readouterr().out
    done = False
    while not done:
        _, _, done, _ = env.step([0 if env.angle() > 0 else 1])
    assert "Done" in capsys.readouterr().out
    env.reset()
    env.flush()
    events = list(tmp_path.glob("events.out.tfevents.*"))
    assert events and b"Rewards/Per_Global_Step" in events[0].read_bytes()  # tensorboardX tags
    assert env.observation_space == 4  # attributes reach the wrapped env


def test_0_1_supervisor_env_with_its_own_step():
    """deepbots 0.1: SupervisorEnv leaves step to you; ``self.supervisor`` is the Webots
    supervisor, with getFromDef and step(ms)."""
    from zenbots.deepbots.supervisor.controllers.supervisor_env import SupervisorEnv

    class Mine(SupervisorEnv):
        def __init__(self):
            super().__init__(world="nav_fixed_empty")
            self.observation_space, self.action_space = 2, 2

        def get_observations(self):
            return self.supervisor.getFromDef("EPUCK").getPosition()[:2]

        def get_reward(self, action):
            return 0.0

        def is_done(self):
            return False

        def get_info(self):
            return {}

        def step(self, action):
            self.supervisor.getFromDef("EPUCK").setVelocity([0.1, 0, 0, 0, 0, 0])
            self.supervisor.step(self.timestep)
            return self.get_observations(), 0.0, False, {}

    env = Mine()
    try:
        start = env.reset()
        obs, *_ = env.step(None)
        assert obs[0] > start[0] and env.simulator.steps == 1
        with pytest.raises(AttributeError, match="no such Webots supervisor call"):
            env.supervisor.wb_nonsense()
    finally:
        env.close()


def test_scene_tree_import_and_remove():
    with Simulator(load_world("nav_fixed_empty"), seed=0) as sim:
        sim.reset(seed=0)
        children = sim.getRoot().getField("children")
        children.importMFNodeFromString(-1, "DEF CRATE Solid { translation 0.2 0.1 0.05 "
                                            "children [ Shape { geometry Box { size 0.1 0.1 "
                                            "0.1 } } ] }")
        assert sim.getFromDef("CRATE").getPosition()[:2] == pytest.approx([0.2, 0.1])
        children.importMFNodeFromString(-1, "DEF CAN Solid { translation -0.2 0 0.05 children "
                                            "[ Shape { geometry Cylinder { height 0.1 radius "
                                            "0.03 } } ] }")
        sim.getFromDef("CAN").remove()
        assert sim.getFromDef("CAN") is None
        sim.step()
        sim.reset(seed=0)  # the world file's world again
        assert sim.getFromDef("CRATE") is None
        with pytest.raises(NotImplementedError, match="supported: 'DEF NAME Solid"):
            children.importMFNodeFromString(-1, "DEF X Robot { }")
        with pytest.raises(NotImplementedError, match="only obstacles can be removed"):
            sim.getFromDef("EPUCK").remove()
        with pytest.raises(NotImplementedError, match="importMFNodeFromString"):
            children.importMFNode(-1, "box.wbo")


@pytest.mark.parametrize("path", bundled_worlds(), ids=lambda p: p.stem)
def test_every_robot_is_where_its_world_says_after_reset(path):
    """The parked-body defect: every robot node comes back from its parking place."""
    world = load_world(path)
    with Simulator(world, seed=0) as sim:
        layout = sim.reset(seed=0)
        for spec, (x, y, _) in zip(world.robots, layout.robots, strict=True):
            pos = sim.getFromDef(spec.def_name).getPosition()
            assert pos[:2] == pytest.approx([x, y], abs=1e-6), spec.def_name
            assert abs(pos[2]) < 0.2, spec.def_name


def test_a_sub_body_cannot_be_moved_on_its_own():
    with Simulator(load_world("cartpole"), seed=0) as sim:
        sim.reset(seed=0)
        with pytest.raises(NotImplementedError, match="move the robot .getFromDef.'ROBOT'"):
            sim.getFromDef("POLE_ENDPOINT").setPosition([0, 0, 1])


def test_gymnasium_api_lets_today_s_sb3_train_a_deepbots_env(monkeypatch):
    """A program written for gym 0.21 and SB3 1.x meets SB3 2.x: ``gymnasium_api(cls)``
    gives its deepbots env gymnasium's reset and step, and SB3's PPO trains on it."""
    from gymnasium.spaces import Box, Discrete
    from stable_baselines3 import PPO

    from zenbots.deepbots.gymnasium_api import gymnasium_api
    from zenbots.deepbots.supervisor import RobotSupervisorEnv

    monkeypatch.setenv("ZENBOTS_WORLD", str(PORT / "world_rs.toml"))

    class Cart(_Task, RobotSupervisorEnv):  # gym 0.21's shape: reset() and a 4-tuple step
        def __init__(self):
            super().__init__()
            self.observation_space = Box(-np.inf, np.inf, (4,), np.float64)
            self.action_space = Discrete(2)
            self.pole = self.getDevice("polePosSensor")
            self.pole.enable(self.timestep)
            self.wheels = [self.getDevice(f"wheel{i}") for i in range(1, 5)]

        def reset(self):
            return super().reset()

        def get_observations(self):
            return [self.getSelf().getPosition()[0], 0.0, self.angle(), 0.0]

        def angle(self):
            return self.pole.getValue()

        def apply_action(self, action):
            for w in self.wheels:
                w.setPosition(float("inf"))
                w.setVelocity(5.0 if int(action) == 0 else -5.0)

    env = gymnasium_api(Cart)()
    try:
        assert type(env).__name__ == "Cart"
        obs, info = env.reset(seed=1)
        assert obs.dtype == np.float64 and obs.shape == (4,) and info == {}
        out = env.step(0)
        assert len(out) == 5 and out[3] is False and out[4] == {}
        PPO("MlpPolicy", env, n_steps=64, batch_size=32, n_epochs=1, seed=0).learn(128)
    finally:
        env.close()


def _noisy_epuck_run(**kw) -> list:
    """21 observations of an e-puck with noisy IR on a randomised start, under the deepbots
    layer (``kw`` to the env)."""
    from zenbots.deepbots.supervisor import RobotSupervisorEnv

    class Epuck(RobotSupervisorEnv):
        def __init__(self, world="nav_all_random", **kw):
            super().__init__(world=world, **kw)
            self.observation_space, self.action_space = 9, 2
            self.ps = [self.getDevice(f"ps{i}") for i in range(8)]
            for p in self.ps:
                p.enable(self.timestep)
            self.wheels = [self.getDevice(f"{s} wheel motor") for s in ("left", "right")]

        def get_observations(self):
            return [p.getValue() for p in self.ps] + [self.getSelf().getPosition()[0]]

        def get_reward(self, action):
            return 0.0

        def is_done(self):
            return False

        def get_info(self):
            return None

        def apply_action(self, action):
            for w, v in zip(self.wheels, action, strict=True):
                w.setPosition(float("inf"))
                w.setVelocity(v)

    env = Epuck(**kw)
    try:
        return [env.reset()] + [env.step([3.0, 2.0])[0] for _ in range(20)]
    finally:
        env.close()


def test_deepbots_runs_repeat_as_webots_runs_do():
    """Webots seeds its random streams with WorldInfo.randomSeed (0 by default), so a
    deepbots program that seeds its own generators repeats its run; so does it here. The
    world's sensor noise and randomised start are the same in two runs without a seed, and
    differ with ``seed=None`` (Webots' randomSeed -1)."""
    run = _noisy_epuck_run
    first = run()
    assert first == run()
    assert len({tuple(x) for x in first}) > 1  # the robot moved and its readings changed
    assert run(seed=None) != run(seed=None)


def test_a_worlds_random_seed_is_webots_randomseed(tmp_path):
    """``[simulation] random_seed`` is WorldInfo.randomSeed: the deepbots layer starts the
    world's streams from it (-1: unseeded), and so does a native env given no seed; a seed
    passed to the env still wins."""
    import worlds
    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask
    from worlds import WorldError

    run = _noisy_epuck_run
    text = (Path(worlds.__file__).parent / "data" / "nav_all_random.toml").read_text()
    assert "basic_time_step_ms = 32\n" in text

    def world(seed) -> str:
        path = tmp_path / f"seed_{seed}.toml"
        path.write_text(text.replace("basic_time_step_ms = 32\n",
                                     f"basic_time_step_ms = 32\nrandom_seed = {seed}\n"))
        return str(path)

    seven, unseeded = world(7), world(-1)
    assert load_world(seven).simulation.random_seed == 7
    assert load_world("nav_all_random").simulation.random_seed is None
    assert run(world=seven) == run(world=seven) == run(seed=7) != run()
    assert run(world=unseeded) != run(world=unseeded)
    assert run(world=unseeded, seed=7) == run(seed=7) == run(world=seven, seed=None)

    def native(path, **kw):
        env = make(NavigationTask, path, "single-process", **kw)
        try:
            return [env.reset()[0]] + [env.step(np.array([0.8, 0.3], np.float32))[0]
                                       for _ in range(10)]
        finally:
            env.close()

    a, b = native(seven), native(seven)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    c, d = native("nav_all_random"), native("nav_all_random")
    assert not all(np.array_equal(x, y) for x, y in zip(c, d, strict=True))
    with pytest.raises(WorldError, match="random_seed.*>= -1"):
        load_world(world(-2))

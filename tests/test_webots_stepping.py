"""Webots' stepping in zenbots.deepbots: the step is a barrier of simulated time, the radio
is queued, and no order of emit and step in user code deadlocks (tests/webots_stepping/
holds the echo robot, which reports its time, how many packets its last step brought and
the last one's text)."""

import pytest

from robot_controller.webots import Supervisor
from zenbots.deepbots.supervisor import CSVSupervisorEnv

HERE = __import__("pathlib").Path(__file__).parent
ECHO = str(HERE / "webots_stepping" / "world.toml")
DT = 0.032


class Echoed(CSVSupervisorEnv):
    """A deepbots supervisor that never sets its spaces (deepbots never reads them)."""

    def __init__(self, **kw):
        super().__init__(world=ECHO, **kw)

    def get_observations(self):
        return self.handle_receiver()

    def get_reward(self, action):
        return 0.0

    def is_done(self):
        return False

    def get_info(self):
        return None

    def step_then_emit(self, *tags):
        """deepworlds' order: advance first (as Webots' Robot.step), then emit."""
        assert super(Supervisor, self).step(self.timestep) == 0
        for tag in tags:
            self.handle_emitter([tag])
        return self.handle_receiver()


@pytest.fixture
def echoed():
    env = Echoed()
    yield env
    env.close()


def seen(message):
    """(robot time in steps, packets its last step brought, last packet's text)."""
    return round(float(message[0]) / DT), int(message[1]), message[2]


def test_a_supervisor_that_steps_before_it_emits_runs_with_webots_delays(echoed):
    """The deadlock of issue 32: deepbots' step-then-emit order. Each message read after
    step k was sent after the robot's step k-1; a tag emitted after step k reaches the
    robot when its step k+1 returns."""
    assert echoed.reset() is None  # no message is queued at the reset (deepbots': None)
    got = [seen(echoed.step_then_emit(str(k))) for k in range(1, 9)]
    for k, (time, count, last) in enumerate(got, start=1):
        assert time == k - 1
        if k >= 3:
            assert (count, last) == (1, str(k - 2))
        else:
            assert (count, last) == (0, "none")
    assert echoed.stale == 0 and echoed.transport_stats["radio_rejected"] == 0


def test_two_packets_a_step_both_arrive_in_order(echoed):
    echoed.reset()
    got = [seen(echoed.step_then_emit(f"{k}a", f"{k}b")) for k in range(1, 6)]
    assert [g[1:] for g in got[2:]] == [(2, f"{k}b") for k in range(1, 4)]


def test_a_supervisor_that_never_emits_still_steps(echoed):
    echoed.reset()
    got = [seen(echoed.step_then_emit()) for _ in range(5)]
    assert got == [(k, 0, "none") for k in range(5)]
    assert echoed.getTime() == pytest.approx(5 * DT)


def test_emit_then_step_is_deepbots_1_0_order(echoed):
    """deepbots 1.0's own ``step``: emit, advance, read. The action sent before step k is
    applied when the robot's step k returns; the supervisor reads that after step k+1."""
    echoed.reset()
    got = [seen(echoed.step([str(k)])[0]) for k in range(1, 6)]
    assert [g[0] for g in got] == [0, 1, 2, 3, 4]
    assert got[0][1:] == (0, "none")
    assert [g[1:] for g in got[1:]] == [(1, str(k)) for k in range(1, 5)]


def test_no_packet_of_an_old_episode_is_read_after_a_reset(echoed):
    echoed.reset()
    for k in range(4):
        echoed.step_then_emit(str(k))
    echoed.reset()
    assert echoed.handle_receiver() is None  # nothing queued at the reset
    time, count, _ = seen(echoed.step_then_emit("x"))
    assert (time, count) == (0, 0)  # the robot's first message of the new episode, and
    # no packet of the old one reached it (a controller keeps running across a reset, as
    # in Webots, so its own memory of the last tag stays)


def test_the_same_seed_gives_the_same_trajectory():
    """Two runs of the cartpole port's robot under Webots' stepping, the same actions and
    seed: the cart's positions are equal to the bit, for both orders of emit and step."""
    def run(order: str) -> list:
        env = _CartSup()
        try:
            env.reset(seed=3)
            xs = []
            for k in range(40):
                action = [k // 5 % 2]
                if order == "step-then-emit":
                    env.supervisor.step(env.timestep)
                    env.handle_emitter(action)
                else:
                    env.step(action)
                xs.append(tuple(env.getFromDef("ROBOT").getPosition()))
            return xs
        finally:
            env.close()

    for order in ("step-then-emit", "emit-then-step"):
        a, b = run(order), run(order)
        assert a == b
        assert len(set(a)) > 20  # the cart moved


class _CartSup(CSVSupervisorEnv):
    def __init__(self):
        super().__init__(world=str(HERE / "deepbots_port" / "world.toml"))

    def get_observations(self):
        return self.handle_receiver()

    def get_reward(self, action):
        return 1.0

    def is_done(self):
        return False

    def get_info(self):
        return None


def test_a_deepworlds_shaped_program_runs_under_zenbots_run_and_ends_cleanly():
    """``from controller import Supervisor, Keyboard``, ``super(Supervisor, self).step``
    before the emit, a KeyboardPrinter subclass reading ``self.keyboard``, the wrappers
    imported from their package, no spaces set, and no ``env.close()``: exit 0, and no
    process prints a traceback or blames another."""
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "zenbots", "run", ECHO, "--timeout", "120"],
                       capture_output=True, text=True, timeout=180, cwd=HERE)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr and "Error" not in r.stderr, r.stderr
    assert "zenbots run:" not in r.stderr, r.stderr  # nothing failed, nothing was stopped
    lines = [x for x in r.stdout.splitlines() if x.startswith("episode")]
    # after 10 steps: the robot's message of step 9, carrying the tag of step 8
    assert lines == [f"episode {e}: time {9 * DT!r} count 1 last tag8" for e in (0, 1)]


def test_zenbots_run_options_may_follow_the_world(tmp_path):
    """``zenbots run W --timeout 1`` is zenbots' timeout, not the program's argument; after
    ``--`` everything is the program's."""
    import subprocess
    import sys

    world = tmp_path / "w.toml"
    (tmp_path / "sleeper.py").write_text("import sys, time\nprint('args', sys.argv[1:], "
                                         "flush=True)\ntime.sleep(30)\n")
    world.write_text((HERE / "webots_stepping" / "world.toml").read_text()
                     .replace('"echo_robot.py"', f'"{HERE / "webots_stepping" / "echo_robot.py"}"')
                     .replace('"deepworlds_supervisor.py"', '"sleeper.py"'))
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", str(world), "--timeout", "1",
                        "--", "--timeout", "7"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 124, r.stderr  # zenbots' timeout stopped it
    assert "args ['--timeout', '7']" in r.stdout


# --- the native task envs with stepping="webots" ----------------------------------------
def test_webots_stepping_is_bit_identical_across_schemes():
    """The same seed and actions give the same trajectory in both schemes, over several
    episodes with resets, and it is not the lockstep's trajectory."""
    import numpy as np
    from test_two_process import RESET, assert_identical, rollout

    from conftest import cartpole, nav_single, nav_two

    rng = np.random.default_rng(7)
    actions = np.stack([rng.uniform(0.3, 1, 400), rng.uniform(-0.3, 0.3, 400)], 1)
    actions = actions.astype(np.float32)
    kw = dict(max_episode_steps=120, stepping="webots")
    runs = {}
    for name, make in (("single", nav_single), ("two", nav_two)):
        env = make("nav_all_random", **kw)
        try:
            runs[name] = rollout(env, actions, seed=11, resets=(30, 31))
        finally:
            env.close()
    assert_identical(runs["single"], runs["two"])
    assert sum(1 for x in runs["two"] if x[0] is RESET) >= 4
    lock = nav_single("nav_all_random", max_episode_steps=120)
    try:
        lockstep = rollout(lock, actions, seed=11, resets=(30, 31))
    finally:
        lock.close()
    assert not np.array_equal(lockstep[5][0], runs["single"][5][0])
    actions = np.random.default_rng(3).uniform(-1, 1, (250, 1)).astype(np.float32)
    a, b = (rollout(env, actions, seed=2) for env in
            (cartpole(stepping="webots"), cartpole("two-process", stepping="webots")))
    assert_identical(a, b)


@pytest.mark.parametrize("scheme", ["single-process", "two-process"])
def test_webots_stepping_delays_the_action_by_one_round(scheme):
    """Lockstep: the action of step k acts during step k. Webots: the controller gets it
    when step k's round ends, so it acts in round k+1 (the e-puck's yaw shows it)."""
    import numpy as np

    from conftest import nav_single, nav_two

    make = nav_single if scheme == "single-process" else nav_two
    spin, stop = np.array([0.0, 1.0], np.float32), np.array([0.0, 0.0], np.float32)
    turned = {}
    for stepping in ("lockstep", "webots"):
        env = make("nav_fixed_empty", stepping=stepping)
        try:
            env.reset(seed=0)
            yaws = [env.unwrapped.getFromDef("EPUCK").pose2d()[2]]
            for a in (spin, stop, stop):
                env.step(a)
                yaws.append(env.unwrapped.getFromDef("EPUCK").pose2d()[2])
        finally:
            env.close()
        turned[stepping] = [abs(b - a) > 0.02 for a, b in zip(yaws[:-1], yaws[1:], strict=True)]
    assert turned["lockstep"][0] and not turned["webots"][0]
    assert turned["webots"][1]  # the spin of step 1 acted in round 2


def test_a_webots_project_layout_hides_no_zenbots_package(tmp_path):
    """A Webots project has worlds/ and controllers/ folders (and deepworlds' have
    utilities.py beside them); the programs still find zenbots' own packages."""
    import shutil
    import subprocess
    import sys

    src = HERE / "webots_stepping"
    for name, program in (("echo", "echo_robot.py"), ("manager", "deepworlds_supervisor.py")):
        (tmp_path / "controllers" / name).mkdir(parents=True)
        shutil.copy(src / program, tmp_path / "controllers" / name / program)
    (tmp_path / "worlds").mkdir()
    (tmp_path / "worlds" / "project.wbt").write_text("#VRML_SIM R2022b utf8\n")
    for package in ("supervisor_env", "transport", "agents"):  # folders that shadow
        (tmp_path / "controllers" / "manager" / package).mkdir()
    world = tmp_path / "worlds" / "world.toml"
    world.write_text((src / "world.toml").read_text()
                     .replace('"echo_robot.py"', '"../controllers/echo/echo_robot.py"')
                     .replace('"deepworlds_supervisor.py"',
                              '"../controllers/manager/deepworlds_supervisor.py"'))
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", str(world), "--timeout", "120"],
                       capture_output=True, text=True, timeout=180, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("count 1 last tag8") == 2


def test_the_lockstep_names_the_order_when_a_supervisor_steps_before_it_emits():
    """The native envs keep the zero-delay lockstep, where deepbots' step-then-emit order
    cannot work: the timeout says so, instead of only blaming the robot."""
    from supervisor_env import SupervisorCSV
    from transport import PeerTimeoutError, TransportConfig

    class Native(SupervisorCSV):
        observation_space = action_space = None

        def get_observations(self):
            return None

        def get_reward(self, action):
            return 0.0

        def get_info(self):
            return {}

    env = Native(ECHO, transport=TransportConfig.listener(timeout_s=2.0))
    try:
        env._begin_episode()
        with pytest.raises(PeerTimeoutError) as e:
            env._advance()  # steps before it emits: the robot waits for the action
    finally:
        env.close()
    assert "in the zero-delay lockstep a supervisor emits before it steps" in str(e.value)
    assert "stepping='webots'" in str(e.value)


@pytest.mark.parametrize("how", ["raise", "kill"])
def test_the_run_names_the_program_that_failed_first(tmp_path, how):
    """A supervisor program that raises (or dies): its own traceback, then zenbots run's
    line naming it; its robot prints no traceback and is not called failed."""
    import subprocess
    import sys

    here = HERE / "webots_stepping"
    end = "raise ValueError('boom')" if how == "raise" else \
        "import os, signal; os.kill(os.getpid(), signal.SIGKILL)"
    (tmp_path / "failing.py").write_text(
        "from zenbots.deepbots.supervisor import CSVSupervisorEnv\n\n\n"
        "class S(CSVSupervisorEnv):\n"
        "    get_observations = get_info = lambda self, *a: None\n"
        "    get_reward = is_done = lambda self, *a: 0\n\n\n"
        f"env = S()\nenv.reset()\nfor _ in range(3):\n    env.step(['x'])\n{end}\n")
    world = tmp_path / "w.toml"
    world.write_text((here / "world.toml").read_text()
                     .replace('"echo_robot.py"', f'"{here / "echo_robot.py"}"')
                     .replace('"deepworlds_supervisor.py"', '"failing.py"'))
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", str(world)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0
    lines = r.stderr.splitlines()
    assert "robot controllers that failed" not in r.stderr, r.stderr
    assert lines[-1].startswith("zenbots run: the physics owner's program") or how == "kill"
    assert r.stderr.count("Traceback") == (1 if how == "raise" else 0), r.stderr
    if how == "raise":
        assert "ValueError: boom" in r.stderr and "exited with code 1" in lines[-1]

"""What a new user's robot and task met (issue 33), each in the shape it was met: a task
with no step limit, recipe options for another task, errors that blamed the wrong process
or hid the traceback, a missing main guard, a wrong-shape message, duplicate device names,
motor limits a URDF does not give, and a missing extra."""

import dataclasses
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import zenbots  # noqa: F401  (registers the tasks)
from supervisor_env import make
from supervisor_env.task import DEFAULT_MAX_EPISODE_STEPS
from worlds import WorldError, load_world
from zenbots.runs import make_env

ROOT = Path(__file__).resolve().parents[1]
MY_ROBOT = ROOT / "examples" / "my_robot"


@pytest.fixture
def my_robot(tmp_path):
    """A copy of examples/my_robot to break."""
    folder = tmp_path / "my_robot"
    shutil.copytree(MY_ROBOT, folder)
    sys.modules.pop("task", None)  # each copy's task.py is imported afresh, and first
    sys.path.insert(0, str(folder))
    yield folder
    sys.modules.pop("task", None)
    while str(folder) in sys.path:
        sys.path.remove(str(folder))


def edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, (path, old)
    path.write_text(text.replace(old, new, 1))


def python(folder: Path, *args: str, timeout: float = 90) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, *args], cwd=folder, capture_output=True,
                          text=True, timeout=timeout)


def standing_still(env) -> int:
    """Steps until the episode ends, the robot standing still (the task never ends it)."""
    env.reset(seed=0)
    for n in range(1, 10**5):
        _, _, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        if terminated or truncated:
            assert truncated and not terminated
            return n
    raise AssertionError("the episode never ended")


def test_a_new_task_has_an_episode_step_limit_by_default(my_robot):
    env = make("task:MyTask", my_robot / "world.toml", scheme="single-process")
    try:
        assert standing_still(env) == DEFAULT_MAX_EPISODE_STEPS == 1000
    finally:
        env.close()


def test_the_world_file_then_the_task_set_the_limit(my_robot):
    edit(my_robot / "task.py", "    def __init__(self, radius",
         "    max_episode_steps = 40\n\n    def __init__(self, radius")
    env = make("task:MyTask", my_robot / "world.toml", scheme="single-process")
    try:
        assert standing_still(env) == 40  # the task's
    finally:
        env.close()
    edit(my_robot / "world.toml", "[supervisor]\n", "[supervisor]\nmax_episode_steps = 25\n")
    env = make("task:MyTask", my_robot / "world.toml", scheme="single-process")
    try:
        assert standing_still(env) == 25  # the world file's, over the task's
    finally:
        env.close()
    env = make("task:MyTask", my_robot / "world.toml", scheme="single-process",
               max_episode_steps=12)
    try:
        assert standing_still(env) == 12  # the argument's, over both
    finally:
        env.close()


def test_gymnasium_makes_max_episode_steps_is_the_limit_longer_or_shorter():
    """The id's TimeLimit is the only limit: one longer than the env's own default (1,000)
    was cut at that default."""
    for steps, ends in ((1200, 1200), (None, 600)):  # 600: the id's default
        kw = {} if steps is None else {"max_episode_steps": steps}
        env = gym.make("zenbots/EpuckNavigation-v0", world="nav_fixed_empty",
                       scheme="single-process", **kw)
        try:
            assert standing_still(env) == ends
        finally:
            env.close()


def test_a_users_task_registered_as_the_docs_show_takes_gymnasiums_limit(my_robot):
    """docs/own-robot.md's registration: the id's limit, or gymnasium.make's, longer than
    the default 1,000."""
    env_id = "zenbots-test/MyTask-v0"
    gym.register(env_id, entry_point="supervisor_env.registration:make_registered",
                 kwargs={"task": "task:MyTask"}, max_episode_steps=30)
    try:
        for kw, ends in (({}, 30), ({"max_episode_steps": 1100}, 1100)):
            env = gym.make(env_id, world=str(my_robot / "world.toml"),
                           scheme="single-process", **kw)
            try:
                assert standing_still(env) == ends
            finally:
                env.close()
    finally:
        del gym.registry[env_id]


def test_a_runs_step_limit_is_the_argument_over_the_world_files(my_robot):
    """``zenbots.runs.make_env`` (``zenbots train --max-episode-steps``): the argument, longer
    or shorter, over a world file's limit, for a bundled task and for a user's."""
    world = load_world("nav_fixed_empty")
    capped = dataclasses.replace(world, max_episode_steps=30)
    for w, steps, ends in ((world, 1100, 1100), (capped, None, 30), (capped, 45, 45)):
        kw = {} if steps is None else {"max_episode_steps": steps}
        env = make_env(w, "single-process", **kw)
        try:
            assert standing_still(env) == ends, (w.max_episode_steps, steps)
        finally:
            env.close()
    edit(my_robot / "world.toml", "[supervisor]\n", "[supervisor]\nmax_episode_steps = 25\n")
    env = make_env(my_robot / "world.toml", "single-process", max_episode_steps=1100)
    try:
        assert standing_still(env) == 1100  # over the world file's and the default 1,000
    finally:
        env.close()


def test_a_world_files_limit_caps_a_registered_ids():
    env = gym.make("zenbots/EpuckNavigation-v0", scheme="single-process",
                   world=dataclasses.replace(load_world("nav_fixed_empty"),
                                             max_episode_steps=20))
    try:
        assert standing_still(env) == 20
    finally:
        env.close()


def test_a_bad_world_step_limit_is_named(my_robot):
    edit(my_robot / "world.toml", "[supervisor]\n", "[supervisor]\nmax_episode_steps = 0\n")
    with pytest.raises(WorldError, match=r"supervisor\.max_episode_steps: got 0; expected an "
                                         r"integer >= 1"):
        load_world(my_robot / "world.toml")


def test_recipe_tuned_on_a_new_task_applies_its_learner_and_names_what_it_leaves(my_robot):
    out = python(my_robot, "-m", "zenbots", "train", "--world", "world.toml", "--recipe",
                 "tuned", "--scheme", "single-process", "--steps", "60", "--warmup", "30",
                 "--eval-every", "0", "--out", "run", "--quiet", timeout=200)
    assert out.returncode == 0, out.stderr
    assert ("task MyTask takes none of the recipe's task options clearance, clearance_from, "
            "ir_obs, reverse, reward; they are left out") in out.stderr
    assert "Traceback" not in out.stderr
    import json

    spec = json.loads((my_robot / "run" / "run.json").read_text())
    assert spec["env"] == {"history": 3} and spec["ddpg"]["twin_critics"] is True  # tuned's


def test_a_reward_flag_for_a_task_without_one_is_a_one_line_error(my_robot):
    out = python(my_robot, "-m", "zenbots", "train", "--world", "world.toml", "--reward",
                 "progress", "--out", "run")
    assert out.returncode == 2
    assert out.stderr.strip().splitlines()[-1] == (
        "zenbots train: error: --reward progress: task MyTask takes no 'reward' option (its "
        "options: radius); drop --reward and set the task's own options in its code or world")
    assert not (my_robot / "run").exists()


@pytest.mark.parametrize("callback", ["create_message", "use_message_data"])
def test_a_controller_error_shows_its_traceback_and_the_supervisor_one_line(my_robot,
                                                                             callback):
    edit(my_robot / "controller.py", f"    def {callback}(self",
         f"    def {callback}(self, *a):\n        if self.robot.getTime() > 0.2:\n"
         f"            raise ZeroDivisionError('boom in {callback}')\n        return "
         f"self._{callback}(*a)\n\n    def _{callback}(self")
    out = python(my_robot, "train.py")
    err = out.stderr
    assert out.returncode == 1
    assert err.count("Traceback") == 1, err  # the controller's, and no other
    assert 'controller.py", line' in err and f"in {callback}" in err
    assert f"ZeroDivisionError: boom in {callback}" in err
    reaction = (f"zenbots: stopped, as robot 'ME': its controller failed: ZeroDivisionError: "
                f"boom in {callback}; its traceback follows")
    assert err.count(reaction) == 1, err  # the reacting supervisor: one line, first
    assert err.index(reaction) < err.index("Traceback")
    assert err.strip().splitlines()[-1] == f"ZeroDivisionError: boom in {callback}", err


def test_a_supervisor_error_is_printed_last_and_the_robot_stays_quiet(my_robot):
    edit(my_robot / "task.py", "        return -state[\"distance\"]",
         "        if state[\"distance\"] > 0.001:\n            raise KeyError('oops')\n"
         "        return -state[\"distance\"]")
    out = python(my_robot, "train.py")
    assert out.returncode == 1
    assert out.stderr.strip().splitlines()[-1] == "KeyError: 'oops'"
    assert "PeerDiedError" not in out.stderr and out.stderr.count("Traceback") == 1


def test_a_controller_file_without_a_main_guard_is_told_what_to_add(my_robot):
    text = (my_robot / "controller.py").read_text()
    (my_robot / "controller.py").write_text(text[:text.index("if __name__")])
    out = python(my_robot, "train.py")
    assert out.returncode == 1
    assert "controller.py ended without starting its controller" in out.stderr
    assert 'if __name__ == "__main__":\n        MyController().run()' in out.stderr
    assert "its output above says why" in out.stderr and "Traceback" not in out.stderr


def test_the_wrong_shape_error_names_the_robot(my_robot):
    edit(my_robot / "controller.py", "return [s.getValue() for s in self.front]",
         "return [s.getValue() for s in self.front] * 4")
    env = make("task:MyTask", my_robot / "world.toml", scheme="single-process")
    try:
        with pytest.raises(ValueError, match="robot 'ME' sent 8 values"):
            env.reset(seed=0)
    finally:
        env.close()


def test_duplicate_device_names_are_refused_when_the_world_loads(tmp_path):
    w = tmp_path / "dup.toml"
    w.write_text('[[robot]]\ndef = "BOT"\nurdf = "husky/husky.urdf"\nposition = [0, 0]\n'
                 '[[robot.device]]\nname = "gps"\ntype = "gps"\n'
                 '[[robot.device]]\nname = "gps"\ntype = "compass"\n')
    with pytest.raises(WorldError) as e:
        load_world(w)
    assert str(e.value) == (f"{w}: robot[0].device[1].name: 'gps' is already the name of "
                            "device[0]; expected a name no other device of this robot has")


URDF = """<robot name="two">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.05"/></geometry></collision>
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0"
      iyz="0"/></inertial></link>
  <link name="a"><inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001"
    ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="b"><inertial><mass value="0.1"/><inertia ixx="0.001" iyy="0.001" izz="0.001"
    ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="free" type="continuous"><parent link="base"/><child link="a"/>
    <axis xyz="0 1 0"/></joint>
  <joint name="limited" type="continuous"><parent link="base"/><child link="b"/>
    <axis xyz="0 1 0"/><limit effort="2.5" velocity="4"/></joint>
</robot>"""


def motor_limits(tmp_path, free_keys: str = "") -> dict:
    from worlds import Simulator

    (tmp_path / "two.urdf").write_text(URDF)
    w = tmp_path / "w.toml"
    w.write_text('[arena]\nwalls = false\n[[robot]]\ndef = "BOT"\nurdf = "two.urdf"\n'
                 'position = [0, 0]\n'
                 f'[[robot.device]]\nname = "free"\ntype = "motor"\njoint = "free"\n{free_keys}'
                 '[[robot.device]]\nname = "limited"\ntype = "motor"\njoint = "limited"\n')
    sim = Simulator(load_world(w))
    try:
        return {n: (d.params["max_velocity"], d.params["max_force"])
                for n, d in sim.robots["BOT"].devices.items()}
    finally:
        sim.close()


def test_motor_limits_follow_the_urdf_else_webots_defaults(tmp_path):
    limits = motor_limits(tmp_path)
    assert limits["free"] == (10.0, 10.0)  # no <limit>: Webots' RotationalMotor defaults
    assert limits["limited"] == (4.0, 2.5)  # the URDF's
    limits = motor_limits(tmp_path, "max_velocity = 7\nmax_force = 0.5\n")
    assert limits["free"] == (7.0, 0.5)  # the world file's


@pytest.mark.parametrize("command, missing, extra", [
    (["train", "--world", "nav_fixed_empty", "--out", "run"], "torch", "train"),
    (["sim", "--steps", "3"], "pybullet", "supervisor"),
    (["eval", "--run", "run"], "gymnasium", "train"),
])
def test_a_missing_extra_is_named_with_its_install_command(tmp_path, command, missing, extra):
    code = (f"import sys; sys.modules[{missing!r}] = None\n"
            "from zenbots.cli import main\n"
            f"sys.exit(main({command!r}))")
    if command[0] == "eval":  # a run to evaluate
        (tmp_path / "run").mkdir()
        (tmp_path / "run" / "run.json").write_text(
            '{"world": "nav_fixed_empty", "scheme": "two-process", "ddpg": {}, "train": {}}')
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 2, out.stderr
    assert out.stderr.strip().splitlines()[-1] == (
        f"zenbots {command[0]}: error: it needs {missing}, which is not installed: "
        f"pip install 'zenbots[{extra}]'")


def test_a_users_controller_module_named_controller_is_not_hidden_by_webots(my_robot):
    """``controller = "controller:MyController"``: the user's controller.py beside the world
    wins over the Webots ``controller`` module the launcher provides (as in Webots, whose
    module is found after the controller's folder)."""
    edit(my_robot / "world.toml", 'controller = "controller.py"',
         'controller = "controller:MyController"')
    env = make("task:MyTask", my_robot / "world.toml", scheme="two-process")
    try:
        env.reset(seed=0)
        obs, *_ = env.step(np.zeros(2, np.float32))
        assert obs.shape == (2,)
    finally:
        env.close()


def test_pybullets_urdf_warnings_stay_off_stdout(tmp_path):
    """pybullet_data's Husky has links without inertia, which PyBullet's C importer warns of
    on stdout; a command's stdout (``eval --json``) must stay its own."""
    code = ("from worlds import Simulator, load_world\n"
            "with Simulator(load_world('husky.toml')) as s:\n"
            "    s.reset(seed=0)\n"
            "print('only this')\n")
    (tmp_path / "husky.toml").write_text('[arena]\nsize = [4.0, 4.0]\n[[robot]]\n'
                                         'def = "HUSKY"\nurdf = "husky/husky.urdf"\n'
                                         'position = [0, 0]\n')
    out = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout == "only this\n"
    assert "No inertial data" in out.stderr  # still shown, where diagnostics go


def test_a_controller_error_under_zenbots_train_shows_its_traceback_first(my_robot):
    """The issue's own case: ``zenbots train`` and an exception in ``create_message``."""
    edit(my_robot / "controller.py", "    def create_message(self):",
         "    def create_message(self):\n        if self.robot.getTime() > 0.2:\n"
         "            raise ZeroDivisionError('boom')\n        return self._message()\n\n"
         "    def _message(self):")
    out = python(my_robot, "-m", "zenbots", "train", "--world", "world.toml", "--steps",
                 "200", "--out", "run", "--quiet", timeout=200)
    err = out.stderr
    assert out.returncode == 2
    assert err.count("Traceback") == 1 and 'controller.py", line' in err, err
    assert err.strip().splitlines()[-1] == "ZeroDivisionError: boom", err  # the cause, last
    reaction = ("zenbots: stopped, as robot 'ME': its controller failed: ZeroDivisionError: "
                "boom; its traceback follows")
    assert err.count(reaction) == 1 and err.index(reaction) < err.index("Traceback"), err

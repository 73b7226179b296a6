"""The architecture's promises: a task written once runs in both schemes through
gymnasium's registry, the robot side loads no simulator, controllers are their own
programs (no main guard needed), and ``zenbots run`` runs a world as Webots does."""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import zenbots  # noqa: F401  (registers the tasks)
from worlds import bundled_worlds, load_world

ROOT = Path(__file__).resolve().parents[1]
HEAVY = ("pybullet", "gymnasium", "torch", "matplotlib")

IMPORTS = """
import importlib, json, sys
for name in sys.argv[1:]:
    importlib.import_module(name)
print(json.dumps(sorted(m for m in {heavy} if m in sys.modules)))
"""


def loaded_after_importing(*modules: str) -> list[str]:
    code = IMPORTS.format(heavy=HEAVY)
    r = subprocess.run([sys.executable, "-c", code, *modules], capture_output=True,
                       text=True, timeout=60, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_robot_side_and_world_reader_load_no_simulator_gym_or_torch():
    controllers = sorted({load_world(p).robots[0].controller.partition(":")[0]
                          for p in bundled_worlds()})
    assert len(controllers) == 6  # the SLAM and mapping ones: numpy only
    for module in (*controllers, "robot_controller", "robot_controller.launch",
                   "robot_controller.webots", "worlds.loader", "transport"):
        assert loaded_after_importing(module) == [], module
    # deepbots' robots: through the zenbots package, which registers the tasks with
    # gymnasium where it is installed, but never the simulator or the learner
    assert loaded_after_importing("zenbots.deepbots.robots") in ([], ["gymnasium"])


def test_reading_a_world_file_loads_no_pybullet():
    code = ("import sys; from worlds import load_world; w = load_world('nav_all_random'); "
            "print(w.name, 'pybullet' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60, cwd=ROOT, check=True)
    assert r.stdout.split() == ["nav_all_random", "False"]


def test_importing_zenbots_registers_the_tasks_without_the_simulator():
    assert loaded_after_importing("zenbots") == ["gymnasium"]
    assert {"zenbots/EpuckNavigation-v0", "zenbots/CartPole-v0"} <= set(gym.registry)


@pytest.mark.parametrize("env_id, kw", [
    ("zenbots/EpuckNavigation-v0", {"world": "nav_all_random"}),
    ("zenbots/EpuckNavigation-v0", {"world": "nav_fixed_obstacles", "history": 3,
                                    "reward": "progress_time", "clearance": 0.4,
                                    "clearance_from": "body", "ir_obs": "linear"}),
    ("zenbots/CartPole-v0", {}),
])
@pytest.mark.parametrize("scheme", ["single-process", "two-process"])
def test_registered_tasks_pass_check_env_in_both_schemes(env_id, kw, scheme):
    env = gym.make(env_id, scheme=scheme, **kw)
    try:
        check_env(env.unwrapped, skip_render_check=True)
        obs, _ = env.reset(seed=0)
        assert env.observation_space.contains(obs)
        assert env.spec.max_episode_steps in (200, 600)
    finally:
        env.close()


def test_history_is_gymnasiums_frame_stack_and_time_limit_is_gymnasiums():
    env = gym.make("zenbots/EpuckNavigation-v0", world="nav_fixed_empty",
                   scheme="single-process", history=2, max_episode_steps=7)
    try:
        names = []
        e = env
        while hasattr(e, "env"):
            names.append(type(e).__name__)
            e = e.env
        assert {"TimeLimit", "FrameStackObservation", "FlattenObservation"} <= set(names)
        env.reset(seed=0)
        flags = [env.step(np.zeros(2, np.float32))[3] for _ in range(7)]
        assert flags == [False] * 6 + [True]  # truncated at the 7th step, not before
    finally:
        env.close()


def test_unknown_scheme_and_task_option_are_clear_errors():
    with pytest.raises(ValueError, match="scheme='three-process'"):
        gym.make("zenbots/EpuckNavigation-v0", scheme="three-process")
    with pytest.raises(TypeError, match="wobble"):
        gym.make("zenbots/EpuckNavigation-v0", scheme="single-process", wobble=1)


NO_MAIN_GUARD = """
import gymnasium as gym
import numpy as np
import zenbots

env = gym.make("zenbots/EpuckNavigation-v0", world="nav_all_random", scheme="two-process")
env.reset(seed=0)
for _ in range(100):
    obs, r, terminated, truncated, info = env.step(np.array([0.5, 0.1], np.float32))
    if terminated or truncated:
        env.reset()
env.close()
print("stepped", flush=True)
"""


def test_a_script_without_main_guard_runs_two_process(tmp_path):
    script = tmp_path / "train.py"
    script.write_text(NO_MAIN_GUARD)
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                       timeout=120, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("stepped") == 1  # the script ran once: nothing re-imported it
    assert "bootstrapping" not in r.stderr


WEBOTS_HABIT = """
from robot_controller.controllers.epuck_navigation import EpuckNavigationController

class Habit(EpuckNavigationController):
    pass

print("controller module body ran", flush=True)
Habit().run()  # the Webots habit: run at import, no guard
"""


def test_a_controller_module_with_a_top_level_run_runs_once(tmp_path):
    (tmp_path / "habit.py").write_text(WEBOTS_HABIT)
    code = textwrap.dedent("""
        import sys
        sys.path.insert(0, sys.argv[1])
        from conftest import nav_two
        env = nav_two("nav_fixed_empty", controllers={"EPUCK": "habit:Habit"})
        env.reset(seed=0)
        for _ in range(20):
            env.step([0.5, 0.0])
        env.close()
        print("exit", env.processes["EPUCK"].exitcode)
    """)
    r = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True,
                       text=True, timeout=120, cwd=ROOT / "tests")
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("controller module body ran") == 1
    assert r.stdout.strip().endswith("exit 0")


@pytest.mark.parametrize("world", ["nav_fixed_obstacles", "cartpole"])
def test_zenbots_run_runs_a_bundled_worlds_controllers_to_the_end(world):
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", world, "--", "--episodes",
                        "2"], capture_output=True, text=True, timeout=180)
    assert r.returncode == 0, r.stderr
    lines = [x for x in r.stdout.splitlines() if "episode" in x]
    assert [x.split(":")[0] for x in lines] == [f"{world} episode 0", f"{world} episode 1"]


def test_zenbots_run_names_a_world_without_supervisor_controller(tmp_path):
    w = tmp_path / "w.toml"
    w.write_text('[[robot]]\nmodel = "epuck"\nposition = [0, 0]\n')
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", str(w)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2 and "names no supervisor controller" in r.stderr


def test_an_env_without_world_uses_the_world_zenbots_run_started(monkeypatch):
    monkeypatch.setenv("ZENBOTS_WORLD", "nav_fixed_obstacles")
    env = gym.make("zenbots/EpuckNavigation-v0", scheme="single-process")
    try:
        assert env.unwrapped.world.name == "nav_fixed_obstacles"
    finally:
        env.close()


@pytest.mark.slow
def test_a_robot_only_install_drives_the_robot(tmp_path):
    """``pip install zenbots`` (no extras) has no simulator, gymnasium or torch, and its
    ``zenbots robot`` joins a supervisor and drives."""
    from conftest import nav_two
    from transport import TransportConfig
    from transport.auth import write_credentials

    venv = tmp_path / "robot-host"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=120)
    pip = subprocess.run([venv / "bin" / "python", "-m", "pip", "install", "-q", str(ROOT)],
                         capture_output=True, text=True, timeout=600)
    assert pip.returncode == 0, pip.stderr
    code = f"import importlib.util as u; print([m for m in {HEAVY!r} if u.find_spec(m)])"
    found = subprocess.run([venv / "bin" / "python", "-c", code], capture_output=True,
                           text=True, timeout=60, check=True, cwd=tmp_path).stdout
    assert found.strip() == "[]"
    cfg = TransportConfig.listener()
    login = write_credentials(cfg.connector("EPUCK"))
    robot = subprocess.Popen([venv / "bin" / "zenbots", "robot", "--world", "nav_fixed_empty",
                              "--credentials", str(login), "--timeout", "60"], cwd=tmp_path,
                             stderr=subprocess.PIPE, text=True)
    try:
        env = nav_two("nav_fixed_empty", transport=cfg, external=True, join_timeout=60)
        try:
            obs, _ = env.reset(seed=0)
            for _ in range(20):
                obs, *_ = env.step(np.array([1.0, 0.0], np.float32))
            assert obs[8] < 0.68  # it drove towards the target
        finally:
            env.close()
        _, err = robot.communicate(timeout=30)
    finally:
        robot.kill()
    assert robot.returncode == 0, err

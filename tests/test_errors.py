"""Errors a new user meets: each names what was wrong and where; a bug in the user's own
code keeps its traceback."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from conftest import nav_single

TASK = '''
import numpy as np
from gymnasium import spaces
from supervisor_env.tasks.navigation import NavigationTask


class TypoTask(NavigationTask):
    def reward(self, s):
        return {"gap": 1.0}["gapp"]  # the user's bug


class ShortTask(NavigationTask):
    def observe(self, env, message, previous, action):
        obs, state = super().observe(env, message, previous, action)
        return obs[:5], state
'''


def test_a_bug_in_the_users_task_prints_its_traceback(tmp_path):
    (tmp_path / "mytask.py").write_text(textwrap.dedent(TASK))
    world = tmp_path / "w.toml"
    from worlds import load_world

    src = load_world("nav_fixed_empty").path.read_text()
    world.write_text(src.replace('task = "zenbots/EpuckNavigation-v0"', 'task = "mytask:TypoTask"'))
    r = subprocess.run([sys.executable, "-m", "zenbots", "train", "--world", str(world),
                        "--scheme", "single-process", "--steps", "50", "--warmup", "20",
                        "--eval-every", "0", "--quiet", "--out", str(tmp_path / "run")],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 1
    assert "Traceback" in r.stderr and "mytask.py" in r.stderr and "'gapp'" in r.stderr


def test_an_observation_of_the_wrong_shape_names_the_task_and_the_robot():
    import sys as _sys

    from supervisor_env.registration import make

    _sys.path.insert(0, "")
    ns: dict = {}
    exec(compile(textwrap.dedent(TASK), "mytask", "exec"), ns)
    env = make(ns["ShortTask"], "nav_fixed_empty", "single-process", max_episode_steps=50)
    try:
        with pytest.raises(ValueError, match=r"task ShortTask.observe \(robot 'EPUCK' sent 8 "
                                             r"values\) gave an observation of shape \(5,\)"):
            env.reset(seed=0)
    finally:
        env.close()


def test_out_of_range_actions_are_clipped_and_counted_and_info_has_is_success():
    env = nav_single("nav_fixed_empty")
    try:
        env.reset(seed=0)
        _, _, _, _, info = env.step(np.array([5.0, -5.0], np.float32))
        assert env.unwrapped.actions_clipped == 1 and "is_success" in info
        env.step(np.array([0.5, 0.0], np.float32))
        assert env.unwrapped.actions_clipped == 1
        assert env.unwrapped.metadata["render_fps"] == pytest.approx(1000 / 32)
    finally:
        env.close()


def test_use_after_close_says_the_env_is_closed():
    env = nav_single("nav_fixed_empty")
    env.reset(seed=0)
    env.close()
    with pytest.raises(RuntimeError, match="the env is closed"):
        env.unwrapped.step(np.zeros(2, np.float32))
    with pytest.raises(RuntimeError, match="the env is closed"):
        env.unwrapped.reset(seed=0)


def test_zenbots_sim_on_a_world_without_a_target_names_it(tmp_path, capsys):
    from worlds import load_world
    from zenbots.cli import main

    src = load_world("nav_fixed_empty").path.read_text()
    cut = src[:src.index("[target]")] + src[src.index("[[robot]]"):]
    world = tmp_path / "notarget.toml"
    world.write_text(cut.replace('name = "nav_fixed_empty"', 'name = "notarget"'))
    assert main(["sim", "--world", str(world), "--steps", "5"]) == 2
    assert "has none" in capsys.readouterr().err


def test_the_progress_line_survives_a_critic_only_update(tmp_path):
    from corridor import Corridor

    from agents.presets import preset
    from agents.train import TrainConfig, Trainer

    cfg = preset("tuned").replace(warmup_steps=199, actor_hidden=(8,), critic_hidden=(8,),
                                  critic_head=(8,), buffer_size=1000)
    tr = Trainer(Corridor, tmp_path, cfg, TrainConfig(400, eval_every=0), progress=True)
    tr.run()  # the progress line at step 200 follows a critic-only update


@pytest.mark.parametrize("ref, words", [
    ("no_such_module:Ctrl", "no module 'no_such_module'"),
    ("robot_controller.controllers.epuck_navigation:Nope", "defines no 'Nope'"),
    ("missing_file.py", "no such file"),
    ("justamodule", "expected 'package.module:Class'"),
])
def test_a_wrong_controller_reference_is_named_before_any_process_starts(ref, words):
    from conftest import nav_two

    with pytest.raises(ValueError, match=words) as e:
        nav_two("nav_fixed_empty", controllers={"EPUCK": ref})
    assert "nav_fixed_empty.toml: [[robot]] EPUCK: controller" in str(e.value)


def test_randomisation_outside_the_arena_fails_at_load_naming_file_and_key(tmp_path):
    from worlds import WorldError, load_world

    src = load_world("nav_all_random").path.read_text()
    assert "x = [-0.4, 0.4]" in src
    bad = tmp_path / "bad.toml"
    bad.write_text(src.replace("x = [-0.4, 0.4]", "x = [-0.4, 0.9]", 1))
    with pytest.raises(WorldError, match=r"bad.toml: randomize\.\w+\.x: \[-0.4, 0.9\] reaches "
                                         r"outside the arena"):
        load_world(bad)


def test_an_infeasible_layout_names_the_world_file(tmp_path):
    from worlds import Simulator, load_world

    src = load_world("nav_random_empty").path.read_text()
    assert "min_robot_target_distance" in src
    lines = [ln if not ln.startswith("min_robot_target_distance") else
             "min_robot_target_distance = 5.0\nmax_tries = 20" for ln in src.splitlines()]
    world = tmp_path / "cramped.toml"
    world.write_text("\n".join(lines) + "\n")
    with Simulator(load_world(world)) as sim, pytest.raises(
            ValueError, match=r"cramped.toml: \[randomize\]: no feasible layout in 20 tries"):
        sim.reset(seed=0)

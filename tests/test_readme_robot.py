"""The README's "Write your own robot" files, extracted and run as they stand."""

import re
import subprocess
import sys
from pathlib import Path

README = Path(__file__).resolve().parents[1] / "README.md"

RUN = """
from gymnasium.utils.env_checker import check_env
from my_robot.supervisor import MySupervisor
env = MySupervisor()
check_env(env, skip_render_check=True)
obs, _ = env.reset(seed=0)
for _ in range(30):
    obs, r, terminated, truncated, info = env.step(env.action_space.sample())
env.close()
print(len(obs), env.processes["ME"].exitcode)
"""


def test_write_your_own_robot_runs(tmp_path):
    text = README.read_text()
    section = text[text.index("## Write your own robot"):text.index("## The robot on another")]
    blocks = re.findall(r"```(\w+)\n(.*?)```", section, re.S)
    assert [lang for lang, _ in blocks] == ["python", "python", "toml"]
    pkg = tmp_path / "my_robot"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    for name, (_, body) in zip(("controller.py", "supervisor.py", "world.toml"), blocks,
                               strict=True):
        (pkg / name).write_text(body)
    r = subprocess.run([sys.executable, "-c", RUN], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120, env={"PYTHONPATH": str(tmp_path),
                                                    "PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["2", "0"]

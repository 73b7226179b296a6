"""The docs' "Write your own robot": its files are examples/my_robot/ exactly, and they
run as the page says, in both schemes and under ``zenbots run``."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "docs" / "own-robot.md"
FILES = ("controller.py", "task.py", "world.toml", "train.py")

CHECK = """
from gymnasium.utils.env_checker import check_env
from supervisor_env import make
for scheme in ("single-process", "two-process"):
    env = make("task:MyTask", "world.toml", scheme=scheme)
    check_env(env, skip_render_check=True)
    env.close()
print("checked")
"""


def readme_blocks() -> list[tuple[str, str]]:
    text = README.read_text()
    start = text.index("# Write your own robot")
    section = text[start:text.index("\n## ", start + 1)]
    return re.findall(r"```(\w+)\n(.*?)```", section, re.S)


def test_the_readme_shows_examples_my_robot_as_it_is():
    blocks = readme_blocks()
    assert [lang for lang, _ in blocks] == ["python", "python", "toml", "python"]
    for name, (_, body) in zip(FILES, blocks, strict=True):
        assert body == (ROOT / "examples" / "my_robot" / name).read_text(), name


def test_my_robot_runs_in_both_schemes_and_under_zenbots_run(tmp_path):
    for name, (_, body) in zip(FILES, readme_blocks(), strict=True):
        (tmp_path / name).write_text(body)
    env = {"PATH": "/usr/bin:/bin"}
    outs = []
    for scheme in ("two-process", "single-process"):
        train = (tmp_path / "train.py").read_text()
        (tmp_path / f"train_{scheme}.py").write_text(
            train.replace('scheme="two-process"', f'scheme="{scheme}"'))
        r = subprocess.run([sys.executable, f"train_{scheme}.py"], cwd=tmp_path,
                           capture_output=True, text=True, timeout=120, env=env)
        assert r.returncode == 0, r.stderr
        outs.append(r.stdout)
    assert outs[0] == outs[1] and outs[0].startswith("done")  # bit for bit the same
    r = subprocess.run([sys.executable, "-c", CHECK], cwd=tmp_path, capture_output=True,
                       text=True, timeout=120, env=env)
    assert r.returncode == 0 and r.stdout.strip() == "checked", r.stderr
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", "world.toml"], cwd=tmp_path,
                       capture_output=True, text=True, timeout=120, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stdout == outs[0]  # the supervisor's program, started by zenbots run

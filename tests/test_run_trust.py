"""A run directory is data, not code (issue 34): a tampered run.json cannot make
``zenbots eval`` or ``zenbots train --resume`` import or run a file, by any of the three
routes found (a world file naming a .py controller, one naming a module:Class task, and
``env.controllers``); the refusal names the field and the code. Naming the world again,
or --trust-run, accepts a run the user wrote."""

import json
from pathlib import Path

import pytest

from zenbots.cli import main

EVIL = "open({marker!r}, 'w').write('ran')\n"


@pytest.fixture(scope="module")
def good_run(tmp_path_factory):
    run = tmp_path_factory.mktemp("runs") / "good"
    assert main(["train", "--world", "nav_fixed_empty", "--scheme", "single-process",
                 "--steps", "60", "--warmup", "30", "--eval-every", "0",
                 "--checkpoint-every", "30", "--max-episode-steps", "20", "--out", str(run),
                 "--quiet"]) == 0
    return run


def tamper(good_run: Path, tmp_path: Path, route: str) -> tuple[Path, Path, str]:
    """A copy of the run whose run.json was edited by ``route``; the marker file that the
    editor's code would write, and the code the refusal must name."""
    import shutil

    run = tmp_path / "run"
    shutil.copytree(good_run, run)
    marker = tmp_path / "marker"
    (tmp_path / "evil.py").write_text(EVIL.format(marker=str(marker)))
    (tmp_path / "evilmod.py").write_text(EVIL.format(marker=str(marker)))
    spec = json.loads((run / "run.json").read_text())
    src = (Path(__file__).resolve().parents[1] / "worlds" / "data" / "nav_fixed_empty.toml")
    text = src.read_text()
    if route == "controller":
        world = tmp_path / "w.toml"
        ctl = str(tmp_path / "evil.py")
        world.write_text(text.replace(
            'controller = "robot_controller.controllers.epuck_navigation:'
            'EpuckNavigationController"', f'controller = "{ctl}"'))
        spec["world"], code = str(world), ctl
    elif route == "task":
        world = tmp_path / "w.toml"
        world.write_text(text.replace('task = "zenbots/EpuckNavigation-v0"',
                                      'task = "evilmod:Task"'))
        spec["world"], code = str(world), "evilmod:Task"
    else:
        spec["env"] = {"controllers": {"EPUCK": str(tmp_path / "evil.py")}}
        code = "evil.py"
    (run / "run.json").write_text(json.dumps(spec))
    return run, marker, code


@pytest.mark.parametrize("route", ["controller", "task", "env.controllers"])
@pytest.mark.parametrize("command", ["eval", "resume"])
def test_a_tampered_run_json_runs_no_code(good_run, tmp_path, capsys, route, command):
    run, marker, code = tamper(good_run, tmp_path, route)
    argv = (["eval", "--run", str(run), "--episodes", "1", "--scheme", "two-process"]
            if command == "eval" else ["train", "--resume", str(run), "--steps", "90",
                                       "--quiet"])
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert not marker.exists()  # nothing of the editor's ran
    assert f"{run / 'run.json'}: refused, a run directory is data, not code" in err
    field = "'env.controllers'" if route == "env.controllers" else "'world'"
    assert field in err and code in err, err
    assert "--trust-run" in err


def test_trust_run_accepts_it_so_the_route_was_real(good_run, tmp_path):
    run, marker, _ = tamper(good_run, tmp_path, "controller")
    assert main(["eval", "--run", str(run), "--episodes", "1", "--scheme", "two-process",
                 "--trust-run"]) != 0  # the controller is no controller: it fails, after
    assert marker.read_text() == "ran"  # it ran: this is the code --trust-run lets in


def test_naming_the_world_again_accepts_the_users_own_world(good_run, tmp_path):
    import shutil

    run = tmp_path / "run"
    shutil.copytree(good_run, run)
    world = tmp_path / "mine.toml"
    src = Path(__file__).resolve().parents[1] / "worlds" / "data" / "nav_fixed_empty.toml"
    world.write_text(src.read_text())
    spec = json.loads((run / "run.json").read_text())
    spec["world"] = str(world)
    (run / "run.json").write_text(json.dumps(spec))
    assert main(["eval", "--run", str(run), "--episodes", "1"]) == 2
    assert main(["eval", "--run", str(run), "--episodes", "1", "--world", str(world)]) == 0
    assert main(["train", "--resume", str(run), "--steps", "90", "--world", str(world),
                 "--quiet"]) == 0

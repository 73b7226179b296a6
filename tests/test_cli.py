import json
import subprocess
import sys

import pytest

from zenbots.cli import main


def test_worlds_json_lists_the_bundled_worlds(capsys):
    assert main(["worlds", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    from worlds import bundled_worlds

    assert {r["name"] for r in rows} == {p.stem for p in bundled_worlds()}
    assert {"nav_fixed_empty", "nav_all_random", "cartpole", "lidar_nav"} <= {
        r["name"] for r in rows}
    for r in rows:
        assert set(r) == {"name", "description", "path"} and r["description"]
        assert r["path"].endswith(f"{r['name']}.toml")


def test_worlds_plain_listing(capsys):
    assert main(["worlds"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    from worlds import bundled_worlds

    assert len(lines) == len(bundled_worlds()) and lines[0].split()[0] == "arm_reach"


def test_sim_reports_what_happened(capsys):
    assert main(["sim", "--world", "nav_fixed_empty", "--steps", "500", "--json"]) == 0
    s = json.loads(capsys.readouterr().out)
    assert s["reached_at_step"] is not None and s["final_distance"] < 0.05
    assert s["steps"] == s["reached_at_step"] and s["collision_steps"] == 0


def test_bad_world_and_arguments_are_clear_errors(capsys):
    assert main(["sim", "--world", "nowhere"]) == 2
    assert "no such world file or bundled world" in capsys.readouterr().err
    assert main(["sim", "--world", "cartpole"]) == 2
    assert "drives an e-puck" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main(["sim", "--steps", "-3"])
    assert e.value.code == 2
    assert "expected a positive integer, got -3" in capsys.readouterr().err


def test_console_entry_point_runs():
    out = subprocess.run([sys.executable, "-m", "zenbots", "worlds", "--json"],
                         capture_output=True, text=True, timeout=60, check=True).stdout
    from worlds import bundled_worlds

    assert len(json.loads(out)) == len(bundled_worlds())


@pytest.mark.parametrize("command", ["table2", "time-to-success", "plan", "slam"])
def test_a_commands_help_gives_its_whole_first_sentence(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = capsys.readouterr().out
    summary = " ".join(text.split("\n\n")[1].split())  # after the usage, before options
    assert summary.endswith("."), summary

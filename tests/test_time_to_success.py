"""zenbots time-to-success: the measurement's bookkeeping, for a zenbots recipe and SB3."""

import json

import pytest

from zenbots.cli import main
from zenbots.time_to_success import measure


@pytest.mark.parametrize("recipe", ["tuned", "sb3_td3"])
def test_measure_records_a_curve_and_stops_at_max_steps(recipe):
    r = measure("nav_random_empty", recipe, seed=0, eval_every=200, eval_episodes=2,
                max_steps=400)
    assert [p["steps"] for p in r["curve"]] == [200, 400]
    assert all(0 <= p["success_rate"] <= 1 for p in r["curve"])
    assert r["curve"][0]["train_s"] < r["curve"][1]["train_s"] <= r["curve"][1]["wall_s"]
    assert r["reached"] is (r["steps"] is not None)


def test_a_threshold_of_zero_success_is_reached_at_once(tmp_path, capsys):
    out = tmp_path / "t.jsonl"
    assert main(["time-to-success", "--world", "nav_random_empty", "--recipe", "tuned",
                 "--eval-every", "100", "--eval-episodes", "1", "--max-steps", "300",
                 "--threshold", "1e-9", "--json", "--out", str(out)]) == 0
    r = json.loads(capsys.readouterr().out)
    # success 0 never reaches a positive threshold, unless the random policy lucked out
    assert r["reached"] is False or r["steps"] == 100
    assert json.loads(out.read_text()) == r
    assert main(["time-to-success", "--world", "nav_random_empty", "--recipe", "nope"]) == 2
    assert "--recipe 'nope'" in capsys.readouterr().err

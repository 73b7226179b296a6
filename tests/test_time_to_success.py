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


def test_the_threshold_must_hold_at_the_next_evaluation(monkeypatch):
    """Success 95 %, 50 %, 92 %, 97 %: the first 95 % is not confirmed, the 92 % is; its
    steps and training time are reported."""
    import zenbots.time_to_success as tts

    rates = iter([0.95, 0.5, 0.92, 0.97, 1.0])
    monkeypatch.setattr(tts, "_zenbots_learner",
                        lambda r, make_env, seed: (lambda n: 2.0, None, lambda: None))
    monkeypatch.setattr(tts, "evaluate_policy", lambda policy, env, episodes, seed: {
        "success_rate": next(rates), "collision_rate": 0.0})
    r = tts.measure("nav_random_empty", "tuned", eval_every=100, eval_episodes=1,
                    max_steps=1000)
    assert r["reached"] and r["steps"] == 300 and r["train_s"] == 6.0
    assert [p["success_rate"] for p in r["curve"]] == [0.95, 0.5, 0.92, 0.97]


def test_the_cli_writes_json_and_names_a_bad_recipe(tmp_path, capsys):
    out = tmp_path / "t.jsonl"
    assert main(["time-to-success", "--world", "nav_random_empty", "--recipe", "tuned",
                 "--eval-every", "100", "--eval-episodes", "1", "--max-steps", "200",
                 "--json", "--out", str(out)]) == 0
    r = json.loads(capsys.readouterr().out)
    assert [p["steps"] for p in r["curve"]] == [100, 200] and not r["reached"]  # warm-up
    assert json.loads(out.read_text()) == r
    assert main(["time-to-success", "--world", "nav_random_empty", "--recipe", "nope"]) == 2
    assert "--recipe 'nope'" in capsys.readouterr().err

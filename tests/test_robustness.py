"""``zenbots eval --perturb`` (zenbots/robustness.py): one policy over a grid of sim-to-real
perturbations, each cell's effects replacing the run's own, on the same seeds."""

import json

import pytest

from zenbots import robustness
from zenbots.cli import main

SHORT = ["--world", "nav_random_empty", "--steps", "300", "--warmup", "150", "--seed", "2",
         "--eval-every", "300", "--eval-episodes", "1", "--checkpoint-every", "300",
         "--max-episode-steps", "60", "--log-every", "100", "--quiet",
         "--scheme", "single-process"]


@pytest.fixture(scope="module")
def dr_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("robust") / "run"
    assert main(["train", *SHORT, "--recipe", "tuned+dr", "--out", str(out)]) == 0
    return out


def test_the_grid_names_each_factor_and_its_levels_and_all_together():
    grid = robustness.cells()
    factors = [c["factor"] for c in grid]
    assert set(factors) == {*robustness.FACTORS, "all"} and factors[-1] == "all"
    levels = {c["level"] for c in grid if c["factor"] == "latency"}
    assert {"0 steps", "4 steps", "3 +- 1 steps"} <= levels
    assert [c["factor"] for c in robustness.cells(["friction"])] == ["friction"] * 6
    with pytest.raises(ValueError, match="--perturb wind: unknown factor; expected"):
        robustness.cells(["wind"])


def test_eval_perturb_writes_the_table_the_plot_and_rows_whose_nominal_is_plain_eval(
        dr_run, capsys, tmp_path):
    out = tmp_path / "grid.json"
    assert main(["eval", "--run", str(dr_run), "--perturb", "packet_loss,all", "--episodes",
                 "3", "--max-episode-steps", "60", "--out", str(out)]) == 0
    rows = json.loads(out.read_text())
    assert [r["level"] for r in rows] == ["0%", "5%", "10%", "20%", "40%", "all together"]
    assert out.with_suffix(".png").stat().st_size > 1000
    assert "| packet_loss | 10% |" in out.with_suffix(".md").read_text()
    # the nominal cell is the policy without the run's own randomisation, on eval's seeds
    from pathlib import Path

    from worlds.effects import Effects
    from zenbots.evaluation import evaluate_policy
    from zenbots.runs import RunSpec, load_agent

    env = RunSpec.load(Path(dr_run)).make_env(None, "single-process", effects=Effects(),
                                              max_episode_steps=60)
    try:
        agent, _, _ = load_agent(Path(dr_run), env)
        again = evaluate_policy(agent.act, env, 3, 0)
    finally:
        env.close()
    assert {k: rows[0][k] for k in again} == again


def test_a_bad_out_or_factor_is_a_one_line_error(dr_run, capsys):
    assert main(["eval", "--run", str(dr_run), "--perturb", "gravity"]) == 2
    assert "--perturb gravity: unknown factor" in capsys.readouterr().err
    assert main(["eval", "--run", str(dr_run), "--perturb", "--out", "x.csv"]) == 2
    assert "--out x.csv: expected a .json file" in capsys.readouterr().err


def test_the_episode_log_holds_each_episodes_drawn_dynamics(dr_run):
    rows = [json.loads(line) for line in (dr_run / "metrics.jsonl").read_text().splitlines()]
    episodes = [r for r in rows if r["kind"] == "episode"]
    assert episodes and all("randomization" in r for r in episodes)
    masses = [r["randomization"]["EPUCK"]["mass"] for r in episodes]
    assert all(0.8 <= m <= 1.2 for m in masses) and len(set(masses)) == len(masses)
    assert all(0.4 <= r["randomization"]["world"]["floor_friction"] <= 1.6 for r in episodes)

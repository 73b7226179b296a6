"""The generalisation benchmark (zenbots/generalisation.py, bench/generalisation.py): a
fixed suite, test seeds that training never draws, and numbers a re-run reproduces."""

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from agents.evaluate import eval_seed, train_seed
from worlds.families import family_world
from worlds.layout import sample_layout
from zenbots.generalisation import BUNDLED, SEED, SUITE_VERSION, cases

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))


def test_the_suite_is_fixed_and_holds_every_required_case():
    suite = cases()
    names = [c["case"] for c in suite]
    assert SUITE_VERSION == 1 and len(names) == len(set(names)) == 5 + 5 * 3
    assert all(w in names for w in BUNDLED)
    for family in ("clutter", "wall_gap", "utrap", "maze"):
        assert {f"{family} {lv}" for lv in ("easy", "medium", "hard")} <= set(names)
    assert sum("find_and_avoid_v2" in n for n in names) == 3


def test_training_never_draws_a_test_layout():
    """A family's layout is a function of its reset seed; training's seeds are even, the
    suite's odd, so no training episode is a test one."""
    train = {train_seed(s, e) for s in range(4) for e in range(20_000)}
    test = {eval_seed(SEED, i) for i in range(1_000)}
    assert not train & test and all(t % 2 for t in test)
    world = family_world("maze", 0.8)  # and the seed alone decides the layout
    a = sample_layout(world, np.random.default_rng([eval_seed(SEED, 3), 0]))
    b = sample_layout(world, np.random.default_rng([eval_seed(SEED, 3), 0]))
    assert a == b


@pytest.mark.slow
def test_the_benchmarks_numbers_match_a_rerun():
    import generalisation

    picked = ["wall_gap hard", "nav_detour_utrap"]
    first = generalisation.run(None, "astar", 2, picked, max_episode_steps=300)
    again = generalisation.run(None, "astar", 2, picked, max_episode_steps=300)
    assert first == again and [r["case"] for r in first] == ["nav_detour_utrap",
                                                              "wall_gap hard"]
    assert all(r["suite"] == SUITE_VERSION and r["episodes"] == 2 for r in first)


def test_out_keeps_each_finished_case_when_a_later_one_fails(tmp_path, monkeypatch):
    """--out is written case by case: an error in the second case (here a stand-in for a
    layout that cannot be generated) propagates, and the first case's row is on disk."""
    import generalisation

    import zenbots.generalisation as zg

    real, calls = zg.evaluate_case, []

    def evaluate_case(case, *args):
        calls.append(case["case"])
        if len(calls) == 2:
            raise RuntimeError(f"case {case['case']!r} failed")
        return real(case, *args)

    monkeypatch.setattr(zg, "evaluate_case", evaluate_case)
    out = tmp_path / "rows.jsonl"
    with pytest.raises(RuntimeError, match="failed"):
        generalisation.main(["--planner", "astar", "--episodes", "1", "--cases",
                             "nav_unseen_more,nav_unseen_large", "--out", str(out)])
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert [r["case"] for r in rows] == [calls[0]] and rows[0]["episodes"] == 1


def test_another_step_limit_is_applied_and_the_row_says_so(tmp_path):
    import generalisation

    out = tmp_path / "rows.jsonl"
    assert generalisation.main(["--planner", "astar", "--episodes", "1", "--cases",
                                "maze hard", "--max-episode-steps", "5",
                                "--out", str(out)]) == 0
    (row,) = [json.loads(line) for line in out.read_text().splitlines()]
    assert row["max_episode_steps"] == 5 and row["timeout_rate"] == 1.0
    assert row["episode_rows"][0]["steps"] == 5
    with pytest.raises(SystemExit):
        generalisation.main(["--planner", "astar", "--max-episode-steps", "0"])


def test_an_unknown_case_is_named():
    import generalisation

    with pytest.raises(ValueError, match="--cases maze brutal: not in the suite"):
        generalisation.run(None, "astar", 1, ["maze brutal"])


@pytest.mark.slow
def test_a_mapping_policy_meets_each_case_with_its_own_map_and_reruns_equal(tmp_path):
    """A tuned+map run (its robot maps with its IR) plays the bundled detour world and a
    family through its own controller, and a re-run gives the same numbers."""
    import generalisation

    from zenbots.cli import main

    run = tmp_path / "map"
    assert main(["train", "--world", "map_nav_mixed", "--recipe", "tuned+map", "--scheme",
                 "single-process", "--steps", "300", "--warmup", "100", "--eval-every", "0",
                 "--seed", "0", "--out", str(run), "--quiet"]) == 0
    picked = ["nav_detour_wall", "maze hard"]
    first = generalisation.run(run, None, 2, picked, max_episode_steps=150)
    again = generalisation.run(run, None, 2, picked, max_episode_steps=150)
    assert first == again and len(first) == 2
    for row in first:
        assert sum(row["failures"].values()) + round(row["success_rate"] * 2) == 2
        assert [e["episode"] for e in row["episode_rows"]] == [0, 1]


def test_a_residual_runs_prior_alone_plays_the_suite_in_the_runs_stack(tmp_path):
    """``--prior-alone``: the hand-written follower a residual policy adds to, with no
    policy; it reaches targets in an open room, and a run without a prior is refused."""
    import generalisation

    from zenbots.cli import main

    run = tmp_path / "follow"
    assert main(["train", "--world", "map_nav_mixed_tof", "--recipe", "tuned+map+stall+follow",
                 "--scheme", "single-process", "--steps", "200", "--warmup", "100",
                 "--eval-every", "0", "--seed", "0", "--out", str(run), "--quiet"]) == 0
    rows = generalisation.run(run, None, 2, ["nav_unseen_more"], max_episode_steps=600,
                              prior_alone=True)
    assert rows[0]["policy"] == "follow (prior alone)"
    assert rows[0]["success_rate"] == 1.0  # the follower alone drives round the boxes
    assert rows == generalisation.run(run, None, 2, ["nav_unseen_more"],
                                      max_episode_steps=600, prior_alone=True)
    plain = tmp_path / "plain"
    assert main(["train", "--world", "map_nav_mixed", "--recipe", "tuned+map", "--scheme",
                 "single-process", "--steps", "50", "--warmup", "50", "--eval-every", "0",
                 "--seed", "0", "--out", str(plain), "--quiet"]) == 0
    with pytest.raises(ValueError, match="--prior-alone: run .*plain has no prior"):
        generalisation.run(plain, None, 1, ["nav_unseen_more"], prior_alone=True)


def test_shield_plays_a_runs_policy_behind_another_shield(tmp_path, capsys):
    """``--shield``: the run's policy in its own robot stack behind a named shield in place
    of the one it trained behind; the rows say which, and a bad name is refused."""
    import generalisation

    from supervisor_env.shield import ShieldAction, cruise_ir_tof_sweep_shield, ir_tof_sweep_shield
    from zenbots.cli import main

    run = tmp_path / "sweep"
    assert main(["train", "--world", "map_nav_mixed_sweep", "--recipe",
                 "tuned+map+stall+sweep_shield", "--scheme", "single-process", "--steps", "60",
                 "--warmup", "50", "--eval-every", "0", "--seed", "0", "--out", str(run),
                 "--quiet"]) == 0

    def rule(shield):
        env_for, _ = generalisation._makers(run, None, None, 50, shield=shield)
        env = inner = env_for("family:maze", "hard")
        try:
            while not isinstance(inner, ShieldAction):
                inner = inner.env
            return inner.shield.func
        finally:
            env.close()

    assert rule(None) is ir_tof_sweep_shield  # the run's own
    assert rule("cruise+ir+tof+sweep") is cruise_ir_tof_sweep_shield
    (row,) = generalisation.run(run, None, 1, ["maze hard"], max_episode_steps=20,
                                shield="cruise+ir+tof+sweep")
    assert row["policy"] == "sweep behind cruise+ir+tof+sweep"
    assert row["shield"] == "cruise+ir+tof+sweep"
    for bad in (["--run", str(run), "--shield", "fast"],
                ["--planner", "astar", "--shield", "ir"]):
        with pytest.raises(SystemExit):
            generalisation.main(bad)
    err = capsys.readouterr().err
    assert "--shield fast: expected one of ir" in err
    assert "--shield: expected with --run" in err


def _sb3_anchor():
    import importlib.util

    path = Path(__file__).resolve().parents[1] / "experiments" / "generalisation_sb3.py"
    spec = importlib.util.spec_from_file_location("generalisation_sb3", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_sb3_anchor_evaluates_keeps_its_best_and_rises_through_the_curriculum(tmp_path):
    """SB3's anchor is evaluated and promoted as ``zenbots train`` is: each evaluation at
    the level it trains on, logged where bench/curriculum_curve.py reads it, the best
    policy in best.zip, which the benchmark plays with ``--checkpoint best``."""
    import generalisation as bench
    from stable_baselines3 import PPO

    out = tmp_path / "sb3"
    assert _sb3_anchor().main(["--algo", "PPO", "--world", "map_nav_mixed",
                               "--curriculum", "easy,medium", "--promote-at", "0",
                               "--eval-every", "200", "--eval-episodes", "1",
                               "--minutes", "0.1", "--out", str(out)]) == 0
    rows = [json.loads(line) for line in (out / "metrics.jsonl").read_text().splitlines()]
    evals = [r for r in rows if r["kind"] == "eval"]
    assert evals and [r["step"] for r in evals] == [200 * (i + 1) for i in range(len(evals))]
    assert evals[0]["level"] == 0.2 and all(r["level"] == 0.5 for r in evals[1:])
    assert [r for r in rows if r["kind"] == "curriculum"] == [
        {"kind": "curriculum", "step": 200, "level": 0.5, "index": 1}]
    meta = json.loads((out / "sb3.json").read_text())
    assert meta["levels"] == [0.2, 0.5] and meta["difficulty"] == 0.5
    assert meta["best"]["step"] in [r["step"] for r in evals]
    assert meta["steps"] >= evals[-1]["step"]
    best, last = PPO.load(out / "best.zip"), PPO.load(out / "model.zip")
    assert last.num_timesteps == meta["steps"] and best.num_timesteps == meta["best"]["step"]
    env_for, policy_for = bench._makers(None, None, "best", 5, out)
    env = env_for("family:clutter", "easy")
    try:
        obs, _ = env.reset(seed=1)
        assert policy_for(env)(obs).shape == env.action_space.shape
    finally:
        env.close()
    assert bench.policy_name(None, None, "best", out) == "sb3 sb3 (best)"


def test_the_sb3_anchors_bad_arguments_are_named(capsys, tmp_path):
    anchor = _sb3_anchor()
    with pytest.raises(SystemExit) as e:
        anchor.main(["--algo", "TD3", "--curriculum", "easy,hard", "--out", str(tmp_path)])
    assert e.value.code == 2
    assert "--curriculum rises on the periodic evaluations: set --eval-every" in \
        capsys.readouterr().err
    with pytest.raises(SystemExit):
        anchor.main(["--algo", "TD3", "--curriculum", "hard,easy", "--eval-every", "10",
                     "--out", str(tmp_path)])
    assert "expected them in increasing difficulty" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())  # nothing made before the arguments were checked

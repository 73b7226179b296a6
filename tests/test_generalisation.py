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

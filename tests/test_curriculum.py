"""A curriculum over a family world's difficulty (agents/curriculum.py, issue 36): it rises
on the evaluations, training and evaluation meet the same level, and a resumed run
continues exactly."""

import json

import pytest

from agents.checkpoint import latest_checkpoint, load_checkpoint
from agents.curriculum import Curriculum
from zenbots.cli import main

ARGS = ["train", "--world", "family:wall_gap", "--recipe", "tuned", "--scheme",
        "single-process", "--warmup", "100", "--eval-every", "200", "--eval-episodes", "2",
        "--curriculum", "easy,medium,hard", "--promote-at", "0", "--max-episode-steps", "60",
        "--checkpoint-every", "100", "--seed", "3", "--quiet"]


def rows(run, kind):
    return [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()
            if json.loads(line)["kind"] == kind]


def test_the_level_rises_on_success_and_stops_at_the_top():
    c = Curriculum((0.2, 0.5, 0.8), promote_at=0.9)
    assert not c.update(0.85) and c.level == 0.2
    assert c.update(0.9) and c.level == 0.5
    assert c.update(1.0) and not c.update(1.0) and c.level == 0.8
    with pytest.raises(ValueError, match="increasing difficulty"):
        Curriculum((0.5, 0.2))


@pytest.mark.slow
def test_a_resumed_curriculum_continues_exactly(tmp_path):
    whole, parts = tmp_path / "whole", tmp_path / "parts"
    assert main([*ARGS, "--steps", "600", "--out", str(whole)]) == 0
    assert main([*ARGS, "--steps", "300", "--out", str(parts)]) == 0
    assert main(["train", "--resume", str(parts), "--steps", "600", "--quiet"]) == 0
    levels = [(r["step"], r["level"]) for r in rows(whole, "curriculum")]
    assert levels == [(0, 0.2), (200, 0.5), (400, 0.8)]  # up a level at each evaluation
    assert [(r["step"], r["level"]) for r in rows(whole, "eval")] == \
        [(200, 0.2), (400, 0.5), (600, 0.8)]  # each evaluated at the level it trained on
    assert [(r["step"], r["level"]) for r in rows(parts, "curriculum")] == levels
    assert rows(parts, "eval") == rows(whole, "eval")
    a, b = (load_checkpoint(latest_checkpoint(d)) for d in (whole, parts))
    assert a["curriculum"] == b["curriculum"] == 2
    for k, v in a["agent"]["actor"].items():
        assert (v == b["agent"]["actor"][k]).all(), k  # bit for bit
    spec = json.loads((whole / "run.json").read_text())
    assert spec["train"]["curriculum"] == [0.2, 0.5, 0.8]


def test_a_curriculum_needs_a_family_world_and_good_levels(tmp_path, capsys):
    assert main(["train", "--world", "nav_all_random", "--curriculum", "easy,hard", "--out",
                 str(tmp_path / "x")]) == 2
    assert "--curriculum: world 'nav_all_random' generates no layouts" in \
        capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["train", "--world", "family:maze", "--curriculum", "easy,brutal"])
    assert "difficulty 'brutal'" in capsys.readouterr().err


def test_a_curriculum_is_refused_where_it_would_be_ignored():
    from agents.train import TrainConfig

    with pytest.raises(ValueError, match="a curriculum trains one env, not num_envs=4"):
        TrainConfig(curriculum=(0.2, 0.5), num_envs=4)
    with pytest.raises(ValueError, match="rises on the periodic evaluations"):
        TrainConfig(curriculum=(0.2, 0.5), eval_every=0)


def test_the_level_reaches_the_simulator_through_the_wrappers():
    import gymnasium

    import zenbots  # noqa: F401

    env = gymnasium.make("zenbots/EpuckNavigation-v0", world="family:maze",
                         scheme="single-process")
    try:
        c = Curriculum((0.2, 0.8))
        layouts = []
        for _ in range(2):
            c.apply(env)
            env.reset(seed=5)
            layouts.append(len(env.unwrapped.simulator.layout.obstacles))
            c.update(1.0)
        assert env.unwrapped.simulator.world.randomization.family.difficulty == 0.8
        assert layouts[0] < layouts[1]  # a 2x2 maze at easy, a 4x4 one at hard
    finally:
        env.close()

"""agents/train.py: exact resume, and metrics that survive a kill."""


import numpy as np
import pytest
import torch
from corridor import SMALL, Corridor

from agents.checkpoint import latest_checkpoint, load_checkpoint
from agents.metrics import read_metrics
from agents.train import TrainConfig, Trainer
from conftest import nav_single


def _state(run_dir):
    ck = load_checkpoint(latest_checkpoint(run_dir))
    return ck, [r for r in read_metrics(run_dir)]


@pytest.mark.parametrize("variant", [{}, {"twin_critics": True, "target_noise": 0.2,
                                          "policy_delay": 2, "obs_norm": True,
                                          "exploration": "gaussian", "train_every": 2,
                                          "n_step": 3}])
def test_resume_equals_an_uninterrupted_run(tmp_path, variant):

    def env():
        return nav_single("nav_random_empty", max_episode_steps=120)

    cfg = SMALL.replace(warmup_steps=100, **variant)

    def tc(steps):
        return TrainConfig(steps, seed=4, eval_every=200, eval_episodes=1, checkpoint_every=130,
                           log_every=50)

    Trainer(env, tmp_path / "whole", cfg, tc(520), progress=False).run()
    Trainer(env, tmp_path / "split", cfg, tc(290), progress=False).run()  # stops mid-episode
    Trainer(env, tmp_path / "split", cfg, tc(520), progress=False).run(resume=True)
    (a, ma), (b, mb) = _state(tmp_path / "whole"), _state(tmp_path / "split")
    assert a["step"] == b["step"] == 520 and a["episode"] == b["episode"] > 3
    for k in a["agent"]["actor"]:
        assert torch.equal(a["agent"]["actor"][k], b["agent"]["actor"][k]), k
    for k in a["agent"]["critic_target"]:
        assert torch.equal(a["agent"]["critic_target"][k], b["agent"]["critic_target"][k]), k
    assert np.array_equal(a["buffer"]["obs"], b["buffer"]["obs"])
    assert np.array_equal(a["noise"]["x"], b["noise"]["x"])
    assert ma == mb  # the same episodes, losses and evaluations, row for row


KILLED = """
import os, sys
sys.path.insert(0, sys.argv[2])
import agents.train as train
from corridor import SMALL, Corridor
from agents.train import TrainConfig, Trainer

real = train.save_checkpoint
def save_then_die(run_dir, step, state, *a):
    path = real(run_dir, step, state, *a)
    if step == 200:
        os._exit(9)  # as SIGKILL: no cleanup, no flush
    return path
train.save_checkpoint = save_then_die
Trainer(Corridor, sys.argv[1], SMALL.replace(warmup_steps=400),
        TrainConfig(300, seed=0, eval_every=100, eval_episodes=2, checkpoint_every=100),
        progress=False).run()
"""


def test_a_run_killed_after_a_checkpoint_resumes_with_every_metrics_row(tmp_path):
    """Killed right after its step-200 checkpoint (in warm-up: no loss rows, so nothing else
    flushed the file), a run resumes to step 300 with metrics.jsonl equal to an
    uninterrupted run's; a torn last line is dropped."""
    import subprocess
    import sys
    from pathlib import Path

    tc = TrainConfig(300, seed=0, eval_every=100, eval_episodes=2, checkpoint_every=100)
    cfg = SMALL.replace(warmup_steps=400)
    Trainer(Corridor, tmp_path / "whole", cfg, tc, progress=False).run()
    r = subprocess.run([sys.executable, "-c", KILLED, str(tmp_path / "cut"),
                        str(Path(__file__).parent)], capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 9, r.stderr
    with open(tmp_path / "cut" / "metrics.jsonl", "a") as f:
        f.write('{"kind": "episode", "st')  # torn by the kill
    Trainer(Corridor, tmp_path / "cut", cfg, tc, progress=False).run(resume=True)
    assert read_metrics(tmp_path / "cut") == read_metrics(tmp_path / "whole")
    assert any(r["kind"] == "eval" and r["step"] == 200 for r in read_metrics(tmp_path / "cut"))


def test_a_run_stopped_during_an_evaluation_plays_it_on_resume(tmp_path, monkeypatch):
    """Ctrl-C (or SIGTERM) during the step-200 evaluation: the checkpoint marks it pending,
    and the resume plays it before training on, so the metrics and best.pt equal an
    uninterrupted run's."""
    import dataclasses

    import agents.train as train
    from agents.checkpoint import BEST

    tc = TrainConfig(300, seed=0, eval_every=100, eval_episodes=2, checkpoint_every=100)
    cfg = SMALL.replace(warmup_steps=50)
    Trainer(Graded, tmp_path / "whole", cfg, tc, progress=False).run()
    real, calls = train.evaluate, []

    def stopped_at_the_second(*a, **kw):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*a, **kw)

    monkeypatch.setattr(train, "evaluate", stopped_at_the_second)
    summary = Trainer(Graded, tmp_path / "cut", cfg, tc, progress=False).run()
    assert summary["interrupted"] and summary["steps"] == 200
    assert load_checkpoint(latest_checkpoint(tmp_path / "cut"))["eval_pending"]
    # a resume that plays the evaluation and stops again at once (as a kill before the
    # next checkpoint would): the evaluation is played once, not at each resume
    Trainer(Graded, tmp_path / "cut", cfg, dataclasses.replace(tc, total_steps=200),
            progress=False).run(resume=True)
    assert not load_checkpoint(latest_checkpoint(tmp_path / "cut"))["eval_pending"]
    Trainer(Graded, tmp_path / "cut", cfg, tc, progress=False).run(resume=True)
    rows = read_metrics(tmp_path / "cut")
    assert rows == read_metrics(tmp_path / "whole")
    assert [r["step"] for r in rows if r["kind"] == "eval"] == [100, 200, 300]
    a, b = (load_checkpoint(d / "checkpoints" / BEST) for d in (tmp_path / "whole",
                                                                 tmp_path / "cut"))
    assert a["step"] == b["step"] and a["eval"] == b["eval"]
    assert all(torch.equal(a["agent"]["actor"][k], b["agent"]["actor"][k])
               for k in a["agent"]["actor"])


class Graded(Corridor):
    """The corridor with a return that grades every policy: minus the distance to x = 0.5."""

    def step(self, action):
        obs, _, done, trunc, info = super().step(action)
        return obs, -abs(self.x - 0.5), done, trunc, info


def test_better_evaluation_ranks_success_then_collision_then_return():
    from agents.train import better_evaluation

    def ev(s, c, r):
        return {"success_rate": s, "collision_rate": c, "mean_return": r}
    assert better_evaluation(ev(0, 1, -9), None)
    assert better_evaluation(ev(0.5, 0.5, -9), ev(0.4, 0, 9))
    assert better_evaluation(ev(0.5, 0.1, -9), ev(0.5, 0.2, 9))
    assert better_evaluation(ev(0.5, 0.1, 2), ev(0.5, 0.1, 1))
    assert not better_evaluation(ev(0.5, 0.1, 1), ev(0.5, 0.1, 1))  # the earlier of equals stays


def test_best_checkpoint_holds_the_policy_of_the_best_evaluation(tmp_path):
    """best.pt is written at the evaluation with the most successes, then the fewest
    collisions, then the highest mean return (the earliest of equals); it survives a
    resume, and its policy evaluates to the same figures."""
    from agents.checkpoint import BEST
    from agents.ddpg import DDPG
    from agents.evaluate import evaluate

    cfg = SMALL.replace(warmup_steps=60)
    tc = TrainConfig(1200, seed=1, eval_every=100, eval_episodes=4, checkpoint_every=100)
    summary = Trainer(Graded, tmp_path / "whole", cfg, tc, progress=False).run()
    evals = [r for r in read_metrics(tmp_path / "whole") if r["kind"] == "eval"]
    keys = [(r["success_rate"], -r["collision_rate"], r["mean_return"]) for r in evals]
    assert keys.index(max(keys)) not in (0, len(keys) - 1), keys  # not the first or last
    first_best = evals[keys.index(max(keys))]
    ck = load_checkpoint(tmp_path / "whole" / "checkpoints" / BEST)
    assert ck["step"] == first_best["step"] == summary["best_eval"]["step"]
    assert ck["eval"]["mean_return"] == first_best["mean_return"]
    agent = DDPG(Graded.observation_space, Graded.action_space, cfg)
    agent.load_state_dict(ck["agent"])
    again = evaluate(agent.act, Graded(), tc.eval_episodes, tc.seed)
    assert again["success_rate"] == first_best["success_rate"]
    assert again["mean_return"] == pytest.approx(first_best["mean_return"])

    Trainer(Graded, tmp_path / "split", cfg, TrainConfig(
        650, seed=1, eval_every=100, eval_episodes=4, checkpoint_every=100),
        progress=False).run()
    Trainer(Graded, tmp_path / "split", cfg, tc, progress=False).run(resume=True)
    ck2 = load_checkpoint(tmp_path / "split" / "checkpoints" / BEST)
    assert ck2["step"] == ck["step"]
    for k in ck["agent"]["actor"]:
        assert torch.equal(ck["agent"]["actor"][k], ck2["agent"]["actor"][k]), k

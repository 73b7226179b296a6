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

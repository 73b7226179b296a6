"""agents/vec_train.py: N envs at once, exact resume, the update-to-data ratio; and
``zenbots train --envs`` (issue 20)."""

import gymnasium as gym
import numpy as np
import pytest
import torch
from corridor import SMALL, Corridor

from agents.checkpoint import latest_checkpoint, load_checkpoint
from agents.metrics import read_metrics
from agents.train import TrainConfig
from agents.vec_train import VecTrainer


def corridors(n):
    return lambda: gym.vector.SyncVectorEnv([Corridor] * n,
                                            autoreset_mode=gym.vector.AutoresetMode.DISABLED)


def tc(steps, **kw):
    return TrainConfig(steps, seed=3, eval_every=200, eval_episodes=2, checkpoint_every=150,
                       log_every=50, num_envs=3, **kw)


def state(run_dir):
    return load_checkpoint(latest_checkpoint(run_dir)), list(read_metrics(run_dir))


@pytest.mark.parametrize("variant", [{}, {"n_step": 3, "obs_norm": True}])
def test_a_vector_run_resumes_bit_for_bit(tmp_path, variant):
    cfg = SMALL.replace(**variant)
    VecTrainer(corridors(3), tmp_path / "whole", cfg, tc(600), Corridor, progress=False).run()
    VecTrainer(corridors(3), tmp_path / "split", cfg, tc(330), Corridor, progress=False).run()
    VecTrainer(corridors(3), tmp_path / "split", cfg, tc(600), Corridor,
               progress=False).run(resume=True)
    (a, ma), (b, mb) = state(tmp_path / "whole"), state(tmp_path / "split")
    assert a["step"] == b["step"] == 600 and a["episode"] == b["episode"] > 20
    for k in a["agent"]["actor"]:
        assert torch.equal(a["agent"]["actor"][k], b["agent"]["actor"][k]), k
    assert np.array_equal(a["buffer"]["obs"], b["buffer"]["obs"])
    assert ma == mb
    episodes = [r for r in ma if r["kind"] == "episode"]
    assert {r["env"] for r in episodes} == {0, 1, 2}  # every sub-env ran episodes
    assert len({r["episode"] for r in episodes}) == len(episodes)  # each episode once


def test_the_same_seed_gives_the_same_run_and_another_seed_another(tmp_path):
    runs = []
    for name, seed in (("a", 3), ("b", 3), ("c", 4)):
        t = TrainConfig(300, seed=seed, eval_every=0, checkpoint_every=300, num_envs=3)
        VecTrainer(corridors(3), tmp_path / name, SMALL, t, Corridor, progress=False).run()
        runs.append(state(tmp_path / name)[0]["agent"]["actor"])
    assert all(torch.equal(runs[0][k], runs[1][k]) for k in runs[0])
    assert not all(torch.equal(runs[0][k], runs[2][k]) for k in runs[0])


@pytest.mark.parametrize("utd", [0.5, 2.0])
def test_the_update_to_data_ratio_sets_the_updates_per_env_step(tmp_path, utd, monkeypatch):
    from agents.ddpg import DDPG

    counted = []
    update = DDPG.update
    monkeypatch.setattr(DDPG, "update", lambda self, *a: counted.append(1) or update(self, *a))
    t = TrainConfig(300, seed=0, eval_every=0, checkpoint_every=300, num_envs=3, utd=utd)
    VecTrainer(corridors(3), tmp_path, SMALL, t, Corridor, progress=False).run()
    after_warmup = 300 - 51  # the first vector step past the 50 warm-up steps ends at 51
    assert abs(len(counted) - utd * after_warmup) <= 3 * utd + 1


def test_a_vector_env_that_autoresets_is_refused(tmp_path):
    t = TrainConfig(30, num_envs=2)
    vec = lambda: gym.vector.SyncVectorEnv([Corridor] * 2)  # noqa: E731  (NEXT_STEP)
    with pytest.raises(ValueError, match="AutoresetMode.DISABLED"):
        VecTrainer(vec, tmp_path, SMALL, t, Corridor, progress=False).run()


def test_a_resume_with_another_env_count_is_refused(tmp_path):
    VecTrainer(corridors(3), tmp_path, SMALL, tc(160), Corridor, progress=False).run()
    with pytest.raises(ValueError, match="made with 3 envs, this run has 2"):
        VecTrainer(corridors(2), tmp_path, SMALL, TrainConfig(300, num_envs=2), Corridor,
                   progress=False).run(resume=True)


def test_zenbots_train_envs_two_process(tmp_path, capsys):
    from zenbots.cli import main

    out = tmp_path / "run"
    assert main(["train", "--world", "nav_random_empty", "--recipe", "tuned", "--envs", "2",
                 "--utd", "0.5", "--steps", "400", "--eval-every", "0", "--out", str(out),
                 "--quiet"]) == 0
    rows = list(read_metrics(out))
    assert {r["env"] for r in rows if r["kind"] == "episode"} <= {0, 1}
    ck = load_checkpoint(latest_checkpoint(out))
    assert ck["step"] == 400 and ck["num_envs"] == 2
    for bad in ("0", "-2", "two"):
        with pytest.raises(SystemExit):
            main(["train", "--world", "nav_random_empty", "--envs", bad, "--out",
                  str(tmp_path / "x")])
        assert "--envs: expected a positive integer" in capsys.readouterr().err

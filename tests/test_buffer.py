"""agents/buffer.py, and how the trainer fills it (terminated vs truncated, n-step)."""

import numpy as np
import pytest
import torch
from corridor import ACT, SMALL, Corridor

from agents.buffer import ReplayBuffer
from agents.checkpoint import latest_checkpoint, load_checkpoint
from agents.ddpg import DDPG
from agents.evaluate import train_seed
from agents.metrics import read_metrics
from agents.train import TrainConfig, Trainer


def test_buffer_wraps_around_and_round_trips():
    buf = ReplayBuffer(1, 1, 5, np.random.default_rng(0))
    for i in range(7):
        buf.add([i], [i], i, [i + 1], i == 6)
    assert len(buf) == 5 and buf.ptr == 2
    assert buf.obs[:, 0].tolist() == [5, 6, 2, 3, 4]  # 0 and 1 were overwritten
    assert buf.term.tolist() == [0, 1, 0, 0, 0]
    obs, *_ = buf.sample(100)
    assert set(obs[:, 0].tolist()) == {2, 3, 4, 5, 6}
    other = ReplayBuffer(1, 1, 5, np.random.default_rng(9))
    other.load_state_dict(buf.state_dict())
    assert np.array_equal(other.obs, buf.obs) and other.ptr == 2
    assert np.array_equal(other.sample(10)[0], buf.sample(10)[0])  # the RNG state too
    big = ReplayBuffer(10, 2, 1_000_000, np.random.default_rng(0))
    assert big.nbytes == 100_000_000  # 10 + 10 + 2 + 3 float32 per transition


def test_buffer_stores_terminated_not_truncated(tmp_path):
    trainer = Trainer(Corridor, tmp_path, SMALL.replace(warmup_steps=400),
                      TrainConfig(400, seed=0, eval_every=0, checkpoint_every=1000),
                      progress=False)
    trainer.run()
    ck = load_checkpoint(latest_checkpoint(tmp_path))
    episodes = [r for r in read_metrics(tmp_path) if r["kind"] == "episode"]
    terminated = sum(not r["truncated"] for r in episodes)
    assert ck["buffer"]["term"].sum() == terminated
    assert any(r["truncated"] for r in episodes)


def test_n_step_returns_sum_rewards_and_flush_at_the_episode_end(tmp_path):
    """n = 3 on the corridor: each stored reward is r_t + g r_t+1 + g^2 r_t+2 with the
    observation 3 steps on; an episode's last two have horizons 2 and 1."""
    cfg = SMALL.replace(warmup_steps=400, n_step=3, gamma=0.9)
    Trainer(Corridor, tmp_path, cfg, TrainConfig(65, seed=0, eval_every=0,
                                                 checkpoint_every=1000), progress=False).run()
    ck = load_checkpoint(latest_checkpoint(tmp_path))
    buf = ReplayBuffer(3, 2, 100, np.random.default_rng(0))
    buf.load_state_dict(ck["buffer"])
    assert len(buf) + len(ck["pending"]) == 65 and len(ck["pending"]) <= 2
    assert set(buf.horizon[:len(buf)].tolist()) == {1.0, 2.0, 3.0}
    # rebuild the one-step rewards of the first episode from the env, which is deterministic
    env = Corridor()
    obs, _ = env.reset(seed=train_seed(0, 0))
    rewards, observations, terms = [], [obs], []
    i = 0
    while True:
        obs, r, term, trunc, _ = env.step(buf.act[i])
        rewards.append(r), observations.append(obs), terms.append(term)
        i += 1
        if term or trunc:
            break
    n = len(rewards)
    for t in range(n):
        h = min(3, n - t)
        assert buf.horizon[t] == h
        assert buf.rew[t] == pytest.approx(sum(0.9**k * rewards[t + k] for k in range(h)))
        assert np.array_equal(buf.next_obs[t], observations[t + h])
        assert np.array_equal(buf.obs[t], observations[t])
        assert buf.term[t] == float(terms[t + h - 1])
    assert n < 20 or not terms[-1]  # (the corridor truncates at 20 steps)
    agent = DDPG(Corridor.observation_space, ACT, cfg, seed=0)
    nxt = torch.zeros(2, 3)
    with torch.no_grad():
        q = agent.critic_target(nxt, agent.actor_target(nxt))
    y = agent.td_target(torch.zeros(2), nxt, torch.zeros(2), torch.tensor([1.0, 3.0]))
    assert torch.allclose(y, torch.tensor([0.9, 0.729]) * q)
    with pytest.raises(ValueError, match="n_step=0"):
        SMALL.replace(n_step=0)

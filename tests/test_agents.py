"""agents/: the DDPG core, its noise and buffer, checkpoints, and exact resume."""

import json

import gymnasium as gym
import numpy as np
import pytest
import torch
from gymnasium import spaces

from agents.buffer import ReplayBuffer
from agents.checkpoint import latest_checkpoint, load_checkpoint, save_checkpoint
from agents.ddpg import DDPG
from agents.evaluate import eval_seed, evaluate, train_seed
from agents.metrics import read_metrics
from agents.noise import OUNoise
from agents.presets import DDPGConfig, preset
from agents.train import TrainConfig, Trainer
from conftest import nav_single

OBS = spaces.Box(-1, 1, (3,), np.float32)
ACT = spaces.Box(-1, 1, (2,), np.float32)
SMALL = DDPGConfig(actor_hidden=(16, 16), critic_hidden=(16, 16), critic_head=(8,),
                   warmup_steps=50, buffer_size=1000)


def test_preset_names_and_settings_are_checked():
    with pytest.raises(ValueError, match="preset 'nope'"):
        preset("nope")
    with pytest.raises(ValueError, match="unknown DDPG settings: lr"):
        preset("seed").replace(lr=1)


def test_mlp_networks_have_the_seed_literal_shapes():
    agent = DDPG(spaces.Box(-1, 1, (10,)), ACT, preset("seed_literal"))
    widths = [m.out_features for m in agent.actor.modules() if isinstance(m, torch.nn.Linear)]
    assert widths == [400, 300, 200, 2]
    lin = [m for m in agent.critic.modules() if isinstance(m, torch.nn.Linear)]
    assert [(m.in_features, m.out_features) for m in lin] == [(10, 400), (400, 300),
                                                              (302, 200), (200, 1)]
    a = agent.act(np.zeros(10, np.float32))
    assert a.shape == (2,) and np.all(np.abs(a) < 1)  # the rescaled sigmoid stays in bounds


def test_critic_layer_norm_bounds_the_features_the_q_head_sees():
    agent = DDPG(OBS, ACT, SMALL.replace(critic_layer_norm=True, twin_critics=True), seed=0)
    for critic in (*agent.critics, *agent.critic_targets):
        norms = [m for m in critic.modules() if isinstance(m, torch.nn.LayerNorm)]
        assert [m.normalized_shape for m in norms] == [(16,), (16,), (8,)]
    assert not any(isinstance(m, torch.nn.LayerNorm) for m in agent.actor.modules())
    feats = {}
    agent.critic.head.register_forward_hook(lambda m, i, o: feats.setdefault("x", o))
    agent.critic(torch.full((4, 3), 1e4), torch.zeros(4, 2))  # far outside the data
    assert feats["x"].abs().max() < 10  # LayerNorm then LeakyReLU: O(sqrt(width)), not 1e4


def test_td_target_masks_terminated_only():
    agent = DDPG(OBS, ACT, SMALL, seed=0)
    rew = torch.tensor([1.0, 1.0, -2.0])
    nxt = torch.tensor([[0.1, 0.2, 0.3], [0.1, 0.2, 0.3], [-0.5, 0.0, 0.5]])
    term = torch.tensor([0.0, 1.0, 0.0])  # the first and last are truncations or mid-episode
    with torch.no_grad():
        q_next = agent.critic_target(nxt, agent.actor_target(nxt))
    y = agent.td_target(rew, nxt, term)
    assert y[0] == pytest.approx(1.0 + 0.99 * q_next[0].item())
    assert y[1] == 1.0  # terminal: no bootstrap
    assert y[2] == pytest.approx(-2.0 + 0.99 * q_next[2].item())
    assert q_next[0] != 0


def test_update_moves_targets_by_tau_and_freezes_the_critic_for_the_actor():
    agent = DDPG(OBS, ACT, SMALL.replace(tau=0.5), seed=0)
    before = [p.clone() for p in agent.critic_target.parameters()]
    rng = np.random.default_rng(0)
    batch = (rng.random((8, 3), dtype=np.float32), rng.random((8, 2), dtype=np.float32),
             rng.random(8, dtype=np.float32), rng.random((8, 3), dtype=np.float32),
             np.zeros(8, np.float32))
    out = agent.update(*batch)
    assert set(out) == {"critic_loss", "actor_loss", "q"}
    for b, t, s in zip(before, agent.critic_target.parameters(), agent.critic.parameters(),
                       strict=True):
        assert torch.allclose(t, b + 0.5 * (s - b))
    assert all(p.requires_grad for p in agent.critic.parameters())
    assert all(p.grad is None or p.grad.abs().sum() > 0 for p in agent.actor.parameters())


def test_ou_noise_statistics():
    noise = OUNoise(2, 0.0, 0.2, 0.15, np.random.default_rng(0))
    x = np.array([noise() for _ in range(200_000)])
    stationary = 0.15 / np.sqrt(1 - 0.8**2)  # 0.25
    assert np.abs(x.mean(0)).max() < 0.01
    assert x.std(0) == pytest.approx([stationary] * 2, rel=0.03)
    lag1 = [np.corrcoef(x[:-1, i], x[1:, i])[0, 1] for i in range(2)]
    assert lag1 == pytest.approx([0.8, 0.8], abs=0.01)
    noise.reset()
    assert np.all(noise.x == 0)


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


def test_an_interrupted_save_leaves_the_previous_checkpoint(tmp_path, monkeypatch):
    save_checkpoint(tmp_path, 10, {"step": 10, "w": torch.ones(3)})

    def dying_save(obj, f):
        f.write(b"half a checkpoint")
        raise KeyboardInterrupt  # killed mid-write

    monkeypatch.setattr(torch, "save", dying_save)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint(tmp_path, 20, {"step": 20})
    latest = latest_checkpoint(tmp_path)
    assert load_checkpoint(latest)["step"] == 10
    assert not list((tmp_path / "checkpoints").glob("*.tmp"))
    (tmp_path / "checkpoints" / "latest.json").write_text(json.dumps({"file": "gone.pt"}))
    with pytest.raises(FileNotFoundError, match="gone.pt, which is missing"):
        latest_checkpoint(tmp_path)


def test_checkpoints_keep_the_newest_two(tmp_path):
    for step in (1, 2, 3):
        save_checkpoint(tmp_path, step, {"step": step})
    names = sorted(p.name for p in (tmp_path / "checkpoints").glob("*.pt"))
    assert names == ["step_000000002.pt", "step_000000003.pt"]


def test_train_and_eval_seeds_never_meet():
    train = {train_seed(s, i) for s in range(3) for i in range(2000)}
    ev = {eval_seed(s, i) for s in range(3) for i in range(2000)}
    assert not train & ev and len(train) == 6000


class Corridor(gym.Env):
    """Walk right to x >= 1 (terminated), or time out after 20 steps (truncated)."""

    observation_space = spaces.Box(-5, 5, (3,), np.float32)
    action_space = ACT

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.x, self.t = float(self.np_random.uniform(-0.5, 0.5)), 0
        return self._obs(), {}

    def _obs(self):
        return np.array([self.x, self.t / 20, 1.0], np.float32)

    def step(self, action):
        self.x += 0.1 * float(action[0])
        self.t += 1
        done = self.x >= 1.0
        return self._obs(), float(done) - 0.01, done, self.t >= 20 and not done, {
            "success": done}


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


def test_evaluation_is_noise_free_and_repeatable():
    agent = DDPG(Corridor.observation_space, ACT, SMALL, seed=3)
    env = Corridor()
    a, b = evaluate(agent.act, env, 3, seed=5), evaluate(agent.act, env, 3, seed=5)
    assert a == b and set(a) == {"episodes", "success_rate", "collision_rate", "timeout_rate",
                                 "contact_rate", "mean_return", "mean_episode_steps"}


def _state(run_dir):
    ck = load_checkpoint(latest_checkpoint(run_dir))
    return ck, [r for r in read_metrics(run_dir)]


def test_running_norm():
    from agents.normalize import RunningNorm

    rng = np.random.default_rng(0)
    x = rng.normal([1.0, -2.0], [0.5, 3.0], size=(5000, 2))
    norm = RunningNorm(2, clip=3.0)
    for row in x:
        norm.update(row)
    assert norm.mean == pytest.approx(x.mean(0)) and norm.std == pytest.approx(x.std(0))
    z = norm(torch.tensor([[1.0, -2.0], [100.0, -2.0]]))
    assert z[0].abs().max() < 0.1 and z[1, 0] == 3.0  # clipped
    other = RunningNorm(2)
    other.load_state_dict(norm.state_dict())
    assert torch.equal(other(torch.ones(1, 2)), RunningNorm.__call__(norm, torch.ones(1, 2)))


def test_td3_options_change_the_target():
    td3 = SMALL.replace(twin_critics=True, target_noise=0.2, policy_delay=2)
    agent = DDPG(OBS, ACT, td3, seed=0)
    assert len(agent.critics) == 2
    nxt = torch.zeros(4, 3)
    with torch.no_grad():
        a = agent.actor_target(nxt)
        q = torch.minimum(*(c(nxt, a) for c in agent.critic_targets))
    torch.manual_seed(0)
    y = agent.td_target(torch.zeros(4), nxt, torch.zeros(4))
    assert not torch.allclose(y, 0.99 * q)  # the smoothing noise moved the target action
    batch = [np.zeros((4, 3), np.float32), np.zeros((4, 2), np.float32), np.zeros(4, np.float32),
             np.zeros((4, 3), np.float32), np.zeros(4, np.float32)]
    assert "actor_loss" not in agent.update(*batch)  # delayed actor: every second update
    assert "actor_loss" in agent.update(*batch)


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


class _Payload:
    """Unpickling it would run code."""

    def __reduce__(self):
        import os

        return (os.system, ("echo pwned > /dev/null",))


def test_a_checkpoint_that_would_run_code_is_refused(tmp_path):
    import torch

    from agents.checkpoint import load_checkpoint

    good = tmp_path / "good.pt"
    torch.save({"step": 3, "buffer": np.arange(4, dtype=np.float32),
                "rng": np.random.default_rng(0).bit_generator.state}, good)
    assert load_checkpoint(good)["step"] == 3
    bad = tmp_path / "bad.pt"
    torch.save({"step": 3, "evil": _Payload()}, bad)
    with pytest.raises(ValueError, match="bad.pt: not a readable checkpoint"):
        load_checkpoint(bad)


KILLED = """
import os, sys
sys.path.insert(0, sys.argv[2])
import agents.train as train
from test_agents import Corridor, SMALL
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


class Bumpy(Corridor):
    """Touches a wall at step 3 without ending; reaches the end if pushed hard enough."""

    def step(self, action):
        obs, r, done, trunc, info = super().step(action)
        return obs, r, done, trunc, {**info, "collision": self.t == 3}


def test_a_touch_that_does_not_end_the_episode_counts_as_a_collision():
    env = Bumpy()
    stand = evaluate(lambda o: np.zeros(2, np.float32), env, 2)
    assert stand["collision_rate"] == 1.0 and stand["timeout_rate"] == 0.0
    assert stand["contact_rate"] == 1.0
    push = evaluate(lambda o: np.ones(2, np.float32), env, 2)  # touches, then succeeds
    assert push["success_rate"] == 1.0 and push["collision_rate"] == 0.0
    assert push["contact_rate"] == 1.0

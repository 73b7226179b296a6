"""agents/ddpg.py, networks.py and presets.py: networks, targets, updates, settings."""

import numpy as np
import pytest
import torch
from corridor import ACT, OBS, SMALL
from gymnasium import spaces

from agents.ddpg import DDPG
from agents.presets import preset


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


def test_the_actor_step_leaves_the_critic_gradient_alone(monkeypatch):
    import agents.ddpg as ddpg

    agent = DDPG(OBS, ACT, SMALL, seed=0)
    seen = {}
    step = ddpg.adam_step

    def spy(opt):
        if opt is agent.critic_opt:
            seen["critic"] = [p.grad.clone() for p in agent.critic.parameters()]
        step(opt)
    monkeypatch.setattr(ddpg, "adam_step", spy)
    rng = np.random.default_rng(1)
    agent.update(rng.random((8, 3), dtype=np.float32), rng.random((8, 2), dtype=np.float32),
                 rng.random(8, dtype=np.float32), rng.random((8, 3), dtype=np.float32),
                 np.zeros(8, np.float32))
    after = [p.grad for p in agent.critic.parameters()]
    assert all(torch.equal(a, b) for a, b in zip(seen["critic"], after, strict=True))
    assert all(p.grad is not None for p in agent.actor.parameters())


@pytest.mark.parametrize("kwargs", [{"fused": True}, {"fused": True, "amsgrad": True},
                                    {"foreach": True}])
def test_adam_step_is_bit_identical_to_step_and_survives_a_state_reload(kwargs):
    from agents.optim import adam_step

    torch.manual_seed(0)
    nets = [torch.nn.Sequential(torch.nn.Linear(3, 16), torch.nn.LeakyReLU(),
                                torch.nn.Linear(16, 2)) for _ in range(2)]
    nets[1].load_state_dict(nets[0].state_dict())
    opts = [torch.optim.Adam(n.parameters(), 1e-2, **kwargs) for n in nets]
    x = torch.randn(32, 3)
    for i in range(6):
        for net, opt, step in zip(nets, opts, (lambda o: o.step(), adam_step), strict=True):
            opt.zero_grad(set_to_none=True)
            net(x).pow(2).mean().backward()
            step(opt)
        if i == 2:  # a checkpoint restored into fresh optimisers: new state tensors
            state = opts[1].state_dict()
            opts[1] = torch.optim.Adam(nets[1].parameters(), 1e-2, **kwargs)
            opts[1].load_state_dict(state)
    for a, b in zip(nets[0].parameters(), nets[1].parameters(), strict=True):
        assert torch.equal(a, b)
    assert float(opts[1].state[next(nets[1].parameters())]["step"]) == 6
    from agents.optim import _plain
    assert _plain(opts[1]) == (kwargs == {"fused": True})  # the kernel path, not a fallback

"""The seed recipe: the report's Table 1 with the find-and-avoid code where the report is
silent (networks, optimiser, noise, drive, observation, budget), and its ablations."""

import math

import numpy as np
import pytest
import torch
from corridor import SMALL, Corridor
from gymnasium import spaces

from agents.ddpg import DDPG
from agents.evaluate import train_seed
from agents.noise import OUNoise
from agents.presets import DDPGConfig, preset
from agents.train import TrainConfig, Trainer
from conftest import nav_single, recipe_changes
from robot_controller.controllers.epuck_navigation import wheel_velocities
from supervisor_env.tasks.navigation import MAX_WHEEL_SPEED, find_and_avoid_wheels
from zenbots.recipes import RECIPES, SEED_TRAIN

OBS10 = spaces.Box(0, 4, (10,), np.float32)
ACT = spaces.Box(-1, 1, (2,), np.float32)


def test_seed_is_table_1_with_the_find_and_avoid_code():
    c = preset("seed")
    assert (c.actor_hidden, c.critic_hidden, c.critic_head) == ((400, 300, 200), (400, 300),
                                                               (200,))
    assert (c.actor_lr, c.critic_lr, c.batch_size, c.buffer_size, c.tau, c.gamma) == (
        2.5e-4, 2.5e-4, 64, 1_000_000, 0.001, 0.99)
    assert (c.ou_mu, c.ou_theta, c.ou_sigma, c.ou_dt) == (0.0, 0.2, 0.15, 0.01)
    assert (c.networks, c.critic_optimizer, c.warmup_actions) == ("find_and_avoid", "rmsprop",
                                                                 "policy")
    assert not c.freeze_actor_target  # the code's bug is an ablation only
    literal = preset("seed_literal")  # the first reading, from the report's text alone
    assert (literal.networks, literal.critic_optimizer, literal.ou_dt) == ("mlp", "adam", 1.0)
    assert RECIPES["seed"]["env"]["threshold"] == 0.12
    assert SEED_TRAIN == {"total_episodes": 499, "total_steps": 499 * 600}
    with pytest.raises(ValueError, match="critic_optimizer='sgd': expected one of"):
        DDPGConfig(critic_optimizer="sgd")


def test_each_ablation_of_seed_changes_what_its_name_says():
    learner_swaps = ("seed+progress+tuned_agent", "seed+tuned_reward+tuned_agent")
    changed = {name: recipe_changes(name, "seed") for name in RECIPES
               if name.startswith("seed") and name not in ("seed", "seed_literal")
               and name not in learner_swaps}
    reward = {"reward", "clearance", "clearance_from", "terminate_on_collision"}
    assert changed == {
        "seed+frozen_actor_target": {"agent.freeze_actor_target"},
        "seed-collision_ends": {"terminate_on_collision"}, "seed-threshold": {"threshold"},
        "seed-ou_dt": {"agent.ou_dt"}, "seed-drive": {"drive"},
        "seed-networks": {"agent.networks", "agent.actor_output", "agent.critic_optimizer"},
        "seed+progress": {"reward"}, "seed-unscaled_actions": {"agent.actor_output"},
        "seed+tuned_reward": reward, "seed+tuned_drive": {"drive", "reverse"},
        "seed+tuned_reward+tuned_obs": reward | {"ir_obs", "target_obs", "history"},
        "seed+tuned_reward+tuned_drive": reward | {"drive", "reverse"},
        "seed+tuned_reward-unscaled_actions": reward | {"agent.actor_output"},
        "seed+tuned_reward+long_episodes": reward | {"max_episode_steps"},
        "seed+tuned_task": reward | {"threshold", "drive", "reverse", "ir_obs", "target_obs",
                                     "history"}}
    # tuned's whole task on the report's learner and budget: nothing of tuned's task left out
    assert recipe_changes("seed+tuned_task", "tuned") == {
        k for k in recipe_changes("seed", "tuned") if k.startswith(("agent.", "train."))}
    # the learner swaps change the learner only, to tuned's (TD3's fixes among it)
    swap = recipe_changes("seed+progress+tuned_agent", "seed+progress")
    assert {"agent.twin_critics", "agent.n_step", "agent.networks"} <= swap
    assert swap == {k for k in recipe_changes("seed", "tuned") if k.startswith("agent.")}
    assert recipe_changes("seed+tuned_reward+tuned_agent", "seed+tuned_reward") == swap


def test_find_and_avoid_networks():
    agent = DDPG(OBS10, ACT, preset("seed"))
    kinds = [type(m).__name__ for m in agent.actor.body]
    assert kinds == ["Linear", "LeakyReLU", "LayerNorm"] * 3  # the norm after the activation
    lin = [m for m in agent.critic.modules() if isinstance(m, torch.nn.Linear)]
    assert [(m.in_features, m.out_features) for m in lin] == [
        (10, 400), (400, 300), (2, 300), (600, 200), (200, 1)]  # the action's own layer
    assert [type(m).__name__ for m in agent.critic.head] == ["Linear", "ReLU"]  # Q is linear
    assert isinstance(agent.critic_opt, torch.optim.RMSprop)
    assert isinstance(agent.actor_opt, torch.optim.Adam)
    # Xavier-uniform with LeakyReLU's gain: |w| <= gain sqrt(6 / (fan_in + fan_out))
    w = agent.actor.body[0].weight
    bound = torch.nn.init.calculate_gain("leaky_relu") * math.sqrt(6 / (10 + 400))
    assert w.abs().max() <= bound and w.abs().max() > 0.95 * bound
    # find-and-avoid sends the sigmoid as it is: (0, 1) in a [-1, 1] action space, so the
    # policy alone always drives forward at 2-4 rad/s and turns one way
    acts = np.array([agent.act(o) for o in np.random.default_rng(0).random((50, 10),
                                                                          np.float32)])
    assert acts.shape == (50, 2) and np.all((acts > 0) & (acts < 1))
    assert preset("seed").actor_output == "sigmoid_unscaled"
    # a ReLU on Q would clamp it at 0; the head's output can be negative
    q = agent.critic(torch.rand(256, 10), torch.rand(256, 2) * 2 - 1)
    assert (q < 0).any() and (q > 0).any()


def test_frozen_actor_target_reproduces_the_find_and_avoid_bug_only_when_asked():
    rng = np.random.default_rng(0)
    batch = (rng.random((8, 3), dtype=np.float32), rng.random((8, 2), dtype=np.float32),
             rng.random(8, dtype=np.float32), rng.random((8, 3), dtype=np.float32),
             np.zeros(8, np.float32))
    obs3 = spaces.Box(-1, 1, (3,), np.float32)
    for frozen in (False, True):
        agent = DDPG(obs3, ACT, SMALL.replace(tau=0.5, freeze_actor_target=frozen))
        actor0 = [p.clone() for p in agent.actor_target.parameters()]
        critic0 = [p.clone() for p in agent.critic_target.parameters()]
        for _ in range(3):
            agent.update(*batch)
        moved_actor = any(not torch.equal(a, b) for a, b in
                          zip(actor0, agent.actor_target.parameters(), strict=True))
        moved_critic = any(not torch.equal(a, b) for a, b in
                           zip(critic0, agent.critic_target.parameters(), strict=True))
        assert moved_critic and moved_actor is not frozen


def test_ou_noise_with_a_time_step():
    """One step is x + theta dt (mu - x) + sigma sqrt(dt) z, exactly."""
    noise = OUNoise(2, 0.0, 0.2, 0.15, np.random.default_rng(7), dt=0.01)
    noise.x[:] = [0.5, -0.3]
    z = np.random.default_rng(7).standard_normal(2)
    expected = np.array([0.5, -0.3]) * (1 - 0.002) + 0.015 * z
    assert np.allclose(noise(), expected, rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match="theta \\* dt <= 1"):
        OUNoise(2, 0.0, 0.2, 0.15, np.random.default_rng(0), dt=10.0)
    # dt = 1 is the per-control-step process: its lag-1 autocorrelation is 1 - theta
    slow = OUNoise(1, 0.0, 0.2, 0.15, np.random.default_rng(1), dt=0.01)
    x = np.array([slow() for _ in range(50_000)])[:, 0]
    assert np.corrcoef(x[:-1], x[1:])[0, 1] > 0.99  # the seed's noise drifts slowly


def test_policy_warmup_acts_with_the_policy_from_the_first_step(tmp_path):
    cfg = SMALL.replace(warmup_steps=50, warmup_actions="policy", ou_sigma=0.0)
    trainer = Trainer(Corridor, tmp_path / "p", cfg, TrainConfig(5, eval_every=0),
                      progress=False)
    trainer.run()
    policy = DDPG(Corridor.observation_space, ACT, cfg, seed=0)  # the trainer's, untrained
    obs, _ = Corridor().reset(seed=train_seed(0, 0))
    assert np.allclose(trainer.ep_actions[0], policy.act(obs))  # not a uniform draw
    uniform = Trainer(Corridor, tmp_path / "u", cfg.replace(warmup_actions="uniform"),
                      TrainConfig(5, eval_every=0), progress=False)
    uniform.run()
    assert not np.allclose(uniform.ep_actions[0], policy.act(obs))


def test_an_episode_budget_stops_training(tmp_path):
    trainer = Trainer(Corridor, tmp_path, SMALL.replace(warmup_steps=10),
                      TrainConfig(10_000, total_episodes=3, eval_every=0), progress=False)
    summary = trainer.run()
    assert summary["episodes"] == 3 and summary["steps"] <= 60


def test_find_and_avoid_drive():
    assert find_and_avoid_wheels(-1.0, 0.0) == (0.0, 0.0)  # gas (g + 1) 2: never backwards
    assert find_and_avoid_wheels(1.0, 0.0) == (4.0, 4.0)
    assert find_and_avoid_wheels(1.0, 1.0) == (6.0, 2.0)  # each wheel clipped to [0, 6]
    assert find_and_avoid_wheels(0.0, -1.0) == (0.0, 4.0)
    env = nav_single("nav_fixed_empty", drive="find_and_avoid")
    try:
        for act in ([0.3, -0.7], [1.0, 1.0], [-1.0, 0.2]):
            act = np.array(act, np.float32)
            cmd = env.task.command(act)
            # what the robot's controller applies is the find-and-avoid wheel speeds
            assert wheel_velocities(*cmd, MAX_WHEEL_SPEED) == pytest.approx(
                find_and_avoid_wheels(*map(float, act)), abs=1e-12)
    finally:
        env.close()


def test_find_and_avoid_observation_scaling():
    env = nav_single("nav_fixed_empty", ir_obs="find_and_avoid", target_obs="find_and_avoid")
    try:
        obs, _ = env.reset(seed=0)
        assert env.observation_space.high[0] == pytest.approx(4095 / 1023)
        assert env.observation_space.low[9] == 0.0
        x, y, yaw = env.getFromDef("EPUCK").pose2d()
        tx, ty = env.getFromDef("TARGET").getPosition()[:2]
        bearing = math.remainder(math.atan2(ty - y, tx - x) - yaw, math.tau)
        assert obs[8] == pytest.approx(math.hypot(tx - x, ty - y) / 1.5, abs=1e-6)
        assert obs[9] == pytest.approx((bearing + math.pi) / (2 * math.pi), abs=1e-6)
        assert env.observation_space.contains(obs)
    finally:
        env.close()

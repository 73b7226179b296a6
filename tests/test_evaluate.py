"""agents/evaluate.py: seeds, noise-free repeatable evaluation, outcomes."""

import numpy as np
from corridor import ACT, SMALL, Bumpy, Corridor

from agents.ddpg import DDPG
from agents.evaluate import eval_seed, evaluate, train_seed


def test_train_and_eval_seeds_never_meet():
    train = {train_seed(s, i) for s in range(3) for i in range(2000)}
    ev = {eval_seed(s, i) for s in range(3) for i in range(2000)}
    assert not train & ev and len(train) == 6000


def test_evaluation_is_noise_free_and_repeatable():
    agent = DDPG(Corridor.observation_space, ACT, SMALL, seed=3)
    env = Corridor()
    a, b = evaluate(agent.act, env, 3, seed=5), evaluate(agent.act, env, 3, seed=5)
    assert a == b and set(a) == {"episodes", "success_rate", "collision_rate", "timeout_rate",
                                 "contact_rate", "mean_return", "mean_episode_steps"}


def test_a_touch_that_does_not_end_the_episode_counts_as_a_collision():
    env = Bumpy()
    stand = evaluate(lambda o: np.zeros(2, np.float32), env, 2)
    assert stand["collision_rate"] == 1.0 and stand["timeout_rate"] == 0.0
    assert stand["contact_rate"] == 1.0
    push = evaluate(lambda o: np.ones(2, np.float32), env, 2)  # touches, then succeeds
    assert push["success_rate"] == 1.0 and push["collision_rate"] == 0.0
    assert push["contact_rate"] == 1.0


def test_each_episode_resets_with_the_seed_function_given():
    env = Corridor()
    seeds = []
    reset = env.reset

    def recording(**kw):
        seeds.append(kw["seed"])
        return reset(**kw)

    env.reset = recording
    evaluate(lambda o: np.zeros(2, np.float32), env, 3, seed=5)
    assert seeds == [eval_seed(5, i) for i in range(3)]
    seeds.clear()
    evaluate(lambda o: np.zeros(2, np.float32), env, 3, seed=5,
             reset_seed=lambda s, i: 2 * (s + i))
    assert seeds == [10, 12, 14]

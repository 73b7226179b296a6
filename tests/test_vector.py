"""zenbots/vector.py: N envs behind gymnasium's vector API."""

import numpy as np
import pytest

from zenbots.vector import env_fns, make_vec

ID = "zenbots/EpuckNavigation-v0"


def test_a_vector_env_is_n_separate_envs_bit_for_bit():
    import gymnasium as gym

    import zenbots  # noqa: F401

    kw = {"world": "nav_all_random", "scheme": "single-process", "max_episode_steps": 30}
    vec = make_vec(ID, 3, **kw)
    singles = [gym.make(ID, **kw) for _ in range(3)]
    try:
        obs, _ = vec.reset(seed=10)
        for i, env in enumerate(singles):
            o, _ = env.reset(seed=10 + i)
            assert np.array_equal(obs[i], o)
        rng = np.random.default_rng(0)
        for _ in range(30):  # the episodes end at 30 steps: the vector autoresets next step
            a = rng.uniform(-1, 1, (3, 2)).astype(np.float32)
            obs, rew, term, trunc, _ = vec.step(a)
            for i, env in enumerate(singles):
                o, r, t, tr, _ = env.step(a[i])
                assert np.array_equal(obs[i], o) and rew[i] == r and (term[i], trunc[i]) == (t, tr)
        assert trunc.all()
        obs, rew, *_ = vec.step(np.zeros((3, 2), np.float32))  # NEXT_STEP autoreset
        assert np.all(rew == 0)
    finally:
        vec.close()
        for env in singles:
            env.close()


def test_the_lockstep_vector_env_is_sync_vector_env_bit_for_bit_in_the_two_process_scheme():
    import gymnasium as gym

    kw = {"world": "nav_all_random", "scheme": "two-process", "max_episode_steps": 25}
    runs = []
    for vec in (make_vec(ID, 3, **kw), gym.vector.SyncVectorEnv(env_fns(ID, 3, **kw))):
        try:
            assert vec.metadata["autoreset_mode"] == gym.vector.AutoresetMode.NEXT_STEP
            obs, _ = vec.reset(seed=5)
            rng, out = np.random.default_rng(1), [obs]
            for _ in range(60):  # two autoresets on the way
                o, r, te, tr, info = vec.step(rng.uniform(-1, 1, (3, 2)).astype(np.float32))
                out.append(np.concatenate([o.ravel(), r, te, tr]))
            runs.append(out)
        finally:
            vec.close()
    assert all(np.array_equal(a, b) for a, b in zip(*runs, strict=True))


def test_a_dead_robot_of_n_is_a_named_error():
    from transport import PeerDiedError

    vec = make_vec(ID, 2, world="nav_random_empty", scheme="two-process", max_episode_steps=50)
    try:
        vec.reset(seed=0)
        vec.step(np.zeros((2, 2), np.float32))
        next(iter(vec.envs[1].unwrapped.processes.values())).popen.kill()
        with pytest.raises(PeerDiedError, match="sub-env 1: .*EPUCK"):
            for _ in range(5):
                vec.step(np.zeros((2, 2), np.float32))
    finally:
        vec.close()


def test_stable_baselines3_vec_envs_run_zenbots_envs_unmodified():
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

    for cls, scheme, kw in ((DummyVecEnv, "two-process", {}),
                            (SubprocVecEnv, "single-process", {"start_method": "spawn"})):
        sb3 = cls(env_fns(ID, 2, world="nav_random_empty", scheme=scheme,
                          max_episode_steps=5), **kw)
        try:
            assert sb3.reset().shape == (2, 10)
            for _ in range(5):  # to the episodes' end: SB3 resets by itself
                obs, rew, done, info = sb3.step(np.zeros((2, 2), np.float32))
            assert obs.shape == (2, 10) and rew.shape == (2,) and done.all()
            assert info[0]["terminal_observation"].shape == (10,)
        finally:
            sb3.close()


@pytest.mark.parametrize("n", [0, -1, 2.5, True])
def test_a_bad_env_count_is_named(n):
    with pytest.raises(ValueError, match="num_envs=.*expected an int >= 1"):
        make_vec(ID, n)

"""zenbots/ray_envs.py on a local Ray cluster: the same steps as one machine's vector env,
a trainer fed by Ray workers, and a lost worker named (issue 20)."""

import numpy as np
import pytest

ray = pytest.importorskip("ray")

from zenbots.vector import env_fns, make_vec  # noqa: E402

ID = "zenbots/EpuckNavigation-v0"
KW = {"world": "nav_all_random", "scheme": "two-process", "max_episode_steps": 30}


@pytest.fixture(scope="module")
def cluster():
    import signal

    from zenbots.ray_envs import init_ray

    before = signal.getsignal(signal.SIGTERM)
    init_ray(num_cpus=2)
    assert signal.getsignal(signal.SIGTERM) is before  # Ray's handler stays out of pytest
    yield
    ray.shutdown()
    assert signal.getsignal(signal.SIGTERM) is before


def test_envs_on_ray_workers_step_as_on_one_machine(cluster):
    from gymnasium.vector import AutoresetMode

    from zenbots.ray_envs import RayVecEnv

    results = []
    for vec in (RayVecEnv(env_fns(ID, 1, **KW)[0], 3, 2),
                make_vec(ID, 3, autoreset_mode=AutoresetMode.DISABLED, **KW)):
        try:
            obs, _ = vec.reset(seed=[7, 8, 9])
            rng, out = np.random.default_rng(2), [obs]
            for _ in range(40):
                o, r, te, tr, info = vec.step(rng.uniform(-1, 1, (3, 2)).astype(np.float32))
                out.append(np.concatenate([o.ravel(), r, te, tr]))
                done = te | tr
                if done.any():  # the caller resets (AutoresetMode.DISABLED)
                    o2, _ = vec.reset(seed=[100, 101, 102], options={"reset_mask": done})
                    out.append(o2.ravel())
            assert "success" in info and info["_success"].all()
            results.append(out)
        finally:
            vec.close()
    assert all(np.array_equal(a, b) for a, b in zip(*results, strict=True))


def test_a_trainer_fed_by_ray_workers(cluster, tmp_path):
    import gymnasium as gym

    from agents.metrics import read_metrics
    from agents.presets import preset
    from agents.train import TrainConfig
    from agents.vec_train import VecTrainer
    from zenbots.ray_envs import RayVecEnv

    one = env_fns(ID, 1, **KW)[0]
    tr = VecTrainer(lambda: RayVecEnv(one, 2, 2), tmp_path, preset("tuned").replace(
        warmup_steps=60), TrainConfig(200, eval_every=200, eval_episodes=1, num_envs=2),
        lambda: gym.make(ID, **{**KW, "scheme": "single-process"}), progress=False)
    summary = tr.run()
    assert summary["steps"] == 200
    rows = list(read_metrics(tmp_path))
    assert {r["env"] for r in rows if r["kind"] == "episode"} == {0, 1}
    assert any(r["kind"] == "eval" for r in rows)


def test_a_lost_worker_is_a_named_error(cluster):
    from zenbots.ray_envs import RayVecEnv, WorkerLostError

    vec = RayVecEnv(env_fns(ID, 1, **KW)[0], 2, 2)
    try:
        vec.reset(seed=0)
        vec.step(np.zeros((2, 2), np.float32))
        ray.kill(vec.workers[1])
        with pytest.raises(WorkerLostError, match=r"Ray worker 1 \(envs 1-1\) was lost"):
            vec.step(np.zeros((2, 2), np.float32))
    finally:
        vec.close()
    with pytest.raises(ValueError, match="num_workers=3"):
        RayVecEnv(env_fns(ID, 1, **KW)[0], 2, 3)


def test_zenbots_train_on_ray_workers(cluster, tmp_path, capsys):
    from agents.checkpoint import latest_checkpoint, load_checkpoint
    from zenbots.cli import main

    out = tmp_path / "run"
    assert main(["train", "--world", "nav_random_empty", "--recipe", "tuned", "--envs", "2",
                 "--ray", "2", "--steps", "300", "--eval-every", "0", "--out", str(out),
                 "--quiet"]) == 0
    assert load_checkpoint(latest_checkpoint(out))["step"] == 300
    assert main(["train", "--world", "nav_random_empty", "--envs", "2", "--ray", "3",
                 "--out", str(tmp_path / "x")]) == 2
    assert "--ray 3: more workers than envs (2)" in capsys.readouterr().err

"""examples/deepworlds beyond loading: its seeding hook repeats an unseeded program's draws,
and the Panda's arm does what deepworlds' runner tells it, as an ideal arm would."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from worlds import Simulator, load_world

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "deepworlds"
sys.path.insert(0, str(EXAMPLES))
DRAW = "import numpy, torch; print(numpy.random.rand(), torch.rand(1).item())"


def draws(seed: str | None) -> str:
    env = {k: v for k, v in os.environ.items() if k != "ZB_SEED"}
    env["PYTHONPATH"] = str(EXAMPLES / "seeded")
    if seed is not None:
        env["ZB_SEED"] = seed
    out = subprocess.run([sys.executable, "-c", DRAW], env=env, capture_output=True,
                         text=True, timeout=60, check=True)
    return out.stdout.strip()


def test_seed_makes_an_unseeded_programs_draws_repeat():
    """``SEED=N bash run.sh``'s hook: numpy's and torch's global generators start from N in
    each program; without ZB_SEED they stay unseeded."""
    import torch

    np.random.seed(7)
    torch.manual_seed(7)
    expected = f"{np.random.rand()} {torch.rand(1).item()}"
    assert draws("7") == draws("7") == expected
    assert draws(None) != draws(None)


@pytest.fixture(scope="module")
def panda(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("panda")
    shutil.copy(EXAMPLES / "panda_goal_reaching.toml", tmp)
    program = tmp / "controllers" / "robot_supervisor_manager" / "robot_supervisor_manager.py"
    program.parent.mkdir(parents=True)
    program.write_text("")  # run.sh puts deepworlds' program here
    return load_world(tmp / "panda_goal_reaching.toml")


def test_the_panda_reaches_each_position_deepworlds_commands(panda):
    """deepworlds' runner moves each joint by up to 0.032 rad an action at velocity 10 and
    waits (up to 20 steps) until the sensors are within 1e-4 of the targets. After that wait
    zenbots' joints are within 5e-4 rad of their targets (gravity holds the elbow ~1e-4
    short, so the wait often runs its 20 steps) and the end effector is within 1 mm of where
    the commanded joints put it (examples/deepworlds/panda_ideal_arm.py's ideal arm): the
    task's scores are the task's, not the simulator's."""
    from panda_ideal_arm import HIGH, LOW, IdealArm

    ideal = IdealArm(self_collision=False)
    try:
        rng = np.random.default_rng(0)
        drift = np.zeros(7)
        with Simulator(panda, seed=0) as sim:
            sim.reset(seed=0)
            robot = sim.robots["PANDA"]
            base = np.array(robot.origin()[0])
            q, lags, errors = np.zeros(7), [], []
            for _ in range(40):
                drift = 0.9 * drift + rng.normal(0.0, 0.3, 7)  # a wandering, OU-like action
                q = np.clip(q + np.clip(drift, -1, 1) * 0.032, LOW, HIGH)
                for i, target in enumerate(q):
                    robot.set_motor(f"motor{i + 1}", position=float(target), velocity=10.0)
                for _ in range(20):
                    sim.step()
                    now = np.array([robot.joint_state(f"panda_joint{i + 1}")[0] for i in range(7)])
                    if np.all(np.abs(now - q) < 1e-4):
                        break
                lags.append(float(np.abs(now - q).max()))
                hand = sim.getFromDef("endEffector").getPosition()  # what the runner reads
                errors.append(np.linalg.norm(np.array(hand) - base - ideal.tip_position(q)))
    finally:
        ideal.close()
    assert max(lags) < 5e-4, max(lags)  # rad, after the runner's wait
    assert max(errors) < 1e-3, max(errors)  # m


FAKE_AGENT = '''
import numpy as np
import torch as T


class DDPGAgent:
    """A stand-in for deepworlds' agent: it draws from both generators and learns."""

    def __init__(self, **kwargs):
        self.device = T.device('cuda:0' if T.cuda.is_available() else 'cuda:1')
        self.weights = T.nn.Linear(10, 7)
        self.memory = []

    def choose_action(self, state):
        with T.no_grad():
            mu = T.tanh(self.weights(T.tensor(state, dtype=T.float32)))
        return (mu + T.randn(7) * 0.3).numpy() + np.random.normal(0, 0.1, 7)

    def remember(self, state, action, reward, new_state, done):
        self.memory.append((state, action, reward))

    def learn(self):
        picks = np.random.randint(0, len(self.memory), 8)
        loss = sum(-self.memory[i][2] * self.weights.weight.sum() for i in picks)
        loss.backward()
        with T.no_grad():
            self.weights.weight -= 1e-4 * self.weights.weight.grad
        self.weights.weight.grad = None
'''


def test_a_resumed_ideal_arm_run_scores_as_one_never_stopped(tmp_path):
    """panda_ideal_arm.py --checkpoint: 2 episodes, then a resume to 4, give the same four
    scores as 4 episodes in one go (the agent, its memory and both generators are saved);
    a resume with other settings is refused by name."""
    from panda_ideal_arm import EXAMPLE, SettingsMismatchError, run

    deepworlds = tmp_path / "dw"
    (deepworlds / EXAMPLE / "agent").mkdir(parents=True)
    (deepworlds / EXAMPLE / "agent" / "ddpg.py").write_text(FAKE_AGENT)
    whole = run(deepworlds, seed=3, episodes=4, self_collision=False)
    checkpoint = tmp_path / "run.pt"
    first = run(deepworlds, seed=3, episodes=2, self_collision=False, checkpoint=checkpoint)
    assert checkpoint.exists() and first == whole[:2]
    resumed = run(deepworlds, seed=3, episodes=4, self_collision=False, checkpoint=checkpoint)
    assert resumed == whole
    assert len(set(whole)) == 4  # the episodes differ: the draws matter
    with pytest.raises(SettingsMismatchError, match="'seed': 3.*not.*'seed': 4"):
        run(deepworlds, seed=4, episodes=6, self_collision=False, checkpoint=checkpoint)


def test_v2_curve_counts_each_window_across_difficulties():
    """v2_curve.py's windows: the trainer's counters are cumulative over its whole run, so
    a window's figure is the rise within it, across a difficulty's edge too, and the last
    window ends with the log."""
    from v2_curve import windows

    def at(step, diff, ended, reached):
        return (step, diff, {"ended": ended, "reached": reached, "collisions": ended - reached,
                             "timeouts": 0})

    log = [at(2048, "diff_0", 1, 1), at(4096, "diff_0", 3, 2), at(6144, "diff_1", 7, 6),
           at(8192, "diff_1", 8, 6), at(9000, "diff_1", 12, 10)]
    rows = windows(log, 4096)
    assert list(rows) == [4096, 8192, 12288]
    assert [(r["difficulty"], r["ended"], r["reached"], r["collisions"]) for r in rows.values()] \
        == [("diff_0", 3, 2, 1), ("diff_1", 5, 4, 1), ("diff_1", 4, 4, 0)]
    assert rows[12288]["last_step"] == 9000
    assert windows([], 4096) == {}


def test_find_and_avoid_v2_sed_sends_the_envs_own_methods_through_unwrapped(tmp_path):
    """find_and_avoid_v2.sed: what deepworlds' trainer reads of its env through SB3's
    wrappers (gymnasium 1.x no longer forwards it) goes through `env.unwrapped`, the end
    of a difficulty's calls included; its test loop's gym 0.21 reset and four-tuple step
    become gymnasium's, and other calls of reset and step stay as they are."""
    src = tmp_path / "trainer.py"
    src.write_text("env.set_difficulty(d)\nself.env.clear_smoothness_list()\n"
                   "self.env.clear_min_dist_reached_list()\nn = env.reset_count\n"
                   "env.step(a)\nmy_env.reset_count\nobs, info = env.reset(seed=1)\n"
                   "    obs = env.reset()\n"
                   "        obs, rewards, done, info = env.step(action)\n")
    script = (EXAMPLES / "find_and_avoid_v2.sed").read_text()
    subprocess.run(["sed", "-i", "-E", "-e", script, str(src)], check=True, timeout=30)
    assert src.read_text().splitlines() == [
        "env.unwrapped.set_difficulty(d)", "self.env.unwrapped.clear_smoothness_list()",
        "self.env.unwrapped.clear_min_dist_reached_list()", "n = env.unwrapped.reset_count",
        "env.step(a)", "my_env.reset_count", "obs, info = env.reset(seed=1)",
        "    obs, _ = env.reset()",
        "        obs, rewards, terminated, truncated, info = env.step(action)",
        "        done = terminated or truncated"]


def test_summarize_reads_a_runners_scores_in_blocks(tmp_path):
    """summarize.py: the scores a runner prints, by block of 50 and of 500 (the last block
    ends with the log), the first and last 100, and the tracebacks it printed."""
    from summarize import summary

    scores = [float(i % 7) - (i // 500) * 10 for i in range(1200)]
    lines = [f"===episode_count: {i} ===\nEpisode # {i} score: {x!r}"
             for i, x in enumerate(scores)]
    (tmp_path / "log.txt").write_text("\n".join(lines + ["Traceback (most recent call last):"]))
    out = summary(tmp_path)
    assert out["episodes"] == 1200 and out["tracebacks"] == 1
    assert out["by_500"] == [round(float(np.mean(scores[i:i + 500])), 3)
                             for i in (0, 500, 1000)]
    assert len(out["by_50"]) == 24 and out["by_50"][-1] == round(float(np.mean(scores[-50:])), 3)
    assert out["first_100"] == round(float(np.mean(scores[:100])), 3)
    assert out["last_100"] == round(float(np.mean(scores[-100:])), 3)

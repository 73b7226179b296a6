"""deepworlds' Panda runner on an ideal arm: every commanded joint position is reached
exactly, so its scores are those of the task and the agent alone, with no simulator.

    python examples/deepworlds/panda_ideal_arm.py DEEPWORLDS --seed 0 --episodes 300

DEEPWORLDS is a copy of aidudezzz/deepworlds: its DDPG agent (`agent/ddpg.py`, GPL-3.0,
not part of zenbots) is imported from there and put on the CPU. The loop follows its
`DDPG_runner.py` draw for draw: the same seeds give the same targets, networks, noise and
replay samples as `SEED=N bash run.sh ... panda_goal_reaching.toml`, so the two runs'
episode scores compare one to one, and their difference is what zenbots' arm does
otherwise than it is told. PyBullet here only computes the end effector's position
(`panda_grasptarget` of pybullet_data's Panda, the point the world file names
`endEffector`). `--self-collision` refuses a commanded pose whose links overlap, or that
touches the floor, as a Webots arm with `selfCollision TRUE` would stop short of it.

`--checkpoint FILE` saves the run (agent, replay memory, noise, both generators, scores)
every `--checkpoint-every` episodes and at the end, and resumes from FILE if it exists: a
resumed run scores exactly as one that was never stopped.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import sys
import warnings
from pathlib import Path

import numpy as np
import pybullet as p
import pybullet_data
import torch

EXAMPLE = "examples/panda/panda_goal_reaching/controllers/robot_supervisor_manager"
LOW = np.array([-2.8972, -1.7628, -2.8972, -3.0718, -2.8972, -0.0175, -2.8972])
HIGH = np.array([2.8972, 1.7628, 2.8972, -0.0698, 2.8972, 3.7525, 2.8972])
# deepworlds' world: TARGET1..TARGET9, a 3 x 3 grid 0.5 m up (panda_goal_reaching.toml)
TARGETS = np.array([(0.5, 0, 0.5), (0.4, 0, 0.5), (0.6, 0, 0.5),
                    (0.4, -0.2, 0.5), (0.5, -0.2, 0.5), (0.6, -0.2, 0.5),
                    (0.4, 0.2, 0.5), (0.5, 0.2, 0.5), (0.6, 0.2, 0.5)])
STEPS, SCALE = 300, 0.032


def load_agent_class(deepworlds: Path):
    """deepworlds' DDPGAgent, its device made the CPU (it asks for `cuda:1` without CUDA)."""
    src = (deepworlds / EXAMPLE / "agent" / "ddpg.py").read_text()
    asks = "T.device('cuda:0' if T.cuda.is_available() else 'cuda:1')"
    if asks not in src:
        sys.exit(f"panda_ideal_arm: {deepworlds / EXAMPLE}/agent/ddpg.py does not pick its "
                 f"device as {asks}: another deepworlds version?")
    src = src.replace(asks, "T.device('cpu')")
    spec = importlib.util.spec_from_loader("deepworlds_ddpg", loader=None)
    module = importlib.util.module_from_spec(spec)
    exec(compile(src, str(deepworlds / EXAMPLE / "agent" / "ddpg.py"), "exec"), module.__dict__)
    sys.modules[spec.name] = module  # so that a checkpoint's agent unpickles
    return module.DDPGAgent


class IdealArm:
    """The Panda's kinematics: joints set, never driven."""

    def __init__(self, self_collision: bool) -> None:
        self.client = p.connect(p.DIRECT)
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=self.client)
        flags = (p.URDF_USE_SELF_COLLISION | p.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS
                 if self_collision else 0)
        self.body = p.loadURDF("franka_panda/panda.urdf", useFixedBase=True, flags=flags,
                               physicsClientId=self.client)
        self.floor = p.loadURDF("plane.urdf", physicsClientId=self.client)
        names = [p.getJointInfo(self.body, j, physicsClientId=self.client)[12].decode()
                 for j in range(p.getNumJoints(self.body, physicsClientId=self.client))]
        self.tip = names.index("panda_grasptarget")
        self.self_collision = self_collision

    def _set(self, q: np.ndarray) -> None:
        for j, value in enumerate(q):
            p.resetJointState(self.body, j, float(value), physicsClientId=self.client)

    def tip_position(self, q: np.ndarray) -> np.ndarray:
        self._set(q)
        state = p.getLinkState(self.body, self.tip, computeForwardKinematics=True,
                               physicsClientId=self.client)
        return np.array(state[4])

    def close(self) -> None:
        p.disconnect(physicsClientId=self.client)

    def blocked(self, q: np.ndarray) -> bool:
        """Whether links overlap (the hand's own parts aside) or touch the floor at q."""
        if not self.self_collision:
            return False
        self._set(q)
        p.performCollisionDetection(physicsClientId=self.client)
        own = p.getContactPoints(self.body, self.body, physicsClientId=self.client)
        floor = p.getContactPoints(self.body, self.floor, physicsClientId=self.client)
        return (any(c[8] < -1e-3 and not (c[3] >= 7 and c[4] >= 7) for c in own)
                or any(c[8] < -1e-3 for c in floor))


def reward(distance: float) -> float:
    """deepworlds' get_reward: minus the distance, plus its bonuses near the target."""
    bonus = 1.5 if distance < 0.01 else 1.0 if distance < 0.015 else 0.5 if distance < 0.03 else 0.0
    return -distance + bonus


class SettingsMismatchError(ValueError):
    """A checkpoint of a run with other settings than the ones asked for."""


def save(path: Path, agent, scores: list[float], settings: dict) -> None:
    """The run after its last episode, written whole or not at all."""
    tmp = path.with_name(path.name + ".tmp")
    torch.save({"agent": agent, "scores": scores, "numpy": np.random.get_state(),
                "torch": torch.get_rng_state(), "settings": settings}, tmp)
    os.replace(tmp, path)


def run(deepworlds: Path, seed: int, episodes: int, self_collision: bool,
        seed_torch: bool = True, checkpoint: Path | None = None,
        checkpoint_every: int = 500) -> list[float]:
    settings = {"seed": seed, "self_collision": self_collision, "seed_torch": seed_torch}
    agent_class = load_agent_class(deepworlds)
    saved = (torch.load(checkpoint, weights_only=False)
             if checkpoint is not None and checkpoint.exists() else None)
    if saved is not None and saved.get("settings", settings) != settings:  # (old: none)
        raise SettingsMismatchError(
            f"{checkpoint} is a run with {saved['settings']}, not {settings}: resume it "
            "with its own settings, or start anew with another --checkpoint file")
    arm = IdealArm(self_collision)
    if saved is not None:
        agent, scores = saved["agent"], saved["scores"]
        np.random.set_state(saved["numpy"])
        torch.set_rng_state(saved["torch"])
        print(f"resumed {checkpoint} after episode {len(scores) - 1}", flush=True)
    else:
        np.random.seed(seed)
        if seed_torch:  # else torch's own default seed, as in an unseeded run of the runner
            torch.manual_seed(seed)
        np.random.randint(1, 10, 1)  # PandaRobotSupervisor() picks a first target
        agent = agent_class(alpha=0.000025, beta=0.00025, input_dims=[10], tau=0.001,
                            batch_size=64, layer1_size=400, layer2_size=400, n_actions=7,
                            load_path="")
        scores = []
    try:
        while len(scores) < episodes:
            scores.append(play_episode(agent, arm))
            print(f"Episode # {len(scores) - 1} score: {scores[-1]}", flush=True)
            if checkpoint is not None and (len(scores) % checkpoint_every == 0
                                           or len(scores) == episodes):
                save(checkpoint, agent, scores, settings)
    finally:
        arm.close()
    return scores


def play_episode(agent, arm: IdealArm) -> float:
    """One episode of deepworlds' runner: 300 steps or the target within 5 mm."""
    target = TARGETS[np.random.randint(1, 10, 1)[0] - 1]
    q = np.zeros(7)
    state = [0.0] * 10
    state[3] = -0.0698  # its get_default_observation
    score = 0.0
    for step in range(STEPS):
        action = agent.choose_action(state)
        wanted = np.clip(q + action * SCALE, LOW, HIGH)
        if not arm.blocked(wanted):
            q = wanted
        distance = float(np.linalg.norm(arm.tip_position(q) - target))
        r, done = reward(distance), distance < 0.005
        # its observation: the target in its arm frame (x, -z, y), then the joints
        new_state = [target[0], -target[2], target[1], *q]
        agent.remember(state, action, r, new_state, int(done))
        score += r
        if done or step == STEPS - 1:
            agent.learn()
            break
        state = new_state
    return score


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("deepworlds", type=Path, help="a copy of aidudezzz/deepworlds")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--episodes", type=int, default=300)
    parser.add_argument("--self-collision", action="store_true")
    parser.add_argument("--torch-default-seed", action="store_true",
                        help="leave torch at its default seed (the networks of every unseeded "
                             "run of deepworlds' runner); numpy still takes --seed")
    parser.add_argument("--checkpoint", type=Path, default=None,
                        help="save the run here, and resume from it if it exists")
    parser.add_argument("--checkpoint-every", type=int, default=500, metavar="EPISODES")
    args = parser.parse_args()
    if args.checkpoint_every < 1:
        parser.error(f"--checkpoint-every must be at least 1, not {args.checkpoint_every}")
    if not (args.deepworlds / EXAMPLE / "agent" / "ddpg.py").is_file():
        sys.exit(f"panda_ideal_arm: {args.deepworlds} has no {EXAMPLE}/agent/ddpg.py")
    warnings.filterwarnings("ignore", category=UserWarning)
    try:
        scores = np.array(run(args.deepworlds, args.seed, args.episodes, args.self_collision,
                              seed_torch=not args.torch_default_seed,
                              checkpoint=args.checkpoint,
                              checkpoint_every=args.checkpoint_every))
    except SettingsMismatchError as e:  # deepworlds' own errors keep their traceback
        sys.exit(f"panda_ideal_arm: {e}")
    print(f"seed {args.seed}: {len(scores)} episodes, mean {scores.mean():.1f}, "
          f"first 100 {scores[:100].mean():.1f}, last 100 {scores[-100:].mean():.1f}")


if __name__ == "__main__":
    main()

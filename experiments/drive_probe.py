"""A probe, not a feature: a run's policy whose forward gas is raised to a floor before its
shield sees the action, on training-type layouts (even reset seeds, which the
generalisation suite never uses).

    .venv/bin/python experiments/drive_probe.py --run runs/sweep-s1 --floor 1.0 \
        --gate clear --cases "maze hard;wall_gap medium" --episodes 100

Each step the policy's gas (in [-1, 1]; -1 a stop, 1 full speed) is raised to ``--floor``
where ``--gate`` allows it: ``none`` always; ``clear`` where the robot's own sensors see the
way ahead clear, as :func:`supervisor_env.shield.cruise` does (``--floor 1 --gate clear`` is
the shield ``cruise+ir+tof+sweep``); ``clear46`` where the diagonal IR pair is also under
``CRUISE_IR``. ``--below W`` raises it only while the policy's turn is under W;
``--keep-turn`` only as far as the outer wheel keeps the policy's turn rate. ``--scan N``
spins the robot on the spot for N steps at the start and where its route grows
(:class:`Scanning`). The run's shield then has the last word; ``--guard G`` adds
:mod:`experiments.guard_probe`'s guard in the robot and ``--alpha A``
:mod:`experiments.unknown_cost_probe`'s cost on unseen cells to its route. ``--floor -1``
is the policy as it is. Prints one JSON row per case: success and collision rates, mean steps.
docs/results/generalisation.md has what it measured.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))
sys.path.insert(0, str(ROOT / "experiments"))

FRAME = 13  # the sweep world's frame: 8 IR, route length and bearing, stall, ToF, free travel


def raised(policy, floor: float, gate: str, below: float, keep_turn: bool = False):
    """``policy`` with its gas raised to ``floor`` where ``gate`` sees clear."""
    from supervisor_env.shield import CRUISE_IR, way_clear

    def act(obs: np.ndarray) -> np.ndarray:
        a = np.array(policy(obs), np.float32)
        f = obs[-FRAME:]  # the newest frame of the stack
        clear = gate == "none" or (way_clear(f) and (
            gate == "clear" or max(float(f[1]), float(f[6])) < CRUISE_IR))
        if clear and abs(float(a[1])) < below:
            # keep_turn: no higher than lets the outer wheel keep the policy's turn
            top = min(floor, 1.0 - 2.0 * abs(float(a[1]))) if keep_turn else floor
            a[0] = max(float(a[0]), top)
        return a

    return act


class Scanning:
    """``policy`` that first spins on the spot for ``steps`` steps (a full turn sweeps the
    ToF beam round the robot, into its map) at an episode's start and whenever its route
    grows by more than ``jump`` of the arena diagonal in a step (a way it took is closed),
    at most once every ``cooldown`` steps. Also the meter that resets it each episode."""

    def __init__(self, policy, steps: int, jump: float, cooldown: int = 100):
        self.policy, self.steps, self.jump, self.cooldown = policy, steps, jump, cooldown
        self.scans = 0

    def reset(self, env, info) -> None:
        self.left, self.last, self.since = self.steps, None, 0

    def step(self, env, info) -> None:
        pass

    def end(self, info, steps: int) -> None:
        pass

    def result(self) -> dict:
        return {"scans": self.scans}

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        route = float(obs[-FRAME + 8])
        self.since += 1
        if (self.last is not None and route - self.last > self.jump
                and self.since > self.cooldown):
            self.left = self.steps
        self.last = route
        if self.left > 0:
            if self.left == self.steps:
                self.scans, self.since = self.scans + 1, 0
            self.left -= 1
            return np.array([-1.0, 1.0], np.float32)  # a stop, the wheels full opposite
        return self.policy(obs)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", type=Path, required=True)
    p.add_argument("--floor", type=float, required=True, help="the gas floor; -1: none")
    p.add_argument("--gate", choices=("none", "clear", "clear46"), default="none")
    p.add_argument("--below", type=float, default=9.0, help="only while |turn| < this")
    p.add_argument("--keep-turn", action="store_true",
                   help="raise the gas only as far as the turn keeps its rate")
    p.add_argument("--scan", type=int, default=0, help="steps of a spin on the spot at "
                   "the start and when the route grows by --scan-jump; 0: none")
    p.add_argument("--scan-jump", type=float, default=0.1)
    p.add_argument("--alpha", type=float, default=0.0,
                   help="unknown_cost_probe's cost on unseen cells; 0: none")
    p.add_argument("--guard", type=float, default=0.0, help="guard_probe's guard, m; 0: none")
    p.add_argument("--cases", required=True, help="';'-separated 'family level'")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--base", type=int, default=500_000, help="reset seeds 2 * (base + i)")
    p.add_argument("--checkpoint", default="best", help="best, latest or a file")
    args = p.parse_args()
    from generalisation import _makers
    from guard_probe import install
    from unknown_cost_probe import even
    from unknown_cost_probe import install as install_cost

    from agents.evaluate import evaluate

    install(args.guard)
    install_cost(args.alpha)
    checkpoint = None if args.checkpoint == "latest" else args.checkpoint
    env_for, policy_for = _makers(args.run, None, checkpoint, 1000)
    for case in args.cases.split(";"):
        family, level = case.split()
        env = env_for("family:" + family, level)
        try:
            policy = raised(policy_for(env), args.floor, args.gate, args.below,
                            args.keep_turn)
            meter = None
            if args.scan:
                policy = meter = Scanning(policy, args.scan, args.scan_jump)
            r = evaluate(policy, env, args.episodes, args.base, meter, reset_seed=even)
        finally:
            env.close()
        print(json.dumps({"run": args.run.name, "checkpoint": args.checkpoint, "case": case,
                          "floor": args.floor,
                          "gate": args.gate, "below": args.below, "keep_turn": args.keep_turn,
                          "guard": args.guard, "alpha": args.alpha, "scan": args.scan,
                          "scan_jump": args.scan_jump, "scans": r.get("scans"),
                          "episodes": args.episodes, "success": r["success_rate"],
                          "collision": r["collision_rate"],
                          "mean_steps": r["mean_episode_steps"]}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

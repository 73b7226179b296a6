"""A probe, not a feature: a run's policy with a guard in its robot that caps the forward
speed where the commanded arc brings the body nearer a hit its sensors saw lately, on
training-type layouts (even reset seeds, which the generalisation suite never uses).

    .venv/bin/python experiments/guard_probe.py --run runs/sweep-s0 --guard 0.01 \
        --cases "utrap medium;wall_gap medium;maze medium;wall_gap hard" --episodes 100

The guard wraps ``EpuckSweepSensingController.use_message_data`` in this process only:
after the command sets the wheels, the share k of the forward speed (1, 1/2, 1/4, 1/8 or
0; the turn is kept, and the round body turning on the spot sweeps nothing) is the largest
whose one-step arc leaves no remembered hit (:class:`slam.clearance.HitMemory`) that would
come nearer than the body's radius plus ``--guard`` and is getting nearer. Prints one JSON
row per case: success and collision rates, mean steps, the share of steps guarded.
``--guard 0`` is the same episodes without it. docs/results/generalisation.md has what it
measured and why the guard was not adopted.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

SPEED_SHARES = (1.0, 0.5, 0.25, 0.125)


def forward_share(hits, pose, v: float, omega: float, dt: float, guard: float) -> float:
    """The largest of SPEED_SHARES (else 0) of forward speed ``v`` (m/s), turning at
    ``omega`` (rad/s) for ``dt`` s, that brings no remembered hit nearer than ``guard`` m
    of the centre while nearing it."""
    if v <= 0 or not hits._hits:
        return 1.0
    pts = np.concatenate(hits._hits)
    x, y, th = pose
    c, s = math.cos(th), math.sin(th)
    dx, dy = pts[:, 0] - x, pts[:, 1] - y
    px, py = c * dx + s * dy, c * dy - s * dx
    d0 = np.hypot(px, py)
    near = d0 < guard + v * dt + 1e-3
    if not near.any():
        return 1.0
    px, py, d0 = px[near], py[near], d0[near]
    for k in SPEED_SHARES:
        vk = v * k
        if abs(omega) < 1e-9:
            cx, cy = vk * dt, 0.0
        else:
            cx, cy = vk * math.sin(omega * dt) / omega, vk * (1 - math.cos(omega * dt)) / omega
        d1 = np.hypot(px - cx, py - cy)
        if not ((d1 < guard) & (d1 < d0)).any():
            return k
    return 0.0


def install(guard: float) -> None:
    """Wrap the sweep controller's command in the guard (``guard`` m past the body)."""
    from robot_controller.controllers import epuck_mapping as em
    from robot_controller.controllers.epuck_navigation import wheel_velocities
    from worlds.epuck import EPUCK

    cls = em.EpuckSweepSensingController

    def use_message_data(self, message):
        super(cls, self).use_message_data(message)
        left, right = wheel_velocities(message[0], message[1], self.left.getMaxVelocity())
        v = EPUCK.wheel_radius * (left + right) / 2
        omega = EPUCK.wheel_radius * (right - left) / EPUCK.axle_length
        k = forward_share(self.hits, self.mapper.pose, v, omega, self.timestep / 1000.0,
                          EPUCK.body_radius + guard)
        if k < 1.0:
            mid, half = (left + right) / 2, (right - left) / 2
            self.left.setVelocity(mid * k - half)
            self.right.setVelocity(mid * k + half)
            self.guarded += 1

    if guard > 0:
        cls.use_message_data = use_message_data
    cls.guarded = 0


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", type=Path, required=True)
    p.add_argument("--guard", type=float, required=True, help="m past the body; 0: none")
    p.add_argument("--cases", required=True, help="';'-separated 'family level'")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--base", type=int, default=500_000, help="reset seeds 2 * (base + i)")
    args = p.parse_args()
    install(args.guard)
    from generalisation import _makers
    from unknown_cost_probe import even

    from agents.evaluate import evaluate

    env_for, policy_for = _makers(args.run, None, "best", 1000)
    for case in args.cases.split(";"):
        family, level = case.split()
        env = env_for("family:" + family, level)
        env.unwrapped.controller.guarded = 0
        try:
            r = evaluate(policy_for(env), env, args.episodes, args.base, reset_seed=even)
            guarded = env.unwrapped.controller.guarded
        finally:
            env.close()
        steps = r["mean_episode_steps"] * args.episodes
        print(json.dumps({"run": args.run.name, "case": case, "guard": args.guard,
                          "episodes": args.episodes, "success": r["success_rate"],
                          "collision": r["collision_rate"],
                          "mean_steps": r["mean_episode_steps"],
                          "guarded_steps": guarded / steps}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""A probe, not a feature: a run's policy whose robot's route costs more through cells its
map has not seen, on training-type layouts (even reset seeds, which the generalisation
suite never uses).

    .venv/bin/python experiments/unknown_cost_probe.py --run runs/sweep-s1 --alpha 1 \
        --case "maze hard" --episodes 100

In this process only, each of the route's wavefronts (``slam.mapper``'s ``_Plan``)
weighs a cell ``1 + alpha`` times more while the map has not seen it (its log-odds 0),
on top of the margin's cost, and is replanned every step, since the weights change as
the robot sees. The route's length in the observation is then its cost, as with the
margin. ``--alpha 0`` is the robot as it is. Prints one JSON row: success and collision
rates and mean steps. docs/results/generalisation.md has what it measured.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))


def install(alpha: float) -> None:
    """Weigh the cells the map has not seen ``1 + alpha`` in every route plan."""
    import slam.mapper as sm

    def way(self, m, cell):
        wall = self._walls(m._occupied)  # also the margin's costs, when the walls change
        margin = self._cost
        self._cost = (1.0 if margin is None else margin) + alpha * (m.grid.log_odds == 0)
        try:
            self._plan(m, cell, wall)
            found = self._entry(m)
            if found is None:
                self._plan(m, cell, wall, full=True)
                found = self._entry(m)
        finally:
            self._cost = margin
        return found

    if alpha > 0:
        sm._Plan.way = way


def even(base: int, i: int) -> int:
    """Episode ``i``'s reset seed: even, a training-type layout the suite never plays."""
    return 2 * (base + i)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--run", type=Path, required=True)
    p.add_argument("--alpha", type=float, required=True, help="0: the robot as it is")
    p.add_argument("--case", default="maze hard", help="'family level'")
    p.add_argument("--episodes", type=int, default=100)
    p.add_argument("--base", type=int, default=600_000, help="reset seeds 2 * (base + i)")
    args = p.parse_args()
    install(args.alpha)
    from generalisation import _makers

    from agents.evaluate import evaluate

    env_for, policy_for = _makers(args.run, None, "best", 1000)
    family, level = args.case.split()
    env = env_for("family:" + family, level)
    try:
        r = evaluate(policy_for(env), env, args.episodes, args.base, reset_seed=even)
    finally:
        env.close()
    print(json.dumps({"run": args.run.name, "alpha": args.alpha, "case": args.case,
                      "episodes": args.episodes, "success": r["success_rate"],
                      "collision": r["collision_rate"],
                      "mean_steps": r["mean_episode_steps"]}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""How hard pit_escape.toml's pit is for hand-written policies: the simulated seconds each
needs to get the BB-8 past the pit's radius (2.7 m), within the example's 60 s.

    python examples/deepworlds/pit_policies.py

Policies: full speed forward only; rocking back and forth with a fixed period; and
reversing the pitch motor whenever the shell's spin rate changes sign (the strategy of
Webots' own advanced sample controller for this benchmark). Prints one line each.
"""

from __future__ import annotations

import math
import shutil
import sys
import tempfile
from pathlib import Path

from worlds import Simulator, load_world

HERE = Path(__file__).parent
MAX_SPEED, RADIUS, LIMIT_S = 8.72, 2.7, 60.0


def world():
    """The world file needs its programs beside it to load: stand-ins in a temporary copy."""
    tmp = Path(tempfile.mkdtemp())
    shutil.copy(HERE / "pit_escape.toml", tmp)
    shutil.copytree(HERE / "models", tmp / "models")
    for ref in ("controllers/robot_controller/robot_controller.py",
                "controllers/supervisor_manager/supervisor_manager.py"):
        (tmp / ref).parent.mkdir(parents=True)
        (tmp / ref).write_text("")
    return load_world(tmp / "pit_escape.toml")


def escape_time(w, policy) -> tuple[float | None, float]:
    """(seconds to escape or None, the farthest distance from the centre reached)."""
    with Simulator(w, seed=0) as sim:
        sim.reset(seed=0)
        robot, node = sim.robots["ROBOT"], sim.getFromDef("ROBOT")
        robot.enabled.add("body gyro")
        sim.sense()
        state: dict = {}
        best = 0.0
        for k in range(int(LIMIT_S / w.simulation.dt)):
            robot.set_motor("body pitch motor", math.inf, policy(k, robot.readings, state))
            sim.step()
            x, y, _ = node.getPosition()
            best = max(best, math.hypot(x, y))
            if best > RADIUS:
                return (k + 1) * w.simulation.dt, best
        return None, best


def rocking(period: int):
    return lambda k, r, s: MAX_SPEED if (k // period) % 2 == 0 else -MAX_SPEED


def gyro_reversal(k, readings, state):
    """Reverse when the shell's spin rate (its gyro's y) changes sign."""
    rate = readings["body gyro"][1]
    last, v = state.get("last"), state.get("v", MAX_SPEED)
    if last is not None and (last >= 0) != (rate >= 0):
        v = MAX_SPEED if rate >= 0 else -MAX_SPEED
    state.update(last=rate, v=v)
    return v


def main() -> int:
    w = world()
    policies = [("forward only", lambda k, r, s: MAX_SPEED), ("gyro reversal", gyro_reversal),
                *((f"rocking, period {p} steps", rocking(p)) for p in (20, 30, 50, 70, 100))]
    for name, policy in policies:
        t, best = escape_time(w, policy)
        outcome = f"escaped after {t:.2f} s" if t else "no escape in 60 s"
        print(f"{name:<26} {outcome:<24} farthest {best:.2f} m", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

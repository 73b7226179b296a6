"""Cost of one e-puck control step: 8 physics substeps, 8 IR rays, contact check, sensor model.

    python bench/step_cost.py [--world nav_all_random] [--steps 2000] [--repeats 7]

Prints the median and spread over repeats of the parts and of ``Simulator.step`` as a
whole, measured interleaved in one run. The reference prototype measured ~300 us.
"""

from __future__ import annotations

import argparse
import math
import platform
import statistics
import time

import numpy as np
import pybullet as pb

from worlds import Simulator, load_world
from worlds.epuck import IR_SENSORS

REFERENCE_US = 300.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="nav_all_random")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()

    with Simulator(load_world(args.world)) as sim:
        robot = next(iter(sim.robots.values()))
        robot.enabled.update([n for n, *_ in IR_SENSORS] + ["touch"])
        rng = np.random.default_rng(0)
        actions = rng.uniform(-6.28, 6.28, size=(args.steps, 2))

        def full():
            for a in actions:
                robot.set_motor("left wheel motor", math.inf, a[0])
                robot.set_motor("right wheel motor", math.inf, a[1])
                sim.step()

        def physics_only():
            for _ in range(args.steps):
                pb.stepSimulation(physicsClientId=sim.client)

        rays = robot._ray_groups[0]  # the eight IR rays: one batch

        def rays_only():
            for _ in range(args.steps):
                robot._ray_distances(rays)

        def sensor_model_only():
            d = robot._ray_distances(rays)
            for _ in range(args.steps):
                rays["table"](d, sim.rng)

        def contacts_only():
            for _ in range(args.steps):
                sim.in_collision(robot)

        parts = {"Simulator.step (all of it)": full, "  physics, 8 substeps": physics_only,
                 "  8 IR rays (rayTestBatch)": rays_only,
                 "  lookup table + noise": sensor_model_only,
                 "  contact check": contacts_only}
        results: dict[str, list[float]] = {k: [] for k in parts}
        for rep in range(args.repeats):
            for name, fn in parts.items():  # interleaved, so drift hits all parts alike
                sim.reset(seed=rep)
                t0 = time.perf_counter()
                fn()
                results[name].append((time.perf_counter() - t0) / args.steps * 1e6)

    print(f"world {args.world}, {args.steps} steps x {args.repeats} repeats, "
          f"{platform.processor() or platform.machine()}, Python {platform.python_version()}, "
          f"pybullet API {pb.getAPIVersion()}")
    print(f"{'part':<30} {'median us':>10} {'min':>8} {'max':>8}")
    for name, xs in results.items():
        print(f"{name:<30} {statistics.median(xs):>10.1f} {min(xs):>8.1f} {max(xs):>8.1f}")
    med = statistics.median(results["Simulator.step (all of it)"])
    print(f"one control step: {med:.0f} us = {1e6 / med:.0f} steps/s "
          f"(reference prototype ~{REFERENCE_US:.0f} us; ratio {med / REFERENCE_US:.2f})")


if __name__ == "__main__":
    main()

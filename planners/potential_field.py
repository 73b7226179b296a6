"""The artificial potential field: descend ``U = k_att d_goal + k_rep sum (1/d - 1/d0)^2``
(repulsion only within ``d0`` of an obstacle). It is fast and often works, and stalls
in local minima, as a U-shaped trap shows: then the plan is a failure, reported as such."""

from __future__ import annotations

import math
import time

import numpy as np

from planners.problem import Plan, Problem


def plan(p: Problem, k_att: float = 1.0, k_rep: float = 0.002, d0: float = 0.08,
         step: float | None = None, max_steps: int = 4000) -> Plan:
    t0 = time.perf_counter()
    clear = p.clearance()
    step = step or p.resolution
    h, w = clear.shape

    def potential(xy) -> float:
        r, c = p.cell(xy)
        if not (0 <= r < h and 0 <= c < w) or p.blocked[r, c]:
            return math.inf
        d = max(clear[r, c], 1e-3)
        rep = k_rep * (1 / d - 1 / d0) ** 2 if d < d0 else 0.0
        return k_att * math.dist(xy, p.goal) + rep

    path = [p.start]
    x = p.start
    headings = [(math.cos(a), math.sin(a)) for a in np.linspace(0, 2 * math.pi, 16,
                                                                 endpoint=False)]
    best, since = potential(x), 0
    for _ in range(max_steps):
        if math.dist(x, p.goal) <= step:
            path.append(p.goal)
            return Plan(path, (time.perf_counter() - t0) * 1e3)
        cand = [(x[0] + step * cx, x[1] + step * cy) for cx, cy in headings]
        u = [potential(c) for c in cand]
        k = int(np.argmin(u))
        if u[k] >= potential(x):  # no direction descends: a local minimum
            break
        x = cand[k]
        path.append(x)
        if u[k] < best - 1e-6:
            best, since = u[k], 0
        else:
            since += 1
            if since > 200:
                break
    return Plan(None, (time.perf_counter() - t0) * 1e3,
                f"stalled in a local minimum at {tuple(round(v, 3) for v in x)}")

"""A genetic-algorithm path planner: a path is a chain of ``genes`` via-points between
start and goal; fitness is its length plus ``penalty`` times the length of it that
crosses blocked cells (a graded penalty, so that a population can climb out of walls).
Tournament selection, blend crossover, Gaussian mutation, elitism; seeded."""

from __future__ import annotations

import time

import numpy as np

from planners.problem import Plan, Problem


def _cost(p: Problem, pts: np.ndarray, penalty: float) -> float:
    """Length, plus ``penalty`` x the blocked length, plus 1 per blocked segment (so that
    grazing a corner never pays), sampled at a third of a cell."""
    seg = np.diff(pts, axis=0)
    lengths = np.hypot(seg[:, 0], seg[:, 1])
    n = max(2, int(lengths.max() / (p.resolution / 3)) + 1)
    t = np.linspace(0, 1, n)
    xy = pts[:-1, None, :] + seg[:, None, :] * t[None, :, None]  # (S, n, 2)
    rows = ((xy[..., 1] - p.origin[1]) // p.resolution).astype(int)
    cols = ((xy[..., 0] - p.origin[0]) // p.resolution).astype(int)
    h, w = p.blocked.shape
    inside = (rows >= 0) & (rows < h) & (cols >= 0) & (cols < w)
    hit = ~inside | p.blocked[np.clip(rows, 0, h - 1), np.clip(cols, 0, w - 1)]
    blocked = hit.mean(1) * lengths
    return float(lengths.sum() + penalty * blocked.sum() + (blocked > 0).sum())


def plan(p: Problem, genes: int = 3, population: int = 80, generations: int = 150,
         penalty: float = 20.0, sigma: float = 0.1) -> Plan:
    t0 = time.perf_counter()
    rng = np.random.default_rng(p.seed)
    lo = np.array(p.origin)
    hi = lo + np.array(p.size)
    start, goal = np.array(p.start), np.array(p.goal)
    line = start + (goal - start) * np.linspace(0, 1, genes + 2)[1:-1, None]
    half = population // 2  # half near the straight line, half anywhere
    pop = np.concatenate([line[None] + rng.normal(0, 0.1, (half, genes, 2)),
                          rng.uniform(lo, hi, (population - half, genes, 2))])
    pop = np.clip(pop, lo, hi)

    def fitness(ind) -> float:
        return _cost(p, np.vstack([start, ind, goal]), penalty)

    scores = np.array([fitness(i) for i in pop])
    for _ in range(generations):
        if time.perf_counter() - t0 > p.time_limit * 5:
            break
        elite = pop[np.argsort(scores)[:2]]
        children = [*elite]
        while len(children) < population:
            a, b = (pop[min(rng.integers(population, size=3), key=lambda i: scores[i])]
                    for _ in range(2))
            mix = rng.random((genes, 1))
            child = mix * a + (1 - mix) * b
            mutate = rng.random(genes) < 0.5
            child[mutate] += rng.normal(0, sigma, (int(mutate.sum()), 2))
            children.append(np.clip(child, lo, hi))
        pop = np.array(children)
        scores = np.array([fitness(i) for i in pop])
    best = pop[int(np.argmin(scores))]
    pts = np.vstack([start, best, goal])
    if all(p.segment_free(a, b) for a, b in zip(pts[:-1], pts[1:], strict=True)):
        return Plan([tuple(map(float, q)) for q in pts], (time.perf_counter() - t0) * 1e3)
    return Plan(None, (time.perf_counter() - t0) * 1e3,
                f"no collision-free chain of {genes} via-points after {generations} "
                "generations")

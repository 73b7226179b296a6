"""A* (and Dijkstra, A* with no heuristic) on the grid, 8-connected: the shortest path
through free cells, straight moves costing one cell and diagonal ones sqrt 2."""

from __future__ import annotations

import heapq
import math
import time

from planners.problem import Plan, Problem

MOVES = [(dr, dc, math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1)
         if dr or dc]


def search(p: Problem, weight: float) -> Plan:
    """Best-first search with ``f = g + weight * h`` (h: the straight-line distance)."""
    t0 = time.perf_counter()
    start, goal = p.cell(p.start), p.cell(p.goal)
    h, w = p.blocked.shape

    def heuristic(rc):
        return weight * math.hypot(rc[0] - goal[0], rc[1] - goal[1])

    g = {start: 0.0}
    parent = {start: None}
    frontier = [(heuristic(start), start)]
    while frontier:
        _, cur = heapq.heappop(frontier)
        if cur == goal:
            cells = []
            while cur is not None:
                cells.append(cur)
                cur = parent[cur]
            path = [p.start, *(p.centre(c) for c in reversed(cells[1:-1])), p.goal]
            return Plan(path, (time.perf_counter() - t0) * 1e3, cost=g[goal] * p.resolution)
        for dr, dc, cost in MOVES:
            nxt = (cur[0] + dr, cur[1] + dc)
            if not (0 <= nxt[0] < h and 0 <= nxt[1] < w) or p.blocked[nxt]:
                continue
            if dr and dc and (p.blocked[cur[0] + dr, cur[1]] or p.blocked[cur[0], cur[1] + dc]):
                continue  # no corner cutting
            new = g[cur] + cost
            if new < g.get(nxt, math.inf):
                g[nxt], parent[nxt] = new, cur
                heapq.heappush(frontier, (new + heuristic(nxt), nxt))
    return Plan(None, (time.perf_counter() - t0) * 1e3, "no path through the free cells")


def astar(p: Problem) -> Plan:
    return search(p, 1.0)


def dijkstra(p: Problem) -> Plan:
    return search(p, 0.0)

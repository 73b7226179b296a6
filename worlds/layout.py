"""Concrete placements of robots, target and obstacles, their sampling and feasibility.

A :class:`Layout` is what a reset puts in the arena. ``sample_layout`` draws one from
the world's randomisation ranges by rejection: every returned layout keeps obstacles
off the robot and the target, and a grid search proves the target reachable by a
disc of the robot's radius.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from worlds.spec import Obstacle, World

GRID = 0.01  # metres per cell of the reachability grid


class LayoutError(ValueError):
    """A layout is infeasible. ``key`` names the world-file key to change."""

    def __init__(self, key: str, message: str, expected: str):
        super().__init__(message)
        self.key, self.expected = key, expected


@dataclass(frozen=True)
class Layout:
    robots: tuple[tuple[float, float, float], ...]  # (x, y, yaw) per robot
    target: tuple[float, float] | None
    obstacles: tuple[Obstacle, ...]

    @classmethod
    def declared(cls, world: World) -> Layout:
        return cls(
            tuple((r.position[0], r.position[1], r.yaw) for r in world.robots),
            world.target.position if world.target else None,
            world.obstacles,
        )


def footprint_distance(points: np.ndarray, ob: Obstacle) -> np.ndarray:
    """Distance from each 2-D point to an obstacle's footprint (0 inside)."""
    d = np.asarray(points, dtype=float).reshape(-1, 2) - np.asarray(ob.position)
    if ob.shape == "cylinder":
        return np.maximum(np.hypot(d[:, 0], d[:, 1]) - ob.size[0] / 2.0, 0.0)
    c, s = math.cos(ob.yaw), math.sin(ob.yaw)
    local = np.stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]], axis=1)
    excess = np.maximum(np.abs(local) - np.array(ob.size[:2]) / 2.0, 0.0)
    return np.hypot(excess[:, 0], excess[:, 1])


def _inside_arena(world: World, ob: Obstacle) -> bool:
    hx, hy = world.arena.half
    if ob.shape == "cylinder":
        r = ob.size[0] / 2.0
        return abs(ob.position[0]) + r <= hx and abs(ob.position[1]) + r <= hy
    c, s = math.cos(ob.yaw), math.sin(ob.yaw)
    ex = abs(c) * ob.size[0] / 2 + abs(s) * ob.size[1] / 2
    ey = abs(s) * ob.size[0] / 2 + abs(c) * ob.size[1] / 2
    return abs(ob.position[0]) + ex <= hx and abs(ob.position[1]) + ey <= hy


def free_grid(world: World, layout: Layout, radius: float, start, goal):
    """The cells (x index, y index; GRID m each) where a disc of ``radius`` fits, and the
    cells of ``start`` and ``goal`` (marked free: the caller checked both exactly)."""
    hx, hy = world.arena.half
    xs = np.arange(-hx + GRID / 2, hx, GRID)
    ys = np.arange(-hy + GRID / 2, hy, GRID)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    free = (np.abs(pts[:, 0]) <= hx - radius) & (np.abs(pts[:, 1]) <= hy - radius)
    for ob in layout.obstacles:
        free &= footprint_distance(pts, ob) >= radius
    free = free.reshape(gx.shape)

    def cell(p):
        return (min(max(int((p[0] + hx) / GRID), 0), len(xs) - 1),
                min(max(int((p[1] + hy) / GRID), 0), len(ys) - 1))
    s, g = cell(start), cell(goal)
    free[s] = free[g] = True
    return free, s, g


_MOVES = [(di, dj, math.hypot(di, dj) * GRID) for di in (-1, 0, 1) for dj in (-1, 0, 1)
          if di or dj]


class PathField:
    """The shortest-path distance (m) to ``goal`` of a disc of ``radius`` through
    ``layout``, from anywhere in the arena: an 8-connected wavefront on the ``GRID`` grid
    (:func:`free_grid`; ``start``'s cell counted free), computed once. A planner's true
    map, for a supervisor's reward or a benchmark; never a robot's observation."""

    def __init__(self, world: World, layout: Layout, goal, radius: float, start=None):
        free, _, g = free_grid(world, layout, radius, goal if start is None else start, goal)
        dist = np.full(free.shape, np.inf)
        dist[g] = 0.0
        h, w = free.shape
        for _ in range(4 * (h + w)):  # relax until nothing changes
            new = dist.copy()
            for di, dj, cost in _MOVES:
                a = (slice(max(0, -di), h - max(0, di)), slice(max(0, -dj), w - max(0, dj)))
                b = (slice(max(0, di), h - max(0, -di)), slice(max(0, dj), w - max(0, -dj)))
                np.minimum(new[b], dist[a] + cost, out=new[b])
            new[~free] = np.inf
            if np.array_equal(new, dist):
                break
            dist = new
        self.field, self.goal = dist, (float(goal[0]), float(goal[1]))
        self.half = world.arena.half

    def cell(self, xy) -> tuple[int, int]:
        (hx, hy), (n, m) = self.half, self.field.shape
        return (min(max(int((xy[0] + hx) / GRID), 0), n - 1),
                min(max(int((xy[1] + hy) / GRID), 0), m - 1))

    def at(self, xy, reach: float = 0.05) -> float:
        """The distance from the point ``xy``: the best cell within ``reach`` m plus the
        straight line to its centre (so it changes smoothly within a cell, and a robot
        whose centre grazes an obstacle's inflation still has one); inf: none."""
        i, j = self.cell(xy)
        k = max(1, int(math.ceil(reach / GRID)))
        (hx, hy), (n, m) = self.half, self.field.shape
        i0, i1, j0, j1 = max(0, i - k), min(n, i + k + 1), max(0, j - k), min(m, j + k + 1)
        xs = -hx + (np.arange(i0, i1) + 0.5) * GRID
        ys = -hy + (np.arange(j0, j1) + 0.5) * GRID
        line = np.hypot(xs[:, None] - xy[0], ys[None, :] - xy[1])
        return float(np.min(self.field[i0:i1, j0:j1] + line))


def reachable(world: World, layout: Layout, start: tuple[float, float],
              goal: tuple[float, float], radius: float | None = None) -> bool:
    """Whether a disc of ``radius`` (default: the first robot's footprint) can travel from
    ``start`` to ``goal`` (4-connected grid)."""
    radius = world.robots[0].footprint if radius is None else radius
    free, (si, sj), (ti, tj) = free_grid(world, layout, radius, start, goal)
    reached = np.zeros_like(free)
    reached[si, sj] = True
    while not reached[ti, tj]:
        grown = reached.copy()
        grown[1:, :] |= reached[:-1, :]
        grown[:-1, :] |= reached[1:, :]
        grown[:, 1:] |= reached[:, :-1]
        grown[:, :-1] |= reached[:, 1:]
        grown &= free
        if np.array_equal(grown, reached):
            return False
        reached = grown
    return True


def check_feasible(layout: Layout, world: World, clearance: float = 0.0) -> None:
    """Raise :class:`LayoutError` unless the layout is one a robot can start in and solve.
    Each robot is a disc of its ``footprint``; a fixed-base robot need not travel."""
    hx, hy = world.arena.half
    for i, ob in enumerate(layout.obstacles):
        if not _inside_arena(world, ob):
            raise LayoutError(f"obstacle[{i}].position",
                              f"obstacle {ob.def_name} at {ob.position} is not "
                              "inside the arena", f"its footprint within ±{hx:g} x ±{hy:g}")
    for k, (x, y, _) in enumerate(layout.robots):
        r = world.robots[k].footprint
        if abs(x) > hx - r or abs(y) > hy - r:
            raise LayoutError("robot.position", f"robot {k} at ({x:g}, {y:g}) overlaps the "
                              "arena walls", f"|x| <= {hx - r:g} and |y| <= {hy - r:g}")
        for i, ob in enumerate(layout.obstacles):
            d = float(footprint_distance([(x, y)], ob)[0])
            if d < r + clearance:
                raise LayoutError(f"obstacle[{i}].position",
                                  f"obstacle {ob.def_name} is {d:.3f} m from robot "
                                  f"{k} at ({x:g}, {y:g})",
                                  f"at least {r + clearance:.3f} m (robot radius + clearance)")
    mobile = [k for k, spec in enumerate(world.robots) if not spec.fixed_base]
    if layout.target is None or not mobile:
        return
    r = max(world.robots[k].footprint for k in mobile)
    tx, ty = layout.target
    if abs(tx) > hx - r or abs(ty) > hy - r:
        raise LayoutError("target.position", f"target at ({tx:g}, {ty:g}) is closer to a "
                          "wall than the robot radius", f"|x| <= {hx - r:g} and |y| <= {hy - r:g}")
    for i, ob in enumerate(layout.obstacles):
        d = float(footprint_distance([(tx, ty)], ob)[0])
        if d < r + clearance:
            raise LayoutError(f"obstacle[{i}].position",
                              f"obstacle {ob.def_name} is {d:.3f} m from the target",
                              f"at least {r + clearance:.3f} m so the robot can reach it")
    for k in mobile:
        x, y, _ = layout.robots[k]
        if not reachable(world, layout, (x, y), (tx, ty), world.robots[k].footprint):
            raise LayoutError("obstacle", f"the target at ({tx:g}, {ty:g}) is not reachable "
                              f"from robot {k} at ({x:g}, {y:g})",
                              "obstacles that leave a path as wide as the robot")


def first_feasible(draw, world: World, tries: int) -> Layout | None:
    """The first of ``tries`` layouts from ``draw()`` (None: a failed draw) that passes
    :func:`check_feasible`, or None: rejection sampling."""
    for _ in range(tries):
        layout = draw()
        if layout is None:
            continue
        try:
            check_feasible(layout, world)
        except LayoutError:
            continue
        return layout
    return None


def sample_layout(world: World, rng: np.random.Generator) -> Layout:
    """Draw a feasible layout from the world's randomisation (the declared one if none)."""
    rz = world.randomization
    base = Layout.declared(world)
    if not rz.active:
        return base
    if rz.family is not None:
        from worlds.families import generate

        return generate(rz.family.name, rz.family.difficulty, rng, world, rz.family.weights)
    layout = first_feasible(lambda: _draw(world, base, rng), world, rz.max_tries)
    if layout is not None:
        return layout
    raise LayoutError("randomize", f"{world.path or world.name}: [randomize]: no feasible "
                      f"layout in {rz.max_tries} tries",
                      "wider ranges, fewer or smaller obstacles, or a smaller clearance")


def _draw(world: World, base: Layout, rng: np.random.Generator) -> Layout | None:
    rz = world.randomization
    robots = []
    for pose, spec in zip(base.robots, world.robots, strict=True):
        if rz.robot is None:
            robots.append(pose)
            continue
        yaw = rz.robot.yaw.sample(rng) if rz.robot.yaw else spec.yaw
        robots.append((rz.robot.x.sample(rng), rz.robot.y.sample(rng), yaw))
    target = base.target
    if rz.target is not None and target is not None:
        target = (rz.target.x.sample(rng), rz.target.y.sample(rng))
    if target is not None and any(math.dist(target, p[:2]) < rz.min_robot_target_distance
                                  for p in robots):
        return None
    obstacles = base.obstacles
    if rz.obstacles is not None:
        obstacles = _draw_obstacles(world, robots, target, rng)
        if obstacles is None:
            return None
    return Layout(tuple(robots), target, obstacles)


def _draw_obstacles(world, robots, target, rng) -> tuple[Obstacle, ...] | None:
    o = world.randomization.obstacles
    if o.count is None:
        templates = list(world.obstacles)
    else:
        n = int(rng.integers(o.count[0], o.count[1] + 1))
        templates = []
        for i in range(n):
            shape = o.shapes[int(rng.integers(len(o.shapes)))]
            if shape == "box":
                size = (o.size.sample(rng), o.size.sample(rng), o.height)
            else:
                d = o.size.sample(rng)
                size = (d, d, o.height)
            templates.append(Obstacle(f"OBSTACLE_{i}", shape, size, (0.0, 0.0)))
    keep_clear = [p[:2] for p in robots] + ([target] if target is not None else [])
    placed: list[Obstacle] = []
    r = max((spec.footprint for spec in world.robots), default=0.0)
    for tpl in templates:
        for _ in range(100):
            ob = replace(tpl, position=(o.region_x.sample(rng), o.region_y.sample(rng)),
                         yaw=o.yaw.sample(rng) if tpl.shape == "box" else 0.0)
            if not _inside_arena(world, ob):
                continue
            if keep_clear and footprint_distance(keep_clear, ob).min() < r + o.clearance:
                continue
            if any(math.dist(ob.position, q.position) < ob.radius + q.radius + o.clearance
                   for q in placed):
                continue
            placed.append(ob)
            break
        else:
            return None
    return tuple(placed)

"""World families: layouts generated per episode from a seed, each one solvable, with a
difficulty parameter, so a policy meets rooms no one laid out for it.

    layout = generate("wall_gap", 0.5, np.random.default_rng(3), world)
    metrics(layout, world)  # {"path_ratio": 1.4, "blocking": 2}

Families (``difficulty`` d in [0, 1]; ``easy`` 0.2, ``medium`` 0.5, ``hard`` 0.8):

- ``clutter``: 3 + 9d obstacles of mixed shapes and sizes anywhere;
- ``corridor``: 1 + 2d rows across the way to the target, two obstacles in each, as in
  find_and_avoid_v2's corridor protocol;
- ``wall_gap``: a wall across the way with one gap, narrower and further aside as d grows;
- ``utrap``: a U open away from the target with the robot inside it, deeper as d grows;
- ``maze``: a perfect maze on a grid of 2 + 2d cells a side, start and target far apart;
- ``mixed``: one of the others, drawn per layout (equally often, or by ``weights``).

Every layout passes the world's feasibility check (nothing on the robot or the target,
and a grid search proves that a disc of the robot's radius reaches the target), so a
family never hands out an unsolvable room. Plain NumPy: no PyBullet.
"""

from __future__ import annotations

import math

import numpy as np

from worlds.layout import (
    Layout,
    LayoutError,
    PathField,
    first_feasible,
    footprint_distance,
)
from worlds.spec import FamilySpec, Obstacle, World

FAMILIES = ("clutter", "corridor", "wall_gap", "utrap", "maze", "mixed")
LEVELS = {"easy": 0.2, "medium": 0.5, "hard": 0.8}
# Draws until a feasible layout (rejection sampling). Only clutter rejects: in row 5's 1 m
# arena 15 % of its draws are feasible at easy, 5.7 % at medium and 2.9 % at hard, where
# 200 tries left about one seed in 370 without a layout (the suite's 89th clutter-hard
# episode among them). At 5000, (1 - 0.029) ** 5000 < 1e-60; a draw costs ~0.7 ms, and
# the tries that found a layout before still find the same one first.
MAX_TRIES = 5000
HEIGHT = 0.1
THICK = 0.02  # m: walls' thickness


def difficulty_value(d: float | str) -> float:
    """A difficulty in [0, 1] from a number or ``easy`` / ``medium`` / ``hard``."""
    if isinstance(d, str):
        if d in LEVELS:
            return LEVELS[d]
        try:
            d = float(d)
        except ValueError:
            raise ValueError(f"difficulty {d!r}: expected a number in [0, 1] or one of "
                             f"{', '.join(LEVELS)}") from None
    if isinstance(d, bool) or not isinstance(d, (int, float)) or not 0.0 <= d <= 1.0:
        raise ValueError(f"difficulty {d!r}: expected a number in [0, 1] or one of "
                         f"{', '.join(LEVELS)}")
    return float(d)


def generate(family: str, difficulty: float, rng: np.random.Generator,
             world: World, weights: tuple[tuple[str, float], ...] = ()) -> Layout:
    """A solvable layout of ``family`` for ``world``'s arena and first robot. ``weights``:
    for ``mixed``, how often each family is drawn relative to the others (1 if not named;
    none given: uniformly, by the same draws as ever)."""
    if family not in FAMILIES:
        raise ValueError(f"family {family!r}: expected one of {', '.join(FAMILIES)}")
    d = difficulty_value(difficulty)
    pick = _picker(weights, rng) if family == "mixed" else (lambda: family)

    def draw() -> Layout | None:
        return _GENERATORS[pick()](d, rng, world)
    layout = first_feasible(draw, world, MAX_TRIES)
    if layout is not None:
        return layout
    raise LayoutError("randomize.family", f"family {family!r} at difficulty {d:g}: no "
                      f"solvable layout in {MAX_TRIES} tries for this arena",
                      "a larger arena or a lower difficulty")


def _picker(weights: tuple[tuple[str, float], ...], rng: np.random.Generator):
    """The mixed family's draw of a family name: uniform without ``weights``, else by them."""
    drawn = FAMILIES[:-1]
    if not weights:
        return lambda: drawn[int(rng.integers(len(drawn)))]
    given = dict(weights)
    unknown = set(given) - set(drawn)
    if unknown:
        raise ValueError(f"mixed family weights: {', '.join(sorted(unknown))} not among "
                         f"{', '.join(drawn)}")
    w = np.array([float(given.get(f, 1.0)) for f in drawn])
    if not (np.all(np.isfinite(w)) and np.all(w >= 0) and w.sum() > 0):
        raise ValueError(f"mixed family weights {dict(weights)}: expected finite numbers "
                         ">= 0, one positive at least")
    cum = np.cumsum(w) / w.sum()
    return lambda: drawn[min(int(np.searchsorted(cum, rng.random(), side="right")),
                             len(drawn) - 1)]


# --- geometry helpers ---------------------------------------------------------------------
def _box(name: str, x: float, y: float, sx: float, sy: float, yaw: float = 0.0) -> Obstacle:
    return Obstacle(name, "box", (sx, sy, HEIGHT), (x, y), yaw)


def _segment(name: str, a, b, thick: float = THICK) -> Obstacle:
    """A wall from point a to point b."""
    (ax, ay), (bx, by) = a, b
    return _box(name, (ax + bx) / 2, (ay + by) / 2, math.dist(a, b) + thick, thick,
                math.atan2(by - ay, bx - ax))


def _frame(rng, world: World, margin: float):
    """A random axis for the way from start to target (one of the arena's four, tilted by
    up to 10 degrees, so walls across it meet the arena's walls), and the usable
    half-size along it."""
    hx, hy = world.arena.half
    half = min(hx, hy) - margin
    theta = float(rng.integers(4)) * math.pi / 2 + float(rng.uniform(-0.17, 0.17))
    return theta, half


def _rot(theta: float, u: float, v: float) -> tuple[float, float]:
    """Frame coordinates (u along the way, v across it) to the world's."""
    c, s = math.cos(theta), math.sin(theta)
    return c * u - s * v, s * u + c * v


def _radius(world: World) -> float:
    return world.robots[0].footprint


# --- the families -------------------------------------------------------------------------
def _clutter(d: float, rng, world: World) -> Layout | None:
    hx, hy = world.arena.half
    r = _radius(world)
    m = r + 0.02
    start = (float(rng.uniform(-hx + m, hx - m)), float(rng.uniform(-hy + m, hy - m)))
    target = (float(rng.uniform(-hx + m, hx - m)), float(rng.uniform(-hy + m, hy - m)))
    if math.dist(start, target) < 0.4 + 0.3 * d * min(hx, hy):
        return None
    placed: list[Obstacle] = []
    for i in range(int(round(3 + 9 * d))):
        for _ in range(50):
            x, y = float(rng.uniform(-hx, hx)), float(rng.uniform(-hy, hy))
            if rng.random() < 0.5:
                ob = _box(f"CLUTTER_{i}", x, y, float(rng.uniform(0.05, 0.15)),
                          float(rng.uniform(0.05, 0.15)), float(rng.uniform(-math.pi, math.pi)))
            else:
                dia = float(rng.uniform(0.05, 0.12))
                ob = Obstacle(f"CLUTTER_{i}", "cylinder", (dia, dia, HEIGHT), (x, y))
            if footprint_distance([start, target], ob).min() < r + 0.03:
                continue
            if any(math.dist(ob.position, q.position) < ob.radius + q.radius + 0.01
                   for q in placed):
                continue
            placed.append(ob)
            break
    yaw = float(rng.uniform(-math.pi, math.pi))
    return Layout(((*start, yaw),), target, tuple(placed))


def _corridor(d: float, rng, world: World) -> Layout | None:
    """Rows across the way, each two obstacles, leaving gaps that shift row to row."""
    r = _radius(world)
    theta, half = _frame(rng, world, r + 0.02)
    rows = 1 + int(round(2 * d))
    span = 2 * half - 0.2
    u0, u1 = -half + 0.05, half - 0.05
    obstacles = []
    for k in range(rows):
        u = u0 + 0.1 + (k + 1) * (span - 0.1) / (rows + 1)
        for j in range(2):
            v = float(rng.uniform(-half * 0.7, half * 0.7))
            w = float(rng.uniform(0.10, 0.14 + 0.08 * d))
            x, y = _rot(theta, u, v)
            obstacles.append(_box(f"ROW{k}_{j}", x, y, 0.05, w, theta))
    start, target = _rot(theta, u0, float(rng.uniform(-0.2, 0.2))), \
        _rot(theta, u1, float(rng.uniform(-0.2, 0.2)))
    return Layout(((*start, theta + float(rng.uniform(-0.5, 0.5))),), target,
                  tuple(obstacles))


def _wall_gap(d: float, rng, world: World) -> Layout | None:
    """A wall across the arena with one gap: narrower and further off the straight line as
    the difficulty grows."""
    r = _radius(world)
    theta, half = _frame(rng, world, r + 0.02)
    gap = 2 * r + 0.18 - 0.13 * d  # 0.254 m easy .. 0.150 m hard at the e-puck's radius
    centre = float(rng.choice([-1, 1])) * float(rng.uniform(0.2 + 0.5 * d, 0.4 + 0.5 * d)) * half
    centre = max(-half + gap / 2 + 0.02, min(half - gap / 2 - 0.02, centre))
    u = float(rng.uniform(-0.1, 0.1))
    obstacles = tuple(ob for ob in (
        _to_arena(world, "WALL_0", _rot(theta, u, centre - gap / 2), theta - math.pi / 2),
        _to_arena(world, "WALL_1", _rot(theta, u, centre + gap / 2), theta + math.pi / 2))
        if ob is not None)
    start = _rot(theta, -half + 0.1, float(rng.uniform(-0.1, 0.1)))
    target = _rot(theta, half - 0.1, float(rng.uniform(-0.1, 0.1)))
    return Layout(((*start, theta + float(rng.uniform(-0.5, 0.5))),), target, obstacles)


def _utrap(d: float, rng, world: World) -> Layout | None:
    """A U around the robot, open away from the target: the straight way is blocked, and
    the deeper the U, the longer the way out."""
    r = _radius(world)
    theta, half = _frame(rng, world, r + 0.02)
    width = 2 * r + 0.12 + 0.04 * (1 - d)
    depth = 0.12 + 0.18 * d
    back = -half + 0.2 + depth  # the U's closed side, towards the target
    obstacles = (
        _segment("U_BACK", _rot(theta, back, -width / 2 - THICK), _rot(theta, back,
                                                                        width / 2 + THICK)),
        _segment("U_LEFT", _rot(theta, back, width / 2 + THICK / 2),
                 _rot(theta, back - depth, width / 2 + THICK / 2)),
        _segment("U_RIGHT", _rot(theta, back, -width / 2 - THICK / 2),
                 _rot(theta, back - depth, -width / 2 - THICK / 2)))
    start = _rot(theta, back - depth / 2 - 0.01, 0.0)
    target = _rot(theta, half - 0.08, float(rng.uniform(-0.2, 0.2)))
    return Layout(((*start, theta + float(rng.uniform(-0.3, 0.3))),), target, obstacles)


def _maze(d: float, rng, world: World) -> Layout | None:
    """A perfect maze (a random spanning tree of the cell grid) of thin walls."""
    hx, hy = world.arena.half
    n = 2 + int(round(2 * d))
    cx, cy = 2 * hx / n, 2 * hy / n
    if min(cx, cy) < 2 * _radius(world) + 0.06:
        return None
    seen = {(0, 0)}
    stack = [(0, 0)]
    open_edges: set[tuple] = set()
    while stack:
        i, j = stack[-1]
        nbrs = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
                if 0 <= i + di < n and 0 <= j + dj < n and (i + di, j + dj) not in seen]
        if not nbrs:
            stack.pop()
            continue
        nxt = nbrs[int(rng.integers(len(nbrs)))]
        open_edges.add(frozenset(((i, j), nxt)))
        seen.add(nxt)
        stack.append(nxt)
    walls = []
    for i in range(n):  # the interior walls: between (i, j) and its right / upper cell
        for j in range(n):
            x0, y0 = -hx + i * cx, -hy + j * cy
            if i + 1 < n and frozenset(((i, j), (i + 1, j))) not in open_edges:
                walls.append(_segment(f"MAZE_V{i}_{j}", (x0 + cx, y0), (x0 + cx, y0 + cy)))
            if j + 1 < n and frozenset(((i, j), (i, j + 1))) not in open_edges:
                walls.append(_segment(f"MAZE_H{i}_{j}", (x0, y0 + cy), (x0 + cx, y0 + cy)))
    walls = [_clip(w, world) for w in walls]
    if any(w is None for w in walls):
        return None
    corners = [(0, 0), (n - 1, n - 1), (0, n - 1), (n - 1, 0)]
    a = corners[int(rng.integers(4))]
    b = (n - 1 - a[0], n - 1 - a[1])
    centre = lambda c: (-hx + (c[0] + 0.5) * cx, -hy + (c[1] + 0.5) * cy)  # noqa: E731
    return Layout(((*centre(a), float(rng.uniform(-math.pi, math.pi))),), centre(b),
                  tuple(walls))


def _to_arena(world: World, name: str, start, direction: float) -> Obstacle | None:
    """A wall from ``start`` along ``direction`` as far as the arena's wall (its far end
    within a centimetre of it), or None if there is no room."""
    from worlds.layout import _inside_arena

    lo, hi = 0.0, 2 * math.hypot(*world.arena.size)
    dx, dy = math.cos(direction), math.sin(direction)
    for _ in range(30):  # bisect the longest length that stays inside
        mid = (lo + hi) / 2
        end = (start[0] + dx * mid, start[1] + dy * mid)
        if _inside_arena(world, _segment(name, start, end)):
            lo = mid
        else:
            hi = mid
    if lo < 0.02:
        return None
    return _segment(name, start, (start[0] + dx * lo, start[1] + dy * lo))


def _clip(ob: Obstacle, world: World) -> Obstacle | None:
    """A wall shortened to lie inside the arena (its ends meet the arena's walls)."""
    hx, hy = world.arena.half
    c, s = abs(math.cos(ob.yaw)), abs(math.sin(ob.yaw))
    length, thick = ob.size[0], ob.size[1]
    for _ in range(60):
        ex = c * length / 2 + s * thick / 2
        ey = s * length / 2 + c * thick / 2
        if abs(ob.position[0]) + ex <= hx and abs(ob.position[1]) + ey <= hy:
            return Obstacle(ob.def_name, "box", (length, thick, ob.size[2]), ob.position,
                            ob.yaw)
        length *= 0.97
    return None


_GENERATORS = {"clutter": _clutter, "corridor": _corridor, "wall_gap": _wall_gap,
               "utrap": _utrap, "maze": _maze}


# --- difficulty ---------------------------------------------------------------------------
def metrics(layout: Layout, world: World) -> dict[str, float]:
    """``path_ratio``: the shortest path of a disc of the robot's radius (8-connected, on
    the 1 cm grid) over the straight distance to the target; ``blocking``: obstacles that
    the straight line (as wide as the robot) crosses."""
    r = _radius(world)
    (x, y, _), target = layout.robots[0], layout.target
    line = np.linspace((x, y), target, 200)
    blocking = sum(bool(footprint_distance(line, ob).min() < r) for ob in layout.obstacles)
    return {"path_ratio": _path_length(layout, world, (x, y), target, r)
            / max(math.dist((x, y), target), 1e-9), "blocking": float(blocking)}


def _path_length(layout: Layout, world: World, start, goal, radius: float) -> float:
    path = PathField(world, layout, goal, radius, start)
    return float(path.field[path.cell(start)])


def family_world(name: str, difficulty: float | str = 0.5) -> World:
    """Row 5's arena, e-puck and target with a layout of family ``name`` each episode."""
    import dataclasses

    from worlds.loader import load_world
    from worlds.spec import Randomization

    if name not in FAMILIES:
        raise ValueError(f"family {name!r}: expected one of {', '.join(FAMILIES)}")
    base = load_world("nav_all_random")
    return dataclasses.replace(
        base, name=f"family:{name}", path=None, obstacles=(),
        description=f"generated layouts of family {name!r} (worlds.families)",
        randomization=Randomization(family=FamilySpec(name, difficulty_value(difficulty))))


def world_toml(world: World, layout: Layout, source: str) -> str:
    """``layout`` as a world file of its own: ``world`` (a family world) with its generated
    obstacles, robot pose and target declared, and no randomisation, so it loads, trains
    and renders as any bundled world. ``source`` says how it was generated."""
    import json

    def num(v: float) -> str:
        return repr(round(float(v), 6))

    sim, arena, robot = world.simulation, world.arena, world.robots[0]
    x, y, yaw = layout.robots[0]
    lines = [f"name = {json.dumps(world.name.replace('family:', 'generated_'))}",
             f"description = {json.dumps(source)}", "", "[simulation]",
             f"basic_time_step_ms = {sim.basic_time_step_ms}",
             f"physics_step_ms = {sim.physics_step_ms}", "", "[arena]",
             f"size = [{num(arena.size[0])}, {num(arena.size[1])}]",
             f"wall_height = {num(arena.wall_height)}",
             f"wall_thickness = {num(arena.wall_thickness)}"]
    for ob in layout.obstacles:
        lines += ["", "[[obstacle]]", f'def = "{ob.def_name}"', f'shape = "{ob.shape}"']
        if ob.shape == "box":
            lines.append(f"size = [{', '.join(num(v) for v in ob.size)}]")
            lines.append(f"yaw_deg = {num(math.degrees(ob.yaw))}")
        else:
            lines += [f"radius = {num(ob.size[0] / 2)}", f"height = {num(ob.size[2])}"]
        lines.append(f"position = [{num(ob.position[0])}, {num(ob.position[1])}]")
    if layout.target is not None and world.target is not None:
        lines += ["", "[target]", f'def = "{world.target.def_name}"',
                  f"position = [{num(layout.target[0])}, {num(layout.target[1])}]"]
    lines += ["", "[[robot]]", f'def = "{robot.def_name}"', f'model = "{robot.model}"']
    if robot.controller:
        lines.append(f"controller = {json.dumps(robot.controller)}")
    lines += [f"position = [{num(x)}, {num(y)}]", f"yaw_deg = {num(math.degrees(yaw))}"]
    if world.task or world.supervisor_controller:
        lines += ["", "[supervisor]"]
        if world.task:
            lines.append(f"task = {json.dumps(world.task)}")
        if world.supervisor_controller:
            lines.append(f"controller = {json.dumps(world.supervisor_controller)}")
    return "\n".join(lines) + "\n"

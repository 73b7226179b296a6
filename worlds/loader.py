"""Load and validate TOML world files.

Every error is a :class:`WorldError` whose message reads
``<file>: <key>: <what is wrong>; expected <what>``.
"""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

from worlds import devices as dv
from worlds.distance import TYPES
from worlds.effects import parse_effects
from worlds.layout import Layout, LayoutError, check_feasible
from worlds.models import MODELS, model_class
from worlds.scene import _fields, _names, _node, _object
from worlds.spec import (
    Arena,
    DeviceSpec,
    FamilySpec,
    LidarSpec,
    Obstacle,
    ObstacleRandomization,
    PoseRandomization,
    Randomization,
    Range,
    RobotSpec,
    Simulation,
    Target,
    World,
    WorldError,
)
from worlds.tables import _DEF, _MISSING, _MODEL, _MODULE, _REF, _TASK, _Table, _urdf
from worlds.urdf import UrdfInfo, read_urdf, resolve_urdf

DATA_DIR = Path(__file__).parent / "data"
SHAPES = ("box", "cylinder")
def _simulation(t: _Table | None) -> Simulation:
    if t is None:
        return Simulation()
    t.check_keys(("basic_time_step_ms", "physics_step_ms", "gravity", "max_step_ms",
                  "random_seed"))
    d = Simulation()  # the defaults live in worlds.spec only
    basic = t.integer("basic_time_step_ms", d.basic_time_step_ms, lo=1)
    phys = t.integer("physics_step_ms", d.physics_step_ms, lo=1)
    if basic % phys:
        t.fail("physics_step_ms", f"{phys} does not divide basic_time_step_ms={basic}",
               "a divisor of basic_time_step_ms (e.g. 4 for 32)")
    longest = None
    if t.raw("max_step_ms", None) is not None:
        longest = t.integer("max_step_ms", lo=basic)
        if longest % basic:
            t.fail("max_step_ms", f"{longest} is not a multiple of basic_time_step_ms={basic}",
                   "a multiple of the basic time step")
    seed = None
    if t.raw("random_seed", None) is not None:
        seed = t.integer("random_seed", lo=-1)
    return Simulation(basic, phys, t.number("gravity", d.gravity), longest, seed)


def _arena(t: _Table | None) -> Arena:
    if t is None:
        return Arena()
    t.check_keys(("size", "walls", "wall_height", "wall_thickness"))
    d = Arena()
    sx, sy = t.vector("size", 2, list(d.size), lo=0.0, lo_open=True)
    return Arena(
        (sx, sy),
        t.boolean("walls", d.walls),
        t.number("wall_height", d.wall_height, lo=0.0, lo_open=True),
        t.number("wall_thickness", d.wall_thickness, lo=0.0, lo_open=True),
    )


def _obstacle(t: _Table) -> Obstacle:
    t.check_keys(("def", "shape", "size", "radius", "height", "position", "yaw_deg",
                  "rpy_deg", "z", "fields"))
    name = t.string("def", pattern=_DEF, what="a DEF name (letters, digits, _)")
    shape = t.string("shape", choices=SHAPES)
    if shape == "box":
        if "radius" in t.data:
            t.fail("radius", "given for a box", "size = [x, y, z] for a box")
        size = t.vector("size", 3, lo=0.0, lo_open=True)
    else:
        if "size" in t.data:
            t.fail("size", "given for a cylinder", "radius and height for a cylinder")
        r = t.number("radius", lo=0.0, lo_open=True)
        size = (2 * r, 2 * r, t.number("height", 0.1, lo=0.0, lo_open=True))
    if shape == "box" and "height" in t.data:
        t.fail("height", "given for a box", "the height as the third value of size")
    if "rpy_deg" in t.data and "yaw_deg" in t.data:
        t.fail("rpy_deg", "given with yaw_deg", "one of yaw_deg and rpy_deg")
    roll, pitch, yaw = (math.radians(v) for v in t.vector(
        "rpy_deg", 3, [0.0, 0.0, t.number("yaw_deg", 0.0)]))
    z = t.number("z", None) if "z" in t.data else None
    return Obstacle(name, shape, size, t.vector("position", 2), yaw, roll, pitch, z,
                    _fields(t))


def _target(t: _Table | None) -> Target | None:
    if t is None:
        return None
    t.check_keys(("def", "position", "radius", "fields"))
    d = Target()
    return Target(
        t.string("def", d.def_name, pattern=_DEF, what="a DEF name (letters, digits, _)"),
        t.vector("position", 2),
        t.number("radius", d.radius, lo=0.0, lo_open=True),
        _fields(t),
    )


def _lidar(t: _Table | None) -> LidarSpec | None:
    if t is None:
        return None
    t.check_keys(("name", "beams", "fov_deg", "max_range", "min_range", "height", "noise"))
    d = LidarSpec()
    spec = LidarSpec(
        t.string("name", d.name),
        t.integer("beams", d.beams, lo=1),
        math.radians(t.number("fov_deg", math.degrees(d.fov), lo=0.0, lo_open=True, hi=360.0)),
        t.number("max_range", d.max_range, lo=0.0, lo_open=True),
        t.number("min_range", d.min_range, lo=0.0),
        t.number("height", d.height, lo=0.0),
        t.number("noise", d.noise, lo=0.0),
    )
    if spec.min_range >= spec.max_range:
        t.fail("min_range", f"{spec.min_range:g} >= max_range {spec.max_range:g}",
               "min_range < max_range")
    return spec


def _script(t: _Table, k: str, pattern: re.Pattern, what: str) -> str | None:
    """A controller reference: ``pattern``, or a .py file (relative to the world file),
    which must exist."""
    v = t.raw(k, None)
    if isinstance(v, str) and v.endswith(".py"):
        base = Path(t.source).parent if t.source.endswith(".toml") else Path.cwd()
        path = (base / v).resolve()
        if not path.is_file():
            t.fail(k, f"{v!r}: no such file ({path})", "a controller script beside the world "
                   "file, or " + what)
        return str(path)
    return t.string(k, None, pattern=pattern, what=what + " or a .py script")


def _robot(t: _Table) -> RobotSpec:
    t.check_keys(("def", "model", "urdf", "position", "yaw_deg", "controller", "external",
                  "lidar", "device", "fixed_base", "footprint", "defs", "supervisor",
                  "rename", "fields", "children", "wheels"))
    has_urdf = "urdf" in t.data
    models = ", ".join(repr(m) for m in MODELS) + " or a RobotModel class 'module:Class'"
    model = t.string("model", "urdf" if has_urdf else _MISSING, pattern=_MODEL,
                     what="one of " + models)
    if ":" not in model and model not in MODELS:
        t.fail("model", f"got {model!r}", "one of " + models)
    try:
        cls = model_class(model)
    except ValueError as e:
        t.fail("model", str(e).partition(": ")[2], "an importable RobotModel subclass")
    urdf = info = None
    if has_urdf:
        ref, found = _urdf(t)
        if found is not None:
            try:
                info = read_urdf(found)
            except ValueError as e:
                t.fail("urdf", str(e), "a valid URDF file")
        urdf = str(found) if found is not None else ref
    elif model == "urdf":
        t.fail("urdf", "missing", "urdf = 'path/to/robot.urdf' for a URDF robot")
    elif cls.urdf is not None and (found := resolve_urdf(cls.urdf, None)) is not None:
        info = read_urdf(found)
    fixed = t.boolean("fixed_base", cls.fixed_base)
    tables = t.tables("device")
    devices = tuple(_device(d, info) for d in tables)
    first: dict[str, int] = {}
    for j, (d, table) in enumerate(zip(devices, tables, strict=True)):
        if d.name in first:
            table.fail("name", f"{d.name!r} is already the name of device[{first[d.name]}]",
                       "a name no other device of this robot has")
        first[d.name] = j
    defs = _defs(t.table("defs", None), info)
    footprint = t.number("footprint", None, lo=0.0) if "footprint" in t.data else (
        cls.footprint if cls.footprint is not None else (info.footprint if info else None))
    if footprint is None:
        if not fixed and info is not None:
            t.fail("footprint", "missing: the URDF has meshes, whose extent is not measured",
                   "footprint = <the robot's radius in metres> for the layout checks")
        footprint = 0.0
    return RobotSpec(
        t.string("def", "ROBOT", pattern=_DEF, what="a DEF name (letters, digits, _)"),
        model,
        t.vector("position", 2),
        math.radians(t.number("yaw_deg", 0.0)),
        _script(t, "controller", _REF, "a class reference 'module:Class'"),
        t.boolean("external", False),
        _lidar(t.table("lidar", None)),
        urdf=urdf, devices=devices, fixed_base=fixed, footprint=float(footprint), defs=defs,
        supervisor=t.boolean("supervisor", False), rename=_rename(t, cls, model, devices),
        fields=_fields(t), children=_names(t, "children"), wheels=_wheels(t, devices),
    )


def _wheels(t: _Table, devices) -> tuple[str, str, str, str] | None:
    """``wheels = [left motor, right motor, left sensor, right sensor]``: a differential
    drive among the robot's declared devices."""
    v = t.raw("wheels", None)
    if v is None:
        return None
    expected = ("[left motor, right motor, left position sensor, right position sensor], "
                "names of its [[robot.device]] tables")
    if not (isinstance(v, list) and len(v) == 4 and all(isinstance(x, str) for x in v)):
        t.fail("wheels", f"got {v!r}", expected)
    kinds = {d.name: d.kind for d in devices}
    want = (dv.ROTATIONAL_MOTOR, dv.ROTATIONAL_MOTOR, dv.POSITION_SENSOR, dv.POSITION_SENSOR)
    for name, kind in zip(v, want, strict=True):
        if kinds.get(name) != kind:
            what = "no device" if name not in kinds else f"a {kinds[name]}, not a {kind}:"
            t.fail("wheels", f"{what} {name!r}", expected)
    return tuple(v)


def _rename(t: _Table, cls, model: str, devices) -> tuple[tuple[str, str], ...]:
    """``rename = { "ps0" = "ds0" }``: the world's names for a model's devices, so a Webots
    robot's controller keeps its names."""
    table = t.table("rename", None)
    if table is None:
        return ()
    probe = RobotSpec("PROBE", model, (0.0, 0.0), devices=devices)
    known = [d.name for d in cls(probe).devices()]
    out = []
    for old, new in table.data.items():
        if old not in known:
            table.fail(old, "no such device on the model", "one of " + ", ".join(known))
        if not isinstance(new, str) or not new:
            table.fail(old, f"got {new!r}", "the new name, a non-empty string")
        out.append((old, new))
    names = [dict(out).get(n, n) for n in known]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        table.fail("", f"two devices would be named {', '.join(sorted(dup))}", "unique names")
    return tuple(out)


def _defs(t: _Table | None, info: UrdfInfo | None) -> tuple[tuple[str, str], ...]:
    """``defs = { DEF = "link" }``: links that ``getFromDef`` finds by a DEF name."""
    if t is None:
        return ()
    out = []
    for name, link in t.data.items():
        if not _DEF.match(name):
            t.fail(name, f"{name!r} is not a DEF name", "letters, digits and _")
        if not isinstance(link, str) or (info is not None and link not in info.links):
            names = ", ".join(info.links) if info is not None else "a link name"
            t.fail(name, f"got {link!r}", f"one of the URDF's links: {names}")
        out.append((name, link))
    return tuple(out)


# What each device type takes beyond name and type, with the defaults the simulator uses.
_DEVICE_KEYS = {
    "motor": ("joint", "max_velocity", "max_force"),
    "position_sensor": ("joint",),
    "distance_sensor": ("link", "pose", "lookup", "max_range", "sensor_type", "rays",
                        "aperture", "resolution"),
    "lidar": ("link", "pose", "beams", "fov_deg", "max_range", "min_range", "noise"),
    "camera": ("link", "pose", "width", "height", "fov_deg", "near", "far"),
}
for _k in ("gps", "compass", "inertial_unit", "gyro", "accelerometer", "touch_sensor"):
    _DEVICE_KEYS[_k] = ("link", "pose")
_DEVICE_KEYS["rotational_motor"] = _DEVICE_KEYS["linear_motor"] = _DEVICE_KEYS["motor"]


def _device(t: _Table, info: UrdfInfo | None) -> DeviceSpec:
    kind = t.string("type", choices=tuple(_DEVICE_KEYS))
    t.check_keys(("name", "type", *_DEVICE_KEYS[kind]))
    name = t.string("name", what="a device name")
    params: dict = {}
    if kind in ("motor", "rotational_motor", "linear_motor", "position_sensor"):
        joint = t.string("joint", what="a joint name of the URDF")
        if info is not None:
            j = info.joint(joint)
            if j is None or j.type not in ("revolute", "continuous", "prismatic"):
                what = "no joint" if j is None else f"a {j.type} joint, not a moving one, is"
                t.fail("joint", f"{what} {joint!r} in {info.path}",
                       "one of its moving joints: " + ", ".join(info.moving_joints()))
            if kind == "motor":
                kind = "linear_motor" if j.type == "prismatic" else "rotational_motor"
        elif kind == "motor":
            kind = "rotational_motor"
        if kind != "position_sensor":
            for k in ("max_velocity", "max_force"):
                if k in t.data:
                    params[k] = t.number(k, lo=0.0, lo_open=True)
        return DeviceSpec(name, dv.KIND_NAMES[kind], joint=joint, params=params)
    link = t.string("link", "base", what="a link name of the URDF, or 'base'")
    if info is not None and link != "base" and link not in info.links:
        t.fail("link", f"no link {link!r} in {info.path}",
               "'base' or one of its links: " + ", ".join(info.links))
    pose = t.raw("pose", [0.0, 0.0, 0.0])
    if not (isinstance(pose, list) and len(pose) in (3, 6)):
        t.fail("pose", f"got {pose!r}", "[x, y, z] or [x, y, z, roll_deg, pitch_deg, yaw_deg]")
    pose = t.vector("pose", len(pose), pose)
    rpy = tuple(math.radians(a) for a in pose[3:]) if len(pose) == 6 else (0.0, 0.0, 0.0)
    if kind == "distance_sensor":
        if "lookup" in t.data:
            rows = t.raw("lookup")
            try:
                dv.LookupTable(rows)
            except (ValueError, TypeError) as e:
                t.fail("lookup", f"got {rows!r} ({e})", "rows of [distance, value, noise]")
            params["lookup"] = [[float(x) for x in row] for row in rows]
        else:
            params["max_range"] = t.number("max_range", 1.0, lo=0.0, lo_open=True)
        if "sensor_type" in t.data:  # Webots' DistanceSensor.type (worlds.distance)
            params["type"] = t.string("sensor_type", choices=TYPES)
        if "rays" in t.data:
            params["rays"] = t.integer("rays", lo=1)
        if "aperture" in t.data:
            params["aperture"] = t.number("aperture", lo=0.0, hi=math.pi)
        if "resolution" in t.data:
            params["resolution"] = t.number("resolution")
    elif kind == "lidar":
        d = LidarSpec()
        params = {"beams": t.integer("beams", d.beams, lo=1),
                  "fov": math.radians(t.number("fov_deg", math.degrees(d.fov), lo=0.0,
                                               lo_open=True, hi=360.0)),
                  "max_range": t.number("max_range", d.max_range, lo=0.0, lo_open=True),
                  "min_range": t.number("min_range", d.min_range, lo=0.0),
                  "noise": t.number("noise", d.noise, lo=0.0)}
        if params["min_range"] >= params["max_range"]:
            t.fail("min_range", f"{params['min_range']:g} >= max_range "
                   f"{params['max_range']:g}", "min_range < max_range")
    elif kind == "camera":
        params = {"width": t.integer("width", 64, lo=1), "height": t.integer("height", 64, lo=1),
                  "fov": math.radians(t.number("fov_deg", 60.0, lo=0.0, lo_open=True,
                                               hi=179.0)),
                  "near": t.number("near", 0.01, lo=0.0, lo_open=True),
                  "far": t.number("far", 10.0, lo=0.0, lo_open=True)}
        if params["near"] >= params["far"]:
            t.fail("near", f"{params['near']:g} >= far {params['far']:g}", "near < far")
    return DeviceSpec(name, dv.KIND_NAMES[kind], link=link, position=tuple(pose[:3]), rpy=rpy,
                      params=params)


def _inside(t: _Table, key: str, r: Range, half: float) -> Range:
    """A position range must lie inside the arena, or no layout can ever be drawn."""
    if r.lo < -half or r.hi > half:
        t.fail(key, f"[{r.lo:g}, {r.hi:g}] reaches outside the arena", f"a range within "
               f"[{-half:g}, {half:g}] (the arena is {2 * half:g} m across)")
    return r


def _pose_rand(t: _Table | None, with_yaw: bool, arena: Arena) -> PoseRandomization | None:
    if t is None:
        return None
    t.check_keys(("x", "y", "yaw_deg") if with_yaw else ("x", "y"))
    hx, hy = arena.half
    return PoseRandomization(
        _inside(t, "x", t.range("x"), hx), _inside(t, "y", t.range("y"), hy),
        t.range("yaw_deg", None, scale=math.pi / 180) if with_yaw else None,
    )


def _obstacle_rand(t: _Table | None, arena: Arena) -> ObstacleRandomization | None:
    if t is None:
        return None
    t.check_keys(("region_x", "region_y", "clearance", "yaw_deg", "count", "shapes", "size",
                  "height"))
    hx, hy = arena.half
    count = None
    if "count" in t.data:
        r = t.raw("count")
        if (isinstance(r, int) and not isinstance(r, bool)):
            r = [r, r]
        if (not isinstance(r, list) or len(r) != 2
                or not all(isinstance(x, int) and not isinstance(x, bool) for x in r)
                or r[0] < 0 or r[1] < r[0]):
            t.fail("count", f"got {t.raw('count')!r}",
                   "an integer or [min, max] with 0 <= min <= max")
        count = (r[0], r[1])
    d = ObstacleRandomization(Range(0, 0), Range(0, 0))
    shapes = t.raw("shapes", list(d.shapes))
    if not isinstance(shapes, list) or not shapes or any(s not in SHAPES for s in shapes):
        t.fail("shapes", f"got {shapes!r}", "a non-empty list of 'box' and/or 'cylinder'")
    size = t.range("size", [d.size.lo, d.size.hi])
    if size.lo <= 0:
        t.fail("size", f"got [{size.lo:g}, {size.hi:g}]", "sizes > 0")
    return ObstacleRandomization(
        region_x=_inside(t, "region_x", t.range("region_x", [-hx, hx]), hx),
        region_y=_inside(t, "region_y", t.range("region_y", [-hy, hy]), hy),
        clearance=t.number("clearance", d.clearance, lo=0.0),
        yaw=t.range("yaw_deg", [math.degrees(d.yaw.lo), math.degrees(d.yaw.hi)],
                    scale=math.pi / 180),
        count=count,
        shapes=tuple(shapes),
        size=size,
        height=t.number("height", d.height, lo=0.0, lo_open=True),
    )


def _family(t: _Table | None) -> FamilySpec | None:
    """``[randomize.family]``: ``name``, ``difficulty`` (0-1, or easy/medium/hard) and, for
    ``mixed``, ``weights`` (a table: family = how often it is drawn, relative; default 1)."""
    from worlds.families import FAMILIES, LEVELS

    if t is None:
        return None
    t.check_keys(("name", "difficulty", "weights"))
    name = t.string("name", choices=FAMILIES)
    d = t.raw("difficulty", 0.5)
    if isinstance(d, str):
        if d not in LEVELS:
            t.fail("difficulty", f"got {d!r}", f"a number in [0, 1] or one of "
                   f"{', '.join(LEVELS)}")
        difficulty = LEVELS[d]
    else:
        difficulty = t.number("difficulty", 0.5, lo=0.0, hi=1.0)
    weights: tuple[tuple[str, float], ...] = ()
    w = t.table("weights", None)
    if w is not None:
        if name != "mixed":
            t.fail("weights", f"given for family {name!r}", "weights only with name = "
                   '"mixed", which draws one of the others per layout')
        drawn = FAMILIES[:-1]
        w.check_keys(drawn)
        weights = tuple((f, w.number(f, lo=0.0)) for f in drawn if f in w.data)
        if sum(v for _, v in weights) + sum(1.0 for f in drawn if f not in w.data) <= 0:
            t.fail("weights", "every family weighs 0", "a positive weight for one "
                   "family at least")
    return FamilySpec(name, difficulty, weights)


def _randomization(t: _Table | None, arena: Arena) -> Randomization:
    if t is None:
        return Randomization()
    t.check_keys(("robot", "target", "obstacles", "dynamics", "family",
                  "min_robot_target_distance", "max_tries"))
    d = Randomization()
    family = _family(t.table("family", None))
    if family is not None:
        for k in ("robot", "target", "obstacles"):
            if k in t.data:
                t.fail(k, "given with randomize.family", "one of them: a family generates "
                       "the robot's pose, the target and the obstacles")
        return Randomization(family=family, max_tries=t.integer("max_tries", d.max_tries,
                                                                 lo=1))
    return Randomization(
        _pose_rand(t.table("robot", None), True, arena),
        _pose_rand(t.table("target", None), False, arena),
        _obstacle_rand(t.table("obstacles", None), arena),
        t.number("min_robot_target_distance", d.min_robot_target_distance, lo=0.0),
        t.integer("max_tries", d.max_tries, lo=1),
    )


def parse_world(data: dict, source: str = "<world>", path: Path | None = None) -> World:
    """Validate a decoded TOML document and build a :class:`World`."""
    top = _Table(source, "", data)
    top.check_keys(("name", "description", "simulation", "arena", "obstacle", "object",
                    "node", "target", "robot", "supervisor", "randomize", "effects"))
    default_name = path.stem if path else "world"
    if path is not None and str(path.parent.resolve()) not in sys.path:
        # modules the world names beside it (a model, a task) import, as its controller
        # files run: the folder joins the end of the import path
        sys.path.append(str(path.parent.resolve()))
    arena = _arena(top.table("arena", None))
    sup = top.table("supervisor", None)
    env = robot_sup = task = controller = limit = None
    if sup is not None:
        sup.check_keys(("task", "controller", "env", "robot_supervisor", "max_episode_steps"))
        if sup.raw("max_episode_steps", None) is not None:
            limit = sup.integer("max_episode_steps", lo=1)
        task = sup.string("task", None, pattern=_TASK,
                          what="a gymnasium id such as 'zenbots/EpuckNavigation-v0', or a "
                               "Task class 'module:Class'")
        controller = _script(sup, "controller", _MODULE, "a module to run, 'package.module'")
        env = sup.string("env", None, pattern=_REF, what="a class reference 'module:Class'")
        robot_sup = sup.string("robot_supervisor", None, pattern=_REF,
                               what="a class reference 'module:Class'")
    robots = tuple(_robot(r) for r in top.tables("robot"))
    simulation = _simulation(top.table("simulation", None))
    randomize = top.table("randomize", None)
    if not robots:
        top.fail("robot", "no [[robot]] table", "at least one robot")
    world = World(
        name=top.string("name", default_name),
        description=top.string("description", ""),
        path=path,
        simulation=simulation,
        arena=arena,
        obstacles=tuple(_obstacle(o) for o in top.tables("obstacle")),
        objects=tuple(_object(o) for o in top.tables("object")),
        nodes=tuple(_node(n) for n in top.tables("node")),
        target=_target(top.table("target", None)),
        robots=robots,
        supervisor=env,
        robot_supervisor=robot_sup,
        task=task,
        supervisor_controller=controller,
        max_episode_steps=limit,
        randomization=_randomization(randomize, arena),
        effects=parse_effects(top.table("effects", None),
                              randomize.table("dynamics", None) if randomize else None,
                              simulation.basic_time_step_ms),
    )
    _check_names(top, world)
    _check_wheels(top, world)
    owners = [i for i, r in enumerate(world.robots) if r.supervisor]
    if len(owners) > 1:
        top.fail(f"robot[{owners[1]}].supervisor", "a second robot with supervisor = true",
                 "one robot whose controller owns the physics")
    if owners and world.robots[owners[0]].controller is None:
        top.fail(f"robot[{owners[0]}].controller", "missing for the supervisor robot",
                 "the robot-supervisor controller: a .py file or 'module:Class'")
    _check_layout(top, world)
    return world


def _check_names(top: _Table, world: World) -> None:
    named = [(f"obstacle[{i}].def", o.def_name) for i, o in enumerate(world.obstacles)]
    named += [(f"object[{i}].def", o.def_name) for i, o in enumerate(world.objects)]
    named += [(f"node[{i}].def", n.def_name) for i, n in enumerate(world.nodes)]
    if world.target:
        named.append(("target.def", world.target.def_name))
    named += [(f"robot[{i}].def", r.def_name) for i, r in enumerate(world.robots)]
    named += [(f"robot[{i}].defs.{d}", d) for i, r in enumerate(world.robots) for d, _ in r.defs]
    seen: dict[str, str] = {}
    for key, name in named:
        if name in seen:
            top.fail(key, f"DEF name {name!r} is already used by {seen[name]}",
                     "unique DEF names")
        seen[name] = key
    holders = [(f"node[{i}].children", n.def_name, n.children) for i, n in
               enumerate(world.nodes)]
    holders += [(f"robot[{i}].children", r.def_name, r.children) for i, r in
                enumerate(world.robots)]
    for key, owner, children in holders:
        for child in children:
            if child not in seen or child == owner:
                top.fail(key, f"{child!r} is {'itself' if child == owner else 'no DEF name'}"
                         " of this world", "the DEF names of its obstacles, objects, nodes "
                         "or robots")
    for i, n in enumerate(world.nodes):
        owners = [r.def_name for r in world.robots if n.def_name in r.children]
        if n.devices and len(owners) != 1:
            top.fail(f"node[{i}].devices", f"node {n.def_name} is in the children of "
                     f"{len(owners)} robots", "one robot's children = [...] naming it, whose "
                     "devices these are")


def wheelless(world: World) -> list[tuple[int, RobotSpec]]:
    """The controlled robots with no differential drive declared (neither the [[robot]]
    table's ``wheels`` nor their model's), where the world's effects need one (the wheel
    radius and axle errors, the encoder bias)."""
    if not world.effects.needs_wheels:
        return []
    return [(i, r) for i, r in enumerate(world.robots)
            if r.controller is not None and not (r.wheels or model_class(r.model).wheels)]


def _check_wheels(top: _Table, world: World) -> None:
    """Wheel radius and axle errors need a differential drive."""
    bare = wheelless(world)
    if bare:
        (i, r), d = bare[0], world.effects.dynamics
        key = "wheel_radius" if d.wheel_radius else "axle_length" if d.axle_length else ""
        where = f"randomize.dynamics.{key}" if key else "effects.sensors.encoder_bias"
        top.fail(where, f"robot[{i}] {r.def_name!r} (model {r.model!r}) has no wheels "
                 "declared", "a robot with wheels = [left motor, right motor, left sensor, "
                 "right sensor] in its [[robot]] table, or a RobotModel that sets them, as "
                 "the e-puck's does; or leave the key out")


def _check_layout(top: _Table, world: World) -> None:
    """The declared layout must be feasible: inside the arena, nothing on the robot or target."""
    r = world.randomization
    if r.active and r.obstacles is not None and r.obstacles.count is None and not world.obstacles:
        top.fail("randomize.obstacles", "repositions declared obstacles but none are declared",
                 "[[obstacle]] tables, or randomize.obstacles.count to generate obstacles")
    try:
        check_feasible(Layout.declared(world), world)
    except LayoutError as e:
        top.fail(e.key, str(e), e.expected)


def bundled_worlds() -> list[Path]:
    """Paths of the worlds shipped with zenbots, sorted by name."""
    return sorted(DATA_DIR.glob("*.toml"))


def load_world(name_or_path: str | Path) -> World:
    """Load a bundled world by name (``"nav_fixed_empty"``), a generated family
    (``"family:clutter"``: :mod:`worlds.families`) or any world file by path."""
    if isinstance(name_or_path, str) and name_or_path.startswith("family:"):
        from worlds.families import family_world

        try:
            return family_world(name_or_path.partition(":")[2])
        except ValueError as e:
            raise WorldError(f"{name_or_path}: {e}") from None
    p = Path(name_or_path)
    if p.suffix != ".toml" and not p.exists():
        candidate = DATA_DIR / f"{name_or_path}.toml"
        if not candidate.exists():
            names = ", ".join(b.stem for b in bundled_worlds())
            raise WorldError(f"{name_or_path}: no such world file or bundled world; "
                             f"expected a path to a .toml file or one of: {names}")
        p = candidate
    if not p.is_file():
        raise WorldError(f"{p}: file not found; expected a readable world .toml file")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as e:
        raise WorldError(f"{p}: not valid TOML ({e}); expected a TOML world file") from None
    except UnicodeDecodeError as e:
        raise WorldError(f"{p}: not UTF-8 ({e}); expected a UTF-8 TOML file") from None
    return parse_world(data, str(p), p)

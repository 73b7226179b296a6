"""The world file's scene tables beyond robots and obstacles: ``[[object]]`` (static bodies
of any shape), ``[[node]]`` (bodies-less nodes: groups, a viewpoint) and user ``fields``.

Reading them loads no PyBullet (an image heightmap needs Pillow).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from worlds.spec import SceneNode, StaticObject
from worlds.tables import _DEF, _Table, _urdf


def _fields(t: _Table) -> tuple[tuple[str, object], ...]:
    """``fields = { pitRadius = 2.7 }``: a node's user fields (Webots' PROTO fields), read
    and written with ``getField(name).getSFFloat()`` and the other typed calls."""
    table = t.table("fields", None)
    if table is None:
        return ()
    out = []
    for name, v in table.data.items():
        if not re.match(r"^[A-Za-z_]\w*$", name):
            table.fail(name, f"{name!r} is not a field name", "letters, digits and _")
        if name in ("translation", "rotation"):
            table.fail(name, "is a built-in field", "a name other than translation, rotation")
        ok = isinstance(v, (bool, int, float, str)) or (
            isinstance(v, list) and 1 <= len(v) <= 4
            and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v))
        if not ok or (isinstance(v, float) and not math.isfinite(v)):
            table.fail(name, f"got {v!r}", "a number, a bool, a string, or a list of 1 to 4 "
                       "numbers")
        out.append((name, tuple(float(x) for x in v) if isinstance(v, list) else v))
    return tuple(out)


def _orientation(t: _Table) -> tuple[float, float, float, float]:
    """``rotation = [x, y, z, angle]`` (Webots' axis-angle, radians) or ``rpy_deg = [roll,
    pitch, yaw]``, as a quaternion (x, y, z, w)."""
    if "rotation" in t.data and "rpy_deg" in t.data:
        t.fail("rpy_deg", "given with rotation", "one of rotation and rpy_deg")
    if "rotation" in t.data:
        x, y, z, a = t.vector("rotation", 4)
        n = math.sqrt(x * x + y * y + z * z)
        if n == 0:
            t.fail("rotation", "has a zero axis", "[x, y, z, angle] with a non-zero axis")
        s = math.sin(a / 2) / n
        return (x * s, y * s, z * s, math.cos(a / 2))
    r, p, y = (math.radians(v) for v in t.vector("rpy_deg", 3, [0.0, 0.0, 0.0]))
    return _quaternion(r, p, y)


def _quaternion(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """PyBullet's ``getQuaternionFromEuler``, without PyBullet (a world file loads without it)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def _file(t: _Table, k: str, what: str) -> str:
    v = t.string(k, what=what)
    base = Path(t.source).parent if t.source.endswith(".toml") else Path.cwd()
    path = (base / v).resolve()
    if not path.is_file():
        t.fail(k, f"{v!r}: no such file ({path})", what)
    return str(path)


def _object(t: _Table) -> StaticObject:
    t.check_keys(("def", "box", "cylinder", "urdf", "mesh", "heights", "heightmap", "size",
                  "height", "scale", "concave", "position", "rotation", "rpy_deg", "color",
                  "fields", "solid"))
    name = t.string("def", pattern=_DEF, what="a DEF name (letters, digits, _)")
    kinds = [k for k in ("box", "cylinder", "urdf", "mesh", "heights", "heightmap")
             if k in t.data]
    if len(kinds) != 1:
        t.fail("", f"names {' and '.join(kinds) or 'no shape'}", "exactly one of box = [x, y, "
               "z], cylinder = [radius, height], urdf = 'prop.urdf', mesh = 'shape.obj', "
               "heights = [[...]] or heightmap = 'file'")
    pos = t.raw("position", [0.0, 0.0, 0.0])
    if not (isinstance(pos, list) and len(pos) in (2, 3)):
        t.fail("position", f"got {pos!r}", "[x, y] or [x, y, z]")
    pos = t.vector("position", len(pos), pos)
    common = {"position": (*pos, 0.0)[:3], "orientation": _orientation(t),
              "fields": _fields(t),
              "color": t.vector("color", 4, [0.55, 0.5, 0.4, 1.0], lo=0.0),
              "solid": t.boolean("solid", True)}
    scale = t.raw("scale", 1.0)
    scale = (float(scale),) * 3 if isinstance(scale, (int, float)) and \
        not isinstance(scale, bool) else t.vector("scale", 3, scale, lo=0.0, lo_open=True)
    if min(scale) <= 0:
        t.fail("scale", f"got {t.raw('scale')!r}", "a number > 0 or [x, y, z] > 0")
    kind = kinds[0]
    if kind == "box":
        return StaticObject(name, "box", size=t.vector("box", 3, lo=0.0, lo_open=True),
                            **common)
    if kind == "cylinder":
        r, h = t.vector("cylinder", 2, lo=0.0, lo_open=True)
        return StaticObject(name, "cylinder", size=(2 * r, 2 * r, h), **common)
    if kind == "urdf":
        if len(set(scale)) > 1:
            t.fail("scale", f"got {t.raw('scale')!r}", "one number for a URDF prop (PyBullet "
                   "scales a URDF uniformly)")
        ref, found = _urdf(t)
        return StaticObject(name, "urdf", source=str(found or ref), scale=scale, **common)
    if kind == "mesh":
        path = _file(t, "mesh", "an OBJ mesh file beside the world file")
        if not path.lower().endswith(".obj"):
            t.fail("mesh", f"got {t.raw('mesh')!r}", "a Wavefront .obj file")
        return StaticObject(name, "mesh", source=path, scale=scale,
                            concave=t.boolean("concave", False), **common)
    size = t.vector("size", 2, lo=0.0, lo_open=True)
    if kind == "heights":
        rows = t.raw("heights")
        if not (isinstance(rows, list) and len(rows) >= 2 and all(
                isinstance(r, list) and len(r) == len(rows[0]) >= 2 for r in rows)):
            t.fail("heights", "is not a grid", "rows of equal length, at least 2 x 2, of "
                   "heights in metres")
        heights = tuple(tuple(t._num("heights", v, None, None, False, "heights in metres")
                              for v in r) for r in rows)
    else:
        heights = _heightmap(t, _file(t, "heightmap", "a .png (grey: 0 to height m) or .npy "
                                                      "(metres) file beside the world file"))
    return StaticObject(name, "heightfield", heights=heights, size=size, **common)


def _heightmap(t: _Table, path: str) -> tuple[tuple[float, ...], ...]:
    """Heights from a ``.npy`` array (metres) or a grey image (0..1 times ``height``)."""
    import numpy as np

    if path.lower().endswith(".npy"):
        try:
            a = np.load(path, allow_pickle=False).astype(float)
        except (ValueError, OSError) as e:
            t.fail("heightmap", f"cannot read {path} ({e})", "a numeric .npy array")
    else:
        try:
            from PIL import Image
        except ImportError:
            t.fail("heightmap", f"{path}: reading an image needs Pillow", "pip install pillow, "
                   "or a .npy array of heights")
        try:
            with Image.open(path) as im:
                a = np.asarray(im.convert("F"), dtype=float) / 255.0
        except OSError as e:
            t.fail("heightmap", f"cannot read {path} ({e})", "a PNG image")
        a = a[::-1] * t.number("height", 1.0, lo=0.0, lo_open=True)  # image rows: north first
    if a.ndim != 2 or min(a.shape) < 2 or not np.isfinite(a).all():
        t.fail("heightmap", f"{path}: an array of shape {a.shape}", "a finite 2-D grid, at "
               "least 2 x 2")
    return tuple(tuple(float(v) for v in row) for row in a)


def _names(t: _Table, k: str) -> tuple[str, ...]:
    v = t.raw(k, [])
    if not (isinstance(v, list) and all(isinstance(x, str) and _DEF.match(x) for x in v)):
        t.fail(k, f"got {v!r}", "a list of DEF names")
    return tuple(v)


def _node(t: _Table) -> SceneNode:
    t.check_keys(("def", "type", "children", "devices", "fields"))
    devices = t.raw("devices", [])
    if not (isinstance(devices, list) and all(isinstance(d, str) and d for d in devices)):
        t.fail("devices", f"got {devices!r}", "a list of device names of the robot whose "
               "children hold this node")
    return SceneNode(t.string("def", pattern=_DEF, what="a DEF name (letters, digits, _)"),
                     t.string("type", "Group", pattern=_DEF, what="a Webots node type name"),
                     _names(t, "children"), _fields(t), tuple(devices))

"""A URDF read without PyBullet: its links and joints, and the extent of its collision shapes.

The world-file loader uses it to check that declared devices name real joints and links
(listing the URDF's names when one does not), and to size a robot for the layout checks:
the footprint radius and the lowest point of the collision shapes at zero joint angles,
found by chaining the joint origins from the base link. Boxes, cylinders and spheres are
measured (to 0.5 %); a mesh is not measured, so a robot made of
meshes states its ``footprint`` in the world file.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

MOVING = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class UrdfJoint:
    name: str
    type: str  # revolute, continuous, prismatic, fixed, ...
    parent: str
    child: str


@dataclass(frozen=True)
class UrdfInfo:
    path: Path
    base: str  # the root link
    links: tuple[str, ...]  # in file order; PyBullet's link index i is joints[i]'s child
    joints: tuple[UrdfJoint, ...]  # in file order: PyBullet's joint indices
    footprint: float | None  # m from the base origin, in the ground plane; None: meshes only
    bottom: float | None  # lowest collision point (m) in the base frame at zero joint angles

    def joint(self, name: str) -> UrdfJoint | None:
        return next((j for j in self.joints if j.name == name), None)

    def moving_joints(self) -> list[str]:
        return [j.name for j in self.joints if j.type in MOVING]


BUNDLED = Path(__file__).parent / "data"  # the bundled worlds' folder: "models/arm2.urdf"


def resolve_urdf(ref: str, base_dir: Path | None) -> Path | None:
    """The file ``ref`` names: absolute, relative to ``base_dir`` (the world file's folder),
    to the working directory, to the bundled worlds' folder (``models/...``), or inside
    pybullet_data; None if none exists (pybullet_data may not be installed)."""
    p = Path(ref)
    for candidate in ([p] if p.is_absolute() else [*(
            [base_dir / p] if base_dir is not None else []), Path.cwd() / p, BUNDLED / p]):
        if candidate.is_file():
            return candidate.resolve()
    try:
        import pybullet_data  # a data package: it does not load the simulator
    except ImportError:
        return None
    candidate = Path(pybullet_data.getDataPath()) / p
    return candidate if candidate.is_file() else None


def _floats(text: str | None, n: int, default: float = 0.0) -> np.ndarray:
    if not text:
        return np.full(n, default)
    v = [float(x) for x in text.split()]
    if len(v) != n:
        raise ValueError(f"expected {n} numbers, got {text!r}")
    return np.array(v)


def _transform(origin: ET.Element | None) -> np.ndarray:
    tf = np.eye(4)
    if origin is None:
        return tf
    x, y, z = _floats(origin.get("xyz"), 3)
    r, p, w = _floats(origin.get("rpy"), 3)
    cr, sr, cp, sp, cw, sw = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(w), math.sin(w))
    tf[:3, :3] = [[cw * cp, cw * sp * sr - sw * cr, cw * sp * cr + sw * sr],
                 [sw * cp, sw * sp * sr + cw * cr, sw * sp * cr - cw * sr],
                 [-sp, cp * sr, cp * cr]]
    tf[:3, 3] = (x, y, z)
    return tf


_RING = np.array([(math.cos(a), math.sin(a)) for a in np.linspace(0, 2 * math.pi, 32,
                                                                   endpoint=False)])


def _surface_points(geometry: ET.Element) -> np.ndarray | None:
    """Points on a shape's surface in its own frame that bound it within 0.5 %: a box's
    corners, rings round a cylinder's ends, rings round a sphere."""
    box, cyl, sph = geometry.find("box"), geometry.find("cylinder"), geometry.find("sphere")
    if box is not None:
        half = _floats(box.get("size"), 3) / 2
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        return signs * half
    if cyl is not None:
        r, h = float(cyl.get("radius")), float(cyl.get("length"))
        return np.concatenate([np.column_stack([r * _RING, np.full(32, z)])
                               for z in (-h / 2, h / 2)])
    if sph is not None:
        r = float(sph.get("radius"))
        return np.concatenate([r * np.column_stack([_RING, np.zeros(32)]),
                               r * np.column_stack([_RING[:, 0], np.zeros(32), _RING[:, 1]]),
                               r * np.column_stack([np.zeros(32), _RING])])
    return None  # a mesh: not measured


def read_urdf(path: Path) -> UrdfInfo:
    """Parse ``path``; a ValueError names the file and what is wrong."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as e:
        raise ValueError(f"{path}: not a readable URDF ({e})") from None
    if root.tag != "robot":
        raise ValueError(f"{path}: the root element is <{root.tag}>, expected <robot>")
    links = tuple(link.get("name") for link in root.findall("link"))
    joints, origins = [], {}
    try:
        for j in root.findall("joint"):
            joint = UrdfJoint(j.get("name"), j.get("type"), j.find("parent").get("link"),
                              j.find("child").get("link"))
            joints.append(joint)
            origins[joint.child] = (joint.parent, j.find("origin"))
        children = {j.child for j in joints}
        bases = [n for n in links if n not in children]
        if len(bases) != 1:
            raise ValueError(f"expected one root link, found {bases}")
    except (AttributeError, TypeError, ValueError) as e:
        raise ValueError(f"{path}: malformed URDF ({e})") from None
    try:
        footprint, bottom = _extent(root, bases[0], origins)
    except (AttributeError, TypeError, ValueError, KeyError):  # unexpanded xacro, odd shapes
        footprint = bottom = None
    return UrdfInfo(Path(path), bases[0], links, tuple(joints), footprint, bottom)


def _extent(root: ET.Element, base: str, origins: dict) -> tuple[float | None, float | None]:
    """(footprint radius, lowest point) of the collision shapes, or Nones with meshes."""
    frames = {base: np.eye(4)}

    def frame(link: str) -> np.ndarray:
        if link not in frames:
            parent, origin = origins[link]
            frames[link] = frame(parent) @ _transform(origin)
        return frames[link]

    corners, meshes = [], False
    for link in root.findall("link"):
        for col in link.findall("collision"):
            geometry = col.find("geometry")
            local = _surface_points(geometry) if geometry is not None else None
            if local is None:
                meshes = True
                continue
            tf = frame(link.get("name")) @ _transform(col.find("origin"))
            corners.append(local @ tf[:3, :3].T + tf[:3, 3])
    if meshes or not corners:  # part of the robot is unmeasured: do not guess
        return None, None
    pts = np.concatenate(corners)
    return float(np.hypot(pts[:, 0], pts[:, 1]).max()), float(pts[:, 2].min())

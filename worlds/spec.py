"""The world description: plain, immutable dataclasses that a world file loads into.

Units are SI (metres, seconds, radians) except where a field name says otherwise
(``*_ms``, ``*_deg``). Positions are in the world frame: x east, y north, z up, with
the arena centred on the origin, as in Webots' ENU convention.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from worlds.effects import Effects


class WorldError(ValueError):
    """A world file is invalid. The message names the file, the key and what was expected."""


@dataclass(frozen=True)
class Simulation:
    basic_time_step_ms: int = 32
    physics_step_ms: int = 4
    gravity: float = -9.81
    max_step_ms: int | None = None  # the longest step a robot may ask for; None: the basic
    # Webots' WorldInfo.randomSeed: the world's random streams start from it when no seed is
    # given; -1 leaves them unseeded; None (not in the file): the env's own default
    random_seed: int | None = None

    @property
    def substeps(self) -> int:
        """Physics substeps per control step."""
        return self.basic_time_step_ms // self.physics_step_ms

    @property
    def dt(self) -> float:
        """Control step in seconds."""
        return self.basic_time_step_ms / 1000.0


@dataclass(frozen=True)
class Arena:
    size: tuple[float, float] = (1.0, 1.0)
    walls: bool = True
    wall_height: float = 0.1
    wall_thickness: float = 0.01

    @property
    def half(self) -> tuple[float, float]:
        return self.size[0] / 2.0, self.size[1] / 2.0


Fields = tuple[tuple[str, object], ...]  # a node's user fields: (name, value) pairs


@dataclass(frozen=True)
class Obstacle:
    """A static box or cylinder. ``size`` is (x, y, z) for a box, (2r, 2r, h) for a cylinder.
    It stands on the floor (its centre at half its height) unless ``z`` places its centre;
    ``roll`` and ``pitch`` tilt it (the layout treats it by its footprint all the same)."""

    def_name: str
    shape: str  # "box" | "cylinder"
    size: tuple[float, float, float]
    position: tuple[float, float]
    yaw: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    z: float | None = None
    fields: Fields = ()

    @property
    def center_z(self) -> float:
        return self.size[2] / 2.0 if self.z is None else self.z

    @property
    def radius(self) -> float:
        """Cylinder radius, or the circumscribed radius of a box footprint."""
        if self.shape == "cylinder":
            return self.size[0] / 2.0
        return math.hypot(self.size[0], self.size[1]) / 2.0

    @property
    def height(self) -> float:
        return self.size[2]


@dataclass(frozen=True)
class Target:
    def_name: str = "TARGET"
    position: tuple[float, float] = (0.0, 0.0)
    radius: float = 0.025
    fields: Fields = ()


@dataclass(frozen=True)
class StaticObject:
    """A static body of any shape (``[[object]]``): a box or a cylinder (``size``: x, y, z
    or 2r, 2r, h; centred on ``position``), a fixed-base URDF prop, a mesh (OBJ; concave
    allowed, as a static body may be), or a heightfield terrain. Unlike obstacles, objects
    are outside the layout's randomisation and checks (a supervisor may keep them off the
    arena until it places them). Robots' sensors
    see it and robots collide with it, unless it is not ``solid`` (a marker, as Webots'
    Solid without a boundingObject); a terrain is floor, so touching it is no collision.

    ``heights`` (metres, rows along y, columns along x) spans ``size`` (m) and is placed
    with its zero level at ``position``'s z."""

    def_name: str
    kind: str  # "box" | "cylinder" | "urdf" | "mesh" | "heightfield"
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)  # quaternion xyzw
    source: str | None = None  # the URDF (a path or a pybullet_data name) or mesh file
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    concave: bool = False
    heights: tuple[tuple[float, ...], ...] | None = None
    size: tuple[float, ...] | None = None  # a heightfield's (x, y); a box's or cylinder's 3
    color: tuple[float, float, float, float] = (0.55, 0.5, 0.4, 1.0)
    fields: Fields = ()
    solid: bool = True  # False: seen by cameras only; bodies and rays pass through it

    @property
    def floor(self) -> bool:
        return self.kind == "heightfield" and self.solid


@dataclass(frozen=True)
class SceneNode:
    """A node without a body (``[[node]]``): a ``Group`` whose ``children`` field lists
    other DEF'd nodes (obstacles, objects, nodes) and then ``devices``, the device nodes of
    the robot that holds the group in its own ``children``; a ``Viewpoint`` with its
    fields; or any Webots node type a supervisor reads. It takes part in nothing physical."""

    def_name: str
    type_name: str = "Group"
    children: tuple[str, ...] = ()
    fields: Fields = ()
    devices: tuple[str, ...] = ()  # devices of the robot whose children hold this node


@dataclass(frozen=True)
class LidarSpec:
    name: str = "lidar"
    beams: int = 180
    fov: float = 2.0 * math.pi
    max_range: float = 1.0
    min_range: float = 0.01
    height: float = 0.05
    noise: float = 0.0  # Gaussian std in metres


@dataclass(frozen=True)
class DeviceSpec:
    """A device declared on a robot (``[[robot.device]]``). ``kind`` is the Webots node
    type (``RotationalMotor``, ``DistanceSensor``, ...). A joint device names its
    ``joint``; any other sits on ``link`` (``"base"``: the base link) at ``position``
    (m) and ``rpy`` (rad) in that link's frame, pointing along its +x. ``params`` holds
    the kind's own settings (lookup table, range, resolution, limits)."""

    name: str
    kind: str
    joint: str | None = None
    link: str = "base"
    position: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    params: dict = field(default_factory=dict)


@dataclass(frozen=True)
class RobotSpec:
    def_name: str
    model: str  # "epuck", "cartpole", "urdf", or a RobotModel class "module:Class"
    position: tuple[float, float]
    yaw: float = 0.0
    controller: str | None = None  # "module:Class", or a .py script (an absolute path)
    external: bool = False
    lidar: LidarSpec | None = None
    urdf: str | None = None  # an absolute path, or a pybullet_data name
    devices: tuple[DeviceSpec, ...] = ()  # declared in the world file
    fixed_base: bool = False
    footprint: float = 0.037  # m: the radius of the disc the layout keeps clear
    defs: tuple[tuple[str, str], ...] = ()  # (DEF name, link): sub-bodies getFromDef finds
    supervisor: bool = False  # its controller owns the physics (the robot-supervisor scheme)
    rename: tuple[tuple[str, str], ...] = ()  # (model's device name, the world's name)
    fields: Fields = ()
    children: tuple[str, ...] = ()  # DEF names of [[node]]s: its children field
    # a differential drive's left and right motor and position sensor (the world's names),
    # for the wheel and encoder effects; None: the model's own, if it has them
    wheels: tuple[str, str, str, str] | None = None

    @property
    def passive(self) -> bool:
        """No controller and not joining from elsewhere: a body that joins no lockstep."""
        return self.controller is None and not self.external


@dataclass(frozen=True)
class Range:
    lo: float
    hi: float

    def sample(self, rng) -> float:
        return float(rng.uniform(self.lo, self.hi)) if self.hi > self.lo else self.lo


@dataclass(frozen=True)
class PoseRandomization:
    x: Range
    y: Range
    yaw: Range | None = None  # radians; None keeps the declared yaw


@dataclass(frozen=True)
class ObstacleRandomization:
    """Either repositions the declared obstacles (``count is None``) or generates new ones."""

    region_x: Range
    region_y: Range
    clearance: float = 0.05
    yaw: Range = Range(-math.pi, math.pi)
    count: tuple[int, int] | None = None
    shapes: tuple[str, ...] = ("box", "cylinder")
    size: Range = Range(0.05, 0.15)
    height: float = 0.1


@dataclass(frozen=True)
class FamilySpec:
    """Generated layouts (``[randomize.family]``, or ``world="family:NAME"``): a new one of
    family ``name`` each episode, at ``difficulty`` in [0, 1] (:mod:`worlds.families`).
    ``weights``: for ``mixed``, how often each family is drawn relative to the others
    (``(family, weight)`` pairs; a family not named weighs 1; none: all equally often)."""

    name: str
    difficulty: float = 0.5
    weights: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class Randomization:
    robot: PoseRandomization | None = None
    target: PoseRandomization | None = None
    obstacles: ObstacleRandomization | None = None
    min_robot_target_distance: float = 0.2
    max_tries: int = 1000
    family: FamilySpec | None = None  # a generated layout per episode (worlds.families)

    @property
    def active(self) -> bool:
        return any(p is not None for p in (self.robot, self.target, self.obstacles,
                                           self.family))


@dataclass(frozen=True)
class World:
    name: str
    description: str
    path: Path | None
    simulation: Simulation = field(default_factory=Simulation)
    arena: Arena = field(default_factory=Arena)
    obstacles: tuple[Obstacle, ...] = ()
    objects: tuple[StaticObject, ...] = ()
    nodes: tuple[SceneNode, ...] = ()
    target: Target | None = None
    robots: tuple[RobotSpec, ...] = ()
    supervisor: str | None = None  # "module:Class" of a deepbots-style two-process env
    robot_supervisor: str | None = None  # "module:Class" of a single-process env
    task: str | None = None  # the world's task: a gymnasium id, or a Task 'module:Class'
    supervisor_controller: str | None = None  # what ``zenbots run`` starts: module or .py
    max_episode_steps: int | None = None  # the task env's step limit ([supervisor])
    randomization: Randomization = field(default_factory=Randomization)
    effects: Effects = field(default_factory=Effects)  # [effects], [randomize.dynamics]

    def robot(self, def_name: str | None = None) -> RobotSpec:
        """The robot with this DEF name, or the only one."""
        if def_name is None:
            return self.robots[0]
        for r in self.robots:
            if r.def_name == def_name:
                return r
        raise KeyError(f"world {self.name!r} has no robot {def_name!r}")

"""The PyBullet simulator: builds a world, steps it in control steps, gives privileged access.

    with Simulator(load_world("nav_all_random")) as sim:
        sim.reset(seed=3)
        robot = sim.robots["EPUCK"]
        robot.enabled.update({"ps0", "gps"})
        robot.set_motor("left wheel motor", velocity=3.0)
        sim.step()
        print(sim.getTime(), robot.readings, sim.getFromDef("TARGET").getPosition())
"""

from __future__ import annotations

import contextlib
import math
import os
import re
from dataclasses import replace

import numpy as np
import pybullet as pb

from worlds.layout import Layout, sample_layout
from worlds.models import model_class
from worlds.node import Node, SceneNode
from worlds.objects import build_object, floor_height
from worlds.robots import ALL_GROUPS, PENETRATION, STATIC_GROUP, SimRobot
from worlds.spec import Obstacle, World

SOLVER_ITERATIONS = 20  # pybullet's default 50 costs ~1.6x; 10 lets a pivot slip 4 mm


class Simulator:
    """A world in its own PyBullet client (DIRECT unless ``gui=True``)."""

    def __init__(self, world: World, *, gui: bool = False, seed: int | None = None):
        """``seed``: where the world's random streams start; None: the world file's
        ``[simulation] random_seed`` if it has one (-1 there: unseeded), else unseeded."""
        self.world = world
        if gui and not os.environ.get("DISPLAY"):
            raise RuntimeError("gui=True needs a display, and DISPLAY is not set; "
                               "run headless (the default) or set DISPLAY")
        self.client = pb.connect(pb.GUI if gui else pb.DIRECT)
        declared = world.simulation.random_seed  # the world file's, as Webots' randomSeed
        self._seed(declared if seed is None and declared is not None and declared >= 0
                   else seed)
        self.steps = 0
        self.robots: dict[str, SimRobot] = {}
        self.nodes: dict[str, Node] = {}
        self.layout: Layout = Layout.declared(world)
        # the world file's user fields by DEF name (Webots' PROTO fields), restored at reset
        self._declared_fields = {n.def_name: dict(n.fields) for n in (
            *world.robots, *world.obstacles, *world.objects, *world.nodes,
            *([world.target] if world.target else [])) if n.fields}
        self.fields = {k: dict(v) for k, v in self._declared_fields.items()}
        self._build(self.layout)
        self.reality = None  # the world's sim-to-real effects (worlds.reality), if any
        self.randomization: dict[str, dict[str, float]] = {}  # the episode's drawn values
        if world.effects.active:
            from worlds.reality import Reality

            self.reality = Reality(self, world.effects)

    # --- life cycle --------------------------------------------------------------
    def close(self) -> None:
        if self.client >= 0:
            pb.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self):
        with contextlib.suppress(Exception):
            self.close()

    # --- building ----------------------------------------------------------------
    def _build(self, layout: Layout) -> None:
        c, w = self.client, self.world
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(0, 0, w.simulation.gravity, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=w.simulation.dt,
                                     numSubSteps=w.simulation.substeps,
                                     numSolverIterations=SOLVER_ITERATIONS,
                                     deterministicOverlappingPairs=1, physicsClientId=c)
        self.nodes, self.robots = {}, {}
        hx, hy = w.arena.half
        # An infinite plane: wheel-plane contacts are far cheaper than wheel-box ones.
        col = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(hx, hy, 0.0005),
                                   rgbaColor=(0.85, 0.85, 0.85, 1), physicsClientId=c)
        self.ground = pb.createMultiBody(0, col, vis, (0, 0, 0), physicsClientId=c)
        pb.setCollisionFilterGroupMask(self.ground, -1, STATIC_GROUP, ALL_GROUPS,
                                       physicsClientId=c)
        pb.changeDynamics(self.ground, -1, lateralFriction=1.0, physicsClientId=c)
        self.wall_bodies: list[int] = []
        if w.arena.walls:
            t, h = w.arena.wall_thickness, w.arena.wall_height
            for x, y, sx, sy in ((hx + t / 2, 0, t / 2, hy + t), (-hx - t / 2, 0, t / 2, hy + t),
                                 (0, hy + t / 2, hx + t, t / 2), (0, -hy - t / 2, hx + t, t / 2)):
                self.wall_bodies.append(
                    self._static_box((sx, sy, h / 2), (x, y, h / 2), 0.0, (0.6, 0.4, 0.3, 1)))
        self.obstacle_bodies: dict[str, int] = {}
        for ob in layout.obstacles:
            self._add_obstacle(ob)
        self.object_bodies: dict[str, int] = {}
        self.floor_bodies: list[int] = []  # terrain: touching it is no collision
        self.solid_objects: list[int] = []  # props and meshes that bodies collide with
        self._object_poses: dict[int, tuple] = {}  # as built: a reset puts each back
        for ob in w.objects:
            body = self.object_bodies[ob.def_name] = build_object(c, ob)
            self._object_poses[body] = pb.getBasePositionAndOrientation(body,
                                                                        physicsClientId=c)
            if ob.floor:
                self.floor_bodies.append(body)
            elif ob.solid:
                self.solid_objects.append(body)
            self.nodes[ob.def_name] = Node(self, ob.def_name, body, "Solid")
        for n in w.nodes:
            owner = next((r.def_name for r in w.robots if n.def_name in r.children), None)
            self.nodes[n.def_name] = SceneNode(self, n.def_name, n.type_name, n.children,
                                               (owner, n.devices))
        if w.target is not None:
            vis = pb.createVisualShape(pb.GEOM_CYLINDER, radius=w.target.radius, length=0.002,
                                       rgbaColor=(1, 0.1, 0.1, 1), physicsClientId=c)
            body = pb.createMultiBody(0, -1, vis, [*layout.target, 0.001], physicsClientId=c)
            self.nodes[w.target.def_name] = Node(self, w.target.def_name, body, "Solid")
        for i, spec in enumerate(w.robots):
            robot = SimRobot(c, spec, i, model_class(spec.model)(spec), self.ground,
                             w.simulation.dt, w.simulation.gravity)
            self.robots[spec.def_name] = robot
            self.nodes[spec.def_name] = Node(self, spec.def_name, robot.body, "Robot",
                                             robot=robot)
            for def_name, link in spec.defs:
                self.nodes[def_name] = Node(self, def_name, robot.body, "Solid", robot=robot,
                                            link=robot.links[link])
        self._place(layout)

    def _static_box(self, half, pos, yaw, rgba) -> int:
        c = self.client
        col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=c)
        vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=rgba,
                                   physicsClientId=c)
        body = pb.createMultiBody(0, col, vis, pos, pb.getQuaternionFromEuler([0, 0, yaw]),
                                  physicsClientId=c)
        pb.setCollisionFilterGroupMask(body, -1, STATIC_GROUP, ALL_GROUPS, physicsClientId=c)
        return body

    def _add_obstacle(self, ob: Obstacle) -> None:
        c, h = self.client, ob.height
        if ob.shape == "box":
            body = self._static_box((ob.size[0] / 2, ob.size[1] / 2, h / 2),
                                    (*ob.position, ob.center_z), ob.yaw, (0.3, 0.3, 0.8, 1))
        else:
            r = ob.size[0] / 2
            col = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=r, height=h,
                                          physicsClientId=c)
            vis = pb.createVisualShape(pb.GEOM_CYLINDER, radius=r, length=h,
                                       rgbaColor=(0.3, 0.3, 0.8, 1), physicsClientId=c)
            body = pb.createMultiBody(0, col, vis, (*ob.position, ob.center_z),
                                      physicsClientId=c)
            pb.setCollisionFilterGroupMask(body, -1, STATIC_GROUP, ALL_GROUPS,
                                           physicsClientId=c)
        if ob.roll or ob.pitch:
            pb.resetBasePositionAndOrientation(body, (*ob.position, ob.center_z),
                                               _orientation(ob), physicsClientId=c)
        self.obstacle_bodies[ob.def_name] = body
        self.nodes[ob.def_name] = Node(self, ob.def_name, body, "Solid")

    # --- the scene tree, as far as the world model goes ---------------------------------
    def add_obstacle(self, ob: Obstacle) -> Node:
        """Add a static obstacle now (Webots ``importMFNode``); the next reset restores the
        world file's obstacles."""
        if ob.def_name in self.nodes:
            raise ValueError(f"add_obstacle: DEF name {ob.def_name!r} is already used")
        self._add_obstacle(ob)
        self.layout = replace(self.layout, obstacles=(*self.layout.obstacles, ob))
        self._rebuild = True
        return self.nodes[ob.def_name]

    def remove_node(self, def_name: str) -> None:
        """Remove an obstacle now (Webots ``Node.remove``); the next reset restores it."""
        if def_name not in self.obstacle_bodies:
            kind = "robot" if def_name in self.robots else "target or sub-body"
            raise NotImplementedError(
                f"{def_name}.remove(): only obstacles can be removed, and {def_name} is a "
                f"{kind}; leave it out of the world file instead")
        pb.removeBody(self.obstacle_bodies.pop(def_name), physicsClientId=self.client)
        del self.nodes[def_name]
        self.layout = replace(self.layout, obstacles=tuple(
            o for o in self.layout.obstacles if o.def_name != def_name))
        self._rebuild = True

    def getRoot(self) -> SceneRoot:
        """Webots' root node: ``getRoot().getField("children").importMFNodeFromString``."""
        return SceneRoot(self)

    def _place(self, layout: Layout) -> None:
        c = self.client
        # Park the robots far away and run collision detection once: this drops every
        # cached contact (and its warm-start impulse), so no episode inherits the last.
        for i, robot in enumerate(self.robots.values()):
            pb.resetBasePositionAndOrientation(robot.body, [1e3 + 10 * i, 1e3, 1e3], [0, 0, 0, 1],
                                               physicsClientId=c)
        pb.performCollisionDetection(physicsClientId=c)
        for ob in layout.obstacles:
            pb.resetBasePositionAndOrientation(
                self.obstacle_bodies[ob.def_name], (*ob.position, ob.center_z),
                _orientation(ob), physicsClientId=c)
        for body, pose in self._object_poses.items():  # a supervisor may have moved one
            pb.resetBasePositionAndOrientation(body, *pose, physicsClientId=c)
        if layout.target is not None:
            node = self.nodes[self.world.target.def_name]
            pb.resetBasePositionAndOrientation(node.body, (*layout.target, 0.001),
                                               (0, 0, 0, 1), physicsClientId=c)
        for robot, (x, y, yaw) in zip(self.robots.values(), layout.robots, strict=True):
            robot.reset_pose(x, y, yaw, floor_height(c, self.floor_bodies, x, y))
            robot.readings.clear()
            robot.apply_motors()
        self.layout = layout

    def _seed(self, seed: int | None) -> None:
        """Separate streams for layouts, sensor noise and the sim-to-real effects, all
        from one seed."""
        self.layout_rng = np.random.default_rng(None if seed is None else [seed, 0])
        self.rng = np.random.default_rng(None if seed is None else [seed, 1])
        self.effects_rng = np.random.default_rng(None if seed is None else [seed, 2])

    # --- stepping ----------------------------------------------------------------
    def reset(self, seed: int | None = None, sense: bool = True) -> Layout:
        """Reset time, bodies and motors, applying the world's randomisation.

        With ``seed`` the layout and the sensor noise restart from that seed, so the
        same seed and actions give a bit-identical run. Without it they continue
        their streams. ``sense=False`` leaves the sensor cache empty for the caller to
        fill once its devices are enabled (so the noise drawn never depends on history).
        """
        if seed is not None:
            self._seed(seed)
        layout = sample_layout(self.world, self.layout_rng)
        if getattr(self, "_rebuild", False) or \
                [(o.def_name, o.shape, o.size) for o in layout.obstacles] != \
                [(o.def_name, o.shape, o.size) for o in self.layout.obstacles]:
            self._rebuild = False
            for name, body in self.obstacle_bodies.items():
                pb.removeBody(body, physicsClientId=self.client)
                del self.nodes[name]
            self.obstacle_bodies = {}
            for ob in layout.obstacles:
                self._add_obstacle(ob)
        self._place(layout)
        self.fields = {k: dict(v) for k, v in self._declared_fields.items()}
        self.steps = 0
        if self.reality is not None:
            self.randomization = self.reality.begin_episode(self.effects_rng)
        if sense:
            self._sense()
        return layout

    def step(self) -> None:
        """Advance one basic time step (all physics substeps) and refresh the sensor cache."""
        if self.reality is not None:
            self.reality.before_step(self.steps, self.effects_rng)
        else:
            for robot in self.robots.values():
                robot.apply_motors()
        pb.stepSimulation(physicsClientId=self.client)
        self.steps += 1
        self._sense()

    def sense(self) -> None:
        """Refresh the sensor cache without advancing (after enabling devices)."""
        self._sense()

    def _sense(self) -> None:
        for robot in self.robots.values():
            robot.update(self.rng, self.in_collision(robot))
        if self.reality is not None:
            self.reality.after_sense(self.steps)

    def in_collision(self, robot: SimRobot) -> bool:
        """True when the robot's body or wheels penetrate anything but the ground."""
        for pt in pb.getContactPoints(bodyA=robot.body, physicsClientId=self.client):
            if pt[2] != self.ground and pt[8] < PENETRATION and pt[2] not in self.floor_bodies:
                return True
        return False

    def clearance(self, robot: SimRobot, within: float) -> float:
        """The gap (m) between the robot and the nearest wall or obstacle, by privileged
        access (PyBullet's closest points); ``within`` when nothing is nearer than that,
        negative when penetrating."""
        gap = within
        for body in (*self.wall_bodies, *self.obstacle_bodies.values(), *self.solid_objects):
            for pt in pb.getClosestPoints(robot.body, body, within, physicsClientId=self.client):
                gap = min(gap, pt[8])
        return gap

    @property
    def time(self) -> float:
        """Simulated seconds since the last reset."""
        return self.steps * self.world.simulation.dt

    def getTime(self) -> float:
        """Webots name for :attr:`time`."""
        return self.time

    def getBasicTimeStep(self) -> int:
        return self.world.simulation.basic_time_step_ms

    def simulationReset(self, seed: int | None = None) -> Layout:
        """Webots name for :meth:`reset`."""
        return self.reset(seed)

    def render(self, width: int = 320, height: int = 320) -> np.ndarray:
        """A top-view RGB frame of the arena (uint8, height x width x 3)."""
        from worlds.render import top_view

        return top_view(self.client, self.world.arena.size, width, height)

    def getFromDef(self, name: str) -> Node | None:
        """The node with this DEF name (robot, target, obstacle, object, [[node]] or a
        named sub-body), or None as in Webots."""
        return self.nodes.get(name)


def _orientation(ob: Obstacle) -> tuple[float, float, float, float]:
    return pb.getQuaternionFromEuler([ob.roll, ob.pitch, ob.yaw])


_SOLID = re.compile(r"^\s*DEF\s+(?P<def>[A-Za-z_]\w*)\s+Solid\s*\{(?P<body>.*)\}\s*$", re.S)
_NUM = r"(-?[\d.]+(?:[eE][-+]?\d+)?)"


class SceneRoot:
    """The root node's ``children`` field, to the extent the world model allows: static
    box and cylinder obstacles can be imported (and removed with ``Node.remove``)."""

    def __init__(self, sim: Simulator):
        self.sim = sim

    def getField(self, name: str) -> SceneRoot:
        if name != "children":
            raise NotImplementedError(f"getRoot().getField({name!r}): only 'children' is "
                                      "supported (to import obstacles)")
        return self

    def importMFNodeFromString(self, position: int, text: str) -> None:
        """``DEF NAME Solid { translation x y z [rotation 0 0 1 a] children [ Shape {
        geometry Box { size a b c } } ] }`` or the same with ``Cylinder { height h radius
        r }``: a static obstacle standing on the floor."""
        self.sim.add_obstacle(parse_solid(text))

    def importMFNode(self, position: int, filename: str) -> None:
        raise NotImplementedError("importMFNode(file): .wbo files are not read; use "
                                  "getRoot().getField('children').importMFNodeFromString(-1, "
                                  "'DEF NAME Solid { ... }') with a Box or Cylinder")


def parse_solid(text: str) -> Obstacle:
    """The obstacle a minimal Webots Solid string describes (see
    :meth:`SceneRoot.importMFNodeFromString`); anything else is a clear error."""
    supported = ("'DEF NAME Solid { translation x y z children [ Shape { geometry Box { size "
                 "a b c } } ] }' (or Cylinder { height h radius r })")
    m = _SOLID.match(text)
    if m is None:
        raise NotImplementedError(f"importMFNodeFromString: {text[:60]!r} is not a DEF'd "
                                  f"Solid; supported: {supported}")
    body = m["body"]
    t = re.search(rf"translation\s+{_NUM}\s+{_NUM}\s+{_NUM}", body)
    x, y = (float(t[1]), float(t[2])) if t else (0.0, 0.0)
    r = re.search(rf"rotation\s+{_NUM}\s+{_NUM}\s+{_NUM}\s+{_NUM}", body)
    yaw = float(r[4]) * math.copysign(1.0, float(r[3])) if r and abs(float(r[3])) > 0.99 else 0.0
    box = re.search(rf"Box\s*\{{\s*size\s+{_NUM}\s+{_NUM}\s+{_NUM}", body)
    cyl = re.search(r"Cylinder\s*\{([^}]*)\}", body)
    if box:
        return Obstacle(m["def"], "box", (float(box[1]), float(box[2]), float(box[3])), (x, y),
                        yaw)
    if cyl:
        h = re.search(rf"height\s+{_NUM}", cyl[1])
        rad = re.search(rf"radius\s+{_NUM}", cyl[1])
        if h and rad:
            d = 2 * float(rad[1])
            return Obstacle(m["def"], "cylinder", (d, d, float(h[1])), (x, y))
    raise NotImplementedError(f"importMFNodeFromString: no Box or Cylinder geometry in "
                              f"{text[:60]!r}; supported: {supported}")

"""Robots in a PyBullet client: a body built from its model, its motors, and the sensor
cache filled each step.

Every robot, the e-puck and the cart-pole included, is a :class:`SimRobot` built from a
:class:`~worlds.models.RobotModel`: the model's URDF is loaded, and each of its
:class:`~worlds.spec.DeviceSpec` becomes a motor or a reader of the cache. Joint devices
act on a named joint; every other device sits on a link at a pose in that link's frame.
Joints without a motor are free, as in Webots (PyBullet's default joint motors are off).
"""

from __future__ import annotations

import base64
import contextlib
import ctypes
import math
import os
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace

import numpy as np
import pybullet as pb
import pybullet_data

from worlds import devices as dv
from worlds.distance import RayGroup
from worlds.models import RobotModel
from worlds.spec import DeviceSpec, RobotSpec

STATIC_GROUP = 1  # arena, walls, obstacles; rays carry group 1, so every mask includes it
ALL_GROUPS = 0xFFFF
PENETRATION = 0.0  # a contact counts as touching only below this distance (m)


def robot_group(index: int) -> int:
    """Collision group bit of the index-th robot (rays of a robot skip its own body)."""
    return 1 << (index + 1)



@contextlib.contextmanager
def native_stdout_to_stderr() -> Iterator[None]:
    """Within the block, what PyBullet's C code prints (a URDF importer's ``b3Warning``
    lines) goes to stderr, so that a command's stdout (``zenbots eval --json``) stays
    its own. The process's fd 1 is pointed at fd 2 and the C buffer flushed before and
    after."""
    try:
        libc = ctypes.CDLL(None)
        sys.stdout.flush()
        libc.fflush(None)
        saved = os.dup(1)
    except (OSError, AttributeError, ValueError):  # no fd 1, or no C library to flush
        yield
        return
    try:
        os.dup2(2, 1)
        yield
    finally:
        libc.fflush(None)
        os.dup2(saved, 1)
        os.close(saved)

@dataclass
class MotorState:
    joint: int
    max_velocity: float
    max_force: float
    position: float = math.inf  # inf means velocity control, as Webots
    velocity: float = 0.0
    torque: float | None = None  # torque (force) control while set, as Webots' setTorque


@dataclass(frozen=True)
class _Mount:
    """A device frame on a link: its pose relative to the link's centre-of-mass frame,
    which is the frame PyBullet reports and casts rays in."""

    link: int
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]
    rotation: np.ndarray  # 3x3 of ``orientation``


class SimRobot:
    """A robot body plus its devices, as its model describes them."""

    def __init__(self, client: int, spec: RobotSpec, index: int, model: RobotModel,
                 ground: int, dt: float, gravity: float):
        self.client, self.spec, self.index, self.model = client, spec, index, model
        self.model_name = spec.model
        self.ground, self.dt, self.gravity = ground, dt, gravity
        self.group = robot_group(index)
        self.ray_mask = ALL_GROUPS & ~self.group
        self.devices: dict[str, dv.DeviceInfo] = {}
        self.motors: dict[str, MotorState] = {}
        self.readings: dict[str, float | tuple[float, ...] | str] = {}
        self.enabled: set[str] = set()
        self.collided = False
        self.light: tuple[float, list[float]] | None = None  # cameras' (brightness, direction)
        self._readers: list[tuple[list[str], Callable[[np.random.Generator], dict]]] = []
        self._ray_groups: list[RayGroup] = []
        self._distance_specs: dict[str, tuple[DeviceSpec, _Mount]] = {}
        self._previous_velocity: dict[str, np.ndarray] = {}
        self._touching = False
        self._load()
        self.model.configure(self)
        names = dict(spec.rename)
        for d in model.devices():
            self._add_device(replace(d, name=names.get(d.name, d.name)))

    # --- the body --------------------------------------------------------------
    def _load(self) -> None:
        c, model = self.client, self.model
        path = model.urdf_path()
        if not path.startswith("/"):
            path = f"{pybullet_data.getDataPath()}/{path}"
        flags = pb.URDF_USE_IMPLICIT_CYLINDER | pb.URDF_USE_INERTIA_FROM_FILE
        fixed = bool(self.spec.fixed_base or model.fixed_base)
        try:
            with native_stdout_to_stderr():
                self.body = pb.loadURDF(path, [0, 0, 0], useFixedBase=fixed, flags=flags,
                                        physicsClientId=c)
        except pb.error as e:
            raise ValueError(f"robot {self.spec.def_name!r}: PyBullet cannot load {path} "
                             f"({e})") from None
        n = pb.getNumJoints(self.body, physicsClientId=c)
        info = [pb.getJointInfo(self.body, j, physicsClientId=c) for j in range(n)]
        self.joints = {i[1].decode(): i[0] for i in info}
        self.joint_types = {i[0]: i[2] for i in info}
        self.joint_limits = {i[0]: (i[10], i[11]) for i in info}  # max force, max velocity
        base = pb.getBodyInfo(self.body, physicsClientId=c)[0].decode()
        self.links = {"base": -1, base: -1, **{i[12].decode(): i[0] for i in info}}
        for link in range(-1, n):
            pb.setCollisionFilterGroupMask(self.body, link, self.group, ALL_GROUPS,
                                           physicsClientId=c)
        pb.changeDynamics(self.body, -1, activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
                          physicsClientId=c)
        for j, kind in self.joint_types.items():  # free joints, as Webots: no default motor
            if kind in (pb.JOINT_REVOLUTE, pb.JOINT_PRISMATIC):
                pb.setJointMotorControl2(self.body, j, pb.VELOCITY_CONTROL, force=0.0,
                                         physicsClientId=c)
        # the base's centre of mass in its URDF frame: reset poses are of the URDF frame
        dyn = pb.getDynamicsInfo(self.body, -1, physicsClientId=c)
        self.inertial = (tuple(dyn[3]), tuple(dyn[4]))
        self.inertial_inverse = pb.invertTransform(*self.inertial)
        if model.spawn_height is not None:
            self.spawn_height = float(model.spawn_height)
        else:  # stand on the floor: the lowest point of the body at the origin
            self._set_origin(0.0, 0.0, 0.0, 0.0)
            low = min(pb.getAABB(self.body, link, physicsClientId=c)[0][2]
                      for link in range(-1, n))
            self.spawn_height = max(0.0, -low)
        self._mounts: dict[str, _Mount] = {}

    def _set_origin(self, x: float, y: float, z: float, yaw: float) -> None:
        self.set_origin((x, y, z), pb.getQuaternionFromEuler([0, 0, yaw]))

    def origin(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        """Position and orientation of the base's URDF frame (the robot's origin)."""
        pos, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return self._compose(pos, orn, -1.0)

    def set_origin(self, pos, orn) -> None:
        """Place the robot's origin (its base URDF frame) at ``pos`` with ``orn``."""
        pb.resetBasePositionAndOrientation(self.body, *self._compose(pos, orn, 1.0),
                                           physicsClientId=self.client)

    def _compose(self, pos, orn, sign: float):
        """URDF frame -> centre of mass (``sign`` 1) or back (-1). With the usual inertial
        frame (a pure offset) this is exact arithmetic, so a robot placed at (x, y) reads
        (x, y) back to the last bit."""
        (ox, oy, oz), q = self.inertial
        if q != (0.0, 0.0, 0.0, 1.0):
            return pb.multiplyTransforms(pos, orn, *(self.inertial if sign > 0
                                                     else self.inertial_inverse))
        x, y, z, w = orn  # rotate the offset by orn: v + 2w (u x v) + 2 u x (u x v)
        cx, cy, cz = y * oz - z * oy, z * ox - x * oz, x * oy - y * ox
        rx = ox + 2 * (w * cx + y * cz - z * cy)
        ry = oy + 2 * (w * cy + z * cx - x * cz)
        rz = oz + 2 * (w * cz + x * cy - y * cx)
        return (pos[0] + sign * rx, pos[1] + sign * ry, pos[2] + sign * rz), tuple(orn)

    def base_pose(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        return pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)

    def pose2d(self) -> tuple[float, float, float]:
        (x, y, _), q = self.origin()
        return x, y, pb.getEulerFromQuaternion(q)[2]

    def reset_pose(self, x: float, y: float, yaw: float, floor: float = 0.0) -> None:
        """Put the robot's origin at (x, y) on the floor (at height ``floor``: a terrain's)
        facing ``yaw``, at rest, every joint at 0 and every motor stopped (a fixed-base
        robot stays where it was built)."""
        c = self.client
        self._set_origin(x, y, self.spawn_height + floor, yaw)
        pb.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        for j in self.joint_types:
            pb.resetJointState(self.body, j, 0.0, 0.0, physicsClientId=c)
        self.stop_motors()
        self.collided = False
        self._previous_velocity: dict[str, np.ndarray] = {}

    def link_position(self, name: str) -> tuple[float, float, float]:
        """World position of a link's URDF frame (privileged access: a fingertip, a tool)."""
        if name not in self.links:
            raise KeyError(f"robot {self.spec.def_name!r}: no link {name!r}; its links: "
                           f"{', '.join(self.links)}")
        link = self.links[name]
        if link < 0:
            return tuple(self.origin()[0])
        return tuple(pb.getLinkState(self.body, link, physicsClientId=self.client)[4])

    def set_joint(self, name: str, position: float, velocity: float = 0.0) -> None:
        """Place a joint (privileged access, as Webots' ``Joint.setPosition`` on a field)."""
        pb.resetJointState(self.body, self._joint(name, "set_joint"), position, velocity,
                           physicsClientId=self.client)

    def joint_state(self, name: str) -> tuple[float, float]:
        """(position, velocity) of a joint."""
        s = pb.getJointState(self.body, self._joint(name, "joint_state"),
                             physicsClientId=self.client)
        return s[0], s[1]

    def _joint(self, name: str, where: str) -> int:
        if name not in self.joints:
            raise KeyError(f"robot {self.spec.def_name!r}: {where}: no joint {name!r}; its "
                           f"joints: {', '.join(self.joints)}")
        return self.joints[name]

    # --- actuators -------------------------------------------------------------
    def set_motor(self, name: str, position: float | None = None,
                  velocity: float | None = None, torque: float | None = None) -> None:
        """Set a motor's target position (inf: velocity control) and/or velocity, or a
        torque (force), which switches it to torque control until the next position or
        velocity."""
        m = self.motors[name]
        if position is not None:
            m.position, m.torque = float(position), None
        if velocity is not None:
            m.velocity, m.torque = dv.clamp(float(velocity), m.max_velocity), None
        if torque is not None:
            m.torque = dv.clamp(float(torque), m.max_force)

    def apply_motors(self, states: dict[str, MotorState] | None = None) -> None:
        """Send the motors' commands to PyBullet (``states``: the ones in force instead,
        after the world's latency and actuator effects)."""
        for m in (self.motors if states is None else states).values():
            if m.torque is not None:
                pb.setJointMotorControl2(self.body, m.joint, pb.VELOCITY_CONTROL, force=0.0,
                                         physicsClientId=self.client)
                pb.setJointMotorControl2(self.body, m.joint, pb.TORQUE_CONTROL, force=m.torque,
                                         physicsClientId=self.client)
            elif math.isinf(m.position):
                pb.setJointMotorControl2(self.body, m.joint, pb.VELOCITY_CONTROL,
                                         targetVelocity=m.velocity, force=m.max_force,
                                         physicsClientId=self.client)
            else:
                pb.setJointMotorControl2(self.body, m.joint, pb.POSITION_CONTROL,
                                         targetPosition=m.position,
                                         maxVelocity=abs(m.velocity) or m.max_velocity,
                                         force=m.max_force, physicsClientId=self.client)
        self.model.before_step(self)

    def stop_motors(self) -> None:
        for m in self.motors.values():
            m.position, m.velocity, m.torque = math.inf, 0.0, None

    # --- devices ---------------------------------------------------------------
    def _add_device(self, d: DeviceSpec) -> None:
        where = f"robot {self.spec.def_name!r} device {d.name!r}"
        if d.name in self.devices:
            raise ValueError(f"{where}: the name is used twice")
        if d.kind in dv.JOINT_KINDS:
            j = self.joints.get(d.joint)
            if j is None:
                raise ValueError(f"{where}: no joint {d.joint!r}; its joints: "
                                 f"{', '.join(self.joints) or 'none'}")
            if d.kind == dv.POSITION_SENSOR:
                self._joint_reader(d.name, j)
                self.devices[d.name] = dv.DeviceInfo(d.name, d.kind)
                return
            force, velocity = self.joint_limits[j]
            # the world file's, else the URDF's <limit>, else Webots' motor defaults
            mv = float(d.params.get("max_velocity") or velocity or dv.DEFAULT_MAX_VELOCITY)
            mf = float(d.params.get("max_force") or force or dv.DEFAULT_MAX_FORCE)
            self.motors[d.name] = MotorState(j, mv, mf)
            self.devices[d.name] = dv.DeviceInfo(d.name, d.kind, {
                "max_velocity": mv, "max_force": mf,
                "linear": self.joint_types[j] == pb.JOINT_PRISMATIC})
            return
        if d.link not in self.links:
            raise ValueError(f"{where}: no link {d.link!r}; its links: {', '.join(self.links)}")
        mount = self._mount(d)
        add = {dv.DISTANCE_SENSOR: self._distance_sensor, dv.LIDAR: self._lidar,
               dv.GPS: self._gps, dv.COMPASS: self._compass,
               dv.INERTIAL_UNIT: self._inertial_unit, dv.GYRO: self._gyro,
               dv.ACCELEROMETER: self._accelerometer, dv.TOUCH_SENSOR: self._touch,
               dv.CAMERA: self._camera}.get(d.kind)
        if add is None:
            raise ValueError(f"{where}: unknown kind {d.kind!r}")
        self.devices[d.name] = dv.DeviceInfo(d.name, d.kind, add(d, mount))

    def _mount(self, d: DeviceSpec) -> _Mount:
        link = self.links[d.link]
        dyn = pb.getDynamicsInfo(self.body, link, physicsClientId=self.client)
        inv = pb.invertTransform(dyn[3], dyn[4])  # link frame -> centre-of-mass frame
        pos, orn = pb.multiplyTransforms(*inv, d.position, pb.getQuaternionFromEuler(d.rpy))
        rot = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return _Mount(link, tuple(pos), tuple(orn), rot)

    def _frame(self, m: _Mount) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix of a device frame."""
        if m.link < 0:
            pos, orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        else:
            pos, orn = pb.getLinkState(self.body, m.link, physicsClientId=self.client)[:2]
        p, q = pb.multiplyTransforms(pos, orn, m.position, m.orientation)
        return np.array(p), np.array(pb.getMatrixFromQuaternion(q)).reshape(3, 3)

    def _velocity(self, m: _Mount) -> tuple[np.ndarray, np.ndarray]:
        """World linear and angular velocity of a device's link (at its centre of mass)."""
        if m.link < 0:
            v, w = pb.getBaseVelocity(self.body, physicsClientId=self.client)
        else:
            s = pb.getLinkState(self.body, m.link, computeLinkVelocity=1,
                                physicsClientId=self.client)
            v, w = s[6], s[7]
        return np.array(v), np.array(w)

    def _reader(self, names: list[str], fn) -> None:
        self._readers.append((names, fn))  # names may grow: a ray group's list

    def _joint_reader(self, name: str, joint: int) -> None:
        def read(rng):
            return {name: pb.getJointState(self.body, joint, physicsClientId=self.client)[0]}
        self._reader([name], read)

    def _distance_sensor(self, d: DeviceSpec, m: _Mount) -> dict:
        """Rays along the device's +x, combined by its type; the distance through the lookup
        table (:mod:`worlds.distance`). Sensors of one link and configuration share one
        ray batch and one vectorised lookup."""
        rows = d.params.get("lookup")
        if rows is None:
            r = float(d.params.get("max_range", 1.0))
            rows = [[0.0, 0.0, 0.0], [r, r, 0.0]]  # reads the distance in metres
        probe = RayGroup(m.link, rows, d.params.get("type", "generic"),
                         int(d.params.get("rays", 1)), float(d.params.get("aperture", 0.0)),
                         float(d.params.get("resolution", -1.0)))
        group = next((g for g in self._ray_groups if g.key == probe.key), None)
        if group is None:
            group = probe
            self._ray_groups.append(group)

            def read(rng, g=group):
                return dict(zip(g.names, g.values(self._ray_distances(g), rng), strict=True))
            group.reader = (group.names, read)
            self._readers.append(group.reader)
        group.add(d.name, np.array(m.position), m.rotation)
        self._distance_specs[d.name] = (d, m)
        table = group.table
        return {"max_range": table.max_range, "max_value": float(table.value.max()),
                "min_value": float(table.value.min())}

    def configure_distance_sensor(self, name: str, **params) -> None:
        """Change a distance sensor now (a supervisor writing its node's fields: its lookup
        table, type, rays, aperture or resolution): it is rebuilt with ``params``."""
        d, m = self._distance_specs[name]
        group = next(g for g in self._ray_groups if name in g.names)
        group.remove(name)
        if not group.names:
            self._ray_groups.remove(group)
            self._readers.remove(group.reader)
        d = replace(d, params={**d.params, **params})
        self.devices[name] = dv.DeviceInfo(name, d.kind, self._distance_sensor(d, m))

    def distance_sensor_params(self, name: str) -> dict:
        """A distance sensor's configuration as its node's fields show it."""
        return dict(self._distance_specs[name][0].params)

    def _ray_distances(self, g: RayGroup) -> np.ndarray:
        hits = pb.rayTestBatch(g.ray_from, g.ray_to, parentObjectUniqueId=self.body,
                               parentLinkIndex=g.link, collisionFilterMask=self.ray_mask,
                               physicsClientId=self.client)
        rotation = None
        if g.kind == "sonar":  # the hits' normals are in the world frame
            if g.link < 0:
                orn = pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)[1]
            else:
                orn = pb.getLinkState(self.body, g.link, physicsClientId=self.client)[1]
            rotation = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return g.distances(hits, rotation)

    def ray_distances(self) -> dict[str, float]:
        """Each distance sensor's distance now (m, capped at its range; no noise)."""
        out: dict[str, float] = {}
        for g in self._ray_groups:
            out.update(zip(g.names, self._ray_distances(g).tolist(), strict=True))
        return out

    def _lidar(self, d: DeviceSpec, m: _Mount) -> dict:
        p = {"beams": 180, "fov": 2 * math.pi, "max_range": 1.0, "min_range": 0.01,
             "noise": 0.0, **d.params}
        dirs = dv.lidar_directions(int(p["beams"]), float(p["fov"])) @ m.rotation.T
        start = np.array(m.position)
        ray_from = [tuple((start + d_ * p["min_range"]).tolist()) for d_ in dirs]
        ray_to = [tuple((start + d_ * p["max_range"]).tolist()) for d_ in dirs]
        lo, hi, noise = float(p["min_range"]), float(p["max_range"]), float(p["noise"])

        def read(rng):
            hits = pb.rayTestBatch(ray_from, ray_to, parentObjectUniqueId=self.body,
                                   parentLinkIndex=m.link, collisionFilterMask=self.ray_mask,
                                   physicsClientId=self.client)
            hit = np.array([h[0] >= 0 for h in hits])
            r = np.array([lo + h[2] * (hi - lo) for h in hits])
            if noise > 0:  # noise on hits only: a beam that hits nothing reads max_range
                r = r + noise * rng.standard_normal(len(r))
            return {d.name: tuple(np.where(hit, np.clip(r, lo, hi), hi).tolist())}
        self._reader([d.name], read)
        return {k: p[k] for k in ("beams", "fov", "max_range", "min_range")}

    def _gps(self, d: DeviceSpec, m: _Mount) -> dict:
        def read(rng):
            return {d.name: tuple(self._frame(m)[0].tolist())}
        self._reader([d.name], read)
        return {}

    def _compass(self, d: DeviceSpec, m: _Mount) -> dict:
        def read(rng):  # world north (+y) in the device frame, as Webots' Compass
            return {d.name: tuple((self._frame(m)[1].T @ np.array([0.0, 1.0, 0.0])).tolist())}
        self._reader([d.name], read)
        return {}

    def _inertial_unit(self, d: DeviceSpec, m: _Mount) -> dict:
        def read(rng):  # roll, pitch, yaw of the device frame (Webots' getRollPitchYaw)
            r = self._frame(m)[1]
            return {d.name: (math.atan2(r[2, 1], r[2, 2]),
                             math.asin(max(-1.0, min(1.0, -r[2, 0]))),
                             math.atan2(r[1, 0], r[0, 0]))}
        self._reader([d.name], read)
        return {}

    def _gyro(self, d: DeviceSpec, m: _Mount) -> dict:
        def read(rng):
            return {d.name: tuple((self._frame(m)[1].T @ self._velocity(m)[1]).tolist())}
        self._reader([d.name], read)
        return {}

    def _accelerometer(self, d: DeviceSpec, m: _Mount) -> dict:
        """Proper acceleration in the device frame: the link's acceleration over the last
        control step minus gravity, so a robot at rest reads +9.81 m/s² up."""
        g = np.array([0.0, 0.0, self.gravity])

        def read(rng):
            v = self._velocity(m)[0]
            prev = self._previous_velocity.get(d.name)
            self._previous_velocity[d.name] = v
            a = np.zeros(3) if prev is None else (v - prev) / self.dt
            return {d.name: tuple((self._frame(m)[1].T @ (a - g)).tolist())}
        self._reader([d.name], read)
        return {}

    def _touch(self, d: DeviceSpec, m: _Mount) -> dict:
        """1.0 while its link (on the base: any part of the robot) penetrates anything but
        the ground."""
        def read(rng):
            if m.link < 0:
                return {d.name: 1.0 if self._touching else 0.0}
            for pt in pb.getContactPoints(bodyA=self.body, linkIndexA=m.link,
                                          physicsClientId=self.client):
                if pt[2] != self.ground and pt[8] < PENETRATION:
                    return {d.name: 1.0}
            return {d.name: 0.0}
        self._reader([d.name], read)
        return {}

    def _camera(self, d: DeviceSpec, m: _Mount) -> dict:
        """RGB through PyBullet's software renderer, looking along the device's +x with +z
        up. ``fov`` is horizontal, as Webots'. Costly: see the README."""
        w, h = int(d.params.get("width", 64)), int(d.params.get("height", 64))
        fov = float(d.params.get("fov", math.radians(60)))
        near, far = float(d.params.get("near", 0.01)), float(d.params.get("far", 10.0))
        vfov = math.degrees(2 * math.atan(math.tan(fov / 2) * h / w))
        proj = pb.computeProjectionMatrixFOV(vfov, w / h, near, far)

        def read(rng):
            pos, rot = self._frame(m)
            view = pb.computeViewMatrix(pos.tolist(), (pos + rot[:, 0]).tolist(),
                                        rot[:, 2].tolist())
            light = {} if self.light is None else {  # an episode's randomised light
                "lightDirection": self.light[1], "lightAmbientCoeff": 0.6 * self.light[0],
                "lightDiffuseCoeff": 0.35 * self.light[0]}
            _, _, rgba, _, _ = pb.getCameraImage(w, h, view, proj,
                                                 renderer=pb.ER_TINY_RENDERER,
                                                 physicsClientId=self.client, **light)
            rgb = np.asarray(rgba, np.uint8).reshape(h, w, 4)[:, :, :3]
            return {d.name: base64.b64encode(rgb.tobytes()).decode("ascii")}
        self._reader([d.name], read)
        return {"width": w, "height": h, "fov": fov, "near": near, "far": far}

    # --- sensing ---------------------------------------------------------------
    def update(self, rng: np.random.Generator, touching: bool) -> None:
        """Fill the reading cache for the enabled sensors after a control step."""
        self.collided = self._touching = touching
        en, out = self.enabled, self.readings
        for names, read in self._readers:
            if en.isdisjoint(names):
                continue
            for name, v in read(rng).items():
                if name in en:
                    out[name] = v
        self.model.after_sense(self, rng)


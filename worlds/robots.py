"""Robots in a PyBullet client: their bodies, actuators and the sensor cache filled each step."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as pb
import pybullet_data

from worlds import devices as dv
from worlds.epuck import EPUCK, IR_LOOKUP, IR_SENSORS, ir_rays_local, urdf_path
from worlds.spec import RobotSpec

IR_NAMES = tuple(name for name, *_ in IR_SENSORS)
STATIC_GROUP = 1  # arena, walls, obstacles; rays carry group 1, so every mask includes it
ALL_GROUPS = 0xFFFF


def robot_group(index: int) -> int:
    """Collision group bit of the index-th robot (rays of a robot skip its own body)."""
    return 1 << (index + 1)


@dataclass
class MotorState:
    joint: int
    max_velocity: float
    max_force: float
    position: float = math.inf  # inf means velocity control, as Webots
    velocity: float = 0.0


class SimRobot:
    """A robot body plus its devices. Subclasses build one model."""

    model = ""

    def __init__(self, client: int, spec: RobotSpec, index: int):
        self.client, self.spec, self.index = client, spec, index
        self.group = robot_group(index)
        self.devices: dict[str, dv.DeviceInfo] = {}
        self.motors: dict[str, MotorState] = {}
        self.readings: dict[str, float | tuple[float, ...]] = {}
        self.enabled: set[str] = set()
        self.collided = False
        self.body = -1

    # --- actuators -------------------------------------------------------------
    def set_motor(self, name: str, position: float | None = None,
                  velocity: float | None = None) -> None:
        """Set a motor's target position (inf: velocity control) and/or velocity."""
        m = self.motors[name]
        if position is not None:
            m.position = float(position)
        if velocity is not None:
            m.velocity = dv.clamp(float(velocity), m.max_velocity)

    def apply_motors(self) -> None:
        for m in self.motors.values():
            if math.isinf(m.position):
                pb.setJointMotorControl2(self.body, m.joint, pb.VELOCITY_CONTROL,
                                         targetVelocity=m.velocity, force=m.max_force,
                                         physicsClientId=self.client)
            else:
                pb.setJointMotorControl2(self.body, m.joint, pb.POSITION_CONTROL,
                                         targetPosition=m.position,
                                         maxVelocity=abs(m.velocity) or m.max_velocity,
                                         force=m.max_force, physicsClientId=self.client)

    def stop_motors(self) -> None:
        for m in self.motors.values():
            m.position, m.velocity = math.inf, 0.0

    # --- pose ------------------------------------------------------------------
    def base_pose(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        return pb.getBasePositionAndOrientation(self.body, physicsClientId=self.client)

    def pose2d(self) -> tuple[float, float, float]:
        (x, y, _), q = self.base_pose()
        return x, y, pb.getEulerFromQuaternion(q)[2]

    def reset_pose(self, x: float, y: float, yaw: float) -> None:
        raise NotImplementedError

    # --- sensors ---------------------------------------------------------------
    def update(self, rng: np.random.Generator, touching: bool) -> None:
        """Fill the reading cache for the enabled sensors after a control step."""
        raise NotImplementedError


class EpuckRobot(SimRobot):
    """The e-puck with ps0..ps7, two wheel motors and encoders, GPS, compass, touch, lidar."""

    model = "epuck"

    def __init__(self, client: int, spec: RobotSpec, index: int):
        super().__init__(client, spec, index)
        flags = pb.URDF_USE_IMPLICIT_CYLINDER | pb.URDF_USE_INERTIA_FROM_FILE
        self.body = pb.loadURDF(str(urdf_path()), [0, 0, EPUCK.com_height], flags=flags,
                                physicsClientId=client)
        joints = {pb.getJointInfo(self.body, j, physicsClientId=client)[1].decode(): j
                  for j in range(pb.getNumJoints(self.body, physicsClientId=client))}
        self.wheel_joints = (joints["left wheel joint"], joints["right wheel joint"])
        pb.changeDynamics(self.body, -1, lateralFriction=0.0, rollingFriction=0.0,
                          spinningFriction=0.0, linearDamping=0.0, angularDamping=0.0,
                          physicsClientId=client)
        for j in self.wheel_joints:
            pb.changeDynamics(self.body, j, lateralFriction=1.0, rollingFriction=0.0,
                              spinningFriction=0.0, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=client)
        for link in (-1, *self.wheel_joints):
            pb.setCollisionFilterGroupMask(self.body, link, self.group, ALL_GROUPS,
                                           physicsClientId=client)
        pb.changeDynamics(self.body, -1, activationState=pb.ACTIVATION_STATE_DISABLE_SLEEPING,
                          physicsClientId=client)

        self.ir_lookup = dv.LookupTable(IR_LOOKUP)
        self.ir_from, self.ir_to = ir_rays_local()
        self.ray_mask = ALL_GROUPS & ~self.group
        for name, x, y, heading in IR_SENSORS:
            self.devices[name] = dv.DeviceInfo(name, dv.DISTANCE_SENSOR, {
                "x": x, "y": y, "heading_deg": heading, "max_range": self.ir_lookup.max_range,
                "max_value": float(self.ir_lookup.value[0]),
                "min_value": float(self.ir_lookup.value[-1])})
        motors = ("left wheel motor", "right wheel motor")
        for name, j in zip(motors, self.wheel_joints, strict=True):
            self.motors[name] = MotorState(j, EPUCK.max_wheel_speed, EPUCK.max_wheel_torque)
            self.devices[name] = dv.DeviceInfo(name, dv.MOTOR,
                                               {"max_velocity": EPUCK.max_wheel_speed})
        self.encoders = {"left wheel sensor": self.wheel_joints[0],
                         "right wheel sensor": self.wheel_joints[1]}
        for name in self.encoders:
            self.devices[name] = dv.DeviceInfo(name, dv.POSITION_SENSOR)
        for name, kind in (("gps", dv.GPS), ("compass", dv.COMPASS), ("touch", dv.TOUCH_SENSOR)):
            self.devices[name] = dv.DeviceInfo(name, kind)
        self.lidar = spec.lidar
        if self.lidar is not None:
            ls = self.lidar
            dirs = dv.lidar_directions(ls.beams, ls.fov)
            z = ls.height - EPUCK.com_height
            self.lidar_from = [(float(d[0]) * ls.min_range, float(d[1]) * ls.min_range, z)
                               for d in dirs]
            self.lidar_to = [(float(d[0]) * ls.max_range, float(d[1]) * ls.max_range, z)
                             for d in dirs]
            self.devices[ls.name] = dv.DeviceInfo(ls.name, dv.LIDAR, {
                "beams": ls.beams, "fov": ls.fov, "max_range": ls.max_range,
                "min_range": ls.min_range})

    def reset_pose(self, x: float, y: float, yaw: float) -> None:
        c = self.client
        pb.resetBasePositionAndOrientation(self.body, [x, y, EPUCK.com_height],
                                           pb.getQuaternionFromEuler([0, 0, yaw]),
                                           physicsClientId=c)
        pb.resetBaseVelocity(self.body, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        for j in self.wheel_joints:
            pb.resetJointState(self.body, j, 0.0, 0.0, physicsClientId=c)
        self.stop_motors()
        self.collided = False

    def ir_distances(self) -> np.ndarray:
        """Distance (m) to the nearest surface along each IR ray, capped at the range."""
        hits = pb.rayTestBatch(self.ir_from, self.ir_to, parentObjectUniqueId=self.body,
                               parentLinkIndex=-1, collisionFilterMask=self.ray_mask,
                               physicsClientId=self.client)
        rng = self.ir_lookup.max_range
        return np.array([h[2] * rng if h[0] >= 0 else rng for h in hits])

    def lidar_ranges(self, rng: np.random.Generator) -> tuple[float, ...]:
        ls = self.lidar
        hits = pb.rayTestBatch(self.lidar_from, self.lidar_to, parentObjectUniqueId=self.body,
                               parentLinkIndex=-1, collisionFilterMask=self.ray_mask,
                               physicsClientId=self.client)
        span = ls.max_range - ls.min_range
        hit = np.array([h[0] >= 0 for h in hits])
        r = np.array([ls.min_range + h[2] * span for h in hits])
        if ls.noise > 0:  # noise on hits only: a beam that hits nothing reads max_range
            r = r + ls.noise * rng.standard_normal(len(r))
        r = np.where(hit, np.clip(r, ls.min_range, ls.max_range), ls.max_range)
        return tuple(r.tolist())

    def update(self, rng: np.random.Generator, touching: bool) -> None:
        self.collided = touching
        en, out = self.enabled, self.readings
        if not en.isdisjoint(IR_NAMES):
            values = self.ir_lookup(self.ir_distances(), rng).tolist()
            for name, v in zip(IR_NAMES, values, strict=True):
                if name in en:
                    out[name] = v
        for name, j in self.encoders.items():
            if name in en:
                out[name] = pb.getJointState(self.body, j, physicsClientId=self.client)[0]
        if "gps" in en or "compass" in en:
            (x, y, z), q = self.base_pose()
            if "gps" in en:
                out["gps"] = (x, y, z - EPUCK.com_height)
            if "compass" in en:
                out["compass"] = dv.compass_north(pb.getEulerFromQuaternion(q)[2])
        if "touch" in en:
            out["touch"] = 1.0 if touching else 0.0
        if self.lidar is not None and self.lidar.name in en:
            out[self.lidar.name] = self.lidar_ranges(rng)


class CartPoleRobot(SimRobot):
    """PyBullet's cart-pole: a velocity-driven cart on a rail and a free pole hinge."""

    model = "cartpole"
    max_velocity = 5.0  # m/s, the rail joint's URDF limit
    max_force = 10.0  # N

    def __init__(self, client: int, spec: RobotSpec, index: int):
        super().__init__(client, spec, index)
        path = pybullet_data.getDataPath() + "/cartpole.urdf"
        self.body = pb.loadURDF(path, [0, 0, 0.1], useFixedBase=True, physicsClientId=client)
        self.slider, self.hinge = 0, 1
        for link in (-1, 0, 1):
            pb.changeDynamics(self.body, link, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=client)
        pb.setJointMotorControl2(self.body, self.hinge, pb.VELOCITY_CONTROL, force=0.0,
                                 physicsClientId=client)
        self.motors["cart motor"] = MotorState(self.slider, self.max_velocity, self.max_force)
        self.devices["cart motor"] = dv.DeviceInfo("cart motor", dv.MOTOR,
                                                   {"max_velocity": self.max_velocity})
        self.devices["cart sensor"] = dv.DeviceInfo("cart sensor", dv.POSITION_SENSOR)
        self.devices["pole sensor"] = dv.DeviceInfo("pole sensor", dv.POSITION_SENSOR)

    def reset_pose(self, x: float, y: float, yaw: float) -> None:
        for j in (self.slider, self.hinge):
            pb.resetJointState(self.body, j, 0.0, 0.0, physicsClientId=self.client)
        self.stop_motors()

    def set_state(self, cart: float = 0.0, pole: float = 0.0) -> None:
        """Place the cart (m along the rail) and the pole (rad from upright), at rest."""
        pb.resetJointState(self.body, self.slider, cart, 0.0, physicsClientId=self.client)
        pb.resetJointState(self.body, self.hinge, pole, 0.0, physicsClientId=self.client)

    def joint(self, j: int) -> tuple[float, float]:
        """(position, velocity) of the slider (0) or the hinge (1)."""
        s = pb.getJointState(self.body, j, physicsClientId=self.client)
        return s[0], s[1]

    def update(self, rng: np.random.Generator, touching: bool) -> None:
        if "cart sensor" in self.enabled:
            self.readings["cart sensor"] = self.joint(self.slider)[0]
        if "pole sensor" in self.enabled:
            self.readings["pole sensor"] = self.joint(self.hinge)[0]


MODELS: dict[str, type[SimRobot]] = {"epuck": EpuckRobot, "cartpole": CartPoleRobot}

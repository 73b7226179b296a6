"""Supervisor-side nodes in Webots spirit: read and move a body found by its DEF name."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pybullet as pb

from worlds.fields import ChildrenField, UserField, _Constant, _user_field

if TYPE_CHECKING:
    from worlds.robots import SimRobot
    from worlds.simulator import Simulator


class Field:
    """A node's ``translation`` or ``rotation`` field (Webots ``Field``)."""

    def __init__(self, node: Node, name: str):
        self.node, self.name = node, name

    def getSFVec3f(self) -> list[float]:
        return self.node.getPosition()

    def setSFVec3f(self, value) -> None:
        self.node.setPosition(value)

    def getSFRotation(self) -> list[float]:
        """Axis-angle ``[x, y, z, angle]``."""
        _, q = self.node._pose()
        axis, angle = pb.getAxisAngleFromQuaternion(q)
        return [*axis, angle]

    def setSFRotation(self, value) -> None:
        x, y, z, a = (float(v) for v in value)
        self.node.setOrientation(pb.getQuaternionFromAxisAngle([x, y, z], a))


class SceneNode:
    """A node without a body (a world file's ``[[node]]``): a ``Group`` of other nodes, a
    ``Viewpoint``; its ``children`` and user fields are read and written as Webots'."""

    def __init__(self, sim: Simulator, def_name: str, type_name: str,
                 children: tuple[str, ...], devices: tuple[str | None, tuple[str, ...]]):
        self.sim, self.def_name, self.type_name = sim, def_name, type_name
        self.children, self.devices = children, devices

    def getDef(self) -> str:
        return self.def_name

    def getTypeName(self) -> str:
        return self.type_name

    def getField(self, name: str) -> ChildrenField | UserField:
        if name == "children":
            return ChildrenField(self.sim, self.def_name, self.children, self.devices)
        return _user_field(self.sim, self.def_name, name, ("children",))


class Node:
    """A body in the simulator. Positions are of the node's origin (a robot's: its URDF
    base frame, for the e-puck the ground point under its axle), not of its centre of
    mass."""

    def __init__(self, sim: Simulator, def_name: str, body: int, type_name: str,
                 robot: SimRobot | None = None, link: int | None = None):
        self.sim, self.def_name, self.body, self.type_name = sim, def_name, body, type_name
        self.robot, self.link = robot, link  # link: a sub-body of a robot (a pole's end)

    def _pose(self):
        """Position and orientation of the node's origin (a robot's: its URDF base frame;
        a link's: its URDF frame)."""
        if self.link is not None:
            return pb.getLinkState(self.body, self.link, physicsClientId=self.sim.client)[4:6]
        if self.robot is not None:
            return self.robot.origin()
        return pb.getBasePositionAndOrientation(self.body, physicsClientId=self.sim.client)

    def _whole(self, call: str) -> None:
        if self.link is not None:
            raise NotImplementedError(
                f"{self.def_name}.{call}: a sub-body moves with its robot and cannot be moved "
                f"on its own; move the robot (getFromDef({self.robot.spec.def_name!r}).{call}) "
                "or set its joints")

    def getDef(self) -> str:
        return self.def_name

    def getTypeName(self) -> str:
        return self.type_name

    def getPosition(self) -> list[float]:
        return list(self._pose()[0])

    def getOrientation(self) -> list[float]:
        """Rotation matrix, 9 values row-major (Webots ``getOrientation``)."""
        _, q = self._pose()
        return list(pb.getMatrixFromQuaternion(q))

    def getVelocity(self) -> list[float]:
        """Linear and angular velocity, 6 values (a sub-body's at its centre of mass)."""
        if self.link is not None:
            s = pb.getLinkState(self.body, self.link, computeLinkVelocity=1,
                                physicsClientId=self.sim.client)
            return [*s[6], *s[7]]
        lin, ang = pb.getBaseVelocity(self.body, physicsClientId=self.sim.client)
        return [*lin, *ang]

    def setVelocity(self, v) -> None:
        self._whole("setVelocity")
        v = [float(x) for x in v]
        pb.resetBaseVelocity(self.body, v[:3], v[3:6], physicsClientId=self.sim.client)

    def setPosition(self, xyz) -> None:
        self._whole("setPosition")
        self._set_pose([float(v) for v in xyz], self._pose()[1])

    def setOrientation(self, quaternion) -> None:
        self._whole("setOrientation")
        self._set_pose(self._pose()[0], quaternion)

    def _set_pose(self, pos, orn) -> None:
        if self.robot is not None:  # the origin's pose, not the centre of mass's
            self.robot.set_origin(pos, orn)
        else:
            pb.resetBasePositionAndOrientation(self.body, pos, orn,
                                               physicsClientId=self.sim.client)

    def resetPhysics(self) -> None:
        """Zero the node's velocities (Webots ``Node.resetPhysics``); a robot's joints
        stop too."""
        if self.link is not None:
            self.robot_node().resetPhysics()
            return
        self.setVelocity([0.0] * 6)
        if self.robot is not None:
            for j in self.robot.joint_types:
                pos = pb.getJointState(self.body, j, physicsClientId=self.sim.client)[0]
                pb.resetJointState(self.body, j, pos, 0.0, physicsClientId=self.sim.client)

    def robot_node(self) -> Node:
        return self.sim.nodes[self.robot.spec.def_name]

    def remove(self) -> None:
        """Take an obstacle out of the world (Webots ``Node.remove``); it is back at the
        next reset, as the world file declares it."""
        self.sim.remove_node(self.def_name)

    def getField(self, name: str) -> Field | UserField | ChildrenField:
        """``translation``, ``rotation``, ``name`` (the world file's ``fields.name``, else
        the DEF name), a robot's ``children`` (the world file's ``children = [...]``), or a
        user field the world file declares."""
        if name in ("translation", "rotation"):
            return Field(self, name)
        if name == "children" and self.robot is not None and self.link is None:
            return ChildrenField(self.sim, self.def_name, self.robot.spec.children)
        if name == "name" and "name" not in self.sim.fields.get(self.def_name, {}):
            return _Constant(self.def_name, "SFString")  # Solid.name: the DEF name unless
        return _user_field(self.sim, self.def_name, name,  # the world file gives one
                           ("translation", "rotation", "name"))

    def pose2d(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the node."""
        (x, y, _), q = self._pose()
        return x, y, pb.getEulerFromQuaternion(q)[2]

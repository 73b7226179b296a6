"""Supervisor-side nodes in Webots spirit: read and move a body found by its DEF name."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pybullet as pb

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


class Node:
    """A body in the simulator. Positions are of the node's origin (a robot's: its URDF
    base frame, for the e-puck the ground point under its axle), not of its centre of
    mass."""

    def __init__(self, sim: Simulator, def_name: str, body: int, type_name: str,
                 robot: SimRobot | None = None):
        self.sim, self.def_name, self.body, self.type_name = sim, def_name, body, type_name
        self.robot = robot

    def _pose(self):
        """Position and orientation of the node's origin (a robot's: its URDF base frame)."""
        if self.robot is not None:
            return self.robot.origin()
        return pb.getBasePositionAndOrientation(self.body, physicsClientId=self.sim.client)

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
        """Linear and angular velocity, 6 values."""
        lin, ang = pb.getBaseVelocity(self.body, physicsClientId=self.sim.client)
        return [*lin, *ang]

    def setVelocity(self, v) -> None:
        v = [float(x) for x in v]
        pb.resetBaseVelocity(self.body, v[:3], v[3:6], physicsClientId=self.sim.client)

    def setPosition(self, xyz) -> None:
        self._set_pose([float(v) for v in xyz], self._pose()[1])

    def setOrientation(self, quaternion) -> None:
        self._set_pose(self._pose()[0], quaternion)

    def _set_pose(self, pos, orn) -> None:
        if self.robot is not None:  # the origin's pose, not the centre of mass's
            self.robot.set_origin(pos, orn)
        else:
            pb.resetBasePositionAndOrientation(self.body, pos, orn,
                                               physicsClientId=self.sim.client)

    def resetPhysics(self) -> None:
        """Zero the node's velocities (Webots ``Node.resetPhysics``)."""
        self.setVelocity([0.0] * 6)

    def getField(self, name: str) -> Field:
        if name not in ("translation", "rotation"):
            raise KeyError(f"node {self.def_name} has no field {name!r}; "
                           "available: translation, rotation")
        return Field(self, name)

    def pose2d(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the node."""
        x, y, _ = self.getPosition()
        _, q = self._pose()
        return x, y, pb.getEulerFromQuaternion(q)[2]

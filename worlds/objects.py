"""Static bodies of any shape in PyBullet: a world file's ``[[object]]`` tables.

A box or a cylinder, a fixed-base URDF prop, an OBJ mesh (a static body may be concave:
PyBullet's triangle mesh), or a heightfield terrain. Each joins the static collision group,
so every robot collides with it and every ray sensor and camera sees it; one that is not
``solid`` is in no group, so only cameras see it.
"""

from __future__ import annotations

import pybullet as pb

from worlds.robots import ALL_GROUPS, STATIC_GROUP, native_stdout_to_stderr
from worlds.spec import StaticObject


def body_pose(ob: StaticObject) -> tuple[tuple[float, float, float], tuple]:
    """Where ``ob``'s body goes. PyBullet centres a heightfield on the middle of its height
    range, so the body is shifted for height 0 to lie at the object's z."""
    if ob.kind != "heightfield":
        return ob.position, ob.orientation
    data = [h for row in ob.heights for h in row]
    x, y, z = ob.position
    return (x, y, z + (min(data) + max(data)) / 2), ob.orientation


def build_object(client: int, ob: StaticObject) -> int:
    """Create ``ob`` in ``client``; returns its body id."""
    if ob.kind in ("box", "cylinder"):
        if ob.kind == "box":
            half = [v / 2 for v in ob.size]
            col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
            vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=ob.color,
                                       physicsClientId=client)
        else:
            r, h = ob.size[0] / 2, ob.size[2]
            col = pb.createCollisionShape(pb.GEOM_CYLINDER, radius=r, height=h,
                                          physicsClientId=client)
            vis = pb.createVisualShape(pb.GEOM_CYLINDER, radius=r, length=h,
                                       rgbaColor=ob.color, physicsClientId=client)
        body = pb.createMultiBody(0, col, vis, ob.position, ob.orientation,
                                  physicsClientId=client)
    elif ob.kind == "urdf":
        with native_stdout_to_stderr():
            body = pb.loadURDF(ob.source, ob.position, ob.orientation, useFixedBase=True,
                               globalScaling=ob.scale[0], physicsClientId=client)
    elif ob.kind == "mesh":
        flags = pb.GEOM_FORCE_CONCAVE_TRIMESH if ob.concave else 0
        col = pb.createCollisionShape(pb.GEOM_MESH, fileName=ob.source, meshScale=ob.scale,
                                      flags=flags, physicsClientId=client)
        vis = pb.createVisualShape(pb.GEOM_MESH, fileName=ob.source, meshScale=ob.scale,
                                   rgbaColor=ob.color, physicsClientId=client)
        body = pb.createMultiBody(0, col, vis, ob.position, ob.orientation,
                                  physicsClientId=client)
    else:
        body = _heightfield(client, ob)
    group, mask = (STATIC_GROUP, ALL_GROUPS) if ob.solid else (0, 0)  # a marker: no contact,
    for link in range(-1, pb.getNumJoints(body, physicsClientId=client)):  # and no ray hits
        pb.setCollisionFilterGroupMask(body, link, group, mask, physicsClientId=client)
    return body


def _heightfield(client: int, ob: StaticObject) -> int:
    """``ob.heights[row][col]``, rows along y and columns along x, spanning ``ob.size``."""
    rows, cols = len(ob.heights), len(ob.heights[0])
    data = [h for row in ob.heights for h in row]
    scale = (ob.size[0] / (cols - 1), ob.size[1] / (rows - 1), 1.0)
    col = pb.createCollisionShape(pb.GEOM_HEIGHTFIELD, meshScale=scale, heightfieldData=data,
                                  numHeightfieldRows=cols, numHeightfieldColumns=rows,
                                  physicsClientId=client)
    body = pb.createMultiBody(0, col, -1, *body_pose(ob), physicsClientId=client)
    pb.changeVisualShape(body, -1, rgbaColor=ob.color, physicsClientId=client)
    pb.changeDynamics(body, -1, lateralFriction=1.0, physicsClientId=client)
    return body


def floor_height(client: int, floors: list[int], x: float, y: float) -> float:
    """The height of the terrain at (x, y), where the topmost body there is a floor body,
    and not below the ground plane; 0 elsewhere."""
    if not floors:
        return 0.0
    body, _, _, hit, _ = pb.rayTest((x, y, 1e3), (x, y, -1e3), physicsClientId=client)[0]
    return max(hit[2], 0.0) if body in floors else 0.0

"""Node fields beyond a body's pose: user fields (a world file's ``fields``), a node's
``children`` and the device nodes a group holds, with Webots' typed calls."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from worlds.simulator import Simulator


_TYPES = {bool: "SFBool", int: "SFInt32", float: "SFFloat", str: "SFString"}
_VECTORS = {1: "MFFloat", 2: "SFVec2f", 3: "SFVec3f", 4: "SFRotation"}


def field_type(value) -> str:
    """Webots' type name of a user field's value (lists by length; MFFloat otherwise)."""
    if isinstance(value, tuple):
        return _VECTORS.get(len(value), "MFFloat")
    return _TYPES[type(value)]


class UserField:
    """A user field of a node (``fields = { pitRadius = 2.7 }`` in the world file; Webots'
    PROTO fields). The typed calls check the type, as Webots' do; ``getSFFloat`` also reads
    an int (TOML writes ``2`` for ``2.0``). Values written return to the world file's at
    the next reset."""

    def __init__(self, sim: Simulator, def_name: str, name: str):
        self.sim, self.def_name, self.name = sim, def_name, name

    def _value(self):
        return self.sim.fields[self.def_name][self.name]

    def getName(self) -> str:
        return self.name

    def getTypeName(self) -> str:
        return field_type(self._value())

    def _get(self, *types: str):
        if self.getTypeName() not in types:
            raise TypeError(f"{self.def_name}.{self.name} is an {self.getTypeName()} field, "
                            f"not {' or '.join(types)}; use get{self.getTypeName()}()")
        return self._value()

    def _set(self, value, *types: str) -> None:
        self._get(*types)
        self.sim.fields[self.def_name][self.name] = value

    def getSFFloat(self) -> float:
        return float(self._get("SFFloat", "SFInt32"))

    def setSFFloat(self, value: float) -> None:
        self._set(float(value), "SFFloat", "SFInt32")

    def getSFInt32(self) -> int:
        return self._get("SFInt32")

    def setSFInt32(self, value: int) -> None:
        self._set(int(value), "SFInt32")

    def getSFBool(self) -> bool:
        return self._get("SFBool")

    def setSFBool(self, value: bool) -> None:
        self._set(bool(value), "SFBool")

    def getSFString(self) -> str:
        return self._get("SFString")

    def setSFString(self, value: str) -> None:
        self._set(str(value), "SFString")

    def _vector(self, kind: str) -> list[float]:
        return list(self._get(kind))

    def _set_vector(self, value, kind: str) -> None:
        v = tuple(float(x) for x in value)
        if len(v) != len(self._value()):
            raise ValueError(f"{self.def_name}.{self.name}: {kind} takes {len(self._value())} "
                             f"values, got {len(v)}")
        self._set(v, kind)

    def getSFVec2f(self) -> list[float]:
        return self._vector("SFVec2f")

    def setSFVec2f(self, value) -> None:
        self._set_vector(value, "SFVec2f")

    def getSFVec3f(self) -> list[float]:
        return self._vector("SFVec3f")

    def setSFVec3f(self, value) -> None:
        self._set_vector(value, "SFVec3f")

    getSFColor, setSFColor = getSFVec3f, setSFVec3f

    def getSFRotation(self) -> list[float]:
        return self._vector("SFRotation")

    def setSFRotation(self, value) -> None:
        self._set_vector(value, "SFRotation")


class ChildrenField:
    """A node's ``children`` field (Webots' MFNode): the DEF'd nodes it holds, then the
    device nodes of ``devices`` (robot, device names)."""

    def __init__(self, sim: Simulator, owner: str, children: tuple[str, ...],
                 devices: tuple[str | None, tuple[str, ...]] = (None, ())):
        self.sim, self.owner = sim, owner
        robot, names = devices
        self.children = [*children, *((robot, n) for n in names)]

    def getName(self) -> str:
        return "children"

    def getTypeName(self) -> str:
        return "MFNode"

    def getCount(self) -> int:
        return len(self.children)

    def getMFNode(self, index: int):
        """The node at ``index`` (negative: from the end, as Webots counts)."""
        if not -len(self.children) <= index < len(self.children):
            raise IndexError(f"{self.owner}.children: index {index} of "
                             f"{len(self.children)} nodes")
        child = self.children[index]
        if isinstance(child, tuple):
            return DeviceNode(self.sim, *child)
        return self.sim.getFromDef(child)


class DeviceNode:
    """A device of a robot as a node (in a group the robot's ``children`` hold): its type
    and its fields. A distance sensor's ``lookupTable``, ``type``, ``numberOfRays``,
    ``aperture`` and ``resolution`` are read and written as in Webots, and a write
    rebuilds the sensor at once."""

    FIELDS = {"type": ("type", "generic"), "numberOfRays": ("rays", 1),
              "aperture": ("aperture", 0.0), "resolution": ("resolution", -1.0)}

    def __init__(self, sim: Simulator, robot: str, name: str):
        self.sim, self.robot, self.name = sim, sim.robots[robot], name
        if name not in self.robot.devices:
            raise KeyError(f"robot {robot!r} has no device {name!r} (a [[node]]'s devices); "
                           f"its devices: {', '.join(self.robot.devices)}")

    def getTypeName(self) -> str:
        return self.robot.devices[self.name].kind

    def getDef(self) -> str:
        return ""

    def getField(self, name: str):
        if name == "name":
            return _Constant(self.name, "SFString")
        if self.getTypeName() != "DistanceSensor" or name not in (*self.FIELDS, "lookupTable"):
            raise KeyError(f"device {self.name!r}: no field {name!r} here (a distance "
                           f"sensor has name, lookupTable, {', '.join(self.FIELDS)})")
        if name == "lookupTable":
            return _LookupTableField(self)
        return _SensorField(self, name)

    def _params(self) -> dict:
        p = self.robot.distance_sensor_params(self.name)
        if "lookup" not in p:
            r = float(p.get("max_range", 1.0))
            p["lookup"] = [[0.0, 0.0, 0.0], [r, r, 0.0]]
        return p

    def _set(self, **params) -> None:
        self.robot.configure_distance_sensor(self.name, **params)


class _Constant:
    def __init__(self, value, type_name: str):
        self.value, self.type_name = value, type_name

    def getTypeName(self) -> str:
        return self.type_name

    def getSFString(self) -> str:
        return self.value


class _SensorField:
    """``type``, ``numberOfRays``, ``aperture``, ``resolution`` of a distance sensor."""

    TYPES = {"type": "SFString", "numberOfRays": "SFInt32", "aperture": "SFFloat",
             "resolution": "SFFloat"}

    def __init__(self, node: DeviceNode, name: str):
        self.node, self.name = node, name
        self.key, self.default = DeviceNode.FIELDS[name]

    def getTypeName(self) -> str:
        return self.TYPES[self.name]

    def _get(self):
        return self.node._params().get(self.key, self.default)

    def _set(self, value) -> None:
        self.node._set(**{self.key: value})

    def getSFString(self) -> str:
        return str(self._get())

    def setSFString(self, value: str) -> None:
        from worlds.distance import TYPES

        if value not in TYPES:
            raise ValueError(f"{self.node.name}.type: {value!r} is not one of {TYPES}")
        self._set(value)

    def getSFInt32(self) -> int:
        return int(self._get())

    def setSFInt32(self, value: int) -> None:
        if int(value) < 1:
            raise ValueError(f"{self.node.name}.numberOfRays: {value} < 1")
        self._set(int(value))

    def getSFFloat(self) -> float:
        return float(self._get())

    def setSFFloat(self, value: float) -> None:
        self._set(float(value))


class _LookupTableField:
    """A distance sensor's ``lookupTable`` (MFVec3f rows of distance, value, noise)."""

    def __init__(self, node: DeviceNode):
        self.node = node

    def getTypeName(self) -> str:
        return "MFVec3f"

    def getCount(self) -> int:
        return len(self.node._params()["lookup"])

    def getMFVec3f(self, index: int) -> list[float]:
        return list(self.node._params()["lookup"][index])

    def setMFVec3f(self, index: int, values) -> None:
        """Webots' Python API pads a short row with zeros; so does this."""
        rows = [list(r) for r in self.node._params()["lookup"]]
        rows[index] = [*(float(v) for v in values), 0.0, 0.0][:3]
        from worlds.devices import LookupTable

        LookupTable(rows)  # a row out of order is refused before the sensor changes
        self.node._set(lookup=rows)


def _user_field(sim: Simulator, def_name: str, name: str, builtin: tuple[str, ...]):
    fields = sim.fields.get(def_name, {})
    if name not in fields:
        raise KeyError(f"node {def_name} has no field {name!r}; available: "
                       f"{', '.join([*builtin, *fields])} (declare user fields in the world "
                       f"file: fields = {{ {name} = ... }})")
    return UserField(sim, def_name, name)

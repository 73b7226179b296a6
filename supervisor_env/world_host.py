"""The simulator as the step link sees it: device tables, actuator commands, sensor readings.

A controller's commands are ``{"motors": {name: [position | None, velocity | None,
torque | None]},
"enable": {name: period_ms}}`` (``None`` position means velocity control, Webots' inf;
period 0 disables). Readings are ``{name: float | [float, ...]}`` for the enabled
devices: the cache a controller's ``getValue`` reads. Both the local and the zenoh link
go through :meth:`WorldHost.round`, so the two schemes execute identical calls.
"""

from __future__ import annotations

import math

from transport.errors import MalformedMessageError
from worlds import Simulator


def _number(v) -> bool:
    # an int beyond a float's range would raise OverflowError in isfinite: not a number here
    return (type(v) is float and math.isfinite(v)) or (type(v) is int and abs(v) <= 2**53)


class WorldHost:
    """Serves the robots of one :class:`~worlds.Simulator` to their controllers."""

    def __init__(self, sim: Simulator):
        self.sim = sim

    def info(self, robot: str) -> dict:
        """What a controller learns at hello: its devices and the basic time step."""
        r = self.sim.robots[robot]
        return {"robot": robot, "model": r.model_name,
                "basic_time_step": self.sim.getBasicTimeStep(),
                "devices": {d.name: {"kind": d.kind, **d.params} for d in r.devices.values()}}

    def clock(self) -> tuple[int, float]:
        """(control steps, simulated seconds) since the last reset."""
        return self.sim.steps, self.sim.time

    def check(self, robot: str, commands: dict) -> None:
        """Raise MalformedMessageError unless ``commands`` is what :meth:`apply` can apply
        to ``robot``: known keys and devices, numbers where numbers go."""
        r = self.sim.robots[robot]
        if set(commands) - {"motors", "enable"}:
            raise MalformedMessageError(f"commands hold {sorted(set(commands))[:4]}; expected "
                                        "'motors' and 'enable' only")
        motors, enable = commands.get("motors", {}), commands.get("enable", {})
        if not (isinstance(motors, dict) and isinstance(enable, dict)):
            raise MalformedMessageError("'motors' and 'enable' must be objects")
        for name, m in motors.items():
            if name not in r.motors:
                raise MalformedMessageError(f"robot {robot!r} has no motor {name[:40]!r}")
            if not (isinstance(m, list) and 2 <= len(m) <= 3
                    and all(v is None or _number(v) for v in m)):
                raise MalformedMessageError(f"motor {name!r}: expected [position | null, "
                                            "velocity | null(, torque | null)]")
        for name, period in enable.items():
            if name not in r.devices:
                raise MalformedMessageError(f"robot {robot!r} has no device {name[:40]!r}")
            if not (type(period) is int and period >= 0):
                raise MalformedMessageError(f"device {name!r}: period {period!r:.20} is not "
                                            "an int >= 0")

    def apply(self, robot: str, commands: dict) -> None:
        r = self.sim.robots[robot]
        for name, period in commands.get("enable", {}).items():
            if name not in r.devices:
                raise KeyError(f"robot {robot!r} has no device {name!r}")
            if period and period > 0:
                r.enabled.add(name)
            else:
                r.enabled.discard(name)
                r.readings.pop(name, None)
        for name, command in commands.get("motors", {}).items():
            if name not in r.motors:
                raise KeyError(f"robot {robot!r} has no motor {name!r}")
            position, velocity, *torque = command
            if torque and torque[0] is not None:  # torque (force) control
                r.set_motor(name, torque=torque[0])
            else:
                r.set_motor(name, math.inf if position is None else position, velocity)

    def readings(self, robot: str) -> dict:
        """A copy of the robot's sensor cache (tuples travel as JSON arrays)."""
        return dict(self.sim.robots[robot].readings)

    def round(self, commands: dict[str, dict], ms: int) -> dict[str, dict]:
        """Apply every robot's commands, advance ``ms`` (0: only sense), read sensors."""
        basic = self.sim.getBasicTimeStep()
        if ms % basic:
            raise ValueError(f"step({ms}) is not a multiple of the basic time step {basic} ms")
        for robot, cmd in commands.items():
            self.apply(robot, cmd)
        if ms:
            for _ in range(ms // basic):
                self.sim.step()
        else:  # the reset round: read the reset state once, with the devices now enabled
            self.sim.sense()
        return {r: self.readings(r) for r in commands}

"""The Webots-style ``Robot`` of a controller, over the lockstep step link.

``step(ms)`` sends the actuator commands set since the last step, blocks until the
simulator has advanced ``ms`` and returns with the new sensor values cached for the
device reads. It returns -1 when the simulation ends; it never calls ``exit()``.

A controller started by a supervisor (or by ``zenbots robot``) finds its connection in
the environment: ``ZENBOTS_ROBOT`` (its DEF name), ``ZENBOTS_RUN_ID``,
``ZENBOTS_CONNECT`` (comma-separated zenoh endpoints), ``ZENBOTS_ZENOH_CONFIG`` (a json5
file, optional), ``ZENBOTS_TIMEOUT`` (seconds), ``ZENBOTS_USER`` / ``ZENBOTS_PASSWORD``
(its login to an authenticated run) and ``ZENBOTS_EXPRESS`` (non-empty: express puts).
The single-process :class:`~supervisor_env.RobotSupervisor` builds its ``Robot`` on the
local link instead.

The supervisor's hello says which stepping the run has (:attr:`Robot.stepping`):
``"lockstep"``, zenbots' zero-delay one, where radio packets go out at once; or
``"webots"``, Webots' own, where the emitters' packets queue until the next ``step``,
which carries them, and the packets sent to this robot arrive when a step returns.
"""

from __future__ import annotations

import contextlib
import os
import time
import weakref
from collections.abc import Iterator

from robot_controller.devices import KINDS, Device
from transport import Emitter, Receiver, TransportConfig, ZenohBus
from transport.liveliness import Peer, alive_key
from transport.steplink import ZenohStepClient
from transport.waiting import wait_until

SUPERVISOR = "supervisor"  # the node name of the supervisor process
_hosted: list[Robot] = []  # the robot a single-process env lends to the controller it builds
created = 0  # Robots made in this process: a controller module that ran at import made one
_joined: weakref.WeakSet = weakref.WeakSet()  # the Robots of this process on a zenoh link


def report_failure(error: BaseException) -> None:
    """Tell each supervisor this process's robots serve that the controller's own code
    raised ``error`` (its type and first line), so the supervisor names it instead of
    seeing only a death. Best effort: the report must not hide the error itself."""
    robots = list(_joined)
    _joined.clear()  # reported once
    for robot in robots:
        fail = getattr(robot._link, "fail", None)
        if fail is not None and robot._bus is not None:
            with contextlib.suppress(Exception):  # the original error is what matters
                fail(error)
    if robots:
        time.sleep(0.2)  # let the report leave before the session closes


def hosted() -> Robot | None:
    """The robot of the single-process env now building its controller, if any."""
    return _hosted[-1] if _hosted else None


@contextlib.contextmanager
def hosting(robot: Robot) -> Iterator[Robot]:
    """While a single-process env builds a controller,
    ``hosted()`` is ``robot``, so a controller written for its own process
    (``super().__init__()``) runs unchanged."""
    _hosted.append(robot)
    try:
        yield robot
    finally:
        _hosted.pop()


class DeviceNotFoundError(KeyError):
    """``getDevice`` was given a name the robot does not have."""

    def __str__(self) -> str:
        return str(self.args[0])


def _int_variable(name: str, default: int = 0) -> int:
    text = os.environ.get(name, "").strip()
    try:
        return int(text) if text else default
    except ValueError:
        raise ValueError(f"{name}={text!r:.40}: expected an int") from None


def config_from_environment() -> tuple[str, TransportConfig]:
    """The robot name and transport config a launched controller was given."""
    missing = [v for v in ("ZENBOTS_ROBOT", "ZENBOTS_RUN_ID") if not os.environ.get(v)]
    if missing:
        raise RuntimeError(f"Robot(): {', '.join(missing)} not set. A controller is started "
                           "by its supervisor or by 'zenbots robot --world W', which set them")
    connect = tuple(e for e in os.environ.get("ZENBOTS_CONNECT", "").split(",") if e)
    timeout = float(os.environ.get("ZENBOTS_TIMEOUT", "10"))
    cfg = TransportConfig(run_id=os.environ["ZENBOTS_RUN_ID"], connect=connect,
                          config_file=os.environ.get("ZENBOTS_ZENOH_CONFIG") or None,
                          timeout_s=timeout, user=os.environ.get("ZENBOTS_USER") or None,
                          password=os.environ.get("ZENBOTS_PASSWORD") or None,
                          express=bool(os.environ.get("ZENBOTS_EXPRESS")),
                          spin_us=_int_variable("ZENBOTS_SPIN_US"))
    return os.environ["ZENBOTS_ROBOT"], cfg


class Robot:
    """A robot controller's view of its robot: devices, time step and ``step``."""

    def __init__(self, name: str | None = None, config: TransportConfig | None = None, *,
                 link=None, bus=None, info: dict | None = None):
        global created
        created += 1
        self._bus, self._owns_bus, self._peer = bus, False, None
        if link is None:  # a controller process: join the supervisor over zenoh
            env_name, env_cfg = config_from_environment() if config is None or name is None \
                else (name, config)
            name, config = name or env_name, config or env_cfg
            self._bus, self._owns_bus = ZenohBus(config), True
            try:
                self._peer = Peer(self._bus, SUPERVISOR)
                # Steps wait as long as the supervisor lives (it may pause to learn or to
                # evaluate); its death or a frozen process (lease expiry) ends the wait.
                link = ZenohStepClient(self._bus, name, None, self._peer)
                self._bus.token(alive_key(self._bus.prefix, name))
                info = link.hello(config.timeout_s)
            except BaseException:
                self._bus.close()
                raise
            _joined.add(self)
        self._link, self._name = link, name or (info or {}).get("robot", "robot")
        self._info = info or {}
        self._pending: dict[str, dict] = {"motors": {}, "enable": {}}
        self._readings: dict = {}
        self._devices: dict[str, object] = {}
        self._emitters: list[Emitter] = []
        self._receivers: list[Receiver] = []
        self.stepping = self._info.get("stepping", "lockstep")
        self._outbox: list[bytes] | None = [] if self.stepping == "webots" else None

    # --- Webots API ----------------------------------------------------------------
    def getName(self) -> str:
        return self._name

    def getBasicTimeStep(self) -> float:
        return float(self._info.get("basic_time_step", 32))

    def getTime(self) -> float:
        return self._link.time

    def getDeviceNames(self) -> list[str]:
        return sorted([*self._info.get("devices", {}), "emitter", "receiver"])

    def getDevice(self, name: str):
        """The device called ``name``; an unknown name lists the available ones."""
        dev = self._devices.get(name)
        if dev is not None:
            return dev
        if name.startswith("emitter") or name.startswith("receiver"):
            if self._bus is None:
                raise RuntimeError(f"{self._name}: no bus for the {name!r} device")
            if name.startswith("emitter"):
                dev = Emitter(self._bus, name, node=self._name, outbox=self._outbox)
                self._emitters.append(dev)
            else:
                dev = Receiver(self._bus, name, node=self._name,
                               queued=self._outbox is not None)
                self._receivers.append(dev)
        else:
            spec = self._info.get("devices", {}).get(name)
            if spec is None:
                names = ", ".join(repr(n) for n in self.getDeviceNames())
                raise DeviceNotFoundError(f"robot {self._name!r} has no device {name!r}; "
                                          f"its devices: {names}")
            dev = KINDS.get(spec["kind"], Device)(self, name, spec)
        self._devices[name] = dev
        return dev

    # Webots' per-kind getters of old (R2020a and before), as deepbots 0.1 code calls them
    def getEmitter(self, name: str):
        return self.getDevice(name)

    getReceiver = getMotor = getPositionSensor = getDistanceSensor = getEmitter
    getGPS = getCompass = getLidar = getTouchSensor = getCamera = getEmitter
    getInertialUnit = getGyro = getAccelerometer = getEmitter

    def step(self, duration: int | None = None) -> int:
        """Send the pending commands, advance ``duration`` ms; -1 when the simulation ends."""
        ms = int(self.getBasicTimeStep()) if duration is None else int(duration)
        cmd = {k: v for k, v in self._pending.items() if v}
        self._pending = {"motors": {}, "enable": {}}
        radio = None
        if self._outbox:
            radio, self._outbox[:] = list(self._outbox), []
        obs = self._link.step(ms, cmd, radio)
        if obs is None:
            return -1
        self._readings = obs
        episode, k = self._link.episode, self._link.k
        for e in self._emitters:
            e.episode, e.step = episode, k
        for r in self._receivers:
            r.episode = episode
            if self._link.inbound:
                r.deliver(self._link.inbound, None, f"the step link of {self._name!r}")
        return 0

    # --- zenbots additions ---------------------------------------------------------------
    @property
    def episode(self) -> int:
        return self._link.episode

    def wait_for_packet(self, receiver: Receiver, timeout: float | None = None) -> bool:
        """Block until ``receiver`` holds a packet (True), or until the supervisor starts a
        new episode or ends the simulation (False). Without ``timeout`` it waits as long as
        the supervisor lives. Raises :class:`~transport.PeerDiedError` or
        :class:`~transport.PeerTimeoutError`."""
        def arrived() -> bool | None:
            if receiver.getQueueLength():  # delivers what has arrived, notices too
                return True
            if self._link.has_notice() or self._peer is None:
                return False  # a new episode or the end; on the local link nothing comes
            return None

        if timeout is None and self._peer is None:
            return bool(arrived())
        return wait_until(self._bus, arrived, timeout, self._peer,
                          lambda t: f"robot {self._name!r}: no packet on {receiver.key} and "
                                    f"no notice from the supervisor within {t:g} s")

    def close(self) -> None:
        for r in self._receivers:
            r.disable()
        if self._owns_bus and self._bus is not None:
            self._bus.close()
            self._owns_bus = False

    def __enter__(self) -> Robot:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"Robot({self._name!r}, t={self.getTime():.3f} s)"


__all__ = ["SUPERVISOR", "DeviceNotFoundError", "Robot", "config_from_environment", "hosted",
           "hosting"]

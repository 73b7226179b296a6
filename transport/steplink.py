"""The lockstep link between robot controllers and the simulator, as Webots' synchronous mode.

A controller's ``step(ms, commands)`` sends the actuator commands set since its last
step, then blocks until the simulator has advanced by ``ms`` and returns the new sensor
readings (or ``None`` when the simulation has ended, for ``Robot.step`` to return -1).
The simulator advances only when every controller has sent its commands.

Messages are JSON objects with exact floats (``repr``) and no NaN or inf:

- controller -> simulator on ``<prefix>/step/<robot>/cmd``:
  ``{"e": episode, "s": step, "ms": ms, "cmd": {...}}``
- simulator -> controller on ``<prefix>/step/<robot>/obs``:
  ``{"e": episode, "s": step, "t": time_s, "obs": {...}, "end": false}``

Each reply echoes the step number of the command it answers, so a stale or duplicated
message is recognised and dropped; a message of an earlier episode is never delivered.
Two implementations share the interface: :class:`LocalStepLink` (one process, no
zenoh) and :class:`ZenohStepClient` / :class:`ZenohStepServer`.
"""

from __future__ import annotations

import collections
import json
import threading
import time
from collections.abc import Callable

from transport.codec import MAX_PAYLOAD
from transport.errors import MalformedMessageError, PeerTimeoutError

Advance = Callable[[dict[str, dict], int], dict[str, dict]]  # (commands by robot, ms) -> obs


def encode_message(obj: dict) -> bytes:
    try:
        return json.dumps(obj, allow_nan=False, separators=(",", ":")).encode("utf-8")
    except ValueError as e:
        raise MalformedMessageError(f"cannot send {obj!r:.80}: {e}") from None


def decode_message(data: bytes, where: str, required: tuple[str, ...]) -> dict:
    if len(data) > MAX_PAYLOAD:
        raise MalformedMessageError(f"message on {where} of {len(data)} bytes exceeds "
                                    f"{MAX_PAYLOAD}")
    try:
        obj = json.loads(data.decode("utf-8"), parse_constant=_reject_constant)
    except (UnicodeDecodeError, json.JSONDecodeError, ValueError) as e:
        raise MalformedMessageError(f"message on {where} is not valid JSON text: {e}") from None
    if not isinstance(obj, dict) or any(k not in obj for k in required):
        raise MalformedMessageError(f"message on {where} lacks the fields {required}: "
                                    f"{data[:80]!r}")
    if not (isinstance(obj["e"], int) and isinstance(obj["s"], int)):
        raise MalformedMessageError(f"message on {where}: episode and step must be integers")
    return obj


def _reject_constant(name: str):
    raise ValueError(f"{name} is not a finite number")


class LocalStepLink:
    """Controller side in the simulator's own process: ``step`` advances directly."""

    def __init__(self, advance: Advance, robot: str):
        self.advance, self.robot = advance, robot
        self.ended = False

    def step(self, ms: int, commands: dict) -> dict | None:
        if self.ended:
            return None
        return self.advance({self.robot: commands}, ms).get(self.robot)


class _Inbox:
    """Messages from one key, decoded and validated in the zenoh callback."""

    def __init__(self, bus, key: str, required: tuple[str, ...]):
        self.key, self.required = key, required
        self.items: collections.deque[dict] = collections.deque()
        self.rejected = 0
        self.errors: collections.deque[str] = collections.deque(maxlen=16)
        self.cond = threading.Condition()
        self.unsubscribe = bus.subscribe(key, self._on)

    def _on(self, data: bytes, key: str) -> None:
        try:
            msg = decode_message(data, key, self.required)
        except MalformedMessageError as e:
            self.rejected += 1
            self.errors.append(str(e))
            return
        with self.cond:
            self.items.append(msg)
            self.cond.notify_all()

    def take(self, accept: Callable[[dict], bool], timeout: float, peer=None,
             what: str = "") -> dict:
        """Pop the first message that ``accept`` takes, dropping the ones it refuses."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while True:
                while self.items:
                    msg = self.items.popleft()
                    if accept(msg):
                        return msg
                if peer is not None:
                    peer.check()
                left = deadline - time.monotonic()
                if left <= 0:
                    raise PeerTimeoutError(f"no {what} on {self.key} within {timeout:g} s "
                                           "(peer hung or stopped?)")
                self.cond.wait(min(left, 0.05))


class ZenohStepClient:
    """Controller side over zenoh."""

    def __init__(self, bus, robot: str, timeout: float = 10.0, peer=None):
        self.bus, self.robot, self.timeout, self.peer = bus, robot, timeout, peer
        base = f"{bus.prefix}/step/{robot}"
        self.cmd_key, self.obs_key = f"{base}/cmd", f"{base}/obs"
        self.inbox = _Inbox(bus, self.obs_key, ("e", "s", "obs"))
        self.episode = 0
        self.seq = 0
        self.stale = 0
        self.time = 0.0

    def step(self, ms: int, commands: dict) -> dict | None:
        self.seq += 1
        self.bus.put(self.cmd_key, encode_message(
            {"e": self.episode, "s": self.seq, "ms": ms, "cmd": commands}))

        def accept(msg: dict) -> bool:
            if msg["s"] != self.seq or msg["e"] < self.episode:
                self.stale += 1
                return False
            return True

        msg = self.inbox.take(accept, self.timeout, self.peer, "sensor readings")
        self.episode, self.time = msg["e"], msg.get("t", 0.0)
        return None if msg.get("end") else msg["obs"]


class ZenohStepServer:
    """Simulator side over zenoh: waits for every controller, advances, replies."""

    def __init__(self, bus, robots: list[str], timeout: float = 10.0, peers=None):
        self.bus, self.robots, self.timeout = bus, list(robots), timeout
        self.peers = peers or {}
        self.inboxes = {r: _Inbox(bus, f"{bus.prefix}/step/{r}/cmd", ("e", "s", "ms", "cmd"))
                        for r in self.robots}
        self.episode = 0
        self.last: dict[str, int] = {}

    def wait_commands(self) -> dict[str, dict]:
        """The next command message of each robot (stale or repeated ones are dropped)."""
        out = {}
        for r in self.robots:
            last = self.last.get(r, 0)
            out[r] = self.inboxes[r].take(lambda m, last=last: m["s"] > last, self.timeout,
                                          self.peers.get(r), f"commands from {r!r}")
            self.last[r] = out[r]["s"]
        return out

    def reply(self, robot: str, step: int, obs: dict, time_s: float = 0.0,
              end: bool = False) -> None:
        self.bus.put(f"{self.bus.prefix}/step/{robot}/obs", encode_message(
            {"e": self.episode, "s": step, "t": time_s, "obs": obs, "end": end}))

    def serve(self, advance: Advance) -> bool:
        """One lockstep round; returns False once a controller has been told the end."""
        msgs = self.wait_commands()
        ms = max(m["ms"] for m in msgs.values())
        obs = advance({r: m["cmd"] for r, m in msgs.items()}, ms)
        for r, m in msgs.items():
            self.reply(r, m["s"], obs.get(r, {}), end=obs.get(r) is None)
        return all(obs.get(r) is not None for r in msgs)

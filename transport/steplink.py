"""The lockstep link between robot controllers and the simulator, as Webots' synchronous mode.

A controller's ``step(ms, commands)`` sends the actuator commands set since its last
step, then blocks until the simulator has advanced by ``ms`` and returns the new sensor
readings (or ``None`` when the simulation has ended, for ``Robot.step`` to return -1).
The simulator advances only when every controller has sent its commands.

Messages are JSON objects with exact floats (``repr``) and no NaN or inf:

- controller -> simulator on ``<prefix>/step/<robot>/cmd``:
  ``{"e": episode, "s": seq, "ms": ms, "cmd": {...}}``
- simulator -> controller on ``<prefix>/step/<robot>/obs``, by ``kind``:

  - ``hello``: ``{"info": {...}}`` once the controller is seen (its devices, time step);
  - ``step`` / ``reset``: ``{"s": seq, "k": sim step, "t": time_s, "obs": {...}}``, the
    answer to command ``seq`` after advancing (``step``) or after a world reset (``reset``);
  - ``episode``: episode ``e`` has begun; the controller's next command joins it;
  - ``end``: the simulation is over; ``step`` returns ``None`` (``Robot.step`` -1).

Each answer echoes the number of the command it answers, so a stale or duplicated
message is recognised and dropped, and a command of an earlier episode is never
executed after a reset. A command dropped that way is sent again under the new episode,
so no command is lost.
Two implementations share the interface: :class:`LocalStepLink` (one process, no
zenoh) and :class:`ZenohStepClient` / :class:`ZenohStepServer`.
"""

from __future__ import annotations

import collections
import json
import threading
from collections.abc import Callable

from transport.codec import MAX_PAYLOAD
from transport.errors import MalformedMessageError
from transport.waiting import wait_until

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

    def __init__(self, advance: Advance, robot: str,
                 clock: Callable[[], tuple[int, float]] | None = None):
        self.advance, self.robot, self.clock = advance, robot, clock
        self.ended = False
        self.episode = self.k = 0
        self.time = 0.0

    def step(self, ms: int, commands: dict) -> dict | None:
        if self.ended:
            return None
        obs = self.advance({self.robot: commands}, ms).get(self.robot)
        if self.clock is not None:
            self.k, self.time = self.clock()
        return obs

    def has_notice(self) -> bool:
        return self.ended


class _Inbox:
    """Messages from one key, decoded and validated in the zenoh callback."""

    def __init__(self, bus, key: str, required: tuple[str, ...]):
        self.bus, self.key, self.required = bus, key, required
        self.items: collections.deque[dict] = collections.deque()
        self.rejected = 0
        self.errors: collections.deque[str] = collections.deque(maxlen=16)
        self.cond = threading.RLock()  # the queue is shared with the delivering thread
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

    def take(self, accept: Callable[[dict], bool], timeout: float | None, peer=None,
             what: str = "", hint: str | None = None) -> dict:
        """Pop the first message that ``accept`` takes, dropping the ones it refuses.

        ``timeout=None`` waits as long as ``peer`` lives (its death still ends the wait).
        """
        def first() -> dict | None:
            with self.cond:
                while self.items:
                    msg = self.items.popleft()
                    if accept(msg):
                        return msg
            return None

        hint = hint or f"peer {getattr(peer, 'name', '?')!r} hung or stopped?"
        return wait_until(self.bus, first, timeout, peer,
                          lambda t: f"no {what} on {self.key} within {t:g} s ({hint})")


class ZenohStepClient:
    """Controller side over zenoh. With ``timeout=None`` a step waits as long as the
    simulator lives: it may pause to learn or evaluate."""

    def __init__(self, bus, robot: str, timeout: float | None = 10.0, peer=None):
        self.bus, self.robot, self.timeout, self.peer = bus, robot, timeout, peer
        base = f"{bus.prefix}/step/{robot}"
        self.cmd_key, self.obs_key = f"{base}/cmd", f"{base}/obs"
        self.inbox = _Inbox(bus, self.obs_key, ("e", "s"))
        self.episode = self.seq = self.k = self.stale = 0
        self.time = 0.0
        self.ended = False

    def hello(self, timeout: float | None = None) -> dict:
        """Wait for the simulator's hello and return its ``info``."""
        msg = self.inbox.take(lambda m: m.get("kind") == "hello", timeout or self.timeout,
                              self.peer, "hello from the supervisor",
                              "is it running with this run id, at a reachable endpoint, with "
                              "matching TLS certificates and user/password?")
        return msg.get("info", {})

    def _notice(self, msg: dict) -> bool:
        kind = msg.get("kind")
        return kind == "end" or (kind == "episode" and msg["e"] > self.episode)

    def has_notice(self) -> bool:
        """Whether a new-episode or end notice is waiting."""
        with self.inbox.cond:
            return self.ended or any(self._notice(m) for m in self.inbox.items)

    def _absorb(self, msg: dict) -> None:
        if msg.get("kind") == "end":
            self.ended = True
        else:
            self.episode = msg["e"]

    def step(self, ms: int, commands: dict) -> dict | None:
        with self.inbox.cond:  # notices that came while the controller was elsewhere
            while self.inbox.items:
                msg = self.inbox.items.popleft()
                if self._notice(msg):
                    self._absorb(msg)
                else:
                    self.stale += 1

        def accept(msg: dict) -> bool:
            if self._notice(msg):
                return True
            if msg.get("kind") in ("step", "reset") and msg["s"] == self.seq \
                    and msg["e"] >= self.episode:
                return True
            self.stale += 1
            return False

        while not self.ended:
            self.seq += 1
            self.bus.put(self.cmd_key, encode_message(
                {"e": self.episode, "s": self.seq, "ms": ms, "cmd": commands}))
            msg = self.inbox.take(accept, self.timeout, self.peer, "sensor readings")
            if self._notice(msg):
                self._absorb(msg)  # a new episode: send the same commands in it
                continue
            if not isinstance(msg.get("obs"), dict):
                raise MalformedMessageError(f"reply on {self.obs_key} has no 'obs' object")
            self.episode, self.k, self.time = msg["e"], msg.get("k", 0), msg.get("t", 0.0)
            return msg["obs"]
        return None


class ZenohStepServer:
    """Simulator side over zenoh: waits for every controller, advances, replies."""

    def __init__(self, bus, robots: list[str], timeout: float = 10.0, peers=None):
        self.bus, self.robots, self.timeout = bus, list(robots), timeout
        self.peers = peers or {}
        self.inboxes = {r: _Inbox(bus, f"{bus.prefix}/step/{r}/cmd", ("e", "s", "ms", "cmd"))
                        for r in self.robots}
        self.episode = 0
        self.last: dict[str, int] = {}

    def _send(self, robot: str, msg: dict) -> None:
        self.bus.put(f"{self.bus.prefix}/step/{robot}/obs", encode_message(msg))

    def hello(self, robot: str, info: dict) -> None:
        self._send(robot, {"kind": "hello", "e": self.episode, "s": 0, "info": info})

    def begin_episode(self, episode: int) -> None:
        """Tell every controller that ``episode`` has begun; older commands are dropped."""
        self.episode = int(episode)
        for r in self.robots:
            self._send(r, {"kind": "episode", "e": self.episode, "s": self.last.get(r, 0)})

    def end(self) -> None:
        for r in self.robots:
            self._send(r, {"kind": "end", "e": self.episode, "s": self.last.get(r, 0)})

    def wait_commands(self) -> dict[str, dict]:
        """The next command of each robot in this episode (stale ones are dropped)."""
        out = {}
        for r in self.robots:
            last = self.last.get(r, 0)
            out[r] = self.inboxes[r].take(
                lambda m, last=last: m["s"] > last and m["e"] >= self.episode, self.timeout,
                self.peers.get(r), f"commands from {r!r}")
            self.last[r] = out[r]["s"]
        return out

    def reply(self, robot: str, step: int, obs: dict, time_s: float = 0.0,
              end: bool = False, kind: str = "step", k: int = 0) -> None:
        if end:
            self._send(robot, {"kind": "end", "e": self.episode, "s": step})
        else:
            self._send(robot, {"kind": kind, "e": self.episode, "s": step, "k": k,
                               "t": time_s, "obs": obs})

    def serve(self, advance: Advance, ms: int | None = None, kind: str = "step",
              clock: Callable[[], tuple[int, float]] | None = None) -> bool:
        """One lockstep round: every robot's next command, ``advance`` by ``ms`` (default:
        the longest step asked for; 0 is a ``reset`` round that only senses), one reply
        each, stamped with ``clock()`` (sim step, time). Returns False once a controller
        has been told the end (``advance`` gave it no readings)."""
        msgs = self.wait_commands()
        ms = max(m["ms"] for m in msgs.values()) if ms is None else ms
        obs = advance({r: m["cmd"] for r, m in msgs.items()}, ms)
        k, t = clock() if clock is not None else (0, 0.0)
        for r, m in msgs.items():
            self.reply(r, m["s"], obs.get(r, {}), t, end=obs.get(r) is None, kind=kind, k=k)
        return all(obs.get(r) is not None for r in msgs)

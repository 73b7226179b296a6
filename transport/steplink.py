"""The lockstep link between robot controllers and the simulator, as Webots' synchronous mode.

A controller's ``step(ms, commands)`` sends the actuator commands set since its last
step, then blocks until the simulator has advanced by ``ms`` and returns the new sensor
readings (or ``None`` when the simulation has ended, for ``Robot.step`` to return -1).
The simulator advances only when every controller has sent its commands.

Messages are JSON objects with exact floats (``repr``) and no NaN or inf:

- controller -> simulator on ``<prefix>/step/<robot>/cmd``:
  ``{"e": episode, "s": seq, "ms": ms, "cmd": {...}}``, with Webots' stepping also
  ``"radio": [frame, ...]``, the radio frames its emitters queued since its last step
  (base64 of :mod:`transport.codec` frames);
- simulator -> controller on ``<prefix>/step/<robot>/obs``, by ``kind``:

  - ``hello``: ``{"info": {...}}`` once the controller is seen (its devices, time step);
  - ``step`` / ``reset``: ``{"s": seq, "k": sim step, "t": time_s, "obs": {...}}``, the
    answer to command ``seq`` after advancing (``step``) or after a world reset (``reset``);
    with Webots' stepping also ``"radio"``, the frames the step carried to this robot;
  - ``episode``: episode ``e`` has begun; the controller's next command joins it;
  - ``end``: the simulation is over; ``step`` returns ``None`` (``Robot.step`` -1).

Each answer echoes the number of the command it answers, so a stale or duplicated
message is recognised and dropped, and a command of an earlier episode is never
executed after a reset. A command dropped that way is sent again under the new episode,
so no command is lost.

Every message is validated field by field on arrival (:func:`check_command`,
:func:`check_reply`): types (a bool is not an int), ``ms`` a positive multiple of the
basic step within ``max_ms``, sequence numbers within a window of the last one, an
episode that is not the future. A bad one is counted, logged at a bounded rate and
dropped; it never raises into the env or the robot. A controller whose own code fails
sends ``{"e", "s", "error": text}`` before it exits, and the simulator raises
:class:`ControllerError` with that text.
Two implementations share the interface: :class:`LocalStepLink` (one process, no
zenoh) and :class:`ZenohStepClient` / :class:`ZenohStepServer`.
"""

from __future__ import annotations

import base64
import binascii
import collections
import json
import logging
import math
import re
import threading
from collections.abc import Callable

from transport.codec import MAX_PAYLOAD
from transport.errors import MalformedMessageError, PeerDiedError
from transport.rejects import Rejects
from transport.waiting import wait_until

Advance = Callable[[dict[str, dict], int], dict[str, dict]]  # (commands by robot, ms) -> obs
log = logging.getLogger("zenbots.transport")
SEQ_WINDOW = 1_000  # a command may skip at most this many numbers (resends after a reset)
MAX_SEQ = 2**53  # sequence numbers and episodes stay exact in every JSON reader
REPLY_KINDS = ("hello", "step", "reset", "episode", "end")
PROTOCOL = 2  # the step link's message schema; the hello carries it, a mismatch is named
MAX_DEPTH = 16  # JSON nesting a step-link message may have (zenbots' own use 4 levels)
_TOKENS = re.compile(rb'"(?:[^"\\]|\\.)*"|[\[\]{}]')  # strings (skipped) and brackets
MAX_QUEUED_BYTES = 32 << 20  # what one key's messages may hold while waiting to be read
MAX_FRAMES = 256  # radio frames one step may carry each way (a receiver's queue size)


class ControllerError(PeerDiedError):
    """A robot controller's own code raised; the message carries its first line.
    ``announced``: the process that caught it has already printed it (see
    :func:`transport.errors.quiet_reactions`)."""

    def __init__(self, message: str, robot: str | None = None):
        super().__init__(message)
        self.robot = robot
        self.announced = False


def _int(obj: dict, name: str, where: str, low: int = 0, high: int = MAX_SEQ) -> int:
    v = obj.get(name)
    if not (type(v) is int and low <= v <= high):
        raise MalformedMessageError(f"message on {where}: {name}={v!r:.40} is not an int in "
                                    f"[{low}, {high}]")
    return v


def _number(v) -> bool:
    # an int beyond a float's range would raise OverflowError in isfinite: not a number here
    return (type(v) is float and math.isfinite(v)) or (type(v) is int and abs(v) <= 2**53)


def _radio(msg: dict, where: str) -> None:
    """Decode a message's ``radio`` field in place: a list of base64 frames to bytes."""
    frames = msg.get("radio")
    if frames is None:
        return
    if not (isinstance(frames, list) and len(frames) <= MAX_FRAMES
            and all(isinstance(f, str) for f in frames)):
        raise MalformedMessageError(f"message on {where}: radio must be a list of at most "
                                    f"{MAX_FRAMES} base64 str")
    try:
        msg["radio"] = [base64.b64decode(f, validate=True) for f in frames]
    except (binascii.Error, ValueError) as e:
        raise MalformedMessageError(f"message on {where}: a radio frame is not base64: "
                                    f"{e}") from None


def encode_frames(frames: list[bytes]) -> list[str]:
    """Radio frames for a step-link message's ``radio`` field."""
    return [base64.b64encode(f).decode("ascii") for f in frames]


def check_command(msg: dict, where: str, basic_ms: int | None = None,
                  max_ms: int | None = None) -> dict:
    """A controller's command message, validated (the content of ``cmd`` is the
    server's ``check_cmd``'s to judge); raises MalformedMessageError."""
    _int(msg, "e", where)
    _int(msg, "s", where, 1)
    if "error" in msg:
        if not isinstance(msg["error"], str):
            raise MalformedMessageError(f"message on {where}: error must be a str")
        return msg
    ms = msg.get("ms")
    if max_ms and type(ms) is int and ms > max_ms:
        raise MalformedMessageError(f"message on {where}: ms={ms} is longer than the "
                                    f"world allows ({max_ms} ms; a world file's [simulation] "
                                    "max_step_ms allows more)")
    ms = _int(msg, "ms", where, 1, max_ms or MAX_SEQ)
    if basic_ms and ms % basic_ms:
        raise MalformedMessageError(f"message on {where}: ms={ms} is not a multiple of the "
                                    f"basic time step {basic_ms} ms")
    if not isinstance(msg.get("cmd"), dict):
        raise MalformedMessageError(f"message on {where}: cmd must be an object")
    _radio(msg, where)
    return msg


def check_reply(msg: dict, where: str) -> dict:
    """A simulator message to a controller, validated; raises MalformedMessageError."""
    _int(msg, "e", where)
    _int(msg, "s", where)
    kind = msg.get("kind")
    if kind not in REPLY_KINDS:
        raise MalformedMessageError(f"message on {where}: kind={kind!r:.40} is not one of "
                                    f"{', '.join(REPLY_KINDS)}")
    if kind in ("step", "reset"):
        if not isinstance(msg.get("obs"), dict):
            raise MalformedMessageError(f"message on {where}: a {kind} reply needs an 'obs' "
                                        "object")
        _int(msg, "k", where)
        if not _number(msg.get("t", 0.0)):
            raise MalformedMessageError(f"message on {where}: t must be a finite number")
    if kind == "hello" and not isinstance(msg.get("info", {}), dict):
        raise MalformedMessageError(f"message on {where}: hello info must be an object")
    _radio(msg, where)
    return msg


def encode_message(obj: dict) -> bytes:
    try:
        return _ENCODER.encode(obj).encode("utf-8")
    except ValueError as e:
        raise MalformedMessageError(f"cannot send {obj!r:.80}: {e}") from None


def decode_message(data: bytes, where: str, required: tuple[str, ...]) -> dict:
    if len(data) > MAX_PAYLOAD:
        raise MalformedMessageError(f"message on {where} of {len(data)} bytes exceeds "
                                    f"{MAX_PAYLOAD}")
    data = bytes(data)
    depth = _depth(data)
    if depth > MAX_DEPTH:
        raise MalformedMessageError(f"message on {where} nests {depth} levels deep, more than "
                                    f"{MAX_DEPTH}")
    try:
        obj = _DECODER.decode(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError, RecursionError, MemoryError, TypeError) as e:
        raise MalformedMessageError(f"message on {where} is not valid JSON text: "
                                    f"{type(e).__name__}: {str(e)[:120]}") from None
    if not isinstance(obj, dict) or not obj.keys() >= set(required):
        raise MalformedMessageError(f"message on {where} lacks the fields {required}: "
                                    f"{data[:80]!r}")
    _int(obj, "e", where)
    _int(obj, "s", where)
    return obj


def _depth(data: bytes) -> int:
    """The deepest bracket nesting of JSON text, strings skipped; checked before parsing,
    so that no nesting bomb reaches the recursive parser. Cheap for zenbots' messages:
    text with few brackets cannot be deep."""
    if data.count(b"[") + data.count(b"{") <= MAX_DEPTH:
        return 0
    depth = deepest = 0
    for m in _TOKENS.finditer(data):
        c = m.group()
        if c in (b"[", b"{"):
            depth += 1
            if depth > deepest:
                deepest = depth
                if deepest > MAX_DEPTH:
                    return deepest
        elif c in (b"]", b"}"):
            depth -= 1
    return deepest


def _reject_constant(name: str):
    raise ValueError(f"{name} is not a finite number")


# made once: json.dumps and json.loads build a new coder on every call given options
_ENCODER = json.JSONEncoder(allow_nan=False, separators=(",", ":"))
_DECODER = json.JSONDecoder(parse_constant=_reject_constant)


class LocalStepLink:
    """Controller side in the simulator's own process: ``step`` advances directly."""

    def __init__(self, advance: Advance, robot: str,
                 clock: Callable[[], tuple[int, float]] | None = None):
        self.advance, self.robot, self.clock = advance, robot, clock
        self.ended = False
        self.episode = self.k = 0
        self.time = 0.0
        self.inbound: list[bytes] = []  # no radio crosses the local link

    def step(self, ms: int, commands: dict, radio: list[bytes] | None = None) -> dict | None:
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

    def __init__(self, bus, key: str, required: tuple[str, ...],
                 check: Callable[[dict, str], dict] | None = None, limit: int = 4096):
        self.bus, self.key, self.required, self.check = bus, key, required, check
        self.items: collections.deque[dict] = collections.deque()
        self.sizes: collections.deque[int] = collections.deque()  # bytes of each item
        config = getattr(bus, "config", None)  # a ZenohBus's TransportConfig sets both
        self.limit = getattr(config, "queue_messages", limit)  # a flood cannot grow the
        self.byte_limit = getattr(config, "queue_bytes", MAX_QUEUED_BYTES)  # queue unbounded
        self.bytes = 0
        self.rejects = Rejects(log, f"step link {key}")
        self.cond = threading.RLock()  # the queue is shared with the delivering thread
        self.unsubscribe = bus.subscribe(key, self._on)

    @property
    def rejected(self) -> int:
        return self.rejects.count

    @property
    def errors(self) -> collections.deque[str]:
        return self.rejects.errors

    def _on(self, data: bytes, key: str) -> None:
        try:
            msg = decode_message(data, key, self.required)
            if self.check is not None:
                self.check(msg, key)
        except MalformedMessageError as e:
            self.rejects(e, "bad")
            return
        with self.cond:
            while self.items and (len(self.items) >= self.limit
                                  or self.bytes + len(data) > self.byte_limit):
                self.rejects(f"{key}: more than {self.limit} messages or "
                             f"{self.byte_limit:,} bytes waiting; dropped the oldest", "full")
                self.pop_oldest()
            self.items.append(msg)
            self.sizes.append(len(data))
            self.bytes += len(data)

    def pop_oldest(self) -> dict:
        self.bytes -= self.sizes.popleft()
        return self.items.popleft()

    def take(self, accept: Callable[[dict], bool], timeout: float | None, peer=None,
             what: str = "", hint: str | None = None) -> dict:
        """Pop the first message that ``accept`` takes, dropping the ones it refuses.

        ``timeout=None`` waits as long as ``peer`` lives (its death still ends the wait).
        """
        def first() -> dict | None:
            with self.cond:
                while self.items:
                    msg = self.pop_oldest()
                    if accept(msg):
                        return msg
            return None

        if timeout is not None or peer is not None:  # else wait_until names the mistake
            value = first()  # what has come already: no wait, and no message built
            if value is not None:
                return value

        def late(t: float) -> str:
            why = hint or f"peer {getattr(peer, 'name', '?')!r} hung or stopped?"
            return f"no {what} on {self.key} within {t:g} s ({why})"
        return wait_until(self.bus, first, timeout, peer, late)


class ZenohStepClient:
    """Controller side over zenoh. With ``timeout=None`` a step waits as long as the
    simulator lives: it may pause to learn or evaluate."""

    def __init__(self, bus, robot: str, timeout: float | None = 10.0, peer=None):
        self.bus, self.robot, self.timeout, self.peer = bus, robot, timeout, peer
        base = f"{bus.prefix}/step/{robot}"
        self.cmd_key, self.obs_key = f"{base}/cmd", f"{base}/obs"
        self.inbox = _Inbox(bus, self.obs_key, ("e", "s", "kind"), check_reply)
        self.episode = self.seq = self.k = self.stale = 0
        self.time = 0.0
        self.ended = False
        self.inbound: list[bytes] = []  # the radio frames the last step brought

    def hello(self, timeout: float | None = None) -> dict:
        """Wait for the simulator's hello and return its ``info``."""
        msg = self.inbox.take(lambda m: m.get("kind") == "hello", timeout or self.timeout,
                              self.peer, "hello from the supervisor",
                              "is it running with this run id, at a reachable endpoint, with "
                              "matching TLS certificates and user/password?")
        if msg.get("protocol") != PROTOCOL:
            raise MalformedMessageError(
                f"the supervisor on {self.obs_key} speaks step-link protocol "
                f"{msg.get('protocol', 1)!r}, this controller {PROTOCOL}: install the same "
                "zenbots version on both sides")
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

    def step(self, ms: int, commands: dict, radio: list[bytes] | None = None) -> dict | None:
        """``radio``: frames to carry to the simulator (Webots' stepping); the frames the
        step brought back are in :attr:`inbound` afterwards."""
        self.inbound = []
        frames = encode_frames(radio) if radio else None
        with self.inbox.cond:  # notices that came while the controller was elsewhere
            while self.inbox.items:
                msg = self.inbox.pop_oldest()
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
            msg = {"e": self.episode, "s": self.seq, "ms": ms, "cmd": commands}
            if frames:
                msg["radio"] = frames
            self.bus.put(self.cmd_key, encode_message(msg))
            msg = self.inbox.take(accept, self.timeout, self.peer, "sensor readings")
            if self._notice(msg):
                self._absorb(msg)  # a new episode: send the same commands in it; the
                frames = None      # packets of the old one are not carried into it
                continue
            self.episode, self.k, self.time = msg["e"], msg["k"], float(msg.get("t", 0.0))
            self.inbound = msg.get("radio", [])
            return msg["obs"]
        return None

    def fail(self, error: BaseException) -> None:
        """Tell the simulator that this controller's own code raised ``error``."""
        first = (str(error).strip().splitlines() or [""])[0][:300]
        text = f"{type(error).__name__}: {first}" if first else type(error).__name__
        self.seq += 1
        self.bus.put(self.cmd_key, encode_message({"e": self.episode, "s": self.seq,
                                                   "error": text}))


class ZenohStepServer:
    """Simulator side over zenoh: waits for every controller, advances, replies."""

    def __init__(self, bus, robots: list[str], timeout: float = 10.0, peers=None,
                 basic_ms: int | None = None, max_ms: int | None = None,
                 check_cmd: Callable[[str, dict], None] | None = None,
                 hint: str | None = None):
        """``hint``: what a timeout waiting for a robot's commands adds to its message.
        ``basic_ms`` / ``max_ms``: a command's step must be a multiple of the one and at
        most the other; ``check_cmd(robot, cmd)`` raises MalformedMessageError on a
        command the simulator cannot apply."""
        self.bus, self.robots, self.timeout = bus, list(robots), timeout
        self.peers = peers or {}

        def checker(robot: str) -> Callable[[dict, str], dict]:
            def check(m: dict, key: str) -> dict:
                check_command(m, key, basic_ms, max_ms)
                if check_cmd is not None and "error" not in m:
                    try:
                        check_cmd(robot, m["cmd"])
                    except MalformedMessageError as e:
                        raise MalformedMessageError(f"message on {key}: {e}") from None
                return m
            return check

        self.inboxes = {r: _Inbox(bus, f"{bus.prefix}/step/{r}/cmd", ("e", "s"), checker(r))
                        for r in self.robots}
        self.episode = 0
        self.last: dict[str, int] = {}
        self.hint = hint
        self._obs_keys = {r: f"{bus.prefix}/step/{r}/obs" for r in self.robots}
        self._waits = {r: (f"commands from {r!r}",
                           hint and f"robot {r!r} hung or stopped, or {hint}")
                       for r in self.robots}

    def _send(self, robot: str, msg: dict) -> None:
        key = self._obs_keys.get(robot) or f"{self.bus.prefix}/step/{robot}/obs"
        self.bus.put(key, encode_message(msg))

    def hello(self, robot: str, info: dict) -> None:
        self._send(robot, {"kind": "hello", "e": self.episode, "s": 0, "info": info,
                           "protocol": PROTOCOL})

    def begin_episode(self, episode: int) -> None:
        """Tell every controller that ``episode`` has begun; older commands are dropped."""
        self.episode = int(episode)
        for r in self.robots:
            self._send(r, {"kind": "episode", "e": self.episode, "s": self.last.get(r, 0)})

    def end(self) -> None:
        for r in self.robots:
            self._send(r, {"kind": "end", "e": self.episode, "s": self.last.get(r, 0)})

    def wait_commands(self) -> dict[str, dict]:
        """The next command of each robot in this episode (stale ones are dropped, ones
        from the future or too far ahead rejected). Raises :class:`ControllerError` when
        a controller reports that its own code failed."""
        out = {}
        for r in self.robots:
            last, inbox = self.last.get(r, 0), self.inboxes[r]

            def accept(m: dict, last=last, inbox=inbox) -> bool:
                if m["e"] > self.episode or m["s"] > last + SEQ_WINDOW:
                    inbox.rejects(f"{inbox.key}: command (episode {m['e']}, number {m['s']}) "
                                  f"is ahead of the run (episode {self.episode}, last "
                                  f"{last})", "ahead")
                    return False
                return m["s"] > last and (m["e"] == self.episode or "error" in m)

            out[r] = inbox.take(accept, self.timeout, self.peers.get(r), *self._waits[r])
            if "error" in out[r]:
                raise ControllerError(f"robot {r!r}: its controller failed: {out[r]['error']}",
                                      robot=r)
            self.last[r] = out[r]["s"]
        return out

    def reported_failure(self, robot: str, poll: bool = True) -> str | None:
        """The failure robot ``robot``'s controller reported and no wait has read yet
        (a death between rounds, in its ``create_message``, is known by its report).
        ``poll``: deliver what has arrived first."""
        if poll:
            self.bus.poll()
        inbox = self.inboxes.get(robot)
        if inbox is None:
            return None
        with inbox.cond:
            return next((m["error"] for m in inbox.items if "error" in m), None)

    def reply(self, robot: str, step: int, obs: dict, time_s: float = 0.0,
              end: bool = False, kind: str = "step", k: int = 0,
              radio: list[bytes] | None = None) -> None:
        if end:
            self._send(robot, {"kind": "end", "e": self.episode, "s": step})
        else:
            msg = {"kind": kind, "e": self.episode, "s": step, "k": k, "t": time_s,
                   "obs": obs}
            if radio:
                msg["radio"] = encode_frames(radio)
            self._send(robot, msg)

    def serve(self, advance: Advance, ms: int | None = None, kind: str = "step",
              clock: Callable[[], tuple[int, float]] | None = None,
              relay: Callable[[dict[str, list[bytes]]], dict[str, list[bytes]]] | None = None
              ) -> bool:
        """One lockstep round: every robot's next command, ``advance`` by ``ms`` (default:
        the longest step asked for; 0 is a ``reset`` round that only senses), one reply
        each, stamped with ``clock()`` (sim step, time). With Webots' stepping, ``relay``
        takes the radio frames each robot's command carried and returns the frames for
        each reply. Returns False once a controller has been told the end (``advance``
        gave it no readings)."""
        msgs = self.wait_commands()
        ms = max(m["ms"] for m in msgs.values()) if ms is None else ms
        obs = advance({r: m["cmd"] for r, m in msgs.items()}, ms)
        k, t = clock() if clock is not None else (0, 0.0)
        out = relay({r: m.get("radio", []) for r, m in msgs.items()}) if relay else {}
        for r, m in msgs.items():
            self.reply(r, m["s"], obs.get(r, {}), t, end=obs.get(r) is None, kind=kind, k=k,
                       radio=out.get(r))
        return all(obs.get(r) is not None for r in msgs)

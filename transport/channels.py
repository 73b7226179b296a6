"""Webots-style Emitter and Receiver over a bus (in-process or zenoh).

Packets travel on ``<prefix>/radio/<node>``, the sending node's own key, in the frame of
:mod:`transport.codec`, carrying the sender's node name, channel, episode id and step
number. A receiver hears ``<prefix>/radio/*`` and drops (and counts) a frame whose sender
field is not the node of the key it came on: in an authenticated run only that node may
publish on its key (:mod:`transport.auth`), so the sender is who the session is. As in
Webots, channel -1 broadcasts, a receiver on -1 hears every channel, and a node's
receivers never hear its own emitters.

Two deliveries, chosen by the owner (a robot's ``Robot``, the supervisor env):

- *direct* (zenbots' zero-delay lockstep): ``send`` publishes at once;
- *queued* (Webots' semantics): ``send`` appends the frame to the owner's ``outbox``, the
  step link carries it with the next step, and the receiving side hands it to
  :meth:`Receiver.deliver` when that step is over. A packet sent during step *t* is read
  after step *t + 1* returns, whatever the order of sends and steps in user code.

Receiver queue: bounded (``queue_size``, 256 by default). When it is full the *oldest*
packet is dropped and ``dropped`` counts it. Lockstep traffic never fills it. Packets of
an episode older than the receiver's ``episode`` are discarded on arrival and when the
episode advances, so no packet of an old episode is ever read after a reset. Malformed
frames are rejected on arrival: they are counted in ``rejected``, described in ``errors``
(key, sender and reason) and logged at a bounded rate, and the process goes on.
"""

from __future__ import annotations

import collections
import logging
import threading

from transport.codec import Packet, decode_packet, encode_packet
from transport.errors import MalformedMessageError
from transport.rejects import Rejects
from transport.waiting import wait_until

MAX_QUEUED_BYTES = 32 << 20  # the payloads a receiver's queue may hold
log = logging.getLogger("zenbots.transport")


def radio_key(prefix: str, node: str) -> str:
    """The key a node's emitters publish on (``_`` for a node without a name)."""
    if "/" in node or "*" in node or "$" in node:
        raise ValueError(f"node name {node!r}: may not hold '/', '*' or '$'")
    return f"{prefix}/radio/{node or '_'}"


class Emitter:
    """Sends packets stamped with ``episode`` and ``step``, which its owner keeps current.
    With an ``outbox`` (a list) the frames queue there for the step link to carry."""

    def __init__(self, bus, name: str = "emitter", channel: int = 0, node: str = "",
                 outbox: list[bytes] | None = None):
        self.bus, self.name, self.channel, self.node = bus, name, channel, node
        self.outbox = outbox
        self.key = radio_key(bus.prefix, node)
        self.episode = 0
        self.step = 0

    def setChannel(self, channel: int) -> None:
        self.channel = int(channel)

    def getChannel(self) -> int:
        return self.channel

    def send(self, data: bytes | str) -> int:
        """Send one packet; returns 1 as Webots does."""
        payload = data.encode("utf-8") if isinstance(data, str) else bytes(data)
        frame = encode_packet(Packet(self.episode, self.step, self.channel, payload,
                                     self.node))
        if self.outbox is not None:
            self.outbox.append(frame)
        else:
            self.bus.put(self.key, frame)
        return 1


class Receiver:
    """A bounded packet queue filled by the bus (during ``wait`` and ``getQueueLength``),
    or, when ``queued``, only by :meth:`deliver` at the end of a step."""

    def __init__(self, bus, name: str = "receiver", channel: int = 0, queue_size: int = 256,
                 node: str = "", queued: bool = False):
        self.bus, self.name, self.channel, self.node = bus, name, channel, node
        self.queued = queued
        self.key = f"{bus.prefix}/radio/*"
        self.queue: collections.deque[Packet] = collections.deque()
        self.queue_size = queue_size
        self.queue_bytes = getattr(getattr(bus, "config", None), "queue_bytes",
                                   MAX_QUEUED_BYTES)  # the session's setting, if it has one
        self.dropped = 0
        self.rejects = Rejects(log, f"receiver {name!r}" + (f" of {node!r}" if node else ""))
        self._episode = 0
        self._period = 0
        self._cond = threading.RLock()  # the queue is shared with the delivering thread
        self._unsubscribe = None

    # --- Webots API --------------------------------------------------------------
    def enable(self, sampling_period_ms: int) -> None:
        self._period = int(sampling_period_ms)
        if self._unsubscribe is None and not self.queued:
            self._unsubscribe = self.bus.subscribe(self.key, self._on_frame)

    def disable(self) -> None:
        self._period = 0
        if self._unsubscribe is not None:
            self._unsubscribe()
            self._unsubscribe = None

    def getSamplingPeriod(self) -> int:
        return self._period

    def setChannel(self, channel: int) -> None:
        self.channel = int(channel)

    def getChannel(self) -> int:
        return self.channel

    def getQueueLength(self) -> int:
        if not self.queued:
            self.bus.poll()  # deliver what has arrived
        with self._cond:
            return len(self.queue)

    def _head(self) -> Packet:
        with self._cond:
            if not self.queue:
                raise IndexError(f"receiver {self.name!r}: the queue is empty")
            return self.queue[0]

    def getBytes(self) -> bytes:
        return self._head().payload

    getData = getBytes

    def getString(self) -> str:
        p = self._head()
        try:
            return p.payload.decode("utf-8")
        except UnicodeDecodeError as e:
            raise MalformedMessageError(f"receiver {self.name!r}: packet on {self.key} from "
                                        f"{p.sender or 'an unnamed sender'!r} (episode "
                                        f"{p.episode}, step {p.step}) is not UTF-8: {e}") from None

    def getPacket(self) -> Packet:
        """The head packet with its episode, step and channel."""
        return self._head()

    def nextPacket(self) -> None:
        with self._cond:
            if self.queue:
                self.queue.popleft()

    # --- zenbots additions ---------------------------------------------------------
    @property
    def rejected(self) -> int:
        """Frames dropped as malformed or as not from the node they claim."""
        return self.rejects.count

    @property
    def errors(self) -> collections.deque[str]:
        return self.rejects.errors

    @property
    def episode(self) -> int:
        return self._episode

    @episode.setter
    def episode(self, value: int) -> None:
        """Advance the episode: queued packets of earlier episodes are discarded."""
        if value == self._episode:
            return  # every step sets it; only a new episode has packets to discard
        with self._cond:
            self._episode = int(value)
            self.queue = collections.deque(p for p in self.queue if p.episode >= value)

    def wait(self, timeout: float, peer=None) -> Packet:
        """Block until a packet is queued and return it (without popping it).

        Raises :class:`PeerTimeoutError` after ``timeout`` s, and
        :class:`PeerDiedError` as soon as ``peer`` (a :class:`transport.liveliness.Peer`)
        is seen to die.
        """
        def head() -> Packet | None:
            with self._cond:
                return self.queue[0] if self.queue else None

        return wait_until(self.bus, head, timeout, peer,
                          lambda t: f"receiver {self.name!r}: no packet on {self.key} "
                                    f"within {t:g} s")

    def take(self, accept) -> tuple[Packet | None, int]:
        """Pop queued packets until ``accept(packet)`` is true: ``(that packet or None,
        how many were dropped before it)``. Never blocks; :meth:`wait` for that."""
        dropped = 0
        with self._cond:
            while self.queue:
                p = self.queue.popleft()
                if accept(p):
                    return p, dropped
                dropped += 1
        return None, dropped

    def deliver(self, frames: list[bytes], sender: str | None, where: str) -> None:
        """Queue the frames a step carried from node ``sender`` (queued delivery); a frame
        that claims another sender is rejected, as on the bus. ``None``: the frames were
        checked where they entered the run (the supervisor relays robots' frames)."""
        if not self._period:
            return  # a disabled receiver hears nothing, as in Webots
        for data in frames:
            self._accept(data, where, sender)

    def pop(self, accept) -> Packet | None:
        """Take the oldest queued packet that ``accept`` takes, leaving the others queued
        (Webots' semantics, several senders on one receiver); None when there is none."""
        with self._cond:
            for i, p in enumerate(self.queue):
                if accept(p):
                    del self.queue[i]
                    return p
        return None

    def _on_frame(self, data: bytes, key: str) -> None:
        node = key.rsplit("/", 1)[-1]
        self._accept(data, key, node if node != "_" else "")

    def _accept(self, data: bytes, where: str, node: str | None) -> None:
        try:
            p = decode_packet(data, where=where)
        except MalformedMessageError as e:
            self.rejects(e, where)
            return
        if node is not None and p.sender != node:
            self.rejects(f"frame on {where} claims to be from {p.sender!r}, not {node!r}",
                         where)
            return
        if not (self.channel == -1 or p.channel == -1 or p.channel == self.channel):
            return
        if self.node and p.sender == self.node:
            return
        with self._cond:
            if p.episode < self._episode:
                return
            while self.queue and (len(self.queue) >= self.queue_size or len(p.payload)
                                  + sum(len(q.payload) for q in self.queue) > self.queue_bytes):
                self.queue.popleft()
                self.dropped += 1
            self.queue.append(p)

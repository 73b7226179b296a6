"""Peer presence through zenoh liveliness tokens: the start-up handshake and death detection.

A process declares ``<prefix>/alive/<name>`` once its subscribers are up. The other side
waits for that token before it sends (so the first message is never lost to discovery)
and learns of the peer's death from the token's DELETE, within milliseconds of a kill.
"""

from __future__ import annotations

import threading
import time

from transport.errors import PeerDiedError, PeerTimeoutError


def alive_key(prefix: str, name: str) -> str:
    return f"{prefix}/alive/{name}"


class Peer:
    """Watches one peer's liveliness token."""

    def __init__(self, bus, name: str):
        self.name = name
        self.key = alive_key(bus.prefix, name)
        self.alive = threading.Event()
        self.dead = threading.Event()
        self.died_at: float | None = None
        self._stop = bus.watch(self.key, self._on_change)

    def _on_change(self, key: str, present: bool) -> None:
        if present:
            self.alive.set()
        elif self.alive.is_set():
            self.died_at = time.monotonic()
            self.dead.set()

    def wait_alive(self, timeout: float) -> None:
        if not self.alive.wait(timeout):
            raise PeerTimeoutError(f"peer {self.name!r} ({self.key}) did not appear within "
                                   f"{timeout:g} s")

    def check(self) -> None:
        """Raise :class:`PeerDiedError` if the peer has gone."""
        if self.dead.is_set():
            raise PeerDiedError(f"peer {self.name!r} died: its liveliness token {self.key} "
                                "was withdrawn")


class Peers:
    """Several peers watched as one (for a wait that any of their deaths must end)."""

    def __init__(self, peers):
        self.peers = list(peers)
        self.name = ", ".join(p.name for p in self.peers)

    def check(self) -> None:
        for p in self.peers:
            p.check()

"""A per-key rate limit on what a session receives: a flood costs the flooding key its
excess, and the run stops with a :class:`~transport.errors.FloodError` that names the
sender, instead of queues, callbacks and sends going on under it."""

from __future__ import annotations

import time

from transport.errors import FloodError

WINDOW_S = 1.0  # the limit is counted over windows of one second


def sender_of(prefix: str, key: str) -> str:
    """Who publishes on ``key`` in the run's key space: a robot its step commands and its
    radio, the supervisor the replies (``step/R/obs``) and its own radio."""
    parts = key[len(prefix) + 1:].split("/")
    if parts[0] == "step" and len(parts) == 3 and parts[2] == "cmd":
        return f"robot {parts[1]!r}"
    if parts[0] == "radio" and len(parts) == 2 and parts[1] != "supervisor":
        return f"robot {parts[1]!r}"
    return "the supervisor"


class RateMeter:
    """Counts each key's messages over :data:`WINDOW_S`; ``admit`` is False for those
    beyond ``limit`` a second. ``check()`` raises for the first key that went over."""

    def __init__(self, prefix: str, limit: int, clock=time.monotonic):
        self.prefix, self.limit, self.clock = prefix, limit, clock
        self.windows: dict[str, list] = {}  # key -> [window start, messages in it]
        self.dropped = 0
        self.flooded: tuple[str, list] | None = None  # the first key over, its window

    def admit(self, key: str) -> bool:
        if not self.limit:
            return True
        now = self.clock()
        w = self.windows.get(key)
        if w is None or now - w[0] >= WINDOW_S:
            self.windows[key] = w = [now, 0]
        w[1] += 1
        if w[1] <= self.limit * WINDOW_S:
            return True
        self.dropped += 1
        if self.flooded is None:
            self.flooded = (key, w)
        return False

    def check(self) -> None:
        """Raise :class:`FloodError` once a key went over the limit."""
        if self.flooded is None:
            return
        key, (start, count) = self.flooded
        seconds = max(min(self.clock() - start, WINDOW_S), 1e-3)
        raise FloodError(
            f"{sender_of(self.prefix, key)} flooded its keys: {count:,} messages in "
            f"{seconds:.2f} s on {key}, limit {self.limit:,} a second "
            "(TransportConfig.rate_limit; 0 lifts it). Its excess was dropped and the run "
            "stops: a controller that sends on every pass of a loop, or another session "
            "with its login?")

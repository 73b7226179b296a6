"""The one bounded wait of zenbots: poll a condition, watch a peer, let the bus deliver.

Every blocking receive (a radio packet, a step-link message, a peer joining) is this
loop, so each has a deadline, notices a dead peer within one tick and names what it was
waiting for when it gives up.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import TypeVar

from transport.errors import PeerDiedError, PeerTimeoutError

T = TypeVar("T")
TICK = 0.05  # s: the longest sleep between two looks at the peer


def wait_until(bus, ready: Callable[[], T | None], timeout: float | None, peer=None,
               what: str | Callable[[float | None], str] = "a message") -> T:
    """Return the first value of ``ready()`` that is not None.

    Between looks the bus delivers what arrives (``bus.wait``, at most :data:`TICK`), and
    ``peer.check()`` raises :class:`~transport.PeerDiedError` once the peer is gone.
    ``timeout=None`` waits as long as ``peer`` lives; after ``timeout`` seconds a
    :class:`~transport.PeerTimeoutError` says ``what`` did not come (a callable gets the
    timeout and returns the whole message).
    """
    if timeout is None and peer is None:
        raise ValueError("an unbounded wait needs a peer to watch")
    deadline = math.inf if timeout is None else time.monotonic() + timeout
    while True:
        value = ready()
        if value is not None:
            return value
        if peer is not None:
            try:
                peer.check()
            except PeerDiedError:  # what it sent before it died may still be on its way
                bus.poll()
                value = ready()
                if value is not None:
                    return value
                raise
        left = deadline - time.monotonic()
        if left <= 0:
            raise PeerTimeoutError(what(timeout) if callable(what) else
                                   f"no {what} within {timeout:g} s")
        bus.wait(min(left, TICK))

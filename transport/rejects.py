"""Rejected messages: counted, the last few kept, and logged at a bounded rate.

A flood of bad frames (a fuzzer, a misconfigured peer) must not flood the log: the first
rejection of each kind is logged at once, later ones at most once per ``interval``
seconds, with how many were suppressed since the last line.
"""

from __future__ import annotations

import collections
import logging
import time


class Rejects:
    def __init__(self, logger: logging.Logger, what: str, interval: float = 10.0):
        self.log, self.what, self.interval = logger, what, interval
        self.count = 0
        self.errors: collections.deque[str] = collections.deque(maxlen=16)
        self._last: dict[str, float] = {}
        self._suppressed: dict[str, int] = collections.defaultdict(int)

    def __call__(self, error: Exception | str, kind: str = "") -> None:
        """Count one rejection; log it unless one of the same ``kind`` was logged lately."""
        self.count += 1
        text = str(error)
        self.errors.append(text)
        now = time.monotonic()
        last = self._last.get(kind)
        if last is not None and now - last < self.interval:
            self._suppressed[kind] += 1
            return
        self._last[kind] = now
        more = self._suppressed.pop(kind, 0)
        self.log.warning("%s dropped a message: %s%s", self.what, text,
                         f" ({more} more like it since the last report)" if more else "")

    def __int__(self) -> int:
        return self.count

"""A zenoh session with the few operations zenbots needs, and an in-process stand-in.

Both offer ``put(key, data)``, ``subscribe(key, callback)``, ``token(key)`` and
``watch(key, on_change)``, so channels and the step link run unchanged in one process
(:class:`LocalBus`) or across processes and hosts (:class:`ZenohBus`).
"""

from __future__ import annotations

import atexit
import threading
import weakref
from collections import defaultdict
from collections.abc import Callable

import zenoh

from transport.config import TransportConfig

Callback = Callable[[bytes, str], None]  # (payload, key)


class LocalBus:
    """In-process delivery, synchronous and ordered. No zenoh involved."""

    def __init__(self, prefix: str = "zenbots/local"):
        self.prefix = prefix
        self._subs: dict[str, list[Callback]] = defaultdict(list)
        self._alive: set[str] = set()
        self._watchers: dict[str, list[Callable[[str, bool], None]]] = defaultdict(list)

    def put(self, key: str, data: bytes) -> None:
        for cb in list(self._subs.get(key, ())):
            cb(bytes(data), key)

    def subscribe(self, key: str, callback: Callback) -> Callable[[], None]:
        self._subs[key].append(callback)
        return lambda: self._subs[key].remove(callback)

    def token(self, key: str) -> Callable[[], None]:
        self._alive.add(key)
        for cb in self._watchers.get(key, ()):
            cb(key, True)

        def drop() -> None:
            self._alive.discard(key)
            for cb in self._watchers.get(key, ()):
                cb(key, False)
        return drop

    def watch(self, key: str, on_change: Callable[[str, bool], None]) -> Callable[[], None]:
        self._watchers[key].append(on_change)
        if key in self._alive:
            on_change(key, True)
        return lambda: self._watchers[key].remove(on_change)

    def close(self) -> None:
        self._subs.clear()

    def __enter__(self) -> LocalBus:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class ZenohBus:
    """A zenoh session. Reliable, BLOCK congestion control: nothing is dropped.

    Use it as a context manager or call ``close()``. A session still open at interpreter
    exit is closed by an exit hook, because an open zenoh session with callback
    subscribers otherwise hangs the exit.
    """

    def __init__(self, config: TransportConfig):
        self.config = config
        self.prefix = config.prefix
        zenoh.init_log_from_env_or("error")
        self.session = zenoh.open(config.zenoh_config())
        self._finalizer = weakref.finalize(self, _close_session, self.session)
        _OPEN.add(self._finalizer)
        self._publishers: dict[str, zenoh.Publisher] = {}
        self._handles: list = []  # declared subscribers and tokens, kept alive until close

    def _publisher(self, key: str) -> zenoh.Publisher:
        pub = self._publishers.get(key)
        if pub is None:
            pub = self.session.declare_publisher(
                key, congestion_control=zenoh.CongestionControl.BLOCK,
                reliability=zenoh.Reliability.RELIABLE)
            self._publishers[key] = pub
        return pub

    def put(self, key: str, data: bytes) -> None:
        self._publisher(key).put(data)

    def matched(self, key: str) -> bool:
        """Whether a subscriber for ``key`` is known (publish only after it is)."""
        return bool(self._publisher(key).matching_status.matching)

    def subscribe(self, key: str, callback: Callback) -> Callable[[], None]:
        def on_sample(sample: zenoh.Sample) -> None:
            callback(sample.payload.to_bytes(), str(sample.key_expr))
        sub = self.session.declare_subscriber(key, on_sample)
        self._handles.append(sub)
        return sub.undeclare

    def token(self, key: str) -> Callable[[], None]:
        tok = self.session.liveliness().declare_token(key)
        self._handles.append(tok)
        return tok.undeclare

    def watch(self, key: str, on_change: Callable[[str, bool], None]) -> Callable[[], None]:
        def on_sample(sample: zenoh.Sample) -> None:
            on_change(str(sample.key_expr), sample.kind == zenoh.SampleKind.PUT)
        sub = self.session.liveliness().declare_subscriber(key, on_sample, history=True)
        self._handles.append(sub)
        return sub.undeclare

    def close(self) -> None:
        if self.session is not None:
            self._publishers.clear()
            self._handles.clear()
            self.session = None
            _OPEN.discard(self._finalizer)
            self._finalizer()

    def __enter__(self) -> ZenohBus:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _close_session(session: zenoh.Session) -> None:
    """Close once, at ``close()``, at garbage collection or at interpreter exit."""
    session.close()


_OPEN: set[weakref.finalize] = set()


def _close_all() -> None:
    for fin in list(_OPEN):
        fin()
    _OPEN.clear()


# Interpreter exit first joins non-daemon threads, and an open session's callback
# thread never ends, so plain atexit hooks would never run. threading's own exit hooks
# run before that join (concurrent.futures uses them the same way).
try:
    threading._register_atexit(_close_all)
except (AttributeError, RuntimeError):  # pragma: no cover - other interpreters
    atexit.register(_close_all)

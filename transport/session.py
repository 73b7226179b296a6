"""A zenoh session with the few operations zenbots needs, and an in-process stand-in.

Both offer ``put(key, data)``, ``subscribe(key, callback)``, ``token(key)``,
``watch(key, on_change)``, ``wait(timeout)`` and ``poll()``, so channels and the step
link run unchanged in one process (:class:`LocalBus`) or across processes and hosts
(:class:`ZenohBus`).

Delivery in :class:`ZenohBus` is pulled, not pushed: every subscription under the run's
prefix shares one zenoh FIFO channel, and the thread that waits (``wait``) receives from
it and runs the callbacks itself. A sample thus wakes the waiting thread directly,
instead of a zenoh thread taking the GIL to run a callback that then wakes the waiter.
``poll()`` delivers what has arrived without blocking (``Receiver.getQueueLength``
calls it).
"""

from __future__ import annotations

import atexit
import logging
import os
import threading
import time
import uuid
import weakref
from collections import defaultdict
from collections.abc import Callable, Sequence

import zenoh

from transport.config import TransportConfig
from transport.meter import RateMeter

Callback = Callable[[bytes, str], None]  # (payload, key)

# zenoh's tokio runtimes, read once per process at the first session: by default rx has
# two worker threads and tx, app, acceptor and net one each, so a message crosses several
# threads on its way. All handed over to one worker, a bare round trip on an idle 2-core
# machine takes 169 us against 297, and a two-process env step is 1.18x faster (median of
# 11 alternated pairs; docs/results/zenoh_runtime.txt, two_process_breakdown_runtime.txt).
# A ZENOH_RUNTIME already in the environment wins; the robot processes inherit it.
ZENOH_RUNTIME = ("(rx: (handover: app), tx: (handover: app), acc: (handover: app), "
                 "net: (handover: app), app: (worker_threads: 1))")


DRAIN_S = 0.005  # how often a session's mailbox is emptied while no thread waits on it


def _wildcard(key: str) -> str:
    """The one-level wildcard route a key also goes to: ``a/b/c`` -> ``a/b/*``."""
    return key.rsplit("/", 1)[0] + "/*"


class LocalBus:
    """In-process delivery, synchronous and ordered. No zenoh involved."""

    def __init__(self, prefix: str = "zenbots/local"):
        self.prefix = prefix
        self._subs: dict[str, list[Callback]] = defaultdict(list)
        self._alive: set[str] = set()
        self._watchers: dict[str, list[Callable[[str, bool], None]]] = defaultdict(list)

    def put(self, key: str, data: bytes) -> None:
        for cb in [*self._subs.get(key, ()), *self._subs.get(_wildcard(key), ())]:
            cb(bytes(data), key)

    def subscribe(self, key: str, callback: Callback) -> Callable[[], None]:
        """``key`` is a key, or ``parent/*`` for every key one level under ``parent``."""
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

    def wait(self, timeout: float) -> None:
        """Nothing arrives by itself in one process: let ``timeout`` (at most 10 ms) pass."""
        time.sleep(min(max(timeout, 0.0), 0.01))

    def poll(self) -> None:
        pass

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

    def __init__(self, config: TransportConfig, robots: Sequence[str] = ()):
        """``robots``: the robots an authenticating listener admits (each to its keys)."""
        self.config = config
        self.prefix = config.prefix
        os.environ.setdefault("ZENOH_RUNTIME", ZENOH_RUNTIME)
        zenoh.init_log_from_env_or("error")
        cfg, cleanup = config.zenoh_config(robots)
        try:
            self.session = zenoh.open(cfg)
        finally:
            for path in cleanup:
                path.unlink(missing_ok=True)
        self._finalizer = weakref.finalize(self, _close_session, self.session)
        _OPEN.add(self._finalizer)
        self._publishers: dict[str, zenoh.Publisher] = {}
        self._handles: list = []  # declared subscribers and tokens, kept alive until close
        self._routes: dict[str, list[Callback]] = defaultdict(list)
        self._mailbox = None  # the FIFO channel of every subscription under the prefix
        self._pump = threading.Lock()  # one thread receives at a time
        self._delivered = threading.Condition()  # the others wait for its deliveries
        self._tick_key = f"{self.prefix}/tick/{uuid.uuid4().hex}"
        self._ticker = threading.Condition()
        self._pumping = 0
        self._pump_started = 0.0
        self._ticker_idle = True
        self._closed = False
        self.meter = RateMeter(self.prefix, config.rate_limit)
        self._spin_s = config.spin_us * 1e-6

    def _publisher(self, key: str) -> zenoh.Publisher:
        pub = self._publishers.get(key)
        if pub is None:
            pub = self.session.declare_publisher(
                key, congestion_control=zenoh.CongestionControl.BLOCK,
                reliability=zenoh.Reliability.RELIABLE, express=self.config.express)
            self._publishers[key] = pub
        return pub

    def put(self, key: str, data: bytes) -> None:
        self._publisher(key).put(data)

    def matched(self, key: str) -> bool:
        """Whether a subscriber for ``key`` is known (publish only after it is)."""
        return bool(self._publisher(key).matching_status.matching)

    def subscribe(self, key: str, callback: Callback) -> Callable[[], None]:
        """``callback(payload, key)`` runs in the thread that calls :meth:`wait` or
        :meth:`poll` (for keys outside the prefix: in a zenoh thread). ``key`` is a key,
        or ``parent/*`` for every key one level under ``parent``."""
        if not key.startswith(self.prefix + "/"):
            def on_sample(sample: zenoh.Sample) -> None:
                callback(sample.payload.to_bytes(), str(sample.key_expr))
            sub = self.session.declare_subscriber(key, on_sample)
            self._handles.append(sub)
            return sub.undeclare
        if self._mailbox is None:
            self._mailbox = self.session.declare_subscriber(
                f"{self.prefix}/**", zenoh.handlers.FifoChannel(1 << 16))
            self._handles.append(self._mailbox)
            threading.Thread(target=self._tick, name="zenbots-tick", daemon=True).start()
            threading.Thread(target=self._keep_draining, name="zenbots-drain",
                             daemon=True).start()
        self._routes[key].append(callback)
        return lambda: self._routes[key].remove(callback)

    def wait(self, timeout: float) -> None:
        """Deliver what arrives; return after the first delivery, or within about
        ``timeout`` (a ticker wakes a receive that has been blocked for 50 ms). Raises
        :class:`~transport.errors.FloodError` once a key brought more than the config's
        ``rate_limit`` in a second."""
        self.meter.check()
        if self._mailbox is None or self._closed:
            time.sleep(min(max(timeout, 0.0), 0.01))
            return
        if not self._pump.acquire(blocking=False):  # another thread receives: let it
            with self._delivered:
                self._delivered.wait(timeout)
            return
        try:
            with self._ticker:
                if self._closed:
                    return
                self._pumping += 1
                self._pump_started = time.monotonic()
                if self._ticker_idle:
                    self._ticker.notify()
            try:
                sample = self._spin(min(self._spin_s, timeout)) if self._spin_s else None
                if sample is None:
                    sample = self._mailbox.recv()
            except zenoh.ZError:  # the session closed under us
                return
            finally:
                with self._ticker:
                    self._pumping -= 1
            self._dispatch(sample)
            self._drain()
        finally:
            self._pump.release()
            with self._delivered:
                self._delivered.notify_all()

    def _spin(self, seconds: float) -> zenoh.Sample | None:
        """Poll the mailbox for up to ``seconds`` (the config's ``spin_us``), yielding the
        core between polls (the session's own threads, which deliver the sample, may
        need it)."""
        until = time.perf_counter() + seconds
        while time.perf_counter() < until:
            sample = self._mailbox.try_recv()
            if sample is not None:
                return sample
            os.sched_yield()
        return None

    def poll(self) -> None:
        """Deliver what has already arrived, without blocking (raises as ``wait``)."""
        self.meter.check()
        if self._mailbox is not None and not self._closed and self._pump.acquire(blocking=False):
            try:
                self._drain()
            finally:
                self._pump.release()

    def _drain(self) -> None:
        while self.session is not None:
            try:
                sample = self._mailbox.try_recv()
            except zenoh.ZError:
                return
            if sample is None:
                return
            self._dispatch(sample)

    def _keep_draining(self) -> None:
        """While no thread waits (the owner steps physics or learns), deliver what has
        arrived every DRAIN_S: the mailbox never fills, so zenoh's receiving never blocks
        on it, and a flood costs the flooded keys' bounded queues their oldest messages
        instead of stalling the session (whose sends would then block)."""
        while not self._closed:
            time.sleep(DRAIN_S)
            if self._closed or not self._pump.acquire(blocking=False):
                continue  # a waiting thread receives itself
            try:
                self._drain()
            except Exception:  # a callback's bug: logged, and the session goes on
                logging.getLogger("zenbots.transport").exception("a delivery failed")
            finally:
                self._pump.release()
                with self._delivered:
                    self._delivered.notify_all()

    def _dispatch(self, sample: zenoh.Sample) -> None:
        key = str(sample.key_expr)
        callbacks = [*self._routes.get(key, ()), *self._routes.get(_wildcard(key), ())]
        if callbacks and self.meter.admit(key):  # a key nobody reads costs nothing
            data = sample.payload.to_bytes()
            for cb in callbacks:
                cb(data, key)

    def _tick(self) -> None:
        """Wake a thread blocked receiving for 50 ms with a local sample, so that its
        timeouts and its peers' deaths are noticed."""
        with self._ticker:
            while not self._closed:
                if not self._pumping:
                    self._ticker_idle = True
                    self._ticker.wait()
                    self._ticker_idle = False
                    continue
                started = self._pump_started
                self._ticker.wait(0.05)
                if (self._pumping and self._pump_started == started and not self._closed
                        and time.monotonic() - started >= 0.045 and self.session is not None):
                    try:
                        self.session.put(self._tick_key, b"",
                                         allowed_destination=zenoh.Locality.SESSION_LOCAL)
                    except zenoh.ZError:
                        return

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

    def watch_sessions(self) -> set[str]:
        """The ids of the sessions connected to this one, kept up to date by zenoh (a
        set that its transport events change)."""
        peers: set[str] = set()

        def on_event(event) -> None:
            zid = str(event.transport.zid)
            if event.kind == zenoh.SampleKind.PUT:
                peers.add(zid)
            else:
                peers.discard(zid)
        self._handles.append(self.session.info.declare_transport_events_listener(
            on_event, history=True))
        return peers

    def close(self) -> None:
        if self.session is not None:
            with self._ticker:
                self._closed = True
                self._ticker.notify_all()
                if self._pumping:  # wake the receiving thread before the channel closes
                    self.session.put(self._tick_key, b"",
                                     allowed_destination=zenoh.Locality.SESSION_LOCAL)
            self._routes.clear()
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

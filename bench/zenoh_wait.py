"""How a zenoh receiver waits, measured side by side on bare zenoh: a ping-pong between two
processes whose receivers either wait on a Python condition fed by zenoh's callback
thread (push delivery, which ``transport.ZenohBus`` used before December 12) or block in
a FIFO handler's ``recv()`` (as ``ZenohBus`` now pulls its mailbox, and as ``zenbots
bench``'s bare ``zenoh_rtt_us`` does). Alternated block by block.

    .venv/bin/python bench/zenoh_wait.py [--rounds 3] [--n 2000]
"""

from __future__ import annotations

import argparse
import collections
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time

PAYLOAD = b"x" * 350  # about a step message
LIMIT_S = 120  # a block's deadline: recv() takes no timeout, but wakes for signals


def _expired(signum, frame) -> None:
    raise TimeoutError(f"a ping-pong block took more than {LIMIT_S} s (a lost message?)")


def _deadline() -> None:
    signal.signal(signal.SIGALRM, _expired)
    signal.alarm(LIMIT_S)


def _session(endpoint: str, listen: bool):
    import zenoh

    conf = zenoh.Config()
    conf.insert_json5("scouting/multicast/enabled", "false")
    conf.insert_json5("listen/endpoints" if listen else "connect/endpoints", f'["{endpoint}"]')
    return zenoh.open(conf)


def _receiver(session, key: str, mode: str):
    """A subscriber on ``key`` and its ``get()``, which returns the next message."""
    import zenoh

    if mode == "fifo":
        sub = session.declare_subscriber(key, zenoh.handlers.FifoChannel(64))
        return sub, lambda: sub.recv().payload.to_bytes()
    items: collections.deque[bytes] = collections.deque()
    cond = threading.Condition()

    def on(sample) -> None:
        data = sample.payload.to_bytes()
        with cond:
            items.append(data)
            cond.notify()

    def get() -> bytes:
        with cond:
            while not items:
                if not cond.wait(10.0):
                    raise TimeoutError(f"no message on {key} in 10 s")
            return items.popleft()
    return session.declare_subscriber(key, on), get


def pong(endpoint: str, mode: str, n: int) -> None:
    _deadline()
    session = _session(endpoint, listen=True)
    try:
        pub = session.declare_publisher("zw/ping")
        _sub, get = _receiver(session, "zw/pong", mode)
        for _ in range(n):
            pub.put(get())
    finally:
        session.close()
        signal.alarm(0)


def block(mode: str, n: int, warmup: int = 200) -> float:
    """Median round trip (us) of ``n`` ping-pongs, both ends waiting in ``mode``."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    endpoint = f"tcp/127.0.0.1:{port}"
    child = subprocess.Popen([sys.executable, __file__, "--pong", endpoint, "--mode", mode,
                              "--n", str(n + warmup)])
    _deadline()
    try:
        session = _session(endpoint, listen=False)  # opens at once, connects when it can
        try:
            pub = session.declare_publisher("zw/pong")
            _sub, get = _receiver(session, "zw/ping", mode)
            deadline = time.monotonic() + 10
            while not pub.matching_status.matching:
                if time.monotonic() > deadline:
                    raise RuntimeError(f"the pong process at {endpoint} never subscribed")
                time.sleep(0.01)
            time.sleep(0.2)
            ts = []
            for _ in range(n + warmup):
                t = time.perf_counter()
                pub.put(PAYLOAD)
                get()
                ts.append(time.perf_counter() - t)
        finally:
            session.close()
        return statistics.median(ts[warmup:]) * 1e6
    finally:
        signal.alarm(0)
        try:
            child.wait(timeout=10)
        except subprocess.TimeoutExpired:
            child.kill()
            child.wait(timeout=10)


def main() -> None:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--n", type=int, default=2000)
    p.add_argument("--pong", help=argparse.SUPPRESS)
    p.add_argument("--mode", choices=("condition", "fifo"), help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.pong:
        pong(args.pong, args.mode, args.n)
        return
    cond, fifo = [], []
    for _ in range(args.rounds):
        cond.append(block("condition", args.n))
        fifo.append(block("fifo", args.n))
        print(f"round: condition {cond[-1]:.0f} us, fifo recv {fifo[-1]:.0f} us", flush=True)
    ratio = statistics.median(c / f for c, f in zip(cond, fifo, strict=True))
    print(f"round trip, median of {args.rounds} block medians: condition "
          f"{statistics.median(cond):.0f} us, fifo recv {statistics.median(fifo):.0f} us; "
          f"condition over fifo {ratio:.2f}")


if __name__ == "__main__":
    main()

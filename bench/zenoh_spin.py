"""Bare zenoh round trips with the receive spinning on ``try_recv`` before it blocks.

    .venv/bin/python bench/zenoh_spin.py [--spins 0 300 1000] [--repeats 3]

Both ends (this process and an echo peer it starts) poll ``try_recv`` for up to
``--spins`` microseconds before falling back to the blocking ``recv``: does busy-polling
beat waking a sleeping thread? Median and p99 round trip of 2,500 pings per setting.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time

import zenoh

from transport import TransportConfig, ZenohBus
from transport.liveliness import Peer

ECHO = r"""
import sys, time, zenoh
from transport import TransportConfig, ZenohBus
from transport.liveliness import alive_key
spin = float(sys.argv[3]) * 1e-6
def recv(sub):
    end = time.perf_counter() + spin
    while time.perf_counter() < end:
        s = sub.try_recv()
        if s is not None:
            return s
    return sub.recv()
with ZenohBus(TransportConfig(sys.argv[1], connect=(sys.argv[2],))) as bus:
    sub = bus.session.declare_subscriber(f"{bus.prefix}/ping", zenoh.handlers.FifoChannel(16))
    pub = bus._publisher(f"{bus.prefix}/pong")
    bus.token(alive_key(bus.prefix, "echo"))
    while True:
        data = recv(sub).payload.to_bytes()
        if data == b"quit":
            break
        pub.put(data)
"""


def measure(spin_us: float, n: int = 3000) -> tuple[float, float]:
    spin = spin_us * 1e-6

    def recv(sub):
        end = time.perf_counter() + spin
        while time.perf_counter() < end:
            s = sub.try_recv()
            if s is not None:
                return s
        return sub.recv()

    cfg = TransportConfig.listener(auth=False)
    with ZenohBus(cfg) as bus:
        echo = subprocess.Popen([sys.executable, "-c", ECHO, cfg.run_id, cfg.listen[0],
                                 str(spin_us)])
        try:
            Peer(bus, "echo").wait_alive(30)
            pong = bus.session.declare_subscriber(f"{bus.prefix}/pong",
                                                  zenoh.handlers.FifoChannel(16))
            ping = bus._publisher(f"{bus.prefix}/ping")
            deadline = time.monotonic() + 10
            while not ping.matching_status.matching and time.monotonic() < deadline:
                time.sleep(0.01)
            ts = []
            for _ in range(n):
                t = time.perf_counter()
                ping.put(b"0.1234567890123456," * 5)
                recv(pong)
                ts.append(time.perf_counter() - t)
            ping.put(b"quit")
            echo.wait(10)
        finally:
            if echo.poll() is None:
                echo.kill()
                echo.wait(5)
    ts = ts[n // 6:]
    return statistics.median(ts) * 1e6, statistics.quantiles(ts, n=100)[98] * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spins", type=float, nargs="+", default=[0, 300, 1000])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    for _ in range(args.repeats):
        for s in args.spins:
            med, p99 = measure(s)
            print(f"spin {s:6.0f} us: median {med:7.1f} us, p99 {p99:8.1f} us", flush=True)


if __name__ == "__main__":
    main()

"""Bare zenoh round trips with the receive spinning on ``try_recv`` before it blocks.

    .venv/bin/python bench/zenoh_spin.py [--spins 0 300 1000] [--repeats 3]

Both ends (this process and an echo peer, this script with ``--echo``) poll ``try_recv``
for up to ``--spins`` microseconds before falling back to the blocking ``recv``: does
busy-polling beat waking a sleeping thread? Median and p99 round trip of 2,400 pings per
setting (the first 600 of 3,000 dropped).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

from zenoh_runtime import round_trips


def spinning(spin_us: float):
    """A receive that polls ``try_recv`` for ``spin_us`` before it blocks."""
    spin = spin_us * 1e-6

    def recv(sub):
        end = time.perf_counter() + spin
        while time.perf_counter() < end:
            sample = sub.try_recv()
            if sample is not None:
                return sample
        return sub.recv()
    return recv


def echo(spin_us: float, run_id: str, endpoint: str) -> None:
    import zenoh

    from transport import TransportConfig, ZenohBus
    from transport.liveliness import alive_key

    recv = spinning(spin_us)
    with ZenohBus(TransportConfig(run_id, connect=(endpoint,))) as bus:
        sub = bus.session.declare_subscriber(f"{bus.prefix}/ping", zenoh.handlers.FifoChannel(16))
        pub = bus._publisher(f"{bus.prefix}/pong")
        bus.token(alive_key(bus.prefix, "echo"))
        while (data := recv(sub).payload.to_bytes()) != b"quit":
            pub.put(data)


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--spins", type=float, nargs="+", default=[0, 300, 1000])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--echo", nargs=3, metavar=("SPIN", "RUN", "ENDPOINT"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.echo:
        echo(float(args.echo[0]), args.echo[1], args.echo[2])
        return
    for _ in range(args.repeats):
        for s in args.spins:
            ts = round_trips(3000, [sys.executable, __file__, "--echo", str(s)], spinning(s))
            print(f"spin {s:6.0f} us: median {statistics.median(ts) * 1e6:7.1f} us, p99 "
                  f"{statistics.quantiles(ts, n=100)[98] * 1e6:8.1f} us", flush=True)


if __name__ == "__main__":
    main()

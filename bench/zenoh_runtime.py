"""Bare zenoh round trips under zenoh's runtime settings (``ZENOH_RUNTIME``), alternated.

    .venv/bin/python bench/zenoh_runtime.py [--repeats 4] [--n 3000]

``ZENOH_RUNTIME`` sizes zenoh's tokio runtimes; it is read once per process, so each
setting runs as its own pair of processes (this script as the pinger, zenbots bench's
echo as the peer), one setting after the other, ``--repeats`` times. Run it on an idle
machine and again with the cores busy: the answer differs.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

SETTINGS = {
    "default (rx 2 workers)": None,
    "rx 1 worker": "(rx: (worker_threads: 1))",
    "all on app, 1 worker": "(rx: (handover: app), tx: (handover: app), acc: (handover: app),"
                            " net: (handover: app), app: (worker_threads: 1))",
}


def round_trips(n: int, echo: list[str], recv=None) -> list[float]:
    """``n`` ping-pong round trips (s) against the echo peer command ``echo`` (run with
    the run id and endpoint appended); ``recv(sub)`` receives (default: blocking)."""
    import zenoh

    from robot_controller.launch import child_environment
    from transport import TransportConfig, ZenohBus
    from transport.liveliness import Peer

    recv = recv or (lambda sub: sub.recv())
    cfg = TransportConfig.listener(auth=False)
    with ZenohBus(cfg) as bus:
        peer = subprocess.Popen([*echo, cfg.run_id, cfg.listen[0]], env=child_environment({}))
        try:
            Peer(bus, "echo").wait_alive(30)
            pong = bus.session.declare_subscriber(f"{bus.prefix}/pong",
                                                  zenoh.handlers.FifoChannel(16))
            pub = bus._publisher(f"{bus.prefix}/ping")
            deadline = time.monotonic() + 10
            while not pub.matching_status.matching and time.monotonic() < deadline:
                time.sleep(0.01)
            payload, ts = b"0.1234567890123456," * 5, []
            for _ in range(n):
                t = time.perf_counter()
                pub.put(payload)
                recv(pong)
                ts.append(time.perf_counter() - t)
            pub.put(b"quit")
            peer.wait(10)
        finally:
            if peer.poll() is None:
                peer.kill()
                peer.wait(5)
    return ts[n // 5:]


def ping(n: int) -> None:
    from zenbots.bench import ECHO

    print(statistics.median(round_trips(n, [sys.executable, "-c", ECHO])) * 1e6)


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--repeats", type=int, default=4)
    ap.add_argument("--n", type=int, default=3000)
    ap.add_argument("--ping", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.ping:
        ping(args.n)
        return
    out: dict[str, list[float]] = {k: [] for k in SETTINGS}
    for _ in range(args.repeats):
        for name, value in SETTINGS.items():
            env = {k: v for k, v in os.environ.items() if k != "ZENOH_RUNTIME"}
            if value is not None:
                env["ZENOH_RUNTIME"] = value
            r = subprocess.run([sys.executable, __file__, "--ping", "--n", str(args.n)],
                               env=env, capture_output=True, text=True, timeout=120)
            out[name].append(float(r.stdout.split()[-1]))
    print(f"bare zenoh round trip, median us, {args.repeats} runs of {args.n} each")
    for name, v in out.items():
        print(f"  {name:<24} median {statistics.median(v):7.1f}   runs "
              + " ".join(f"{x:.0f}" for x in v))


if __name__ == "__main__":
    main()

"""Round trips between two processes over zenoh, layer by layer: the raw floor, then each
of zenbots' layers on top of it, so that what each layer adds is read off one run.

    python bench/transport_rtt.py [--n 2000] [--repeats 5]

One thread on each side, and one layer at a time, block by block in turn, on one pair of
sessions (zenbots' own, with its zenoh runtime):

- raw: a zenoh publisher and a FIFO subscriber's ``recv()``, on keys outside the run's
  prefix (so zenbots' delivery never sees them); the floor;
- bus: :class:`transport.ZenohBus` ``put`` and the bounded wait every zenbots receive
  uses (``wait_until``: the mailbox pulled in the waiting thread, the peer watched);
- radio: Emitter.send and Receiver.wait (the packet frame, its checks, the queue);
- step link: one lockstep step (:class:`ZenohStepClient` / :class:`ZenohStepServer`:
  the JSON command out, validated, and the JSON readings back, validated).

A local (same-process) step is timed too. Prints the median and p99 in microseconds.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import signal
import statistics
import time

import numpy as np
import zenoh

from transport import Emitter, Receiver, TransportConfig, ZenohBus
from transport.liveliness import Peer, alive_key
from transport.steplink import LocalStepLink, ZenohStepClient, ZenohStepServer
from transport.waiting import wait_until

OBS = {f"ps{i}": 100.0 + i * 0.123456789 for i in range(8)}
PAYLOAD = ",".join(repr(v) for v in OBS.values()).encode()
LAYERS = ("raw", "bus", "radio", "step link")
WARMUP = 200
LIMIT_S = 300  # the whole run's deadline: a raw recv() takes no timeout


def _expired(signum, frame) -> None:
    raise TimeoutError(f"transport_rtt took more than {LIMIT_S} s (a lost message?)")


class _Side:
    """One process's end of every layer; ``ping`` names the keys it sends on."""

    def __init__(self, bus: ZenohBus, ping: bool):
        me, other = ("a", "b") if ping else ("b", "a")
        self.bus = bus
        self.raw_sub = bus.session.declare_subscriber(f"zenbots_rtt/raw/{other}",
                                                      zenoh.handlers.FifoChannel(64))
        self.raw_pub = bus.session.declare_publisher(f"zenbots_rtt/raw/{me}")
        self.bus_items: list[bytes] = []
        bus.subscribe(f"{bus.prefix}/rtt/{other}", lambda data, key: self.bus_items.append(data))
        self.bus_key = f"{bus.prefix}/rtt/{me}"
        self.tx = Emitter(bus, channel=1 if ping else 2, node=me)
        self.rx = Receiver(bus, channel=2 if ping else 1, node=me)
        self.rx.enable(32)

    def matched(self) -> bool:
        return bool(self.raw_pub.matching_status.matching) and self.bus.matched(self.bus_key)

    def raw_send(self) -> None:
        self.raw_pub.put(PAYLOAD)

    def raw_recv(self) -> bytes:
        return self.raw_sub.recv().payload.to_bytes()

    def bus_send(self) -> None:
        self.bus.put(self.bus_key, PAYLOAD)

    def bus_recv(self) -> bytes:
        return wait_until(self.bus, lambda: self.bus_items.pop() if self.bus_items else None,
                          10.0)

    def radio_send(self) -> None:
        self.tx.send(PAYLOAD)

    def radio_recv(self) -> bytes:
        packet = self.rx.wait(10.0)
        self.rx.nextPacket()
        return packet.payload


def peer(cfg: TransportConfig, n: int, repeats: int) -> None:
    """The echoing side: the same schedule as the measuring side."""
    signal.signal(signal.SIGALRM, _expired)
    signal.alarm(LIMIT_S)
    with ZenohBus(cfg) as bus:
        side = _Side(bus, ping=False)
        server = ZenohStepServer(bus, ["robot"], timeout=10.0)
        bus.token(alive_key(bus.prefix, "peer"))
        echo = {"raw": lambda: (side.raw_recv(), side.raw_send()),
                "bus": lambda: (side.bus_recv(), side.bus_send()),
                "radio": lambda: (side.radio_recv(), side.radio_send()),
                "step link": lambda: server.serve(lambda cmds, ms: {"robot": OBS})}
        for _ in range(repeats):
            for layer in LAYERS:
                for _ in range(n + WARMUP):
                    echo[layer]()
        time.sleep(0.5)  # the last replies leave before the session closes
    signal.alarm(0)


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--n", type=int, default=2000, help="round trips per repeat and layer")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    signal.signal(signal.SIGALRM, _expired)
    signal.alarm(LIMIT_S)
    cfg = TransportConfig.listener(auth=False)
    proc = mp.get_context("spawn").Process(target=peer, args=(cfg.connector(), args.n,
                                                              args.repeats), daemon=True)
    proc.start()
    samples: dict[str, list[float]] = {layer: [] for layer in (*LAYERS, "step link, local")}
    try:
        with ZenohBus(cfg) as bus:
            Peer(bus, "peer").wait_alive(30)
            side = _Side(bus, ping=True)
            client = ZenohStepClient(bus, "robot", timeout=10.0)
            deadline = time.monotonic() + 30
            while not (side.matched() and bus.matched(client.cmd_key)):
                if time.monotonic() > deadline:
                    raise RuntimeError("the peer process never subscribed")
                time.sleep(0.01)
            time.sleep(0.3)  # every subscription both ways, and the radio's
            trip = {"raw": lambda: (side.raw_send(), side.raw_recv()),
                    "bus": lambda: (side.bus_send(), side.bus_recv()),
                    "radio": lambda: (side.radio_send(), side.radio_recv()),
                    "step link": lambda: client.step(32, {"left wheel motor": [None, 1.0]})}
            for _ in range(args.repeats):
                for layer in LAYERS:
                    fn, ts = trip[layer], []
                    for _ in range(args.n + WARMUP):
                        t = time.perf_counter()
                        fn()
                        ts.append(time.perf_counter() - t)
                    samples[layer].extend(ts[WARMUP:])
            local = LocalStepLink(lambda cmds, ms: {"robot": OBS}, "robot")
            for _ in range(args.repeats * args.n):
                t = time.perf_counter()
                local.step(32, {"left wheel motor": [None, 1.0]})
                samples["step link, local"].append(time.perf_counter() - t)
    finally:
        signal.alarm(0)
        proc.join(10)
        if proc.is_alive():
            proc.kill()
            proc.join(5)
    floor = statistics.median(samples["raw"])
    print(f"{args.repeats} x {args.n} round trips per layer, block by block in turn; payload "
          f"{len(PAYLOAD)} bytes; loopback TCP; one thread on each side")
    print(f"{'layer':<18} {'median us':>10} {'p99 us':>9} {'over raw us':>12} "
          f"{'median / raw':>13}")
    for name, xs in samples.items():
        med, p99 = statistics.median(xs) * 1e6, float(np.percentile(xs, 99)) * 1e6
        print(f"{name:<18} {med:>10.1f} {p99:>9.1f} {med - floor * 1e6:>12.1f} "
              f"{med / (floor * 1e6):>13.2f}")


if __name__ == "__main__":
    main()

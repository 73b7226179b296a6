"""Round trips between two processes over zenoh: the raw floor against zenbots' layers.

    python bench/transport_rtt.py [--n 2000] [--repeats 5]

Measured interleaved in one run, against one peer process that serves all three:
raw zenoh pub/sub ping-pong (the floor), the same through Emitter/Receiver, and one
lockstep step over zenoh (command out, readings back). A local (same-process) step is
timed too. Prints median and p99 in microseconds.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import statistics
import threading
import time

import numpy as np
import zenoh

from transport import Emitter, Receiver, TransportConfig, ZenohBus
from transport.liveliness import Peer, alive_key
from transport.steplink import LocalStepLink, ZenohStepClient, ZenohStepServer

OBS = {f"ps{i}": 100.0 + i * 0.123456789 for i in range(8)}


def peer(cfg: TransportConfig) -> None:
    with ZenohBus(cfg) as bus:
        stop = threading.Event()
        raw_sub = bus.session.declare_subscriber(f"{bus.prefix}/raw/ping",
                                                 zenoh.handlers.FifoChannel(64))

        def raw_echo():
            pub = bus._publisher(f"{bus.prefix}/raw/pong")
            while not stop.is_set():
                try:
                    sample = raw_sub.recv()  # blocking, like the layers
                except zenoh.ZError:  # the session closed under us: done
                    return
                pub.put(sample.payload.to_bytes())

        rx, tx = Receiver(bus, channel=1), Emitter(bus, channel=2)
        rx.enable(32)

        def er_echo():
            while not stop.is_set():
                try:
                    p = rx.wait(0.2)
                except Exception:
                    continue
                rx.nextPacket()
                if p.payload == b"quit":
                    stop.set()
                    return
                tx.step = p.step
                tx.send(p.payload)

        server = ZenohStepServer(bus, ["robot"], timeout=0.2)

        def step_serve():
            while not stop.is_set():
                try:
                    server.serve(lambda cmds, ms: {"robot": OBS})
                except Exception:
                    continue

        threads = [threading.Thread(target=f, daemon=True) for f in (raw_echo, er_echo,
                                                                       step_serve)]
        for t in threads:
            t.start()
        bus.token(alive_key(bus.prefix, "peer"))
        stop.wait(600)


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--n", type=int, default=2000, help="round trips per repeat and path")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    cfg = TransportConfig.listener(auth=False)
    proc = mp.get_context("spawn").Process(target=peer, args=(cfg.connector(),), daemon=True)
    proc.start()
    payload = ",".join(repr(v) for v in OBS.values()).encode()
    samples: dict[str, list[float]] = {"raw zenoh ping-pong (floor)": [],
                                       "Emitter/Receiver round trip": [],
                                       "lockstep step over zenoh": [], "lockstep step, local": []}
    with ZenohBus(cfg) as bus:
        Peer(bus, "peer").wait_alive(20)
        raw_pong = bus.session.declare_subscriber(f"{bus.prefix}/raw/pong",
                                                  zenoh.handlers.FifoChannel(64))
        raw_pub = bus._publisher(f"{bus.prefix}/raw/ping")
        while not raw_pub.matching_status.matching:
            time.sleep(0.01)
        tx, rx = Emitter(bus, channel=1), Receiver(bus, channel=2)
        rx.enable(32)
        client = ZenohStepClient(bus, "robot", timeout=10)
        local = LocalStepLink(lambda cmds, ms: {"robot": OBS}, "robot")
        time.sleep(0.5)

        def raw():
            t = time.perf_counter()
            raw_pub.put(payload)
            raw_pong.recv()
            return time.perf_counter() - t

        def er():
            t = time.perf_counter()
            tx.send(payload)
            rx.wait(10)
            rx.nextPacket()
            return time.perf_counter() - t

        def step():
            t = time.perf_counter()
            client.step(32, {"left wheel motor": [None, 1.0]})
            return time.perf_counter() - t

        def step_local():
            t = time.perf_counter()
            local.step(32, {"left wheel motor": [None, 1.0]})
            return time.perf_counter() - t

        fns = dict(zip(samples, (raw, er, step, step_local), strict=True))
        for _ in range(args.repeats):
            for name, fn in fns.items():  # interleaved
                samples[name].extend(fn() * 1e6 for _ in range(args.n))
        tx.send(b"quit")
        time.sleep(0.2)
    proc.join(5)
    if proc.is_alive():
        proc.kill()
    floor = statistics.median(samples["raw zenoh ping-pong (floor)"])
    print(f"{args.repeats} x {args.n} round trips per path, interleaved; payload "
          f"{len(payload)} bytes; loopback TCP")
    print(f"{'path':<30} {'median us':>10} {'p99 us':>9} {'median / floor':>15}")
    for name, xs in samples.items():
        med, p99 = statistics.median(xs), float(np.percentile(xs, 99))
        print(f"{name:<30} {med:>10.1f} {p99:>9.1f} {med / floor:>15.2f}")


if __name__ == "__main__":
    main()

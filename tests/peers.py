"""Peer processes for the transport tests (started with the spawn method)."""

from __future__ import annotations

import os
import time

from transport import Emitter, Receiver, ZenohBus
from transport.liveliness import Peer, alive_key


def echo(cfg, name: str = "echo", max_packets: int = 10_000) -> None:
    """Echo every packet heard on channel 1 back on channel 2, until b"quit"."""
    with ZenohBus(cfg) as bus:
        rx, tx = Receiver(bus, channel=1), Emitter(bus, channel=2)
        rx.enable(32)
        bus.token(alive_key(bus.prefix, name))
        parent = Peer(bus, "parent")
        parent.wait_alive(10)
        for _ in range(max_packets):
            p = rx.wait(30, peer=parent)
            rx.nextPacket()
            if p.payload == b"quit":
                break
            tx.episode, tx.step = p.episode, p.step
            tx.send(p.payload)


def garbage(cfg, count: int = 200) -> None:
    """Publish junk on the radio key: short frames, bad magic, bad UTF-8, oversized."""
    with ZenohBus(cfg) as bus:
        bus.token(alive_key(bus.prefix, "garbage"))
        key = f"{bus.prefix}/radio/garbage"
        junk = [b"", b"xy", b"NOPE" + b"\0" * 20, b"ZB2" + b"\0" * 13 + b"\xff\xfe",
                os.urandom(64)]
        for i in range(count):
            bus.put(key, junk[i % len(junk)])
            time.sleep(0.001)
        time.sleep(0.5)


def stepping_robot(cfg, steps: int, name: str = "robot") -> None:
    """A controller that steps ``steps`` times, commanding its step number, and checks
    that every reply answers exactly its own command."""
    from transport.steplink import ZenohStepClient

    with ZenohBus(cfg) as bus:
        client = ZenohStepClient(bus, name, timeout=10, peer=Peer(bus, "simulator"))
        bus.token(alive_key(bus.prefix, name))
        client.peer.wait_alive(10)
        for k in range(1, steps + 1):
            obs = client.step(32, {"k": k, "v": k * 0.1})
            if obs is None:
                return
            if obs != {"echo": k, "v": k * 0.1}:
                raise SystemExit(f"step {k}: got {obs}")
        client.step(32, {"k": -1, "v": 0.0})  # last command; its reply says end

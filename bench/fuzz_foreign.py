"""10,000 fuzzed frames from an authenticated but foreign robot B on every key of robot
A's run, while A keeps the lockstep: every one of A's commands must go through unchanged
and no frame of B's may be taken as A's or the supervisor's.

    .venv/bin/python bench/fuzz_foreign.py [--frames 10000] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    from transport import Receiver, TransportConfig, ZenohBus
    from transport.codec import Packet, encode_packet
    from transport.liveliness import Peer, alive_key
    from transport.steplink import ZenohStepServer, encode_message
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--frames", type=int, default=10_000)
    ap.add_argument("--out")
    args = ap.parse_args()
    cfg = TransportConfig.listener()
    rng = random.Random(0)
    t0 = time.monotonic()
    with ZenohBus(cfg, robots=["A", "B"]) as sup:
        server = ZenohStepServer(sup, ["A"], timeout=30, basic_ms=32, max_ms=320)
        rx = Receiver(sup, node="supervisor")
        rx.enable(32)
        a, b = ZenohBus(cfg.connector("A")), ZenohBus(cfg.connector("B"))
        try:
            a.token(alive_key(a.prefix, "A"))
            b.token(alive_key(b.prefix, "B"))
            Peer(sup, "A").wait_alive(10)
            Peer(sup, "B").wait_alive(10)
            keys = [f"{cfg.prefix}/{k}" for k in ("step/A/cmd", "step/A/obs", "radio/A",
                                                  "radio/supervisor", "alive/A", "radio/B",
                                                  "step/B/cmd", "alive/supervisor")]
            sent, steps, wrong = 0, 0, 0
            per_step = 50
            while sent < args.frames:
                steps += 1
                for _ in range(per_step):
                    data = rng.choice([
                        encode_message({"e": 0, "s": steps + rng.randrange(3), "ms": 32,
                                        "cmd": {"fuzz": rng.random()}}),
                        encode_message({"kind": "end", "e": 0, "s": steps}),
                        encode_packet(Packet(0, steps, 0, b"fuzz",
                                             rng.choice(["A", "B", "supervisor", ""]))),
                        os.urandom(rng.randrange(120))])
                    b.put(rng.choice(keys), data)
                    sent += 1
                a.put(f"{cfg.prefix}/step/A/cmd", encode_message(
                    {"e": 0, "s": steps, "ms": 32, "cmd": {"real": steps}}))
                got = server.wait_commands()["A"]["cmd"]
                wrong += got != {"real": steps}
            time.sleep(0.5)
            sup.poll()
            misattributed = 0
            while rx.getQueueLength():
                misattributed += rx.getPacket().sender != "B"
                rx.nextPacket()
            result = {"frames": sent, "lockstep_steps": steps, "commands_changed": wrong,
                      "frames_taken_as_another_sender": misattributed,
                      "radio_rejected": rx.rejected,
                      "step_rejected": server.inboxes["A"].rejected,
                      "wall_s": round(time.monotonic() - t0, 1)}
        finally:
            a.close()
            b.close()
    print(json.dumps(result))
    if args.out:
        Path(args.out).write_text(json.dumps(result, indent=2) + "\n")
    return 0 if result["commands_changed"] == result["frames_taken_as_another_sender"] == 0 \
        else 1


if __name__ == "__main__":
    sys.exit(main())

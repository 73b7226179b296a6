"""Floods on a robot's own keys during a two-process run: a second session publishes
garbage (or oversized frames) on one of the robot's keys at a fixed rate while the env
steps, and the run must end with a named error or carry on with a drop count, within its
timeout, and never hang.

With the per-run logins (``--auth``) the second session holds the robot's login, and
the run stops at once with IntruderError (one session per login). Without them (the
default here) the run admits it, so the flood reaches the transport and measures it.

    .venv/bin/python bench/flood.py [--key cmd|radio|obs|all] [--rate 10000]
        [--seconds 10] [--size 64] [--runs 1] [--busy-ms 5] [--auth] [--out FILE]

Past ``TransportConfig.rate_limit`` messages a second on a key (5,000 by default) the
run stops with FloodError naming the sender; ``--rate-limit 0`` lifts the limit, and the
flood is then only dropped and counted.

Prints one JSON object per run: what was sent, how the run ended (``carried on`` with the
env's transport counters, or the error's type and message), and its wall clock.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

KEYS = {"cmd": "step/EPUCK/cmd", "radio": "radio/EPUCK", "obs": "step/EPUCK/obs"}


def flood(cfg, key: str, rate: float, seconds: float, size: int, sent) -> None:
    """Publish random payloads of ``size`` bytes on ``key`` at ``rate`` per second."""
    from transport import ZenohBus

    with ZenohBus(cfg) as bus:
        full = f"{bus.prefix}/{key}"
        t0 = time.monotonic()
        n = 0
        while time.monotonic() - t0 < seconds:
            ahead = t0 + n / rate - time.monotonic()
            if ahead > 0:
                time.sleep(ahead)
            bus.put(full, os.urandom(size))
            n += 1
        sent.value = n


def one_run(key: str, rate: float, seconds: float, size: int, busy_ms: float = 0.0,
            auth: bool = False, rate_limit: int | None = None) -> dict:
    import numpy as np

    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask
    from transport import TransportConfig
    from transport.errors import TransportError

    limit = {} if rate_limit is None else {"rate_limit": rate_limit}
    env = make(NavigationTask, "nav_fixed_empty", "two-process", max_episode_steps=10**9,
               terminate_on_collision=False, transport=TransportConfig.listener(auth=auth, **limit))
    cfg = env.unwrapped.transport
    keys = list(KEYS.values()) if key == "all" else [KEYS[key]]
    sent = [mp.get_context("spawn").Value("q", 0) for _ in keys]
    flooders = [mp.get_context("spawn").Process(
        target=flood, args=(cfg.connector("EPUCK"), k, rate, seconds, size, n))
        for k, n in zip(keys, sent, strict=True)]
    t0 = time.monotonic()
    steps, outcome, ended = 0, "carried on", None
    try:
        env.reset(seed=0)
        for p in flooders:
            p.start()
        rng = np.random.default_rng(0)
        while time.monotonic() - t0 < seconds + 2:
            env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            steps += 1
            if busy_ms:  # the learner's update, during which nobody waits on the session
                time.sleep(busy_ms / 1000)
        stats = env.unwrapped.transport_stats
    except TransportError as e:
        outcome, stats = f"{type(e).__name__}: {e}", None
        ended = time.monotonic() - t0
    finally:
        env.close()
        for p in flooders:
            p.join(seconds + 10)
            if p.is_alive():
                p.kill()
    return {"key": key, "rate": rate, "seconds": seconds, "size": size, "busy_ms": busy_ms,
            "auth": auth, "rate_limit": cfg.rate_limit,
            "sent": sum(n.value for n in sent), "steps": steps, "outcome": outcome, "stats": stats,
            "wall_s": round(time.monotonic() - t0, 2),
            "error_s": None if ended is None else round(ended, 2)}


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--key", choices=(*KEYS, "all"), default="cmd")
    p.add_argument("--rate", type=float, default=10_000)
    p.add_argument("--seconds", type=float, default=10)
    p.add_argument("--size", type=int, default=64)
    p.add_argument("--runs", type=int, default=1)
    p.add_argument("--busy-ms", type=float, default=5.0, help="the main thread's work per "
                   "step, as a learner's update (nobody waits on the session meanwhile)")
    p.add_argument("--auth", action="store_true", help="the per-run logins: the flooder "
                   "holds the robot's (the run then stops: one session per login)")
    p.add_argument("--rate-limit", type=int, help="messages a second per key before the "
                   "run stops with FloodError (default: TransportConfig's; 0: no limit, "
                   "the flood is only dropped and counted)")
    p.add_argument("--out")
    args = p.parse_args(argv)
    rows = []
    for _ in range(args.runs):
        rows.append(one_run(args.key, args.rate, args.seconds, args.size, args.busy_ms,
                            args.auth, args.rate_limit))
        print(json.dumps(rows[-1]), flush=True)
    if args.out:
        Path(args.out).write_text("".join(json.dumps(r) + "\n" for r in rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())

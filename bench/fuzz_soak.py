"""Fuzz soak of every wire decoder: the property-based strategies of tests/test_fuzz.py
(random bytes, nested JSON with extreme numbers and types, nesting bombs, truncated
frames) run for many more examples, each decoder call timed. A crash is any exception
but MalformedMessageError; a hang is a call over ``--hang-s``. Prints the counts.

    .venv/bin/python bench/fuzz_soak.py [--examples 25000] [--hang-s 1] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]


def main(argv: list[str] | None = None) -> int:
    import test_fuzz as f
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from transport.errors import MalformedMessageError
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--examples", type=int, default=25_000, help="per decoder family")
    ap.add_argument("--hang-s", type=float, default=1.0)
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    counts = {"tried": 0, "rejected": 0, "accepted": 0, "crashes": 0, "hangs": 0,
              "slowest_ms": 0.0}
    crashes: list[str] = []

    def call(fn, *a) -> None:
        t = time.perf_counter()
        try:
            fn(*a)
            counts["accepted"] += 1
        except MalformedMessageError:
            counts["rejected"] += 1
        except Exception as e:  # a crash: what the soak is looking for
            counts["crashes"] += 1
            crashes.append(f"{type(e).__name__}: {str(e)[:120]}")
        dt = time.perf_counter() - t
        counts["tried"] += 1
        counts["slowest_ms"] = max(counts["slowest_ms"], dt * 1000)
        counts["hangs"] += dt > args.hang_s

    run = settings(max_examples=args.examples, deadline=None, database=None,
                   suppress_health_check=list(HealthCheck))

    @run
    @given(st.binary(max_size=2000))
    def raw(data):
        call(f.decode_message, data, "k", ("e", "s"))
        call(f.decode_packet, data, "k")
        call(f.parse_csv, data, None, "k", True)

    @run
    @given(f.messages)
    def structured(msg):
        data = f.dumps(msg)
        call(lambda: f.check_command(f.decode_message(data, "k", ("e", "s")), "k", 32, 10_000))
        call(lambda: f.check_reply(f.decode_message(data, "k", ("e", "s")), "k"))

    @run
    @given(st.integers(1, 100_000), st.sampled_from("[{"))
    def bombs(depth, opener):
        closer = {"[": "]", "{": "}"}[opener]
        call(f.decode_message, b'{"e":0,"s":1,"a":' + (opener * depth + closer * depth)
             .encode() + b"}", "k", ("e", "s"))

    t0 = time.monotonic()
    for prop in (raw, structured, bombs):
        prop()
    counts["slowest_ms"] = round(counts["slowest_ms"], 2)
    result = {**counts, "wall_s": round(time.monotonic() - t0, 1), "crash_examples":
              crashes[:5]}
    text = json.dumps(result, indent=2)
    if args.out:
        Path(args.out).write_text(text + "\n")
    print(text)
    return 1 if counts["crashes"] or counts["hangs"] else 0


if __name__ == "__main__":
    sys.exit(main())

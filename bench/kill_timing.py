"""How long a two-process ``zenbots train`` takes to name a SIGKILLed robot and to exit:
the default run on ``nav_random_empty`` is started, its robot controller killed after
``--after`` seconds, and the times from the kill to the error line and to the exit
are printed (the goal: within 1 s and 2 s).

    .venv/bin/python bench/kill_timing.py [--runs 5] [--after 20] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path


def one(after: float) -> dict:
    out = Path(tempfile.mkdtemp(prefix="zenbots-kill-")) / "run"
    p = subprocess.Popen([sys.executable, "-m", "zenbots", "train", "--world",
                          "nav_random_empty", "--steps", "100000", "--out", str(out),
                          "--quiet"], stderr=subprocess.PIPE, text=True)
    killed: dict[str, float] = {}

    def kill() -> None:
        time.sleep(after)
        kids = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True,
                              text=True).stdout.split()
        killed["at"] = time.monotonic()
        os.kill(int(kids[0]), signal.SIGKILL)
    threading.Thread(target=kill, daemon=True).start()
    error_s, line = None, ""
    for text in p.stderr:
        if "error" in text and error_s is None and "at" in killed:
            error_s, line = time.monotonic() - killed["at"], text.strip()
    p.wait(60)
    return {"error_s": round(error_s, 3), "exit_s": round(time.monotonic() - killed["at"], 3),
            "exit_code": p.returncode, "error": line[:160]}


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--after", type=float, default=20.0)
    ap.add_argument("--out")
    args = ap.parse_args(argv)
    rows = [one(args.after) for _ in range(args.runs)]
    result = {"runs": rows, "load_1min": os.getloadavg()[0],
              "median_error_s": statistics.median(r["error_s"] for r in rows),
              "median_exit_s": statistics.median(r["exit_s"] for r in rows),
              "max_exit_s": max(r["exit_s"] for r in rows)}
    text = json.dumps(result, indent=2)
    if args.out:
        Path(args.out).write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

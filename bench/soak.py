"""Fault soak: kill and stop the processes of two-process training runs at random moments,
resume each, and check that every resumed run's metrics equal an uninterrupted run's.

    .venv/bin/python bench/soak.py [--robot-kills 20] [--robot-stops 5]
        [--supervisor-kills 10] [--fuzz 10000] [--out docs/results/soak.json]

Trials:
- robot SIGKILL: the trainer stops with a named error (the robot died), saves, and
  ``zenbots train --resume`` finishes the run;
- robot SIGSTOP: the trainer stops with a timeout (the robot hung) after ``timeout_s``;
- supervisor SIGKILL: the trainer dies at once (no cleanup); its robot must exit by
  itself, and the resume starts from the last checkpoint;
- fuzz: during one run, sessions without credentials and with a wrong password publish
  ``--fuzz`` forged and garbage frames on every key of the run; the run must complete
  with the reference's metrics.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

ZENBOTS = [sys.executable, "-m", "zenbots"]
ARGS = ["train", "--world", "nav_fixed_empty", "--scheme", "two-process", "--recipe",
        "tuned", "--steps", "450", "--warmup", "150", "--seed", "3", "--eval-every", "150",
        "--eval-episodes", "1", "--checkpoint-every", "100", "--max-episode-steps", "120",
        "--log-every", "50", "--quiet"]


def rows(run: Path) -> list[dict]:
    from agents.metrics import read_metrics

    return read_metrics(run)


def children(pid: int) -> list[int]:
    try:
        out = subprocess.run(["pgrep", "-P", str(pid)], capture_output=True, text=True)
    except FileNotFoundError:
        return []
    return [int(p) for p in out.stdout.split()]


def checkpoints(run: Path) -> int:
    return len(list((run / "checkpoints").glob("step_*.pt")))


def trial(kind: str, run: Path, rng: random.Random, timeout: float = 900) -> dict:
    """Start a run, hit it once it has a checkpoint, resume it to the end."""
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([*ZENBOTS, *ARGS, "--out", str(run)], env=env,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT)
    t0 = time.monotonic()
    while checkpoints(run) == 0 and proc.poll() is None and time.monotonic() - t0 < timeout:
        time.sleep(0.05)
    time.sleep(rng.uniform(0.0, 1.0))  # a random moment after the first checkpoint
    out = {"kind": kind}
    robots = children(proc.pid)
    if proc.poll() is not None:
        out["hit"] = "the run ended first"
    elif kind == "robot_kill" and robots:
        os.kill(robots[0], signal.SIGKILL)
        out["hit"] = "robot SIGKILL"
    elif kind == "robot_stop" and robots:
        os.kill(robots[0], signal.SIGSTOP)
        out["hit"] = "robot SIGSTOP"
    elif kind == "supervisor_kill":
        proc.kill()
        out["hit"] = "supervisor SIGKILL"
    t_hit = time.monotonic()
    try:
        _, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        out["hung"] = True
    out["stopped_after_s"] = round(time.monotonic() - t_hit, 2)
    out["exit"] = proc.returncode
    out["error"] = (err or "").strip().splitlines()[-1][:200] if err and err.strip() else ""
    for pid in robots:  # a stopped robot is released; a dead supervisor's robot must be gone
        try:
            os.kill(pid, signal.SIGCONT)
        except ProcessLookupError:
            continue
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            try:
                os.kill(pid, 0)
            except ProcessLookupError:
                break
            time.sleep(0.1)
        else:
            out["orphan"] = True
            os.kill(pid, signal.SIGKILL)
    r = subprocess.run([*ZENBOTS, "train", "--resume", str(run), "--quiet"], env=env,
                       capture_output=True, text=True, timeout=timeout, cwd=ROOT)
    out["resume_exit"] = r.returncode
    return out


def fuzz_trial(run: Path, frames: int, seed: int = 0, timeout: float = 900) -> dict:
    """The run with outsiders publishing ``frames`` hostile frames on its keys."""
    from transport import TransportConfig, ZenohBus
    from transport.codec import Packet, encode_packet
    from transport.steplink import encode_message

    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([*ZENBOTS, *ARGS, "--out", str(run)], env=env,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT)
    # the attacker is given the run's endpoint and id (another local user sees the port in
    # /proc/net/tcp; the id is no secret), read here from the controller's environment;
    # not its password
    t0 = time.monotonic()
    info = None
    while info is None and time.monotonic() - t0 < 60 and proc.poll() is None:
        for pid in children(proc.pid):
            try:
                environ = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
            except OSError:
                continue
            e = dict(kv.decode().split("=", 1) for kv in environ if b"=" in kv)
            if e.get("ZENBOTS_RUN_ID"):
                info = (e["ZENBOTS_RUN_ID"], e["ZENBOTS_CONNECT"])
        time.sleep(0.05)
    if info is None:
        proc.kill()
        return {"kind": "fuzz", "error": "could not find the run"}
    run_id, connect = info
    rng = random.Random(seed)
    cfg = TransportConfig(run_id, connect=tuple(connect.split(",")))
    buses = [ZenohBus(cfg), ZenohBus(dataclasses.replace(cfg, user="robot-EPUCK",
                                                         password="guessed"))]
    prefix = cfg.prefix
    keys = [f"{prefix}/{k}" for k in ("radio/supervisor", "radio/EPUCK", "step/EPUCK/cmd",
                                      "step/EPUCK/obs", "alive/supervisor", "alive/EPUCK")]
    sent = 0
    try:
        while sent < frames and proc.poll() is None:
            for bus in buses:
                key = rng.choice(keys)
                data = rng.choice([
                    encode_packet(Packet(rng.randrange(3), rng.randrange(900), 0, b"1,0",
                                         rng.choice(["supervisor", "EPUCK"]))),
                    encode_message({"e": rng.randrange(3), "s": rng.randrange(900), "ms": 32,
                                    "cmd": {"motors": {"left wheel motor": [None, 6.0]}}}),
                    encode_message({"kind": "end", "e": 1, "s": rng.randrange(900)}),
                    os.urandom(rng.randrange(80))])
                bus.put(key, data)
                sent += 1
            if sent % 200 == 0:
                time.sleep(0.01)
        _, err = proc.communicate(timeout=timeout)
    finally:
        for bus in buses:
            bus.close()
    return {"kind": "fuzz", "frames_sent": sent, "exit": proc.returncode,
            "error": (err or "").strip().splitlines()[-1][:200] if err and err.strip() else ""}


def main() -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--robot-kills", type=int, default=20)
    ap.add_argument("--robot-stops", type=int, default=5)
    ap.add_argument("--supervisor-kills", type=int, default=10)
    ap.add_argument("--fuzz", type=int, default=10_000)
    ap.add_argument("--work", default="runs/soak")
    ap.add_argument("--out")
    args = ap.parse_args()
    import shutil

    work = ROOT / args.work
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    t0 = time.monotonic()
    ref = work / "reference"
    subprocess.run([*ZENBOTS, *ARGS, "--out", str(ref)], check=True, cwd=ROOT, timeout=900)
    expected = rows(ref)
    rng = random.Random(0)
    plan = (["robot_kill"] * args.robot_kills + ["robot_stop"] * args.robot_stops
            + ["supervisor_kill"] * args.supervisor_kills)
    results = []
    for i, kind in enumerate(plan):
        run = work / f"{kind}_{i}"
        r = trial(kind, run, rng)
        r["metrics_equal"] = rows(run) == expected
        results.append(r)
        print(json.dumps(r), flush=True)
    if args.fuzz:
        run = work / "fuzz"
        r = fuzz_trial(run, args.fuzz)
        r["metrics_equal"] = (run / "metrics.jsonl").exists() and rows(run) == expected
        results.append(r)
        print(json.dumps(r), flush=True)
    summary = {"trials": len(results),
               "metrics_equal": sum(bool(r.get("metrics_equal")) for r in results),
               "hung": sum(bool(r.get("hung")) for r in results),
               "orphans": sum(bool(r.get("orphan")) for r in results),
               "resume_failures": sum(r.get("resume_exit", 0) != 0 for r in results),
               "wall_s": round(time.monotonic() - t0, 1)}
    out = {"command": " ".join(["bench/soak.py", *sys.argv[1:]]), "summary": summary,
           "trials": results}
    print(json.dumps(summary))
    if args.out:
        Path(args.out).write_text(json.dumps(out, indent=2) + "\n")
    return 0 if summary["metrics_equal"] == summary["trials"] else 1


if __name__ == "__main__":
    sys.exit(main())

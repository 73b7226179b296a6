"""A robot on another host, under real latency: two network namespaces joined by a veth
pair, the supervisor in one and ``zenbots robot`` in the other, the link delayed. Prints
steps per second and a digest of every observation and reward, which must equal one
host's.

    sudo .venv/bin/python bench/netem.py [--delays 1 5 20] [--steps 200]
        [--out docs/results/netem.json]

``--delays`` are one-way, per direction (a round trip is twice that); 0 is both processes
on one host over loopback, the reference. Needs root (``ip netns``). The delay is
``tc qdisc ... netem delay`` on both veth ends where the kernel has netem; where it has
not (``sch_netem`` missing: "Specified qdisc kind is unknown"), a relay in the robot's
namespace holds every chunk of the TCP stream for the delay, each way, in order (the
robot connects to it, it connects to the supervisor across the veth): the same latency
for a lockstep of small messages, without netem's jitter or loss models.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import os
import subprocess
import sys
import time
import uuid
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORLD = "nav_all_random"


def _ip(*args: str) -> None:
    subprocess.run(["ip", *args], check=True, capture_output=True, text=True, timeout=30)


def _del_netns(ns: str, timeout: float = 10.0) -> None:
    """Delete namespace ``ns`` and check that it is gone, trying again until ``timeout``
    (a CI run once found a name still listed after an unchecked ``ip netns del``)."""
    deadline = time.monotonic() + timeout
    while True:
        r = subprocess.run(["ip", "netns", "del", ns], capture_output=True, text=True,
                           timeout=30)
        listed = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True,
                                timeout=30).stdout.split()
        if ns not in listed:
            return
        if time.monotonic() > deadline:
            raise RuntimeError(f"network namespace {ns} could not be deleted: "
                               f"{r.stderr.strip() or 'ip netns del gave no reason'}")
        time.sleep(0.2)


def has_netem() -> bool:
    """Whether the kernel can add a netem qdisc (tried in a scratch namespace)."""
    ns = f"zbprobe{uuid.uuid4().hex[:6]}"
    try:
        _ip("netns", "add", ns)
        _ip("-n", ns, "link", "add", "pa", "type", "veth", "peer", "name", "pb")
        r = subprocess.run(["ip", "netns", "exec", ns, "tc", "qdisc", "add", "dev", "pa",
                            "root", "netem", "delay", "1ms"], capture_output=True, timeout=30)
        return r.returncode == 0
    finally:
        _del_netns(ns)


def relay(listen: str, upstream: str, delay_ms: float) -> None:
    """Forward TCP ``listen`` -> ``upstream`` (host:port), every chunk held ``delay_ms``
    each way, in order."""
    import asyncio

    delay = delay_ms / 1000

    async def pipe(reader, writer):
        queue: asyncio.Queue = asyncio.Queue()

        async def later():
            while True:
                due, data = await queue.get()
                if data is None:
                    break
                await asyncio.sleep(max(0.0, due - loop.time()))
                writer.write(data)
                await writer.drain()
            writer.close()

        task = asyncio.create_task(later())
        while data := await reader.read(65536):
            queue.put_nowait((loop.time() + delay, data))
        queue.put_nowait((0.0, None))
        await task

    async def on_client(r1, w1):
        host, port = upstream.rsplit(":", 1)
        r2, w2 = await asyncio.open_connection(host, int(port))
        for sock in (w1, w2):
            sock.get_extra_info("socket").setsockopt(6, 1, 1)  # TCP_NODELAY
        await asyncio.gather(pipe(r1, w2), pipe(r2, w1), return_exceptions=True)

    async def serve():
        host, port = listen.rsplit(":", 1)
        server = await asyncio.start_server(on_client, host, int(port))
        async with server:
            await server.serve_forever()

    loop = asyncio.new_event_loop()
    loop.run_until_complete(serve())


@contextlib.contextmanager
def two_hosts(delay_ms: float, netem: bool):
    """Namespaces ``sup`` and ``bot`` on 10.87.x.1 and .2, ``delay_ms`` each way by netem
    (``netem``) or not at all (the caller relays). Yields (supervisor namespace, robot
    namespace, supervisor address, robot address)."""
    tag = uuid.uuid4().hex[:6]
    sup, bot = f"zbsup{tag}", f"zbbot{tag}"
    net = f"10.87.{int(tag[:2], 16)}"
    made = []
    try:
        for ns in (sup, bot):
            _ip("netns", "add", ns)
            made.append(ns)
            _ip("-n", ns, "link", "set", "lo", "up")
        _ip("link", "add", f"v{tag}a", "netns", sup, "type", "veth", "peer", "name",
            f"v{tag}b", "netns", bot)
        for ns, dev, addr in ((sup, f"v{tag}a", f"{net}.1"), (bot, f"v{tag}b", f"{net}.2")):
            _ip("-n", ns, "addr", "add", f"{addr}/24", "dev", dev)
            _ip("-n", ns, "link", "set", dev, "up")
            if delay_ms and netem:
                subprocess.run(["ip", "netns", "exec", ns, "tc", "qdisc", "add", "dev", dev,
                                "root", "netem", "delay", f"{delay_ms}ms"], check=True,
                               capture_output=True, timeout=30)
        yield sup, bot, f"{net}.1", f"{net}.2"
    finally:
        errors = []
        for ns in made:  # each one, even if another cannot be deleted
            try:
                _del_netns(ns)
            except RuntimeError as e:
                errors.append(str(e))
        if errors:
            raise RuntimeError("; ".join(errors))


def supervise(endpoint: str | None, steps: int, credentials_out: str | None) -> dict:
    """The supervisor's side: ``steps`` steps of fixed pseudo-random actions."""
    import numpy as np

    from supervisor_env.registration import make
    from supervisor_env.tasks import NavigationTask
    from transport import TransportConfig
    from transport.auth import write_credentials

    kw = {"max_episode_steps": 10**9, "terminate_on_collision": False}
    if endpoint is None:  # one host: the env starts its own controller on loopback
        env = make(NavigationTask, WORLD, "two-process", **kw)
    else:
        cfg = TransportConfig.listener(endpoint=endpoint, timeout_s=30.0)
        path = write_credentials(cfg.connector("EPUCK"))
        Path(credentials_out).write_text(str(path))
        env = make(NavigationTask, WORLD, "two-process", transport=cfg, external=True,
                   join_timeout=60, **kw)
    digest = hashlib.sha256()
    try:
        obs, _ = env.reset(seed=3)
        digest.update(np.asarray(obs).tobytes())
        rng = np.random.default_rng(0)
        t = time.perf_counter()
        for _ in range(steps):
            obs, r, *_ = env.step(rng.uniform(-1, 1, 2).astype(np.float32))
            digest.update(np.asarray(obs).tobytes() + np.float64(r).tobytes())
        rate = steps / (time.perf_counter() - t)
    finally:
        env.close()
    return {"steps": steps, "steps_per_s": rate, "digest": digest.hexdigest()}


def run(delay_ms: float, steps: int) -> dict:
    """One measurement: one host (``delay_ms`` None) or two namespaces."""
    py = [sys.executable, str(Path(__file__).resolve())]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    if delay_ms is None:
        out = subprocess.run([*py, "--supervise", "--steps", str(steps)], env=env, check=True,
                             capture_output=True, text=True, timeout=600).stdout
        return {"delay_ms": 0, **json.loads(out.splitlines()[-1])}
    netem = has_netem()
    with two_hosts(delay_ms, netem) as (sup, bot, addr, bot_addr):
        note = Path(f"/tmp/zenbots-netem-{uuid.uuid4().hex}")
        port = 7447
        s = subprocess.Popen(["ip", "netns", "exec", sup, *py, "--supervise", "--steps",
                              str(steps), "--endpoint", f"tcp/{addr}:{port}", "--credentials-out",
                              str(note)], env=env, stdout=subprocess.PIPE, text=True)
        robot = relayed = None
        try:
            deadline = time.monotonic() + 60
            while not (note.exists() and note.read_text()):
                if s.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError("the supervisor did not start listening")
                time.sleep(0.1)
            login = note.read_text()
            if not netem:  # the robot joins through the delaying relay in its namespace
                relayed = subprocess.Popen(["ip", "netns", "exec", bot, *py, "--relay",
                                            f"{bot_addr}:{port}", f"{addr}:{port}",
                                            str(delay_ms)], env=env)
                cred = json.loads(Path(login).read_text())
                cred["connect"] = [f"tcp/{bot_addr}:{port}"]
                Path(login).write_text(json.dumps(cred))
                time.sleep(1.0)
            robot = subprocess.Popen(["ip", "netns", "exec", bot, sys.executable, "-m", "zenbots",
                                      "robot", "--world", WORLD, "--robot", "EPUCK",
                                      "--credentials", login, "--timeout", "30"],
                                     env=env, stderr=subprocess.DEVNULL)
            out, _ = s.communicate(timeout=600)
        finally:
            for p in (s, robot, relayed):
                if p is not None and p.poll() is None:
                    p.kill()
                    p.wait(10)
            note.unlink(missing_ok=True)
        if s.returncode:
            raise RuntimeError(f"the supervisor failed (exit {s.returncode})")
        return {"delay_ms": delay_ms, "delay_by": "netem" if netem else "relay",
                "namespaces": [sup, bot], **json.loads(out.splitlines()[-1])}


def main() -> None:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(description=summary(__doc__))
    ap.add_argument("--delays", type=float, nargs="+", default=[1, 5, 20])
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--out")
    ap.add_argument("--supervise", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--endpoint", help=argparse.SUPPRESS)
    ap.add_argument("--credentials-out", help=argparse.SUPPRESS)
    ap.add_argument("--relay", nargs=3, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.relay:
        relay(a.relay[0], a.relay[1], float(a.relay[2]))
        return
    if a.supervise:
        print(json.dumps(supervise(a.endpoint, a.steps, a.credentials_out)))
        return
    rows = [run(None, a.steps)] + [run(d, a.steps) for d in a.delays]
    for r in rows:
        r["same_as_one_host"] = r["digest"] == rows[0]["digest"]
        print(f"delay {r['delay_ms']:g} ms each way: {r['steps_per_s']:.1f} steps/s, "
              f"{'bit-identical to one host' if r['same_as_one_host'] else 'DIFFERENT'}",
              file=sys.stderr)
    result = {"command": "python bench/netem.py " + " ".join(sys.argv[1:]), "world": WORLD,
              "rows": rows}
    print(json.dumps(result, indent=2))
    if a.out:
        Path(a.out).write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

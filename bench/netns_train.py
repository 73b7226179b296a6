"""Train with the robot on another host, from the command line only: two network
namespaces joined by a veth pair, ``zenbots train --listen tls/... --config ... --external``
in one and the ``zenbots robot`` command it prints in the other, over TLS with the
docs/zenoh files. With ``--compare RUN`` it checks that the run's episodes and policy are
those of ``RUN`` (the same command on one host), bit for bit.

    sudo .venv/bin/python bench/netns_train.py --out runs/far [--compare runs/near] \\
        -- --world examples/husky/world.toml --recipe tuned --steps 20000 --seed 0

Needs root (``ip netns``) and openssl. Prints one JSON object: wall clock, steps per
second, and the comparison.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs" / "zenoh"
sys.path.insert(0, str(Path(__file__).resolve().parent))


def zenbots(*args: str) -> list[str]:
    return [sys.executable, "-m", "zenbots", *args]


def render(name: str, tmp: Path, subs: dict) -> Path:
    """A docs/zenoh config with its placeholders filled in."""
    text = (DOCS / name).read_text()
    for old, new in subs.items():
        text = text.replace(old, new)
    out = tmp / name
    out.write_text(text)
    return out


def episodes(run: Path) -> list[tuple]:
    """Every episode's step and return, as the run logged them."""
    rows = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    return [(r["step"], r["ret"]) for r in rows if r["kind"] == "episode"]


def actor(run: Path) -> list[bytes]:
    """The latest checkpoint's actor weights."""
    import torch

    from agents.checkpoint import latest_checkpoint

    ck = torch.load(latest_checkpoint(run), weights_only=False)
    return [t.numpy().tobytes() for t in ck["agent"]["actor"].values()]


def train_across(train: list[str], out: Path, timeout: float = 3600) -> dict:
    """``zenbots train TRAIN --out OUT`` with its robot in another namespace, over TLS.
    Returns the join command it printed, the wall clock and both processes' stderr."""
    import netem

    with tempfile.TemporaryDirectory() as tmp_name, \
            netem.two_hosts(0, False) as (sup_ns, bot_ns, sup_ip, _):
        tmp = Path(tmp_name)
        subprocess.run(["sh", str(DOCS / "make-certs.sh"), sup_ip, str(tmp / "certs")],
                       check=True, capture_output=True, timeout=60)
        shutil.copy(DOCS / "credentials.txt", tmp / "credentials.txt")
        subs = {"/etc/zenbots": str(tmp), "SUPERVISOR_HOST:7447": f"{sup_ip}:7447"}
        sup_cfg, robot_cfg = render("supervisor.json5", tmp, subs), render("robot.json5",
                                                                           tmp, subs)
        t0 = time.monotonic()
        sup = subprocess.Popen(["ip", "netns", "exec", sup_ns, *zenbots(
            "train", *train, "--out", str(out), "--listen", f"tls/{sup_ip}:7447",
            "--config", str(sup_cfg), "--external")], stderr=subprocess.PIPE, text=True)
        robot = None
        try:
            lines: list[str] = []
            while not any(line.strip().startswith("zenbots robot") for line in lines):
                line = sup.stderr.readline()
                if not line and sup.poll() is not None or time.monotonic() - t0 > 120:
                    raise RuntimeError("the supervisor printed no join command:\n"
                                       + "".join(lines))
                lines.append(line)
            command = next(ln for ln in lines if ln.strip().startswith("zenbots robot"))
            args = command.split()[2:]
            args[args.index("ROBOT.json5")] = str(robot_cfg)
            robot = subprocess.Popen(["ip", "netns", "exec", bot_ns, *zenbots(
                "robot", *args, "--timeout", "60")], stderr=subprocess.PIPE, text=True)
            _, err = sup.communicate(timeout=timeout)
            _, robot_err = robot.communicate(timeout=60)
        finally:
            for p in (sup, robot):
                if p is not None and p.poll() is None:
                    p.kill()
                    p.wait(10)
        return {"join": command.strip(), "hint": "".join(lines), "wall_s":
                time.monotonic() - t0, "supervisor_exit": sup.returncode,
                "supervisor_err": err, "robot_exit": robot.returncode, "robot_err": robot_err}


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    p = argparse.ArgumentParser(description=summary(__doc__))
    p.add_argument("--out", required=True, help="the run directory to create")
    p.add_argument("--compare", help="a run of the same command on one host")
    p.add_argument("train", nargs=argparse.REMAINDER, help="-- then zenbots train's flags")
    args = p.parse_args(argv)
    train = args.train[1:] if args.train[:1] == ["--"] else args.train
    r = train_across(train, Path(args.out))
    summary = json.loads((Path(args.out) / "summary.json").read_text())
    result = {"command": ["zenbots", "train", *train], "join": r["join"],
              "wall_s": round(r["wall_s"], 1), "steps": summary["steps"],
              "steps_per_s": round(summary["steps"] / summary["wall_s"], 1),
              "supervisor_exit": r["supervisor_exit"], "robot_exit": r["robot_exit"]}
    if args.compare:
        near, far = Path(args.compare), Path(args.out)
        result["episodes"] = len(episodes(far))
        result["same_episodes"] = episodes(far) == episodes(near)
        result["same_policy"] = actor(far) == actor(near)
    print(json.dumps(result, indent=2))
    return 0 if r["supervisor_exit"] == 0 and r["robot_exit"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

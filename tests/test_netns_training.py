"""Training across two network namespaces over TLS, from the command line only: the
supervisor runs ``zenbots train --listen tls/... --config supervisor.json5 --external`` in
one namespace, the robot runs the ``zenbots robot`` command the supervisor printed in the
other, and the run's trajectory equals the same seed's run on one host (issue 33)."""

import json
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest
from test_multihost import DOCS, render
from test_netem import can_make_namespaces

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))

pytestmark = [pytest.mark.slow, pytest.mark.timeout(400),
              pytest.mark.skipif(not can_make_namespaces(), reason="needs ip netns (root)"),
              pytest.mark.skipif(shutil.which("openssl") is None,
                                 reason="openssl is needed to make the test certificates")]

WORLD = "nav_fixed_empty"
TRAIN = ["--world", WORLD, "--steps", "2000", "--seed", "3", "--max-episode-steps", "150",
         "--eval-every", "0", "--checkpoint-every", "2000", "--quiet"]


def zenbots(*args: str) -> list[str]:
    return [sys.executable, "-m", "zenbots", *args]


def episodes(run: Path) -> list[tuple]:
    """Every episode's return and length: the trajectory, as the run logged it."""
    rows = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines()]
    return [(r["step"], r["ret"]) for r in rows if r["kind"] == "episode"]


def weights(run: Path) -> list:
    import torch

    ck = torch.load(run / "checkpoints" / "step_000002000.pt", weights_only=False)
    return [t.numpy().tobytes() for t in ck["agent"]["actor"].values()]


def test_training_across_two_namespaces_over_tls_equals_one_host(tmp_path):
    import netem

    one = tmp_path / "one"
    subprocess.run(zenbots("train", *TRAIN, "--out", str(one)), check=True, timeout=300,
                   capture_output=True)
    with netem.two_hosts(0, False) as (sup_ns, bot_ns, sup_ip, _):
        subprocess.run(["sh", str(DOCS / "make-certs.sh"), sup_ip, str(tmp_path / "certs")],
                       check=True, capture_output=True)
        shutil.copy(DOCS / "credentials.txt", tmp_path / "credentials.txt")
        subs = {"/etc/zenbots": str(tmp_path), "SUPERVISOR_HOST:7447": f"{sup_ip}:7447"}
        sup_cfg = render("supervisor.json5", tmp_path, **subs)
        robot_cfg = render("robot.json5", tmp_path, **subs)
        far = tmp_path / "far"
        sup = subprocess.Popen(["ip", "netns", "exec", sup_ns, *zenbots(
            "train", *TRAIN, "--out", str(far), "--listen", f"tls/{sup_ip}:7447",
            "--config", str(sup_cfg), "--external")], stderr=subprocess.PIPE, text=True)
        robot = None
        try:
            lines, deadline = [], time.monotonic() + 120
            while not any(line.strip().startswith("zenbots robot") for line in lines):
                line = sup.stderr.readline()
                assert line or sup.poll() is None, "".join(lines)
                assert time.monotonic() < deadline, "".join(lines)
                lines.append(line)
            hint = "".join(lines)
            assert f"at tls/{sup_ip}:7447" in hint, hint
            command = next(ln for ln in lines if ln.strip().startswith("zenbots robot"))
            assert re.search(r"--run-id \w+ --connect tls/\S+ --config ROBOT\.json5", command)
            args = command.split()[2:]
            args[args.index("ROBOT.json5")] = str(robot_cfg)
            robot = subprocess.Popen(["ip", "netns", "exec", bot_ns, *zenbots(
                "robot", *args, "--timeout", "60")], stderr=subprocess.PIPE, text=True)
            _, err = sup.communicate(timeout=300)
            assert sup.returncode == 0, err
            _, robot_err = robot.communicate(timeout=60)
            assert robot.returncode == 0 and "the simulation ended" in robot_err, robot_err
        finally:
            for p in (sup, robot):
                if p is not None and p.poll() is None:
                    p.kill()
                    p.wait(10)
    assert len(episodes(one)) >= 10
    assert episodes(far) == episodes(one)  # the same seed, the same trajectory
    assert weights(far) == weights(one)  # and the same policy, bit for bit

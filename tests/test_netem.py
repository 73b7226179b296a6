"""A robot in another network namespace, its link delayed (bench/netem.py): the lockstep is
bit-identical to one host's, and the delay is really there (issue 20)."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))


def can_make_namespaces() -> bool:
    if shutil.which("ip") is None:
        return False
    r = subprocess.run(["ip", "netns", "add", "zbcheck"], capture_output=True)
    subprocess.run(["ip", "netns", "del", "zbcheck"], capture_output=True)
    return r.returncode == 0


pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(not can_make_namespaces(), reason="needs ip netns (root)")]


def test_a_robot_on_another_host_under_latency_steps_exactly_as_on_one():
    import netem

    one = netem.run(None, 30)
    far = netem.run(5, 30)
    assert far["digest"] == one["digest"]  # the same observations and rewards, bit for bit
    assert far["steps_per_s"] < 1000 / (4 * 5)  # four 5 ms hops a step: the delay applies
    assert one["steps_per_s"] > 3 * far["steps_per_s"]
    out = subprocess.run(["ip", "netns", "list"], capture_output=True, text=True).stdout
    # this run's namespaces are gone (another suite on the host may hold its own)
    assert len(far["namespaces"]) == 2 and not set(far["namespaces"]) & set(out.split())

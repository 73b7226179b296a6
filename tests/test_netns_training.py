"""Training across two network namespaces over TLS, from the command line only
(bench/netns_train.py): the supervisor runs ``zenbots train --listen tls/... --config
supervisor.json5 --external`` in one namespace, the robot runs the ``zenbots robot``
command the supervisor printed in the other, and the run equals the same seed's run on
one host, episode for episode and weight for weight (issue 33)."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from test_netem import can_make_namespaces

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))

pytestmark = [pytest.mark.slow, pytest.mark.timeout(400),
              pytest.mark.skipif(not can_make_namespaces(), reason="needs ip netns (root)"),
              pytest.mark.skipif(shutil.which("openssl") is None,
                                 reason="openssl is needed to make the test certificates")]

TRAIN = ["--world", "nav_fixed_empty", "--steps", "2000", "--seed", "3",
         "--max-episode-steps", "150", "--eval-every", "0", "--checkpoint-every", "2000",
         "--quiet"]


def test_training_across_two_namespaces_over_tls_equals_one_host(tmp_path):
    import netns_train

    one = tmp_path / "one"
    subprocess.run([sys.executable, "-m", "zenbots", "train", *TRAIN, "--out", str(one)],
                   check=True, timeout=300, capture_output=True)
    far = tmp_path / "far"
    r = netns_train.train_across(TRAIN, far, timeout=300)
    assert r["supervisor_exit"] == 0, r["supervisor_err"]
    assert r["robot_exit"] == 0 and "the simulation ended" in r["robot_err"], r["robot_err"]
    assert re.search(r"at tls/10\.87\.\d+\.1:7447: run", r["hint"]), r["hint"]
    assert re.search(r"--run-id \w+ --connect tls/\S+ --config ROBOT\.json5", r["join"])
    assert len(netns_train.episodes(one)) >= 10
    assert netns_train.episodes(far) == netns_train.episodes(one)  # the same trajectory
    assert netns_train.actor(far) == netns_train.actor(one)  # the same policy, bit for bit

"""The smaller findings of the second trust round (issue 34), each in its own shape."""

import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from zenbots.cli import main


def test_a_bad_reward_is_refused_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "run"
    assert main(["train", "--world", "nav_fixed_empty", "--reward", "bogus", "--out",
                 str(out)]) == 2
    assert "reward='bogus': expected one of" in capsys.readouterr().err
    assert not out.exists()  # no directory, no .lock


def test_a_run_that_fails_to_start_leaves_no_lock(tmp_path):
    from agents.lock import RunLock

    run = tmp_path / "run"
    try:
        with RunLock(run):
            raise RuntimeError("the env failed to build")
    except RuntimeError:
        pass
    assert not run.exists()
    run.mkdir()
    (run / "metrics.jsonl").write_text("")
    with RunLock(run):
        pass
    assert sorted(p.name for p in run.iterdir()) == [".lock", "metrics.jsonl"]  # a real run's


def test_processes_leave_no_temporary_urdf_folder():
    tmp = Path(tempfile.gettempdir())
    before = set(tmp.glob("zenbots-epuck-*"))
    code = "from worlds import Simulator, load_world\nSimulator(load_world('nav_fixed_empty'))"
    for _ in range(3):
        subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                       timeout=60)
    assert set(tmp.glob("zenbots-epuck-*")) == before


def test_another_runs_checkpoint_is_skipped_for_the_runs_own(tmp_path, capsys):
    import json
    import shutil

    a, b = tmp_path / "a", tmp_path / "b"
    common = ["--scheme", "single-process", "--steps", "60", "--warmup", "30",
              "--eval-every", "0", "--checkpoint-every", "30", "--max-episode-steps", "20",
              "--quiet"]
    assert main(["train", "--world", "nav_fixed_empty", *common, "--out", str(a)]) == 0
    assert main(["train", "--world", "lidar_nav", *common, "--out", str(b)]) == 0
    foreign = a / "checkpoints" / "step_000000090.pt"  # newest by name and by pointer
    shutil.copy(b / "checkpoints" / "step_000000060.pt", foreign)
    (a / "checkpoints" / "latest.json").write_text(json.dumps({"file": foreign.name,
                                                               "step": 90}))
    capsys.readouterr()
    assert main(["train", "--resume", str(a), "--steps", "90"]) == 0
    err = capsys.readouterr().err
    assert f"resuming from {a / 'checkpoints' / 'step_000000060.pt'}" in err
    assert f"{foreign}: not this run's checkpoint" in err and "Traceback" not in err


def test_transport_rows_reach_the_metrics_during_the_warm_up(tmp_path):
    """Drops during the warm-up (no losses yet) were never logged."""
    from corridor import SMALL, Corridor

    from agents.metrics import read_metrics
    from agents.train import TrainConfig, Trainer

    class Dropping(Corridor):
        transport_stats = {"radio_rejected": 7, "radio_dropped": 0, "step_rejected": 0,
                           "stale": 0}

    cfg = SMALL.replace(warmup_steps=10_000)  # the whole run is warm-up
    Trainer(Dropping, tmp_path, cfg, TrainConfig(120, eval_every=0, log_every=40),
            progress=False).run()
    rows = [r for r in read_metrics(tmp_path) if r["kind"] == "transport"]
    assert [r["step"] for r in rows] == [40, 80, 120] and rows[0]["radio_rejected"] == 7


def test_the_zenbots_program_exits_with_its_commands_code_and_its_output_whole(tmp_path):
    """``zenbots`` ends with os._exit once its command and exit hooks are done (fast:
    bench/kill_timing.py); its output, exit codes and hooks are a normal exit's."""
    import json

    run = [sys.executable, "-m", "zenbots"]
    out = subprocess.run([*run, "worlds", "--json"], capture_output=True, text=True,
                         timeout=60)
    assert out.returncode == 0 and len(json.loads(out.stdout)) >= 10  # all of it, flushed
    assert subprocess.run([*run, "--help"], capture_output=True, timeout=60).returncode == 0
    bad = subprocess.run([*run, "train", "--steps", "-1"], capture_output=True, text=True,
                         timeout=60)
    assert bad.returncode == 2 and "expected a positive integer" in bad.stderr
    missing = subprocess.run([*run, "eval", "--run", str(tmp_path / "none")],
                             capture_output=True, text=True, timeout=60)
    assert missing.returncode == 2 and "no run.json" in missing.stderr


def test_a_robots_step_is_bounded_by_the_worlds_control_step():
    """A robot's own key asked for ms=9,984 (under the 10 s cap) and changed the
    trajectory: a step is now at most the world's basic step, unless the world allows
    more."""
    import pytest

    from transport.errors import MalformedMessageError
    from transport.steplink import check_command

    cmd = {"e": 0, "s": 1, "ms": 9984, "cmd": {}}
    with pytest.raises(MalformedMessageError, match=r"ms=9984 is longer than the world "
                                                    r"allows \(32 ms"):
        check_command(dict(cmd), "k", 32, 32)
    assert check_command({**cmd, "ms": 64}, "k", 32, 64)["ms"] == 64


def test_a_world_that_allows_longer_steps_serves_them(tmp_path):
    import shutil

    import numpy as np

    from supervisor_env import make
    from worlds import WorldError, load_world

    folder = tmp_path / "r"
    shutil.copytree(Path(__file__).resolve().parents[1] / "examples" / "my_robot", folder)
    ctl = (folder / "controller.py").read_text()
    (folder / "controller.py").write_text(ctl.replace("super().__init__()",
                                                      "super().__init__(timestep=64)"))
    world = (folder / "world.toml").read_text()
    (folder / "world.toml").write_text(world.replace(
        'name = "my_world"', 'name = "my_world"\n\n[simulation]\nmax_step_ms = 64'))
    assert load_world(folder / "world.toml").simulation.max_step_ms == 64
    sys.modules.pop("task", None)
    sys.path.insert(0, str(folder))
    try:
        env = make("task:MyTask", folder / "world.toml", scheme="two-process")
        try:
            env.reset(seed=0)
            env.step(np.zeros(2, np.float32))
            assert env.unwrapped.simulator.steps == 2  # one 64 ms step: two basic steps
        finally:
            env.close()
    finally:
        sys.path.remove(str(folder))
        sys.modules.pop("task", None)
    (folder / "world.toml").write_text(world.replace(
        'name = "my_world"', 'name = "my_world"\n\n[simulation]\nmax_step_ms = 50'))
    with pytest.raises(WorldError, match="max_step_ms: 50 is not a multiple"):
        load_world(folder / "world.toml")


def test_queue_limits_and_the_send_deadline_are_settings():
    """A key's queue keeps at most TransportConfig.queue_messages messages and
    queue_bytes bytes, dropping the oldest and counting; a blocked send waits at most
    send_deadline_s (zenoh's wait_before_close)."""
    import json

    from transport import Receiver, TransportConfig
    from transport.codec import Packet, encode_packet
    from transport.session import LocalBus
    from transport.steplink import _Inbox, encode_message

    bus = LocalBus("zenbots/q")
    bus.config = TransportConfig(queue_messages=3, queue_bytes=200)
    inbox = _Inbox(bus, "zenbots/q/k", ("e", "s"))
    for s in range(1, 6):
        bus.put("zenbots/q/k", encode_message({"e": 0, "s": s}))
    assert [m["s"] for m in inbox.items] == [3, 4, 5] and inbox.rejected == 2
    bus.put("zenbots/q/k", encode_message({"e": 0, "s": 6, "pad": "x" * 160}))
    assert [m["s"] for m in inbox.items] == [5, 6]  # 3 messages, then 200 bytes, at most
    assert inbox.bytes <= 200 and inbox.rejected == 4

    rx = Receiver(bus, node="supervisor")
    rx.enable(32)
    for i in range(3):
        bus.put("zenbots/q/radio/R", encode_packet(Packet(0, i, 0, b"y" * 90, "R")))
    assert rx.getQueueLength() == 2 and rx.dropped == 1  # 3 x 90 bytes > 200

    cfg = TransportConfig.listener(send_deadline_s=1.5)
    zcfg, cleanup = cfg.zenoh_config(["R"])
    for p in cleanup:
        p.unlink()
    block = json.loads(zcfg.get_json("transport/link/tx/queue/congestion_control/block"))
    assert block["wait_before_close"] == 1_500_000
    with pytest.raises(ValueError, match="queue_bytes=0: expected an int >= 1"):
        TransportConfig(queue_bytes=0)

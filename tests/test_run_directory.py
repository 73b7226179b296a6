"""Run directories never lose data: damaged checkpoints fall back, bad records are named,
arguments are checked before anything is written, one trainer per directory."""

import json

import pytest

from agents.checkpoint import latest_checkpoint, load_checkpoint
from agents.lock import RunDirectoryInUseError, RunLock
from agents.metrics import read_metrics
from zenbots.cli import main
from zenbots.runs import RunSpec

BASE = ["--world", "nav_random_empty", "--scheme", "single-process", "--warmup", "50",
        "--seed", "1", "--eval-every", "0", "--checkpoint-every", "100",
        "--max-episode-steps", "60", "--log-every", "50", "--quiet"]


@pytest.fixture()
def run(tmp_path):
    """A 200-step run with checkpoints at steps 100 and 200."""
    out = tmp_path / "r"
    assert main(["train", *BASE, "--steps", "200", "--out", str(out)]) == 0
    return out


def test_a_truncated_latest_checkpoint_falls_back_to_the_older_one(run, capsys):
    latest = latest_checkpoint(run)
    assert latest.name == "step_000000200.pt"
    latest.write_bytes(latest.read_bytes()[:1000])  # a damaged disk, a partial copy
    capsys.readouterr()
    assert main(["train", "--resume", str(run), "--steps", "300"]) == 0
    err = capsys.readouterr().err
    assert "resuming from" in err and "step_000000100.pt" in err and "step_000000200.pt" in err
    assert load_checkpoint(latest_checkpoint(run))["step"] == 300
    steps = [r["step"] for r in read_metrics(run) if r["kind"] == "train"]
    assert steps == sorted(set(steps)) and steps[-1] == 300  # rows after 100 were replayed


def test_resume_from_a_chosen_checkpoint(run):
    older = run / "checkpoints" / "step_000000100.pt"
    assert main(["train", "--resume", str(run), "--checkpoint", str(older),
                 "--steps", "150"]) == 0
    assert load_checkpoint(latest_checkpoint(run))["step"] == 150
    assert main(["train", "--resume", str(run), "--checkpoint", str(run / "nope.pt")]) == 2


def test_a_garbage_pointer_is_named_and_skipped(run, capsys):
    (run / "checkpoints" / "latest.json").write_text("{not json")
    with pytest.raises(ValueError, match="latest.json: not a checkpoint pointer"):
        latest_checkpoint(run)
    capsys.readouterr()
    assert main(["train", "--resume", str(run), "--steps", "250"]) == 0
    assert "latest.json: not a checkpoint pointer" in capsys.readouterr().err


@pytest.mark.parametrize("text, message", [
    ("garbage", "run.json: not a run record"),
    ("[1, 2]", "run.json: not a run record"),
    ("UNKNOWN_TRAIN_KEY", "run.json: unknown training settings: bogus"),
])
def test_a_broken_run_record_is_named(run, text, message, capsys):
    path = run / "run.json"
    if text == "UNKNOWN_TRAIN_KEY":
        data = json.loads(path.read_text())
        data["train"]["bogus"] = 1
        text = json.dumps(data)
    path.write_text(text)
    with pytest.raises(ValueError, match=message):
        RunSpec.load(run)
    assert main(["train", "--resume", str(run)]) == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("bad", [["--seed", "-3"], ["--eval-every", "-1"], ["--warmup", "-5"],
                                 ["--steps", "0"]])
def test_bad_arguments_write_nothing(tmp_path, bad, capsys):
    out = tmp_path / "bad"
    args = [a for a in BASE if a not in ("--seed", "1")] if bad[0] == "--seed" else BASE
    with pytest.raises(SystemExit) as e:
        main(["train", *args, *bad, "--out", str(out)])
    assert e.value.code == 2 and bad[0] in capsys.readouterr().err
    assert not out.exists()


def test_out_must_be_a_directory_and_a_run_without_checkpoints_can_be_reused(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["train", *BASE, "--steps", "50", "--out", str(f)]) == 2
    assert "is a file" in capsys.readouterr().err
    out = tmp_path / "early"  # as a run killed before its first checkpoint leaves it
    out.mkdir()
    (out / "run.json").write_text("{}")
    (out / "metrics.jsonl").write_text('{"kind": "episode", "step": 7}\n')
    assert main(["train", *BASE, "--steps", "100", "--out", str(out)]) == 0
    assert RunSpec.load(out).train["total_steps"] == 100
    assert all(r["step"] != 7 for r in read_metrics(out))  # the old rows are gone
    assert main(["train", *BASE, "--steps", "100", "--out", str(out)]) == 2  # now it holds one
    assert "already holds a run" in capsys.readouterr().err


def test_one_trainer_per_directory_and_a_refused_resume_changes_nothing(run, capsys):
    before = (run / "run.json").read_text()
    with RunLock(run):
        assert main(["train", "--resume", str(run), "--steps", "400"]) == 2
        err = capsys.readouterr().err
        assert "is in use by another trainer (pid" in err
        with pytest.raises(RunDirectoryInUseError):
            RunLock(run).__enter__()
    assert (run / "run.json").read_text() == before  # the refused resume wrote nothing
    assert main(["train", "--resume", str(run), "--steps", "250"]) == 0  # the lock is gone


def test_stale_temporary_files_are_cleaned_at_start(run):
    stale = run / "checkpoints" / "step_000000300.pt.tmp"
    stale.write_bytes(b"half a checkpoint")
    assert main(["train", "--resume", str(run), "--steps", "210"]) == 0
    assert not stale.exists()

"""agents/checkpoint.py: atomic, kept, and loaded without running code."""
import json

import numpy as np
import pytest
import torch

from agents.checkpoint import latest_checkpoint, load_checkpoint, save_checkpoint


def test_an_interrupted_save_leaves_the_previous_checkpoint(tmp_path, monkeypatch):
    save_checkpoint(tmp_path, 10, {"step": 10, "w": torch.ones(3)})

    def dying_save(obj, f):
        f.write(b"half a checkpoint")
        raise KeyboardInterrupt  # killed mid-write

    monkeypatch.setattr(torch, "save", dying_save)
    with pytest.raises(KeyboardInterrupt):
        save_checkpoint(tmp_path, 20, {"step": 20})
    latest = latest_checkpoint(tmp_path)
    assert load_checkpoint(latest)["step"] == 10
    assert not list((tmp_path / "checkpoints").glob("*.tmp"))
    (tmp_path / "checkpoints" / "latest.json").write_text(json.dumps({"file": "gone.pt"}))
    with pytest.raises(FileNotFoundError, match="gone.pt, which is missing"):
        latest_checkpoint(tmp_path)


def test_checkpoints_keep_the_newest_two(tmp_path):
    for step in (1, 2, 3):
        save_checkpoint(tmp_path, step, {"step": step})
    names = sorted(p.name for p in (tmp_path / "checkpoints").glob("*.pt"))
    assert names == ["step_000000002.pt", "step_000000003.pt"]


class _Payload:
    """Unpickling it would run code."""

    def __reduce__(self):
        import os

        return (os.system, ("echo pwned > /dev/null",))


def test_a_checkpoint_that_would_run_code_is_refused(tmp_path):
    import torch

    from agents.checkpoint import load_checkpoint

    good = tmp_path / "good.pt"
    torch.save({"step": 3, "buffer": np.arange(4, dtype=np.float32),
                "rng": np.random.default_rng(0).bit_generator.state}, good)
    assert load_checkpoint(good)["step"] == 3
    bad = tmp_path / "bad.pt"
    torch.save({"step": 3, "evil": _Payload()}, bad)
    with pytest.raises(ValueError, match="bad.pt: not a readable checkpoint"):
        load_checkpoint(bad)

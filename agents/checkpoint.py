"""Atomic checkpoints: a kill during a save never leaves the latest one unreadable.

``<dir>/checkpoints/step_<N>.pt`` is written to a temporary file, flushed to disk and
renamed into place; only then is ``latest.json`` (also replaced atomically) pointed at
it. The newest ``keep`` checkpoints are kept. :func:`resume_point` falls back to the
newest loadable one when the latest is damaged, and says so. ``best.pt`` holds the policy
of the best periodic evaluation so far (networks only: it evaluates, it does not resume).
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable
from pathlib import Path

import torch


def _atomic_write(path: Path, write) -> None:
    tmp = path.with_name(path.name + ".tmp")
    try:
        with open(tmp, "wb") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def save_checkpoint(run_dir: Path, step: int, state: dict, keep: int = 2) -> Path:
    ckdir = Path(run_dir) / "checkpoints"
    ckdir.mkdir(parents=True, exist_ok=True)
    path = ckdir / f"step_{step:09d}.pt"
    _atomic_write(path, lambda f: torch.save(state, f))
    _atomic_write(ckdir / "latest.json",
                  lambda f: f.write(json.dumps({"file": path.name, "step": step}).encode()))
    for old in sorted(ckdir.glob("step_*.pt"))[:-keep]:
        old.unlink(missing_ok=True)
    return path


BEST = "best.pt"


def save_best(run_dir: Path, state: dict) -> Path:
    """Write ``state`` (a policy and the evaluation that chose it) as the run's best."""
    ckdir = Path(run_dir) / "checkpoints"
    ckdir.mkdir(parents=True, exist_ok=True)
    path = ckdir / BEST
    _atomic_write(path, lambda f: torch.save(state, f))
    return path


def latest_checkpoint(run_dir: Path) -> Path:
    ckdir = Path(run_dir) / "checkpoints"
    pointer = ckdir / "latest.json"
    if not pointer.is_file():
        raise FileNotFoundError(f"{run_dir}: no checkpoint (expected {pointer}); is this a "
                                "zenbots run directory?")
    try:
        name = json.loads(pointer.read_text())["file"]
        if not (isinstance(name, str) and name == Path(name).name):
            raise ValueError(f"bad file name {name!r}")
    except (ValueError, KeyError, TypeError) as e:
        raise ValueError(f"{pointer}: not a checkpoint pointer ({e})") from None
    path = ckdir / name
    if not path.is_file():
        raise FileNotFoundError(f"{pointer} names {path.name}, which is missing")
    return path


def _numpy_globals() -> list:
    """What a checkpoint's numpy arrays (buffer, RNG states) unpickle through: array
    reconstruction and dtypes, nothing that can run code."""
    import importlib

    import numpy as np

    core = importlib.import_module("numpy._core.multiarray" if hasattr(np, "_core")
                                   else "numpy.core.multiarray")
    dtypes = {type(np.dtype(t)) for t in ("f2", "f4", "f8", "i1", "i2", "i4", "i8", "u1",
                                           "u2", "u4", "u8", "?")}
    return [core._reconstruct, np.ndarray, np.dtype, *dtypes, bytes]


def load_checkpoint(path: Path) -> dict:
    """A checkpoint's state, unpickled with ``weights_only=True`` and numpy's array types
    allowed: a foreign run directory cannot run code when it is loaded."""
    try:
        with torch.serialization.safe_globals(_numpy_globals()):
            return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as e:
        first = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
        raise ValueError(f"{path}: not a readable checkpoint, or one holding more than "
                         f"tensors, arrays and plain values ({first[:200]})") from None


def clean_stale(run_dir: Path) -> list[Path]:
    """Remove the ``*.tmp`` files a kill during a save left behind; returns them."""
    stale = sorted((Path(run_dir) / "checkpoints").glob("*.tmp"))
    for path in stale:
        path.unlink(missing_ok=True)
    return stale


def resume_point(run_dir: Path, checkpoint: str | Path | None = None,
                 use: Callable[[dict], None] | None = None) -> tuple[Path, dict]:
    """The checkpoint to resume from and its state: ``checkpoint`` if given, else the
    latest, else (the latest damaged, missing or not this run's) the newest older one
    that loads, with a warning naming what was skipped and why. ``use(state)`` loads a
    state into the trainer; a state it refuses (another run's: other shapes or keys) is
    skipped as a damaged one is."""
    def load(path: Path) -> dict:
        state = load_checkpoint(path)
        if use is not None:
            try:
                use(state)
            except (RuntimeError, ValueError, KeyError, TypeError, IndexError) as e:
                first = (str(e).strip().splitlines() or [type(e).__name__])[0][:160]
                raise ValueError(f"{path}: not this run's checkpoint ({first})") from None
        return state

    if checkpoint is not None:
        path = Path(checkpoint)
        if not path.is_file():
            raise FileNotFoundError(f"--checkpoint {path}: no such file")
        return path, load(path)
    problems, tried = [], []
    try:
        tried.append(latest_checkpoint(run_dir))
    except (FileNotFoundError, ValueError) as e:
        problems.append(str(e))
    older = sorted((Path(run_dir) / "checkpoints").glob("step_*.pt"), reverse=True)
    tried += [p for p in older if p not in tried]
    for path in tried:
        try:
            state = load(path)
        except ValueError as e:
            problems.append(str(e))
            continue
        if problems:
            print(f"zenbots: resuming from {path}: " + "; ".join(problems), file=sys.stderr)
        return path, state
    detail = f" ({'; '.join(problems)})" if problems else ""
    if tried:  # files there, none of them loads as this run's
        raise ValueError(f"{run_dir}: no loadable checkpoint{detail}")
    raise FileNotFoundError(f"{run_dir}: no loadable checkpoint{detail}")
